// The symmetric eigen-decompositions of eacik/decompositions.hpp, compiled once for the sizes and
// scalars that header declares extern.
#include "eacik/decompositions.hpp"

namespace eacik {
EACIK_EIGEN_DECOMPOSITIONS()
}  // namespace eacik
