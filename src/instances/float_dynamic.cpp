// Precompiled solver instantiations of the eacik library (eacik/instances.hpp): ZNN, DLS and the
// relative-first law in float, run-time sizes. In one file, so that the stages they share compile
// once.
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, ZnnLaw, RotationVector, float>;
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, DlsLaw, RotationVector, float>;
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, SyncLaw, RotationVector, float>;
}  // namespace eacik
