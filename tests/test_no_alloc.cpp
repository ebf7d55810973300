// The control-loop step performs no heap allocation: global operator new is counted, and Eigen's
// own check (EIGEN_RUNTIME_NO_MALLOC) is armed during the loop, in the precompiled solver code as
// well (tests/CMakeLists.txt; NoAllocDeathTest.EigenCheckIsArmed shows it is).
#include <cstdlib>
#include <new>

#include "no_alloc_check.hpp"

std::atomic<long> eacik_test::g_allocations{0};

// The replacement operator new is malloc-based, so its operator delete is free-based; GCC cannot
// see that they are a pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

// Every non-aligned form is replaced, the nothrow ones included. Without a sanitizer, libstdc++'s
// nothrow forms call the replaced throwing ones anyway; under AddressSanitizer every form not
// replaced here is the sanitizer's own, and a block from its nothrow new (as
// std::get_temporary_buffer takes) freed by the free()-based delete below would be reported as an
// allocation-deallocation mismatch. The aligned (std::align_val_t) forms are left alone, a
// matched set from libstdc++ or the sanitizer, and are not counted: without AVX no Eigen type is
// aligned beyond the default 16 bytes, so nothing in eacik asks for them.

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
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++eacik_test::g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}

namespace eacik::instances {
bool eigen_malloc_check_armed() noexcept;  // src/instances/malloc_check.cpp
}

// The solver code runs from the linked instances: they must carry Eigen's check too, or the
// tests below could not see an Eigen allocation there (the flag is compiled with their flags).
// Then the check must stop a run-time-size solver's constructor, which sizes Eigen vectors.
TEST(NoAllocDeathTest, EigenCheckIsArmed) {
  ASSERT_TRUE(eacik::instances::eigen_malloc_check_armed())
      << "the linked solver instances are compiled without Eigen's allocation check";
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  using Solver = eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic>;
  const auto& robot = eacik_test::PaperRobot::get();
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Solver ik(robot.model, robot.topo, eacik::SolverParams::paper());
      },
      "heap allocation is forbidden");
}

TEST(NoAlloc, EacIkFixed) {
  eacik_test::expect_no_allocation<eacik::EacIk<3, 8>>();
}
TEST(NoAlloc, EacIkEuler) {
  eacik_test::expect_no_allocation<eacik::EacIk<3, 8, eacik::EulerZYX>>();
}
TEST(NoAlloc, ZnnFixed) {
  eacik_test::expect_no_allocation<eacik::ZnnIk<3, 8>>();
}
TEST(NoAlloc, EacIkDynamic) {
  eacik_test::expect_no_allocation<eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic>>();
}
TEST(NoAlloc, DlsDynamic) {
  eacik_test::expect_no_allocation<eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic>>();
}
