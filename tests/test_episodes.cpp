// Limit episodes on generated robots (episodes.hpp) with the run-time-size solvers: a reachable
// pose held, a target out of reach for 2 s, the reachable pose again. Every method with the
// project's recommended parameters must be back within 1e-4 m and 1e-3 rad within the bound
// run_episode() derives from the robot's speed limits, and end neither Degraded nor pinned.
#include <gtest/gtest.h>

#include "episodes.hpp"

namespace {

using eacik_test::SeedRange;
using eacik_test::SweepReport;

using Eac = eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic>;
using EacEuler = eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic, eacik::EulerZYX>;
using Znn = eacik::ZnnIk<Eigen::Dynamic, Eigen::Dynamic>;
using ZnnEuler = eacik::ZnnIk<Eigen::Dynamic, Eigen::Dynamic, eacik::EulerZYX>;
using Dls = eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic>;
using DlsEuler = eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic, eacik::EulerZYX>;

// Episodes per method in ctest (EACIK_EPISODES overrides): the recovery sweeps (seeds 1-50), and
// the safety sweeps (fewer: they add no recovery criterion).
constexpr long kEpisodes = 50;
#ifdef EACIK_SAFETY_EPISODES
constexpr long kSafetyEpisodes = EACIK_SAFETY_EPISODES;
#else
constexpr long kSafetyEpisodes = 10;
#endif

eacik::SolverParams params() {
  return eacik::SolverParams::recommended();
}

template <typename Solver>
void expect_recovery(const char* method, long count) {
  const SeedRange seeds = eacik_test::seed_range(1, count);
  const SweepReport rep = eacik_test::sweep<Solver>(seeds, params(), {}, {}, -1, method);
  std::cout << rep.table(method);
  EXPECT_EQ(rep.failures, 0) << rep.failures << " of " << seeds.count << " episodes failed:\n"
                             << rep.first_failures;
}

// Safety through the episodes, whatever the recovery: no NaN, speeds and positions within the
// limits, up to 1 s after the return.
template <typename Solver>
void expect_safety(const char* method, long count) {
  const SeedRange seeds = eacik_test::seed_range(1, count);
  const SweepReport rep = eacik_test::sweep<Solver>(seeds, params(), {}, {}, 1.0);
  EXPECT_EQ(rep.unsafe, 0) << method << ":\n" << rep.first_failures;
}

// The harness itself: with the "out of reach" targets equal to the start, every method holds the
// start pose within the tolerance from the first period on, so the criterion can be met. The
// posture objective moves 7-joint arms in their null space, through a damped projector: the
// hands drift by up to 2.4e-6 m while held (measured; the same for all three methods).
template <typename Solver>
void expect_held(const char* method) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const eacik_test::GeneratedRobot robot(eacik_test::random_robot_spec(seed));
    eacik_test::Episode e = eacik_test::make_episode(robot, seed);
    e.variant = eacik_test::Variant::PastWorkspace;
    e.away = e.start.poses;
    const auto res = eacik_test::run_episode<Solver>(robot, e, params());
    EXPECT_TRUE(res.passed()) << method << " episode " << seed << "\n"
                              << eacik_test::describe(robot.spec);
    EXPECT_LE(res.recover_time, 2e-3) << method << " episode " << seed;
    // Holding a pose while the posture objective reconfigures the arm in the task's null space,
    // an Euler step of 1 ms moves the hand by second-order terms: a few micrometres.
    EXPECT_LT(res.final_error(), 1e-5) << method << " episode " << seed;
  }
}

TEST(EpisodeHarness, IsDeterministic) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const eacik_test::GeneratedRobot robot(eacik_test::random_robot_spec(seed));
    const auto a = eacik_test::make_episode(robot, seed), b = eacik_test::make_episode(robot, seed);
    EXPECT_EQ(a.variant, b.variant);
    EXPECT_EQ(a.start.q[0], b.start.q[0]);
    EXPECT_EQ(a.start.q[1], b.start.q[1]);
    EXPECT_EQ(a.away[0].position, b.away[0].position);
    EXPECT_EQ(a.qb_away, b.qb_away);
  }
}

// Every variant drawn; (b) and (c) out of reach by construction; the start inside the limits.
TEST(EpisodeHarness, DrawsEveryVariant) {
  std::array<int, eacik_test::kVariants> seen{};
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const eacik_test::GeneratedRobot robot(eacik_test::random_robot_spec(seed));
    const auto e = eacik_test::make_episode(robot, seed);
    ++seen[static_cast<int>(e.variant)];
    if (e.variant == eacik_test::Variant::TorsoMotion) {
      EXPECT_GT(robot.kin.nb(), 0);
    }
    for (int k = 0; k < 2; ++k) {
      EXPECT_TRUE(((e.start.q[k].array() > robot.kin.arm_lower(k).array()) &&
                   (e.start.q[k].array() < robot.kin.arm_upper(k).array()))
                      .all());
    }
  }
  for (int count : seen) EXPECT_GT(count, 10);
}

// Euler ZYX, seed 76 (torso motion, a 7-joint left arm whose shoulder roll and forearm yaw move
// at 0.5 rad/s at most): after the return the posture's null-space motion asked 0.78 rad/s of
// the forearm yaw. The limit-aware solve held the shoulder roll and the forearm yaw at opposite
// speed limits, the other way round every period: the IK state alternated between two
// configurations and the hand error between 6.1e-5 and 1.04e-4 m, never recovered. Holding the
// joint over its limit alone (SaturatedSolve) ends it.
TEST(EpisodeRegression, EulerZyxSeed76EndsWithoutATwoPeriodCycle) {
  const eacik_test::GeneratedRobot robot(eacik_test::random_robot_spec(76));
  const eacik_test::Episode e = eacik_test::make_episode(robot, 76);
  ASSERT_EQ(e.variant, eacik_test::Variant::TorsoMotion);
  const auto res = eacik_test::run_episode<EacEuler>(robot, e, params());
  EXPECT_TRUE(res.recovered) << "final error " << res.final_error() << " m";
  EXPECT_TRUE(res.passed());
}

// Seed 41 at rest on its start: the posture's null-space motion of the 7-joint right arm asks
// 0.57 rad/s of its shoulder roll (limit 0.5 rad/s). The limit-aware solve held seven other
// joints for it at their speed limits, and EAC-IK, which solves both arms as one, carried the left
// hand 0.87 mm off the target it was on in the first period. Holding the joint over its limit
// alone keeps both hands on their targets.
template <typename Solver>
void expect_first_period_on_target(const char* method) {
  const eacik_test::GeneratedRobot robot(eacik_test::random_robot_spec(41));
  eacik_test::Episode e = eacik_test::make_episode(robot, 41);
  e.variant = eacik_test::Variant::PastWorkspace;
  e.away = e.start.poses;
  e.t_hold = 1e-3;  // one period
  e.t_out = 0;
  const auto res = eacik_test::run_episode<Solver>(robot, e, params(), {}, 0.0);
  EXPECT_EQ(res.status[0] + res.status[1] + res.status[2] + res.status[3], 1);
  EXPECT_LT(std::max(res.ik_p[0], res.ik_p[1]), 1e-6) << method;
  EXPECT_LT(std::max(res.ik_a[0], res.ik_a[1]), 1e-5) << method;
}
TEST(EpisodeRegression, Seed41FirstPeriodAtRestKeepsTheHands) {
  expect_first_period_on_target<Eac>("eac");
  expect_first_period_on_target<EacEuler>("eac_euler");
  expect_first_period_on_target<Znn>("znn");
  expect_first_period_on_target<Dls>("dls");
}

// Limit traps on the way back (traced with EACIK_EPISODE_TRACE): the target out of reach through
// a limit, or with the torso turned away, was reachable on another IK branch and tracked there,
// so the last configuration that tracked any references was the away one. After the return the
// arm met a limit on the way back, and the retreat led to the away configuration, from which the
// task ran into the same trap (seed 515, EAC-IK: left_wrist_roll at its lower limit, 4.3 cm off
// to the end; 465, DLS: 0.32 m; 218, ZNN: the right elbow straight, 6.0 cm). The retreat now goes
// to the configuration that tracked the references held before the excursion. Two traps had no
// joint at a limit, so no stall was seen: seed 615 (EAC-IK, past the workspace) left the right
// arm singular (sigma_min 8e-5) with the task scaled to 0.18 and both hands 1.5-2.3 cm off, the
// IK state still; seed 587 (ZNN, torso motion) left the undamped left arm singular (sigma_min
// 2e-7), its task scaled to 4e-8, the hand 0.15 m off. Both targets had been tracked at the
// start, so they are reachable, and that now counts as a trap.
template <typename Solver>
void expect_recovered(std::uint64_t seed, eacik_test::Variant variant, const char* method) {
  const eacik_test::GeneratedRobot robot(eacik_test::random_robot_spec(seed));
  const eacik_test::Episode e = eacik_test::make_episode(robot, seed);
  ASSERT_EQ(e.variant, variant) << method << " seed " << seed;
  const auto res = eacik_test::run_episode<Solver>(robot, e, params());
  EXPECT_TRUE(res.recovered) << method << " seed " << seed << ": final error " << res.final_error()
                             << " m";
  EXPECT_TRUE(res.passed()) << method << " seed " << seed;
}
TEST(EpisodeRegression, TheRetreatGoesBackToTheHoldBeforeTheExcursion) {
  expect_recovered<Eac>(515, eacik_test::Variant::ThroughLimit, "eac");
  expect_recovered<EacEuler>(719, eacik_test::Variant::ThroughLimit, "eac_euler");
  expect_recovered<Dls>(465, eacik_test::Variant::ThroughLimit, "dls");
  expect_recovered<Znn>(218, eacik_test::Variant::TorsoMotion, "znn");
}
TEST(EpisodeRegression, AStallOffAReachableTargetWithNoJointAtALimitRetreats) {
  expect_recovered<Eac>(615, eacik_test::Variant::PastWorkspace, "eac");
  expect_recovered<Znn>(587, eacik_test::Variant::TorsoMotion, "znn");
}

TEST(EpisodeHarness, HoldsTheStartEac) {
  expect_held<Eac>("eac");
}
TEST(EpisodeHarness, HoldsTheStartZnn) {
  expect_held<Znn>("znn");
}
TEST(EpisodeHarness, HoldsTheStartDls) {
  expect_held<Dls>("dls");
}

TEST(EpisodeSafety, Eac) {
  expect_safety<Eac>("eac", kSafetyEpisodes);
}
TEST(EpisodeSafety, EacEulerZyx) {
  expect_safety<EacEuler>("eac_euler", kSafetyEpisodes);
}
TEST(EpisodeSafety, Znn) {
  expect_safety<Znn>("znn", kSafetyEpisodes);
}
TEST(EpisodeSafety, Dls) {
  expect_safety<Dls>("dls", kSafetyEpisodes);
}

// The recovery criterion (docs/reliability.md, "Robot-like generated models and the limit
// episodes"), every method on seeds 1-50 in ctest (0.15-0.5 s an episode); the counts of larger
// runs are there. EACIK_EPISODES=100000 and EACIK_EPISODE_SEED for more, EACIK_EPISODE_LOG=<file>
// for a line per episode.
TEST(Episodes, EacRecovers) {
  expect_recovery<Eac>("eac", kEpisodes);
}
TEST(Episodes, EacEulerZyxRecovers) {
  expect_recovery<EacEuler>("eac_euler", kEpisodes);
}
TEST(Episodes, ZnnRecovers) {
  expect_recovery<Znn>("znn", kEpisodes);
}
TEST(Episodes, DlsRecovers) {
  expect_recovery<Dls>("dls", kEpisodes);
}
TEST(Episodes, ZnnEulerZyxRecovers) {
  expect_recovery<ZnnEuler>("znn_euler", kEpisodes);
}
TEST(Episodes, DlsEulerZyxRecovers) {
  expect_recovery<DlsEuler>("dls_euler", kEpisodes);
}

}  // namespace
