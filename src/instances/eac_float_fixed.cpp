// A precompiled solver instantiation of the eacik library (eacik/instances.hpp).
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmSolver<3, 8, float>;
template class DualArmIk<3, 8, EacLaw, RotationVector, float>;
}  // namespace eacik
