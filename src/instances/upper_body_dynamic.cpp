// A precompiled solver instantiation of the eacik library (eacik/upper_body.hpp).
#include "eacik/upper_body.hpp"

namespace eacik {
template class UpperBodyIk<Eigen::Dynamic, Eigen::Dynamic, RotationVector, double>;
}  // namespace eacik
