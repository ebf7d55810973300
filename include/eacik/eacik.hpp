// eacik: real-time bimanual inverse kinematics for humanoid upper bodies. Umbrella header.
#pragma once

#include "eacik/eac.hpp"
#include "eacik/errors.hpp"
#include "eacik/kinematics.hpp"
#include "eacik/model.hpp"
#include "eacik/orientation.hpp"
#include "eacik/params.hpp"
#include "eacik/shaper.hpp"
#include "eacik/solver.hpp"
#include "eacik/static_solve.hpp"
#include "eacik/topology.hpp"
#include "eacik/types.hpp"
#include "eacik/urdf.hpp"
