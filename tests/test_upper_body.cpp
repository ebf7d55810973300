// The torso in the solve (upper_body.hpp) on generated robots: with no torso joint it is
// DualArmIk; with one, it reaches targets that only a torso motion makes reachable, inside every
// limit, and comes back from targets out of every joint's reach.
#include <gtest/gtest.h>

#include <memory>
#include <sstream>

#include "../examples/common/torso_lean.hpp"
#include "episodes.hpp"

namespace {

using eacik_test::GeneratedRobot;
using eacik_test::SeededRandom;
using eacik_test::StartPose;
using Upper = eacik::DynamicUpperBodyIk;

constexpr double kDt = 1e-3;
const eacik::Method kMethods[] = {eacik::Method::EacIk, eacik::Method::Znn, eacik::Method::Dls};

const char* name(eacik::Method m) {
  return m == eacik::Method::EacIk ? "eac" : m == eacik::Method::Znn ? "znn" : "dls";
}

// DualArmIk of method m, run-time sizes, from the precompiled instances (make_solver would
// instantiate every method here, the relative-first law among them).
std::unique_ptr<eacik::DualArmSolver<Eigen::Dynamic, Eigen::Dynamic>> given_torso(
    eacik::Method m, const GeneratedRobot& r, const eacik::SolverParams& p = {}) {
  constexpr int D = Eigen::Dynamic;
  if (m == eacik::Method::Znn) return std::make_unique<eacik::ZnnIk<D, D>>(r.model, r.topo, p);
  if (m == eacik::Method::Dls) return std::make_unique<eacik::DlsIk<D, D>>(r.model, r.topo, p);
  return std::make_unique<eacik::EacIk<D, D>>(r.model, r.topo, p);
}

Eigen::VectorXd stack(const StartPose& s) {
  Eigen::VectorXd q(s.qb.size() + s.q[0].size() + s.q[1].size());
  q << s.qb, s.q[0], s.q[1];
  return q;
}

std::array<lean::Pose, 2> shifted(const std::array<lean::Pose, 2>& p, const Eigen::Vector3d& d) {
  std::array<lean::Pose, 2> out = p;
  out[0].position += d;
  out[1].position -= d;
  return out;
}

// With no torso joint the stacked 12-row system is block diagonal: the same law as DualArmIk's,
// to rounding, wherever no limit binds (DualArmIk scales each arm's task apart at a limit, the
// coupled solve both together).
TEST(UpperBody, WithoutTorsoJointsIsDualArmIk) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    eacik_test::SpecConstraints c;
    c.torso_joints = 0;
    const GeneratedRobot r(eacik_test::random_robot_spec(seed, c));
    SeededRandom rng(seed);
    const StartPose s = eacik_test::sample_start(r, rng);
    const Eigen::VectorXd q0 = stack(s);
    const lean::Phase phase{"move", s.poses, shifted(s.poses, Eigen::Vector3d(0.01, 0.01, 0.005)),
                            1.0, 1.5};
    for (eacik::Method m : kMethods) {
      eacik::SolverParams p;
      Upper upper(r.model, r.topo, m, p);
      upper.reset(q0);
      upper.set_posture(q0);
      auto given = given_torso(m, r, p);
      given->reset(s.q[0], s.q[1]);
      given->set_posture(q0);
      const auto a = lean::run(upper, {phase}, kDt, [](auto&) {});
      const auto b = lean::run(*given, {phase}, kDt, [](auto& in) {
        in.torso_position.resize(0);
        in.torso_velocity.resize(0);
      });
      if (a[0].limited > 0 || b[0].limited > 0) continue;  // a limit bound: not the same law
      ++compared;
      double diff = 0;
      for (std::size_t i = 0; i < a[0].final_q.size(); ++i) {
        diff = std::max(diff, std::abs(a[0].final_q[i] - b[0].final_q[i]));
      }
      // Rounding apart: the 12-row and the per-arm factorizations round differently, and 1500
      // periods accumulate it (2.5e-9 rad seen); a different law would differ by the tracking
      // error itself, 1e-4 and more.
      EXPECT_LT(diff, 1e-7) << name(m) << " seed " << seed;
      EXPECT_NEAR(a[0].max_p, b[0].max_p, 1e-10) << name(m) << " seed " << seed;
      EXPECT_LE(a[0].final_p[0], lean::kPositionTolerance) << name(m) << " seed " << seed;
    }
  }
  // Most robots must take part: a comparison skipped everywhere would prove nothing.
  EXPECT_GE(compared, 9) << "of 12";
}

/// A lean case on a generated robot: a start configuration and targets beyond one hand's reach
/// from the start's torso, reachable at another torso position with nearly the same arms.
struct LeanCase {
  Eigen::VectorXd start, target;
  std::array<lean::Pose, 2> start_pose, target_pose;
  int hand = 0;
  double beyond = 0;
};

bool make_case(const GeneratedRobot& r, std::uint64_t seed, LeanCase& out) {
  SeededRandom rng(seed * 7919 + 3);
  const int nb = r.kin.nb();
  for (int attempt = 0; attempt < 100; ++attempt) {
    StartPose start;
    try {
      start = eacik_test::sample_start(r, rng, 0.8);  // some hand near its reach
    } catch (const std::runtime_error&) {
      return false;
    }
    // The target: the torso moved by up to a third of its range per joint, the arms by up to
    // 0.2 rad per joint, inside the limits.
    const Eigen::VectorXd q0 = stack(start);
    Eigen::VectorXd q1 = q0;
    const auto move = [&](int i, double lo, double hi, double by) {
      const double q = q0[i] + rng.uniform(-by, by);
      q1[i] = std::isfinite(lo) ? std::clamp(q, lo + 0.05 * (hi - lo), hi - 0.05 * (hi - lo)) : q;
    };
    for (int i = 0; i < nb; ++i) {
      const double lo = r.kin.torso_lower()[i], hi = r.kin.torso_upper()[i];
      move(i, lo, hi, std::isfinite(hi - lo) ? (hi - lo) / 3 : 1.0);
    }
    for (int k = 0, at = nb; k < 2; ++k) {
      for (int i = 0; i < r.kin.na(k); ++i, ++at) {
        move(at, r.kin.arm_lower(k)[i], r.kin.arm_upper(k)[i], 0.2);
      }
    }
    const auto target_pose = lean::poses(r.kin, q1);
    for (int k = 0; k < 2; ++k) {
      const double beyond = lean::beyond_reach(r.model, r.topo, k, start.qb, target_pose[k]);
      if (beyond > 0.01) {
        out.start = q0;
        out.target = q1;
        out.start_pose = start.poses;
        out.target_pose = target_pose;
        out.hand = k;
        out.beyond = beyond;
        return true;
      }
    }
  }
  return false;
}

// Each method with its recommended parameters: both hands onto targets that the arms alone cannot
// reach, then out of every joint's reach (the hands pulled apart by four arm lengths), then back,
// within 1e-4 m and 1e-3 rad at the end of each reachable phase, not Degraded; every joint inside
// its position and speed limits in every period; the same targets with the torso given stay
// centimetres off.
TEST(UpperBody, ReachesWhatOnlyATorsoMotionMakesReachable) {
  int cases = 0;
  std::ostringstream log;
  // Robots 1-10; EACIK_EPISODES and EACIK_EPISODE_SEED choose others (episodes.hpp).
  const eacik_test::SeedRange seeds = eacik_test::seed_range(1, 10);
  for (std::uint64_t seed = seeds.first; seed < seeds.first + std::uint64_t(seeds.count); ++seed) {
    eacik_test::SpecConstraints c;
    c.torso_joints = 1 + int(seed % 3);
    const GeneratedRobot r(eacik_test::random_robot_spec(seed, c));
    LeanCase lc;
    if (!make_case(r, seed, lc)) continue;
    ++cases;
    const int nb = r.kin.nb();
    const double reach =
        std::max(lean::reach_bound(r.model, r.topo, 0), lean::reach_bound(r.model, r.topo, 1));
    const auto away = shifted(lc.target_pose, Eigen::Vector3d(0, 2 * reach, 0));
    // The ramp's time: every joint across its travel between the two configurations at two
    // thirds of its speed limit (at least 1 s); then 3 s to converge. Back from out of reach, the
    // bound of the limit episodes (episodes.hpp): twice the time the slowest joint needs to cross
    // its range at its speed limit, and 1 s for the shaper, after the ramp.
    const Upper probe(r.model, r.topo);
    const Eigen::VectorXd vmax = probe.speed_limit();
    double travel = 1.0, crossing = 0;
    for (int i = 0; i < vmax.size(); ++i) {
      travel = std::max(travel, 1.5 * std::abs(lc.target[i] - lc.start[i]) / vmax[i]);
      const double lo = probe.lower_limit()[i], hi = probe.upper_limit()[i];
      crossing = std::max(crossing, (std::isfinite(hi - lo) ? hi - lo : 2 * M_PI) / vmax[i]);
    }
    const double lean_s = travel + 3.0, back_s = travel + 2 * crossing + 1.0;
    for (eacik::Method m : kMethods) {
      Upper ik(r.model, r.topo, m);
      ik.reset(lc.start);
      const auto res = lean::run(ik,
                                 {{"lean", lc.start_pose, lc.target_pose, travel, lean_s},
                                  {"away", lc.target_pose, away, 0.5, 1.0},
                                  {"back", away, lc.target_pose, travel, back_s}},
                                 kDt, [](auto&) {});
      const std::string where = std::string(name(m)) + " seed " + std::to_string(seed) + "\n" +
                                eacik_test::describe(r.spec);
      for (const lean::PhaseResult& ph : res) {
        EXPECT_TRUE(ph.finite) << ph.name << " " << where;
        EXPECT_LE(ph.max_violation, 0.0) << ph.name << " " << where;
        EXPECT_LE(ph.max_speed_ratio, 1.0 + 1e-6) << ph.name << " " << where;
        if (ph.name == "away") continue;
        for (int k = 0; k < 2; ++k) {
          EXPECT_LE(ph.final_p[k], lean::kPositionTolerance)
              << ph.name << " hand " << k << " " << where;
          EXPECT_LE(ph.final_a[k], lean::kOrientationTolerance)
              << ph.name << " hand " << k << " " << where;
        }
        EXPECT_NE(ph.final_status, eacik::StepStatus::Degraded) << ph.name << " " << where;
        log << name(m) << " seed " << seed << " " << ph.name << ": " << ph.final_p[0] << " "
            << ph.final_p[1] << " m, on target from " << ph.recover_s << " s\n";
      }
      // The torso moved: the lean needs it.
      double torso_move = 0;
      for (int i = 0; i < nb; ++i) {
        torso_move = std::max(torso_move, std::abs(res[0].final_q[std::size_t(i)] - lc.start[i]));
      }
      EXPECT_GT(torso_move, 1e-3) << where;
    }
    // The torso given (held where it starts): the hand beyond its reach stays off by at least the
    // distance the geometry says.
    auto given = given_torso(eacik::Method::EacIk, r);
    given->reset(lc.start.segment(nb, r.kin.na(0)), lc.start.tail(r.kin.na(1)));
    const Eigen::VectorXd qb = lc.start.head(nb);
    const auto fixed = lean::run(*given, {{"lean", lc.start_pose, lc.target_pose, travel, lean_s}},
                                 kDt, [&](auto& in) {
                                   in.torso_position = qb;
                                   in.torso_velocity.setZero(nb);
                                 });
    EXPECT_GT(fixed[0].final_p[std::size_t(lc.hand)], lc.beyond - 1e-9) << "seed " << seed;
  }
  // 8 of robots 1-10 have one (robots 6 and 9 none within 100 draws): a guard on the draw.
  EXPECT_GE(cases, 7 * seeds.count / 10) << "of " << seeds.count << " robots had a lean case";
  std::cout << cases << " lean cases\n" << log.str();
}

// Bad inputs get a status and a held, finite output; the torso's fields must be empty.
TEST(UpperBody, RejectsBadInputAndHolds) {
  const GeneratedRobot r(eacik_test::random_robot_spec(5));
  Upper ik(r.model, r.topo, eacik::Method::EacIk);
  SeededRandom rng(5);
  const StartPose s = eacik_test::sample_start(r, rng);
  ik.reset(stack(s));
  auto in = ik.make_input();
  auto out = ik.make_output();
  in.reference = s.poses;
  ASSERT_NE(ik.step(in, out), eacik::StepStatus::RejectedInput);
  const Eigen::VectorXd held = out.command_position;
  in.reference[1].position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ik.step(in, out), eacik::StepStatus::RejectedInput);
  EXPECT_EQ(out.diagnostics.input_fault, eacik::InputFault::RightPosition);
  EXPECT_TRUE(out.command_position.allFinite());
  EXPECT_LT((out.command_position - held).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_EQ(out.command_velocity.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_THROW(Upper(r.model, r.topo, eacik::Method::Sync), eacik::ParameterError);
  Eigen::VectorXd outside = stack(s);
  for (int i = 0; i < outside.size(); ++i) {
    if (std::isfinite(ik.upper_limit()[i])) {
      outside[i] = ik.upper_limit()[i] + 0.1;
      break;
    }
  }
  EXPECT_THROW(ik.reset(outside), eacik::ParameterError);
  EXPECT_THROW(ik.reset(Eigen::VectorXd::Zero(3)), eacik::ParameterError);
}

}  // namespace
