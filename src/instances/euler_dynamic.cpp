// Precompiled solver instantiations of the eacik library (eacik/instances.hpp): ZNN, DLS and the
// relative-first law with Euler ZYX, run-time sizes. In one file, so that the stages they share
// compile once.
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, ZnnLaw, EulerZYX, double>;
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, DlsLaw, EulerZYX, double>;
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, SyncLaw, EulerZYX, double>;
}  // namespace eacik
