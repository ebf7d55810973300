// Building a Model from an already parsed urdfdom model (needs urdfdom's headers).
#pragma once

#include <urdf_model/model.h>

#include "eacik/model.hpp"

namespace eacik {

/// Build a Model from a urdf::ModelInterface. Throws ModelError naming the offending element:
/// checks that urdfdom leaves out (self-parented joints, zero axes, inverted limits,
/// non-positive velocity limits, kinematic loops).
Model model_from_urdf(const urdf::ModelInterface& urdf_model);

}  // namespace eacik
