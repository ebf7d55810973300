// The LDL^T factors and solves of eacik/decompositions.hpp, compiled once for the sizes and
// scalars that header declares extern.
#include "eacik/decompositions.hpp"

namespace eacik {
EACIK_LDLT_DECOMPOSITIONS()
}  // namespace eacik
