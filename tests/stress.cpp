// Seeded random stress test: random valid models (random_tree), random parameters, random and
// sometimes hostile references; invariants checked at every control period: finite outputs,
// velocity and position limits, a status consistent with the flags and with the outputs, no heap
// allocation.
// Size and seed from the command line of test_no_alloc:
//   test_no_alloc --gtest_filter='Stress*' --stress-periods=10000000 --stress-seed=7
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

#include "no_alloc_check.hpp"

namespace eacik_test {
long g_stress_periods = 10000;  // CI size; --stress-periods=N on demand
unsigned g_stress_seed = 2026;  // --stress-seed=S
}  // namespace eacik_test

namespace {

using Eac = eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic>;
using Dls = eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic>;

struct Totals {
  long periods = 0, rejected = 0, degraded = 0, limited = 0, models = 0;
};

template <typename S>
void stress_one(unsigned seed, long periods, Totals& totals) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const eacik_test::RandomTree tree = eacik_test::random_tree(seed, 3, 8);
  const eacik::Model model = eacik::load_urdf_string(tree.xml);
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "tip_left", "tip_right");
  eacik::SolverParams p = std::uniform_int_distribution<int>(0, 1)(rng)
                              ? eacik::SolverParams::recommended()
                              : eacik::SolverParams::paper();
  p.task.gamma = std::pow(10.0, 3 * u(rng));      // 1e-3 .. 1e3
  p.task.gain = 10 + 140 * (0.5 + 0.5 * u(rng));  // 10 .. 150
  p.secondary.limit_avoidance_gain = u(rng) > 0 ? 0.5 : 0.0;
  p.limits.max_joint_speed = 0.5 + 4.5 * (0.5 + 0.5 * u(rng));
  S ik(model, topo, p);
  const auto& kin = ik.kinematics();
  auto in = ik.make_input();
  auto out = ik.make_output();
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  const Eigen::VectorXd q1 = eacik_test::random_within(kin.arm_lower(0), kin.arm_upper(0), rng);
  const Eigen::VectorXd q2 = eacik_test::random_within(kin.arm_lower(1), kin.arm_upper(1), rng);
  ik.reset(q1, q2);
  const Eigen::VectorXd qb = eacik_test::random_within(kin.torso_lower(), kin.torso_upper(), rng);
  kin.forward(qb, q1, q2, tl, tr);
  const Eigen::Vector3d home[2] = {tl.position, tr.position};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd torso = qb;
  const long before = eacik_test::g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (long i = 0; i < periods; ++i) {
    const double t = i * p.dt;
    in.torso_position = torso;
    in.torso_velocity.setConstant(0.05 * std::sin(t));
    for (int k = 0; k < 2; ++k) {
      auto& r = in.reference[k];
      // A slowly moving target around the start pose, sometimes far out of reach.
      const double far = (i / 500) % 7 == 3 ? 2.0 : 0.05;
      r.position = home[k] + far * Eigen::Vector3d(std::sin(t + k), std::cos(0.7 * t), 0.3);
      r.rotation = eacik::so3_exp<double>(Eigen::Vector3d(0.3 * std::sin(t), 0.2, -0.1 * k));
      r.linear_velocity = far * Eigen::Vector3d(std::cos(t + k), -0.7 * std::sin(0.7 * t), 0);
      r.angular_velocity = Eigen::Vector3d(0.3 * std::cos(t), 0, 0);
    }
    const bool hostile = i % 997 == 500;
    if (hostile) in.reference[i % 2].position[i % 3] = nan;
    const eacik::StepStatus st = ik.step(in, out);
    torso += p.dt * in.torso_velocity;
    torso = torso.cwiseMax(kin.torso_lower()).cwiseMin(kin.torso_upper());
    // Invariants of every period.
    std::string broken;
    if (!(out.command_position.allFinite() && out.command_velocity.allFinite() &&
          out.ik_position.allFinite() && out.ik_velocity.allFinite() &&
          out.diagnostics.eps.allFinite() && out.diagnostics.lambda.allFinite())) {
      broken = "non-finite output";
    }
    for (int j = 0; j < ik.num_joints() && broken.empty(); ++j) {
      if (out.command_position[j] < ik.lower_limit()[j] ||
          out.command_position[j] > ik.upper_limit()[j]) {
        broken = "position limit of joint " + std::to_string(j);
      } else if (std::abs(out.command_velocity[j]) > ik.speed_limit()[j] * (1 + 1e-12) ||
                 // The mean IK rate is recomputed as (theta1 - theta0) / dt: allow its rounding,
                 // a few ulps of |theta| divided by dt.
                 std::abs(out.ik_velocity[j]) > ik.speed_limit()[j] * (1 + 1e-12) +
                                                    8 * std::numeric_limits<double>::epsilon() *
                                                        (std::abs(out.ik_position[j]) + 1) / p.dt) {
        broken = "speed limit of joint " + std::to_string(j) + ": " +
                 std::to_string(out.command_velocity[j]) + ", " +
                 std::to_string(out.ik_velocity[j]) + " > " + std::to_string(ik.speed_limit()[j]);
      }
    }
    const auto& f = out.diagnostics.flags;
    if (broken.empty() && hostile != (st == eacik::StepStatus::RejectedInput)) {
      broken = "rejection does not match the input";
    }
    if (broken.empty() && st == eacik::StepStatus::Ok &&
        (f.velocity_limited || f.position_limited)) {
      broken = "status ok with a limit flag set";
    }
    // From the outputs, not the flags: a limit holds a value exactly (clamped), and a period
    // that ends a joint on a position limit, or its command on a limit or at full speed, was
    // shaped by that limit in one of its evaluations, so it cannot be Ok.
    for (int j = 0; j < ik.num_joints() && broken.empty() && st == eacik::StepStatus::Ok; ++j) {
      const double lo = ik.lower_limit()[j], hi = ik.upper_limit()[j];
      if (out.ik_position[j] == lo || out.ik_position[j] == hi || out.command_position[j] == lo ||
          out.command_position[j] == hi ||
          std::abs(out.command_velocity[j]) == ik.speed_limit()[j]) {
        broken = "status ok with joint " + std::to_string(j) + " held at a limit";
      }
    }
    if (!broken.empty()) {
      Eigen::internal::set_is_malloc_allowed(true);
      FAIL() << "invariant broken (" << broken << "): model seed " << seed << ", period " << i
             << ", status " << eacik::to_string(st);
    }
    totals.rejected += st == eacik::StepStatus::RejectedInput;
    totals.degraded += st == eacik::StepStatus::Degraded;
    totals.limited += st == eacik::StepStatus::Limited;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(eacik_test::g_allocations.load() - before, 0) << "model seed " << seed;
  totals.periods += periods;
  ++totals.models;
}

TEST(Stress, RandomModelsParametersAndReferencesKeepTheInvariants) {
  const long per_model = 1000;
  const long models = std::max(1L, eacik_test::g_stress_periods / per_model);
  Totals totals;
  for (long m = 0; m < models; ++m) {
    const unsigned seed = eacik_test::g_stress_seed + static_cast<unsigned>(m);
    if (m % 2 == 0) {
      stress_one<Eac>(seed, per_model, totals);
    } else {
      stress_one<Dls>(seed, per_model, totals);
    }
    if (HasFatalFailure() || HasNonfatalFailure()) return;
  }
  std::cout << "[ figures  ] stress: " << totals.periods << " periods over " << totals.models
            << " random models (seed " << eacik_test::g_stress_seed << "): " << totals.rejected
            << " hostile inputs rejected, " << totals.degraded << " degraded, " << totals.limited
            << " limited, every invariant held, no allocation\n";
  EXPECT_GT(totals.rejected, 0);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--stress-periods=", 17) == 0) {
      eacik_test::g_stress_periods = std::atol(argv[i] + 17);
    } else if (std::strncmp(argv[i], "--stress-seed=", 14) == 0) {
      eacik_test::g_stress_seed = static_cast<unsigned>(std::atol(argv[i] + 14));
    }
  }
  return RUN_ALL_TESTS();
}
