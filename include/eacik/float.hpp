// The library with its solvers in single precision (Scalar = float) precompiled: every law
// (EacLaw, ZnnLaw, DlsLaw, SyncLaw) with either orientation convention, at run-time sizes and the
// shipped robot's (3 torso joints, 8 per arm), from libeacik (src/instances/). A file that uses a
// float solver includes this header (it includes <eacik/eacik.hpp>); without it, the solver is
// instantiated in that file, which then compiles for tens of seconds. <eacik/eacik.hpp> does not
// declare these: each declaration instantiates its class, with every Eigen type of it in float, in
// every file that includes it (docs/performance.md, "Compile cost for a user").
#pragma once

#ifdef EACIK_DYNAMIC_ONLY
#error "<eacik/float.hpp> needs the whole library: include it instead of <eacik/dynamic.hpp>"
#endif

#include "eacik/eacik.hpp"

namespace eacik {
extern template class DualArmSolver<Eigen::Dynamic, Eigen::Dynamic, float>;
EACIK_INSTANCE_LAWS(Eigen::Dynamic, Eigen::Dynamic, RotationVector, float)
EACIK_INSTANCE_LAWS(Eigen::Dynamic, Eigen::Dynamic, EulerZYX, float)
extern template class DualArmSolver<3, 8, float>;
EACIK_INSTANCE_LAWS(3, 8, RotationVector, float)
EACIK_INSTANCE_LAWS(3, 8, EulerZYX, float)
}  // namespace eacik
