// The control-loop step performs no heap allocation: every operator new and every malloc-family
// call from the program and the static eacik library is counted (count_new.cpp), and where the
// build leaves assertions on (the sanitizer build), Eigen's own check (EIGEN_RUNTIME_NO_MALLOC) is
// armed during the loop as well.
#include "no_alloc_check.hpp"

// The solver code runs from the linked instances: the count must see allocations made there, or
// the tests below could not see an Eigen allocation in the step. A run-time-size solver's
// constructor sizes Eigen vectors with malloc, in the precompiled constructor.
TEST(NoAlloc, CountSeesTheLibrarysAllocations) {
  using Solver = eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic>;
  const auto& robot = eacik_test::PaperRobot::get();
  const long before = eacik_test::g_allocations.load();
  {
    Solver ik(robot.model, robot.topo, eacik::SolverParams::paper());
    EXPECT_EQ(ik.num_joints(), 16);
  }
  EXPECT_GT(eacik_test::g_allocations.load() - before, 10)
      << "the allocation count does not see the library's code (is eacik a shared library here? "
         "the --wrap link options only reach static libraries)";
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
TEST(NoAlloc, SyncFixed) {
  eacik_test::expect_no_allocation<eacik::SyncIk<3, 8>>();
}
TEST(NoAlloc, SyncDynamic) {
  eacik_test::expect_no_allocation<eacik::SyncIk<Eigen::Dynamic, Eigen::Dynamic>>();
}
TEST(NoAlloc, EacIkDynamic) {
  eacik_test::expect_no_allocation<eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic>>();
}
TEST(NoAlloc, DlsDynamic) {
  eacik_test::expect_no_allocation<eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic>>();
}
