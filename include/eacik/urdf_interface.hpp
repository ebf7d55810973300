// urdfdom at eacik's boundary: its parser made safe for any text, and a Model built from a parsed
// urdfdom model (needs urdfdom's headers).
#pragma once

#include <urdf_model/model.h>

#include <cstddef>
#include <memory>
#include <string>

#include "eacik/model.hpp"

namespace eacik {

namespace detail {
/// NUL bytes appended to the text handed to urdfdom's parser (TinyXML 2.6): twice the longest
/// UTF-8 sequence it skips at once (4 bytes), also across the string's terminator.
constexpr std::size_t kTinyXmlPadding = 8;
}  // namespace detail

/// urdf::parseURDF(xml) on a copy of `xml` followed by detail::kTinyXmlPadding NUL bytes. In a
/// document declared UTF-8 (`<?xml ...?>` without another encoding, the usual URDF header),
/// TinyXML 2.6 skips a character by the length its lead byte announces without looking for the
/// end, so text that ends inside such a sequence (a truncated or corrupt file) is read past its
/// buffer; the padding ends it within. Returns what urdfdom returns (null for a document it
/// rejects) and logs through console_bridge as it does. Text after a NUL byte in `xml` is not
/// XML; load_urdf_string() refuses it, this function leaves it to urdfdom.
std::shared_ptr<urdf::ModelInterface> parse_urdfdom(const std::string& xml);

/// Build a Model from a urdf::ModelInterface. Throws ModelError naming the offending element:
/// checks that urdfdom leaves out (self-parented joints, zero axes, inverted limits,
/// non-positive velocity limits, kinematic loops).
Model model_from_urdf(const urdf::ModelInterface& urdf_model);

}  // namespace eacik
