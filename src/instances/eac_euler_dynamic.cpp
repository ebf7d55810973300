// Precompiled solver instantiation for the project's own tests, examples and benchmarks.
#include "eacik/solver.hpp"

namespace eacik {
template class DualArmIk<Eigen::Dynamic, Eigen::Dynamic, Method::EacIk, EulerZYX, double>;
}  // namespace eacik
