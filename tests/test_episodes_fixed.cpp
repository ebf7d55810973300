// Limit episodes (episodes.hpp) with fixed-size solvers: robots of two torso joints and two
// 7-joint arms, every method with its recommended parameters (instantiated here: the precompiled
// fixed sizes are the shipped robot's, <3, 8>).
#include <gtest/gtest.h>

#include "episodes.hpp"

namespace {

template <typename Solver>
void expect_fixed_recovery(const char* method) {
  const eacik_test::SeedRange seeds = eacik_test::seed_range(1, 50);
  const auto rep = eacik_test::sweep<Solver>(seeds, eacik::SolverParams::recommended(), {2, 7});
  std::cout << rep.table(method);
  EXPECT_EQ(rep.failures, 0) << rep.failures << " of " << seeds.count << " episodes failed:\n"
                             << rep.first_failures;
}

TEST(EpisodesFixedSize, EacRecovers) {
  expect_fixed_recovery<eacik::EacIk<2, 7>>("eac<2,7>");
}
TEST(EpisodesFixedSize, ZnnRecovers) {
  expect_fixed_recovery<eacik::ZnnIk<2, 7>>("znn<2,7>");
}
TEST(EpisodesFixedSize, DlsRecovers) {
  expect_fixed_recovery<eacik::DlsIk<2, 7>>("dls<2,7>");
}

}  // namespace
