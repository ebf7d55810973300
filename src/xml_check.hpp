// Well-formedness diagnosis of XML text, for parser messages with a line and column (internal).
#pragma once

#include <string>

namespace eacik {
namespace detail {

/// The first well-formedness problem of `xml`: "line L, column C: ..." (1-based, columns in
/// characters), or "the document ends early (truncated?) at line L, column C, inside ...", or a
/// note that the document has no element; "" when this check finds none. It reads elements,
/// attributes (quoted or not, as TinyXML does), comments, CDATA sections, processing
/// instructions and declarations; text after the root element is ignored, as TinyXML ignores it.
std::string xml_problem(const std::string& xml);

}  // namespace detail
}  // namespace eacik
