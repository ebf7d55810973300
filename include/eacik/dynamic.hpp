// A light entry point for a file that uses only DynamicEacIk, the run-time-size EAC-IK that
// libeacik precompiles (directly or as a DualArmSolver<Eigen::Dynamic, Eigen::Dynamic>), with the
// models, topologies, URDF loading, parameters and the step's types. It declares what
// <eacik/eacik.hpp> declares, but leaves out Eigen's Geometry and Eigenvalues modules, which that
// solver needs only inside libeacik, and the other instances' extern template declarations, each
// of which instantiates its class in every file that includes it: such a file compiles in about
// four fifths of the time (docs/performance.md, "Compile cost for a user").
//
// What needs the modules left out is declared but not usable in such a file: the kinematics'
// evaluation (kinematics().compute()), make_solver(), solve_static(), the helpers of
// orientation.hpp and eac.hpp, joint_motion(), and any other solver instantiation. A file that
// needs them includes <eacik/eacik.hpp> instead. This header takes effect only when it comes
// before every other eacik header, and a file that includes it does not get the full headers by
// including <eacik/eacik.hpp> after it.
#pragma once

#ifndef EACIK_DYNAMIC_ONLY
#define EACIK_DYNAMIC_ONLY
#endif

#include "eacik/eacik.hpp"
