// Limit episodes (episodes.hpp) with the run-time-size solvers in float (precompiled,
// <eacik/float.hpp>), every method with its recommended parameters, held to the same criterion
// as in double.
#include <gtest/gtest.h>

#include "eacik/float.hpp"
#include "episodes.hpp"

namespace {

template <typename Solver>
void expect_float_recovery(const char* method) {
  const eacik_test::SeedRange seeds = eacik_test::seed_range(1, 50);
  const auto rep = eacik_test::sweep<Solver>(seeds, eacik::SolverParams::recommended());
  std::cout << rep.table(method);
  EXPECT_EQ(rep.failures, 0) << rep.failures << " of " << seeds.count << " episodes failed:\n"
                             << rep.first_failures;
}

using eacik::RotationVector;
constexpr int kDyn = Eigen::Dynamic;

TEST(EpisodesFloat, EacRecovers) {
  expect_float_recovery<eacik::EacIk<kDyn, kDyn, RotationVector, float>>("eac_float");
}
TEST(EpisodesFloat, ZnnRecovers) {
  expect_float_recovery<eacik::ZnnIk<kDyn, kDyn, RotationVector, float>>("znn_float");
}
TEST(EpisodesFloat, DlsRecovers) {
  expect_float_recovery<eacik::DlsIk<kDyn, kDyn, RotationVector, float>>("dls_float");
}

}  // namespace
