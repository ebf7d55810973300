// Whether Eigen's run-time allocation check is compiled in with this library's flags, which its
// instance files share: EIGEN_RUNTIME_NO_MALLOC defined, and eigen_assert not compiled out.
#include <Eigen/Core>

namespace eacik::instances {

/// True when Eigen's allocation check is armed in this library's code (test_no_alloc).
bool eigen_malloc_check_armed() noexcept {
#if defined(EIGEN_RUNTIME_NO_MALLOC) && !defined(EIGEN_NO_DEBUG)
  return true;
#else
  return false;
#endif
}

}  // namespace eacik::instances
