// Precompiled solver instantiations of the eacik library (eacik/instances.hpp): every law with
// Euler ZYX in float, run-time sizes. In one file, so that the stages they share compile once.
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, EacLaw, EulerZYX, float>;
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, ZnnLaw, EulerZYX, float>;
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, DlsLaw, EulerZYX, float>;
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, SyncLaw, EulerZYX, float>;
}  // namespace eacik
