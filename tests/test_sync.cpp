// The synchronization-priority law (stages/law_sync.hpp) on generated robots: where both hands
// can be tracked it is ZNN; where they cannot (a held object carried out of reach, sideways into
// the joint limits, shaken faster than the joints can follow, or against a torso motion), the
// strict priority keeps the held object within 1 mm and 10 mrad wherever ZNN lets it strain more
// than 1 cm, on these robots (seeds 1-24; on further seeds, carried out of reach or sideways, not
// everywhere: docs/results.md, "A held object").
#include <gtest/gtest.h>

#include "../examples/common/held_object.hpp"
#include "episodes.hpp"

namespace {

using eacik_test::GeneratedRobot;
using eacik_test::StartPose;
using Sync = eacik::SyncIk<Eigen::Dynamic, Eigen::Dynamic>;
using Znn = eacik::ZnnIk<Eigen::Dynamic, Eigen::Dynamic>;

// The carrying configuration: recommended, without the retreat out of limit traps (it moves the
// joints without regard to the relative pose; docs/solver.md).
eacik::SolverParams sync_params() {
  eacik::SolverParams p;
  p.recovery.enabled = false;
  return p;
}

/// A held-object case on a generated robot.
struct HeldCase {
  std::string name;
  StartPose start;
  held::Grasp grasp;
  std::function<void(double, held::Motion&)> schedule;
  std::vector<held::Phase> phases;
  double duration = 0;
};

constexpr const char* kCaseNames[] = {"out_of_reach", "sideways", "shaken", "torso"};

// Case v (0-3) of robot r: the object's frame at the hands' midpoint with the left hand's
// orientation; 0.2 s held, the excursion, then 1.5 s at rest at the start.
HeldCase make_case(const GeneratedRobot& r, std::uint64_t seed, int v) {
  eacik_test::SeededRandom rng(seed * 0x9E3779B97F4A7C15ULL + std::uint64_t(v));
  HeldCase c;
  c.name = kCaseNames[v];
  c.start = eacik_test::sample_start(r, rng);
  const auto& P = c.start.poses;
  const Eigen::Vector3d o = 0.5 * (P[0].position + P[1].position);
  const Eigen::Matrix3d R0 = P[0].rotation;
  for (int k = 0; k < 2; ++k) {
    c.grasp.position[k] = R0.transpose() * (P[k].position - o);
    c.grasp.rotation[k] = R0.transpose() * P[k].rotation;
  }
  const Eigen::VectorXd qb = c.start.qb;
  const Eigen::Vector3d s0 = r.shoulder(0, qb), s1 = r.shoulder(1, qb);
  const double reach = std::max(r.spec.arms[0].reach, r.spec.arms[1].reach);
  const double t0 = 0.2;
  double t_end = t0 + 3.0;
  Eigen::Vector3d dir = Eigen::Vector3d::Zero();
  double distance = 0;
  Eigen::VectorXd qb_away = qb;
  switch (v) {
    case 0:  // the object a full reach further from the shoulders
      dir = (o - 0.5 * (s0 + s1)).normalized();
      distance = reach;
      break;
    case 1:  // sideways toward the left shoulder by 0.8 x reach: the right arm into its limits
      dir = (s0 - s1).normalized();
      distance = 0.8 * reach;
      break;
    case 2:  // shaken: 0.12 m at 2 Hz, (1 - cos) so it starts at rest; peak speed 0.75 m/s
      dir = Eigen::Vector3d::UnitZ();
      t_end = t0 + 2.0;
      break;
    case 3: {  // the torso to where its speed takes it in 1.2 s, the object still
      for (int i = 0; i < r.kin.nb(); ++i) {
        const double step = 0.9 * r.kin.torso_velocity_limit()[i] * 1.2 / 1.875;
        qb_away[i] = std::clamp(qb[i] + (rng.chance(0.5) ? step : -step), r.kin.torso_lower()[i],
                                r.kin.torso_upper()[i]);
      }
      t_end = t0 + 3.0;
      break;
    }
  }
  c.schedule = [=](double t, held::Motion& m) {
    m.position = o;
    m.rotation = R0;
    m.linear_velocity.setZero();
    m.angular_velocity.setZero();
    m.torso_position = qb;
    m.torso_velocity = Eigen::VectorXd::Zero(qb.size());
    double s = 0, ds = 0;
    if (v == 2) {
      if (t >= t0 && t < t_end) {
        const double w = 2 * M_PI * 2.0, a = 0.12;
        s = 0.5 * a * (1 - std::cos(w * (t - t0)));
        ds = 0.5 * a * w * std::sin(w * (t - t0));
      }
      m.position += s * dir;
      m.linear_velocity = ds * dir;
      return;
    }
    held::excursion(t, t0, 1.2, t_end, s, ds);
    if (v == 3) {
      m.torso_position = qb + s * (qb_away - qb);
      m.torso_velocity = ds * (qb_away - qb);
      return;
    }
    m.position += s * distance * dir;
    m.linear_velocity = ds * distance * dir;
  };
  c.phases = {{"held", 0, t0}, {"away", t0, t_end}, {"rest", t_end, t_end + 1.5}};
  c.duration = t_end + 1.5;
  return c;
}

template <typename Solver>
held::RunFigures run_case(const GeneratedRobot& r, const HeldCase& c,
                          const eacik::SolverParams& p) {
  Solver ik(r.model, r.topo, p);
  ik.reset(c.start.q[0], c.start.q[1]);
  return held::run(ik, c.grasp, c.schedule, c.phases, c.duration, true);
}

// Where the references can be tracked, the strict priority tracks at least as well as ZNN: the
// relative and the mean task together are the two hands' tasks (the relative one as the hands'
// true relative pose, so the rates agree with ZNN's to first order in the errors, not to
// rounding). Where a posture term pushes a joint out of its box, ZNN's limit-aware solve may hold
// another joint at a bound (the reference algorithm's choice; the relative-first law holds the
// stuck joint first) and ZNN's hands then drift by up to 1e-4 m: hence at most, not equal.
TEST(SyncLaw, IsZnnWhereBothHandsCanBeTracked) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const GeneratedRobot r(eacik_test::random_robot_spec(seed));
    HeldCase c = make_case(r, seed, 2);
    // A slow, small motion: 1.2 cm at 0.5 Hz.
    const auto shake = c.schedule;
    held::Motion rest;
    shake(0, rest);
    c.schedule = [shake, o = rest.position](double t, held::Motion& m) {
      shake(0.25 * t, m);
      m.position = o + 0.1 * (m.position - o);
      m.linear_velocity *= 0.025;
    };
    const auto sync = run_case<Sync>(r, c, sync_params());
    const auto znn = run_case<Znn>(r, c, eacik::SolverParams{});
    ASSERT_TRUE(sync.finite && znn.finite);
    for (std::size_t i = 0; i < sync.phases.size(); ++i) {
      for (int k = 0; k < 2; ++k) {
        EXPECT_LE(sync.phases[i].position_max[k], znn.phases[i].position_max[k] + 1e-6)
            << "seed " << seed << " phase " << sync.phases[i].name;
      }
    }
  }
}

// The law's tasks carry the reference motion (SyncLaw::kOwnFeedforward), so the per-arm
// feedforward of the secondary input is not added for it: the strict priority's commands are the
// same, bit for bit, with secondary.feedforward on and off, on a case where the limits bind (the
// right arm pushed sideways into its limits). For ZNN the same switch changes the commands.
TEST(SyncLaw, TheTasksCarryTheReferenceMotion) {
  const std::uint64_t seed = 3;
  const GeneratedRobot r(eacik_test::random_robot_spec(seed));
  const HeldCase c = make_case(r, seed, 1);
  eacik::SolverParams on = sync_params(), off = sync_params();
  off.secondary.feedforward = false;
  const auto a = run_case<Sync>(r, c, on);
  const auto b = run_case<Sync>(r, c, off);
  ASSERT_TRUE(a.finite && b.finite);
  ASSERT_EQ(a.series.size(), b.series.size());
  long limited = 0;
  for (const auto& f : a.phases) limited += f.limited;
  EXPECT_GT(limited, 0);
  for (std::size_t t = 0; t < a.series.size(); ++t) {
    ASSERT_EQ(a.series[t], b.series[t]) << "t " << t * 1e-3;
  }
  const auto za = run_case<Znn>(r, c, on);
  const auto zb = run_case<Znn>(r, c, off);
  bool differ = false;
  for (std::size_t t = 0; t < za.series.size() && t < zb.series.size(); ++t) {
    differ = differ || za.series[t] != zb.series[t];
  }
  EXPECT_TRUE(differ);
}

// The retreat out of a limit trap with the relative pose kept (recovery.keep_relative, the
// default), on random robots carried out of reach and against the torso, the cases whose targets,
// held still, start retreats. Every retreat strains the object less than the same retreat in
// joint space alone (keep_relative = false), which strains it by up to 0.24 m, and none strains
// it beyond 1 mm and 10 mrad, nor starts strained beyond that. (Before a joint that the correction
// carries across a position limit was held, and the rest corrected again, robots 13 and 21 reached
// 1.23 and 1.02 mm: the clamp after the correction stopped that joint alone.)
TEST(SyncLaw, TheRetreatKeepsTheRelativePose) {
  const eacik_test::SeedRange seeds = eacik_test::seed_range(1, 24);
  long retreats = 0, episodes = 0, from_strain = 0, over = 0;
  double worst_kept = 0, worst_joint_space = 0;
  for (long i = 0; i < seeds.count; ++i) {
    const std::uint64_t seed = seeds.first + std::uint64_t(i);
    const GeneratedRobot r(eacik_test::random_robot_spec(seed));
    for (int v : {0, 3}) {
      if (v == 3 && r.kin.nb() == 0) continue;
      const HeldCase c = make_case(r, seed, v);
      eacik::SolverParams joint_space;
      joint_space.recovery.keep_relative = false;
      const auto a = run_case<Sync>(r, c, eacik::SolverParams{});
      const auto b = run_case<Sync>(r, c, joint_space);
      ASSERT_TRUE(a.finite) << "seed " << seed << " " << c.name;
      EXPECT_LE(a.max_violation, 0.0) << "seed " << seed << " " << c.name;
      EXPECT_LE(a.max_speed_ratio, 1 + 1e-8) << "seed " << seed << " " << c.name;
      if (a.retreat_periods == 0) continue;
      ++episodes;
      retreats += a.retreat_periods;
      worst_kept = std::max(worst_kept, a.retreat_strain[0]);
      worst_joint_space = std::max(worst_joint_space, b.retreat_strain[0]);
      const bool entered_strained =
          a.retreat_entry_strain[0] > 1e-3 || a.retreat_entry_strain[1] > 1e-2;
      from_strain += entered_strained;
      const bool within = a.retreat_strain[0] <= 1e-3 && a.retreat_strain[1] <= 1e-2;
      if (!within) {
        ++over;
        std::cout << "seed " << seed << " " << c.name << ": strain in the retreat "
                  << a.retreat_strain[0] << " m / " << a.retreat_strain[1] << " rad, before it "
                  << a.retreat_entry_strain[0] << " m / " << a.retreat_entry_strain[1] << " rad\n";
      }
      EXPECT_LE(a.retreat_strain[0], b.retreat_strain[0] + 1e-6)
          << "seed " << seed << " " << c.name;
    }
  }
  std::cout << "[ retreat ] episodes with a retreat " << episodes << " | periods " << retreats
            << " | entered over 1 mm / 10 mrad " << from_strain << " | over 1 mm / 10 mrad in it "
            << over << " | worst strain " << worst_kept << " m kept, " << worst_joint_space
            << " m in joint space\n";
  EXPECT_GT(episodes, 10);
  EXPECT_EQ(from_strain, 0);
  EXPECT_EQ(over, 0);
}

struct PriorityCount {
  long episodes = 0;   // episodes run
  long worse = 0;      // episodes where the strict priority's largest strain exceeds ZNN's and 1 mm
  long periods = 0;    // periods where ZNN's strain exceeds 1 cm
  long violated = 0;   // of those, periods where the strict priority's exceeds 1 mm or 10 mrad
  double worst_p = 0;  // the strict priority's largest strain over those periods [m]
  double worst_a = 0;  // [rad]
  std::string first;   // the first violation
};

// Runs case v of robot `seed` with the strict priority and ZNN and adds it to n.
void count_case(std::uint64_t seed, int v, const GeneratedRobot& r, PriorityCount& n) {
  const HeldCase c = make_case(r, seed, v);
  const auto sync = run_case<Sync>(r, c, sync_params());
  const auto znn = run_case<Znn>(r, c, eacik::SolverParams{});
  ASSERT_TRUE(sync.finite) << "seed " << seed << " " << c.name;
  EXPECT_LE(sync.max_violation, 0.0) << "seed " << seed << " " << c.name;
  EXPECT_LE(sync.max_speed_ratio, 1 + 1e-8) << "seed " << seed << " " << c.name;
  ++n.episodes;
  double sync_worst = 0, znn_worst = 0;
  for (const auto& e : sync.series) sync_worst = std::max(sync_worst, e[0]);
  for (const auto& e : znn.series) znn_worst = std::max(znn_worst, e[0]);
  n.worse += sync_worst > std::max(znn_worst, 1e-3);
  for (std::size_t t = 0; t < sync.series.size() && t < znn.series.size(); ++t) {
    if (!(znn.series[t][0] > 1e-2)) continue;
    ++n.periods;
    n.worst_p = std::max(n.worst_p, sync.series[t][0]);
    n.worst_a = std::max(n.worst_a, sync.series[t][1]);
    if (sync.series[t][0] > 1e-3 || sync.series[t][1] > 1e-2) {
      if (std::getenv("SYNC_TRACE")) {
        std::cout << "seed " << seed << " " << c.name << " t " << t * 1e-3 << " "
                  << sync.series[t][0] << " " << sync.series[t][1] << "\n";
      }
      if (n.violated++ == 0) {
        n.first = "seed " + std::to_string(seed) + " at t = " + std::to_string(t * 1e-3) +
                  " s: " + std::to_string(sync.series[t][0]) + " m, " +
                  std::to_string(sync.series[t][1]) + " rad\n" + eacik_test::describe(r.spec);
      }
    }
  }
}

// The priority over random robots and the four cases: within 1 mm and 10 mrad wherever ZNN's strain
// exceeds 1 cm; limits and finiteness throughout. Robots 25-192 on demand:
// EACIK_EPISODES=72 EACIK_EPISODE_SEED=25, EACIK_EPISODES=96 EACIK_EPISODE_SEED=97.
TEST(SyncLaw, StrictPriorityHoldsTheObjectWhereZnnStrainsIt) {
  const eacik_test::SeedRange seeds = eacik_test::seed_range(1, 24);
  std::array<PriorityCount, 4> count;
  long total = 0;
  for (long i = 0; i < seeds.count; ++i) {
    const std::uint64_t seed = seeds.first + std::uint64_t(i);
    const GeneratedRobot r(eacik_test::random_robot_spec(seed));
    for (int v = 0; v < 4; ++v) {
      if (v == 3 && r.kin.nb() == 0) continue;
      count_case(seed, v, r, count[v]);
      ++total;
    }
  }
  for (int v = 0; v < 4; ++v) {
    const PriorityCount& n = count[v];
    std::cout << "[ priority ] " << kCaseNames[v] << " | episodes " << n.episodes
              << " | periods with ZNN strain > 1 cm " << n.periods
              << " | strict over 1 mm / 10 mrad " << n.violated << " | worst " << n.worst_p
              << " m / " << n.worst_a << " rad | episodes strained more than ZNN " << n.worse
              << "\n";
    // Within 1 mm and 10 mrad wherever ZNN exceeds 1 cm, and never a larger strain than ZNN's
    // (beyond 1 mm), in every case.
    EXPECT_EQ(n.violated, 0) << kCaseNames[v] << ": " << n.first;
    EXPECT_EQ(n.worse, 0) << kCaseNames[v];
  }
  EXPECT_GT(total, 0);
}

// The four episodes of robots 25-96 that failed while u carried the per-arm feedforward (robots
// 50 and 79 sideways, 33 and 92 out of reach: up to 33 mm / 47 mrad), in every ctest run.
TEST(SyncLaw, StrictPriorityHoldsWhereTheFeedforwardBrokeIt) {
  PriorityCount n;
  for (const auto& [seed, v] : {std::pair<std::uint64_t, int>{50, 1}, {79, 1}, {33, 0}, {92, 0}}) {
    const GeneratedRobot r(eacik_test::random_robot_spec(seed));
    count_case(seed, v, r, n);
  }
  std::cout << "[ priority ] robots 50, 79, 33, 92 | periods with ZNN strain > 1 cm " << n.periods
            << " | strict over 1 mm / 10 mrad " << n.violated << " | worst " << n.worst_p << " m / "
            << n.worst_a << " rad\n";
  EXPECT_EQ(n.episodes, 4);
  EXPECT_GT(n.periods, 0);
  EXPECT_EQ(n.violated, 0) << n.first;
  EXPECT_EQ(n.worse, 0);
}

}  // namespace
