// A precompiled solver instantiation of the eacik library (eacik/instances.hpp).
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmSolver<Eigen::Dynamic, Eigen::Dynamic, float>;
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, EacLaw, RotationVector, float>;
}  // namespace eacik
