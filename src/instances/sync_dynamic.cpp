// A precompiled solver instantiation of the eacik library (eacik/instances.hpp).
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, SyncLaw, RotationVector, double>;
}  // namespace eacik
