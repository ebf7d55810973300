// The solver instantiations precompiled in the eacik library (src/instances/): a file that uses
// one of them compiles in seconds instead of instantiating the whole pipeline itself. Other
// sizes, laws, conventions and scalars are instantiated from the headers as usual.
#pragma once

#include "eacik/solver.hpp"

namespace eacik {
extern template class DualArmSolver<Eigen::Dynamic, Eigen::Dynamic, double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, EacLaw, RotationVector, double>;
// eacik/dynamic.hpp declares DynamicEacIk only: each declaration here instantiates its class in
// every file that includes this header, and the others need Eigen modules it leaves out.
#ifndef EACIK_DYNAMIC_ONLY
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, EacLaw, EulerZYX, double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, ZnnLaw, RotationVector, double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, DlsLaw, RotationVector, double>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, SyncLaw, RotationVector, double>;
extern template class DualArmSolver<3, 8, double>;
extern template class DualArmIk<3, 8, EacLaw, RotationVector, double>;
extern template class DualArmIk<3, 8, EacLaw, EulerZYX, double>;
extern template class DualArmIk<3, 8, ZnnLaw, RotationVector, double>;
extern template class DualArmIk<3, 8, DlsLaw, RotationVector, double>;
extern template class DualArmIk<3, 8, SyncLaw, RotationVector, double>;
// EAC-IK in single precision (Scalar = float), run-time and the shipped robot's sizes.
extern template class DualArmSolver<Eigen::Dynamic, Eigen::Dynamic, float>;
extern template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, EacLaw, RotationVector, float>;
extern template class DualArmSolver<3, 8, float>;
extern template class DualArmIk<3, 8, EacLaw, RotationVector, float>;
#endif
}  // namespace eacik
