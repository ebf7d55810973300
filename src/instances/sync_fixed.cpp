// A precompiled solver instantiation of the eacik library (eacik/instances.hpp).
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmIk<3, 8, SyncLaw, RotationVector, double>;
}  // namespace eacik
