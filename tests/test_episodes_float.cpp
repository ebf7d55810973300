// Limit episodes (episodes.hpp) with the solver in float.
#include <gtest/gtest.h>

#include "episodes.hpp"

namespace {

using FloatEac = eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic, eacik::RotationVector, float>;

TEST(EpisodesFloat, DISABLED_EacRecovers) {
  const eacik_test::SeedRange seeds = eacik_test::seed_range(1, 50);
  const auto rep = eacik_test::sweep<FloatEac>(seeds, eacik::SolverParams::recommended());
  std::cout << rep.table("eac_float");
  EXPECT_EQ(rep.failures, 0) << rep.failures << " of " << seeds.count << " episodes failed:\n"
                             << rep.first_failures;
}

}  // namespace
