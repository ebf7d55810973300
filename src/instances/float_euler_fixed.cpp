// Precompiled solver instantiations of the eacik library (eacik/instances.hpp): every law with
// Euler ZYX in float, the shipped robot's sizes. In one file, so that the stages they share compile
// once.
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmIk<3, 8, EacLaw, EulerZYX, float>;
template class DualArmIk<3, 8, ZnnLaw, EulerZYX, float>;
template class DualArmIk<3, 8, DlsLaw, EulerZYX, float>;
template class DualArmIk<3, 8, SyncLaw, EulerZYX, float>;
}  // namespace eacik
