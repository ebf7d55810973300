// The control-loop step performs no heap allocation: global operator new is counted, and Eigen's
// own check (EIGEN_RUNTIME_NO_MALLOC) is armed during the loop. These files instantiate the
// solvers themselves (no precompiled instances), so that the check is compiled into them; one
// solver type per file keeps the build parallel.
#include <cstdlib>
#include <new>

#include "no_alloc_check.hpp"

std::atomic<long> eacik_test::g_allocations{0};

// The replacement operator new is malloc-based, so its operator delete is free-based; GCC cannot
// see that they are a pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  ++eacik_test::g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

TEST(NoAlloc, EacIkFixed) {
  eacik_test::expect_no_allocation<eacik::EacIk<3, 8>>();
}
