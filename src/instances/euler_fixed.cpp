// Precompiled solver instantiations of the eacik library (eacik/instances.hpp): ZNN, DLS and the
// relative-first law with Euler ZYX, the shipped robot's sizes. In one file, so that the stages
// they share compile once.
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmIk<3, 8, ZnnLaw, EulerZYX, double>;
template class DualArmIk<3, 8, DlsLaw, EulerZYX, double>;
template class DualArmIk<3, 8, SyncLaw, EulerZYX, double>;
}  // namespace eacik
