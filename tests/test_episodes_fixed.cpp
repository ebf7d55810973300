// Limit episodes (episodes.hpp) with a fixed-size solver: robots of two torso joints and two
// 7-joint arms.
#include <gtest/gtest.h>

#include "episodes.hpp"

namespace {

using FixedEac = eacik::EacIk<2, 7>;

TEST(EpisodesFixedSize, EacRecovers) {
  const eacik_test::SeedRange seeds = eacik_test::seed_range(1, 50);
  const auto rep = eacik_test::sweep<FixedEac>(seeds, eacik::SolverParams::recommended(), {2, 7});
  std::cout << rep.table("eac<2,7>");
  EXPECT_EQ(rep.failures, 0) << rep.failures << " of " << seeds.count << " episodes failed:\n"
                             << rep.first_failures;
}

}  // namespace
