// The double-precision solver instantiations precompiled in the eacik library (src/instances/):
// a file that uses one of them compiles in seconds instead of instantiating the whole pipeline
// itself. The float ones are declared in <eacik/float.hpp>. Other sizes, laws, conventions and
// scalars are instantiated from the headers as usual.
#pragma once

#include "eacik/solver.hpp"

// Every law (EacLaw, ZnnLaw, DlsLaw, SyncLaw) with the orientation convention O in the scalar S.
#define EACIK_INSTANCE_LAWS(NB, NA, O, S)                \
  extern template class DualArmIk<NB, NA, EacLaw, O, S>; \
  extern template class DualArmIk<NB, NA, ZnnLaw, O, S>; \
  extern template class DualArmIk<NB, NA, DlsLaw, O, S>; \
  extern template class DualArmIk<NB, NA, SyncLaw, O, S>;

namespace eacik {
extern template class DualArmSolver<Eigen::Dynamic, Eigen::Dynamic, double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, EacLaw, RotationVector, double>;
// eacik/dynamic.hpp declares DynamicEacIk only: each declaration here instantiates its class in
// every file that includes this header, and the others need Eigen modules it leaves out.
#ifndef EACIK_DYNAMIC_ONLY
// Every law with either convention, at run-time sizes and the shipped robot's (3 torso joints, 8
// per arm).
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, ZnnLaw, RotationVector, double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, DlsLaw, RotationVector, double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, SyncLaw, RotationVector, double>;
EACIK_INSTANCE_LAWS(Eigen::Dynamic, Eigen::Dynamic, EulerZYX, double)
extern template class DualArmSolver<3, 8, double>;
EACIK_INSTANCE_LAWS(3, 8, RotationVector, double)
EACIK_INSTANCE_LAWS(3, 8, EulerZYX, double)
#endif
}  // namespace eacik
