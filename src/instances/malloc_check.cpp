// Whether the instances of this library carry Eigen's allocation check: compiled with
// EIGEN_RUNTIME_NO_MALLOC and without NDEBUG, as the other files of the same library are.
namespace eacik::instances {

/// True when Eigen's run-time allocation check is compiled into this library (test_no_alloc).
bool eigen_malloc_check_armed() noexcept {
#if defined(EIGEN_RUNTIME_NO_MALLOC) && !defined(NDEBUG)
  return true;
#else
  return false;
#endif
}

}  // namespace eacik::instances
