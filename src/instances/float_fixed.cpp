// Precompiled solver instantiations of the eacik library (eacik/instances.hpp): ZNN, DLS and the
// relative-first law in float, the shipped robot's sizes. In one file, so that the stages they
// share compile once.
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmIk<3, 8, ZnnLaw, RotationVector, float>;
template class DualArmIk<3, 8, DlsLaw, RotationVector, float>;
template class DualArmIk<3, 8, SyncLaw, RotationVector, float>;
}  // namespace eacik
