// Building a Model from URDF (compiled part of eacik, uses urdfdom).
#pragma once

#include <string>

#include "eacik/errors.hpp"
#include "eacik/model.hpp"

namespace eacik {

/// Parse a URDF file into a Model. Throws ModelError naming the file and the offending element.
Model load_urdf_file(const std::string& path);

/// Parse a URDF document held in a string. Throws ModelError naming the offending element.
Model load_urdf_string(const std::string& xml);

}  // namespace eacik
