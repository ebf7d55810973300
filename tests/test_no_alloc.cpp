// The control-loop step performs no heap allocation: global operator new is counted, and Eigen's
// own check (EIGEN_RUNTIME_NO_MALLOC) is armed during the loop, in the precompiled solver code as
// well (tests/CMakeLists.txt; NoAllocDeathTest.EigenCheckIsArmed shows it is).
#include "no_alloc_check.hpp"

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
