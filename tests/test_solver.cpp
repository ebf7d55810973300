// EAC-IK on the 22-DOF model: the reduced system against finite differences, the law after a
// step, null-space input, degenerate errors, convergence, the Section 4 path and the limits.
// Every test runs for the fixed-size and run-time-size solvers and both orientation conventions.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "solver_fixture.hpp"

namespace {

using eacik::SolverParams;
using eacik::StepStatus;
using eacik_test::PaperRobot;
using Vector6d = Eigen::Matrix<double, 6, 1>;

template <typename S>
class Solver : public ::testing::Test {};

using Solvers = ::testing::Types<eacik::EacIk<3, 8>, eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic>,
                                 eacik::EacIk<3, 8, eacik::EulerZYX>,
                                 eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic, eacik::EulerZYX>>;
class SolverNames {
 public:
  template <typename S>
  static std::string GetName(int i) {
    static const char* names[] = {"Fixed", "Dynamic", "FixedEuler", "DynamicEuler"};
    return names[i];
  }
};
TYPED_TEST_SUITE(Solver, Solvers, SolverNames);

// A random reachable configuration and references a given error away from it.
template <typename S>
struct Scenario {
  typename S::ArmVector q1, q2;
  typename S::Input in;
};

template <typename S>
Scenario<S> random_scenario(const S& ik, std::mt19937& rng, double pos_err, double rot_err) {
  const auto& kin = ik.kinematics();
  Scenario<S> sc{typename S::ArmVector(), typename S::ArmVector(), ik.make_input()};
  // Sample away from the limits so that no limit shapes the step.
  const auto shrink = [](const auto& lo, const auto& hi, double f) {
    return std::make_pair((lo + f * (hi - lo)).eval(), (hi - f * (hi - lo)).eval());
  };
  const auto [l1, h1] = shrink(kin.arm_lower(0), kin.arm_upper(0), 0.25);
  const auto [l2, h2] = shrink(kin.arm_lower(1), kin.arm_upper(1), 0.25);
  sc.q1 = eacik_test::random_within(l1, h1, rng);
  sc.q2 = eacik_test::random_within(l2, h2, rng);
  std::normal_distribution<double> n;
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(std::uniform_real_distribution<double>(0, 40)(rng), qb, qbd);
  sc.in.torso_position = typename S::TorsoVector(qb);
  sc.in.torso_velocity = typename S::TorsoVector(qbd);
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  kin.forward(sc.in.torso_position, sc.q1, sc.q2, tl, tr);
  for (int k = 0; k < 2; ++k) {
    const auto& tip = k == 0 ? tl : tr;
    const Eigen::Vector3d dp(n(rng), n(rng), n(rng)), dr(n(rng), n(rng), n(rng));
    auto& r = sc.in.reference[k];
    r.position = tip.position + pos_err * dp.normalized();
    r.rotation = eacik::so3_exp<double>(Eigen::Vector3d(rot_err * dr.normalized())) * tip.rotation;
    r.linear_velocity = 0.1 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    r.angular_velocity = 0.2 * Eigen::Vector3d(n(rng), n(rng), n(rng));
  }
  return sc;
}

// N, W and V of eq. (23) at (q1, q2, input) from the free functions, as the solver should see them.
template <typename S, typename Orientation>
void reduced_pair(const S& ik, const typename S::ArmVector& q1, const typename S::ArmVector& q2,
                  const typename S::Input& in, Eigen::Matrix<double, 3, 16>& N, Eigen::Vector3d& W,
                  Eigen::Vector3d& V) {
  const auto& kin = ik.kinematics();
  const SolverParams& p = ik.params();
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  kin.compute(in.torso_position, q1, q2, tl, tr);
  Vector6d E[2], a[2];
  Eigen::Matrix<double, 6, 11> J[2];
  for (int k = 0; k < 2; ++k) {
    const auto& tip = k == 0 ? tl : tr;
    const auto& r = in.reference[k];
    E[k] =
        eacik::pose_error<Orientation, double>(r.position, r.rotation, tip.position, tip.rotation);
    J[k] = tip.jacobian;
    EXPECT_TRUE(Orientation::to_task_jacobian(tip.rotation, J[k]));
    Eigen::Vector3d rate = Eigen::Vector3d::Zero();
    EXPECT_TRUE(Orientation::template reference_rate<double>(r.rotation, tip.rotation,
                                                             r.angular_velocity, rate));
    a[k] << r.linear_velocity, rate;
    a[k] -= J[k].leftCols<3>() * Eigen::Vector3d(in.torso_velocity);
  }
  const Eigen::Vector3d eps(
      eacik::weighted_norm<double>(E[0], p.task.position_weight, p.task.orientation_weight),
      eacik::weighted_norm<double>(E[1], p.task.position_weight, p.task.orientation_weight),
      eacik::weighted_norm<double>(Vector6d(E[0] - E[1]), p.task.position_weight,
                                   p.task.orientation_weight));
  const Eigen::Vector3d lambda = eacik::softmax_weights<double>(eps, p.task.gamma);
  V = eacik::cost_vector<double>(lambda, eps);
  const Eigen::Matrix3d C = eacik::cost_gradient<double>(lambda, eps, p.task.gamma);
  const auto n = [&](const Vector6d& e, double ep) {
    return eacik::normalized_gradient<double>(e, ep, p.task.position_weight,
                                              p.task.orientation_weight);
  };
  eacik::reduced_system<double>(C, n(E[0], eps[0]), n(E[1], eps[1]),
                                n(Vector6d(E[0] - E[1]), eps[2]), J[0].rightCols<8>(),
                                J[1].rightCols<8>(), a[0], a[1], N, W);
}

template <typename S>
using OrientationOf = std::conditional_t<
    std::is_same_v<S, eacik::EacIk<3, 8, eacik::EulerZYX>> ||
        std::is_same_v<S, eacik::EacIk<Eigen::Dynamic, Eigen::Dynamic, eacik::EulerZYX>>,
    eacik::EulerZYX, eacik::RotationVector>;

TYPED_TEST(Solver, CostDerivativeMatchesFiniteDifferencesAlongTheMotion) {
  using S = TypeParam;
  using O = OrientationOf<S>;
  const PaperRobot& robot = PaperRobot::get();
  const S ik(robot.model, robot.topo);
  std::mt19937 rng(31);
  const bool euler = std::is_same_v<O, eacik::EulerZYX>;
  // The Euler error phi_r - phi has the analytic Jacobian exactly; log(R_r R^T) has the
  // geometric one only to first order in the orientation error, so test it at a small one.
  const double rot_err = euler ? 0.1 : 1e-4;
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    auto sc = random_scenario(ik, rng, 0.05, rot_err);
    Eigen::Matrix<double, 3, 16> N;
    Eigen::Vector3d W, V;
    reduced_pair<S, O>(ik, sc.q1, sc.q2, sc.in, N, W, V);
    Eigen::Matrix<double, 16, 1> thd = Eigen::Matrix<double, 16, 1>::Random();
    // V along theta(t) = theta + t thd, theta_b(t), and the references moving with their rates.
    const auto V_at = [&](double t) {
      auto in = sc.in;
      in.torso_position += t * in.torso_velocity;
      for (auto& r : in.reference) {
        r.position += t * r.linear_velocity;
        if (euler) {
          // Move phi_r linearly (phi_r' = T^-1 w_r), which is what the Euler error differentiates.
          Eigen::Matrix3d Tinv = Eigen::Matrix3d::Identity();
          const Eigen::Vector3d phi = eacik::rotation_to_rpy<double>(r.rotation);
          eacik::EulerZYX::rate_matrix_inverse<double>(phi, Tinv);
          r.rotation =
              eacik::rpy_to_rotation<double>(Eigen::Vector3d(phi + t * Tinv * r.angular_velocity));
        } else {
          r.rotation = eacik::so3_exp<double>(Eigen::Vector3d(t * r.angular_velocity)) * r.rotation;
        }
      }
      Eigen::Matrix<double, 3, 16> N2;
      Eigen::Vector3d W2, V2;
      reduced_pair<S, O>(ik, typename S::ArmVector(sc.q1 + t * thd.head<8>()),
                         typename S::ArmVector(sc.q2 + t * thd.tail<8>()), in, N2, W2, V2);
      return V2;
    };
    const double h = 1e-6;
    const Eigen::Vector3d fd = (V_at(h) - V_at(-h)) / (2 * h);
    const Eigen::Vector3d model = W - N * thd;
    const double tol = euler ? 1e-5 * std::max(1.0, fd.norm()) : 2e-3 * std::max(1.0, fd.norm());
    EXPECT_MAT_NEAR(model, fd, tol) << "trial " << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 30);
}

TYPED_TEST(Solver, StepSolvesTheReducedLawAndNullSpaceInputLeavesItUnchanged) {
  using S = TypeParam;
  using O = OrientationOf<S>;
  const PaperRobot& robot = PaperRobot::get();
  SolverParams p = SolverParams::paper();
  p.integration.scheme = eacik::Integrator::Euler;
  S ik(robot.model, robot.topo, p);
  std::mt19937 rng(41);
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    auto sc = random_scenario(ik, rng, 0.01, 0.02);
    Eigen::Matrix<double, 3, 16> N;
    Eigen::Vector3d W, V;
    reduced_pair<S, O>(ik, sc.q1, sc.q2, sc.in, N, W, V);
    ik.reset(sc.q1, sc.q2);
    auto out = ik.make_output();
    const StepStatus st = ik.step(sc.in, out);
    if (st != StepStatus::Ok) continue;  // a limit or damping shaped the rate: not this test
    const Eigen::Matrix<double, 16, 1> rate = out.ik_velocity;
    EXPECT_MAT_NEAR((N * rate).eval(), (p.task.gain * V + W).eval(), 1e-8 * (1 + W.norm()));
    // With matched_decay the Euler gain is (1 - e^(-k dt))/dt: one step decays V by e^(-k dt).
    {
      SolverParams pm = p;
      pm.integration.matched_decay = true;
      S ikm(robot.model, robot.topo, pm);
      ikm.reset(sc.q1, sc.q2);
      auto outm = ikm.make_output();
      if (ikm.step(sc.in, outm) == StepStatus::Ok) {
        const double kd = (1 - std::exp(-p.task.gain * p.dt)) / p.dt;
        EXPECT_MAT_NEAR((N * outm.ik_velocity).eval(), (kd * V + W).eval(), 1e-8 * (1 + W.norm()));
      }
    }
    // A caller's secondary input is projected into the arms' task null spaces: N thd unchanged.
    typename S::JointVector z = 0.05 * S::JointVector::Random(16);
    sc.in.secondary = z;
    sc.in.use_secondary = true;
    ik.reset(sc.q1, sc.q2);
    if (ik.step(sc.in, out) != StepStatus::Ok) continue;  // a limit would scale N thd too
    EXPECT_MAT_NEAR((N * out.ik_velocity).eval(), (N * rate).eval(), 1e-6);
    EXPECT_GT((out.ik_velocity - rate).norm(), 1e-4);  // ... yet the joints moved differently
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

TYPED_TEST(Solver, DegenerateErrorsStayFiniteAndConverge) {
  using S = TypeParam;
  const PaperRobot& robot = PaperRobot::get();
  std::mt19937 rng(51);
  for (const double factor : {1.0, -1.0, 0.5}) {  // E2 = E1, E2 = -E1, E2 = E1/2 (E1 || E2)
    S ik(robot.model, robot.topo, SolverParams::recommended());
    auto sc = random_scenario(ik, rng, 0.0, 0.0);
    ik.reset(sc.q1, sc.q2);
    const auto& kin = ik.kinematics();
    auto tl = kin.make_tip(0), tr = kin.make_tip(1);
    kin.forward(sc.in.torso_position, sc.q1, sc.q2, tl, tr);
    const Eigen::Vector3d dp(0.02, -0.01, 0.015), dr(0.02, 0.03, -0.01);
    const bool euler = std::is_same_v<OrientationOf<S>, eacik::EulerZYX>;
    for (int k = 0; k < 2; ++k) {
      const double f = k == 0 ? 1.0 : factor;
      const auto& tip = k == 0 ? tl : tr;
      sc.in.reference[k].position = tip.position + f * dp;
      // The same orientation error in the solver's own convention (rotation vector or rpy).
      sc.in.reference[k].rotation =
          euler ? eacik::rpy_to_rotation<double>(
                      Eigen::Vector3d(eacik::rotation_to_rpy<double>(tip.rotation) + f * dr))
                : eacik::so3_exp<double>(Eigen::Vector3d(f * dr)) * tip.rotation;
      sc.in.reference[k].linear_velocity.setZero();
      sc.in.reference[k].angular_velocity.setZero();
    }
    sc.in.torso_velocity.setZero();
    auto out = ik.make_output();
    ik.step(sc.in, out);
    if (factor == 1.0) {
      EXPECT_LT(out.diagnostics.eps[2], 1e-12) << "E1 = E2 must give eps3 = 0";
    }
    for (int i = 0; i < 600; ++i) {
      ASSERT_NE(ik.step(sc.in, out), StepStatus::RejectedInput);
      ASSERT_TRUE(out.command_position.allFinite() && out.command_velocity.allFinite());
    }
    EXPECT_LT(out.diagnostics.eps.maxCoeff(), 1e-6) << "factor " << factor;
  }
}

TYPED_TEST(Solver, NonFiniteInputIsRejectedAndTheCommandHeld) {
  using S = TypeParam;
  const PaperRobot& robot = PaperRobot::get();
  S ik(robot.model, robot.topo, SolverParams::recommended());
  std::mt19937 rng(61);
  auto sc = random_scenario(ik, rng, 0.01, 0.01);
  ik.reset(sc.q1, sc.q2);
  auto out = ik.make_output();
  for (int i = 0; i < 5; ++i) ik.step(sc.in, out);
  const typename S::JointVector held = out.command_position;
  for (int field = 0; field < 4; ++field) {
    auto bad = sc.in;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (field == 0) bad.reference[0].position[1] = nan;
    if (field == 1) bad.reference[1].angular_velocity[2] = std::numeric_limits<double>::infinity();
    if (field == 2) bad.torso_position[0] = nan;
    if (field == 3) bad.reference[0].rotation(0, 0) = 2.0;  // not a rotation
    EXPECT_EQ(ik.step(bad, out), StepStatus::RejectedInput) << "field " << field;
    EXPECT_TRUE(out.diagnostics.flags.bad_input);
    EXPECT_MAT_NEAR(out.command_position, held, 0.0);
    EXPECT_MAT_NEAR(out.command_velocity, S::JointVector::Zero(16), 0.0);
  }
  EXPECT_NE(ik.step(sc.in, out), StepStatus::RejectedInput);  // and it carries on
}

// 20 seeded random initial errors of about 0.05 m and 0.1 rad per arm, static references and
// torso: the recommended configuration converges below 1e-6 within 0.5 s in every case.
TYPED_TEST(Solver, ConvergesFromRandomInitialErrors) {
  using S = TypeParam;
  const PaperRobot& robot = PaperRobot::get();
  std::mt19937 rng(71);
  struct Outcome {
    int converged = 0;
    double worst_time = 0, worst_final = 0, max_speed_ratio = 0;
  };
  Outcome outcome[2];
  const SolverParams configs[2] = {SolverParams::recommended(), SolverParams::paper()};
  for (int c = 0; c < 20; ++c) {
    S probe(robot.model, robot.topo);
    auto sc = random_scenario(probe, rng, 0.05, 0.1);
    sc.in.torso_velocity.setZero();
    for (auto& r : sc.in.reference) {
      r.linear_velocity.setZero();
      r.angular_velocity.setZero();
    }
    // Start from the configuration, aim at the perturbed pose: the error is the perturbation.
    for (int which = 0; which < 2; ++which) {
      S ik(robot.model, robot.topo, configs[which]);
      ik.reset(sc.q1, sc.q2);
      auto out = ik.make_output();
      double t_conv = -1;
      for (int i = 0; i < 500; ++i) {
        ik.step(sc.in, out);
        for (int j = 0; j < 16; ++j) {
          outcome[which].max_speed_ratio = std::max(
              outcome[which].max_speed_ratio, std::abs(out.ik_velocity[j]) / ik.speed_limit()[j]);
        }
        if (t_conv < 0 && out.diagnostics.eps.maxCoeff() < 1e-6) t_conv = (i + 1) * 1e-3;
      }
      if (t_conv >= 0) {
        ++outcome[which].converged;
        outcome[which].worst_time = std::max(outcome[which].worst_time, t_conv);
      }
      outcome[which].worst_final =
          std::max(outcome[which].worst_final, out.diagnostics.eps.maxCoeff());
    }
  }
  for (int which = 0; which < 2; ++which) {
    std::cout << "[ figures  ] " << (which == 0 ? "recommended" : "paper      ") << ": converged "
              << outcome[which].converged << "/20 within 0.5 s, worst time "
              << outcome[which].worst_time << " s, worst final max eps " << std::scientific
              << std::setprecision(2) << outcome[which].worst_final << std::defaultfloat
              << ", max |thd|/limit " << std::setprecision(3) << outcome[which].max_speed_ratio
              << "\n";
  }
  EXPECT_EQ(outcome[0].converged, 20);
  EXPECT_LE(outcome[0].worst_time, 0.5);
  EXPECT_LE(outcome[0].max_speed_ratio, 1.0 + 1e-12);
  EXPECT_LE(outcome[1].max_speed_ratio, 1.0 + 1e-12);
}

// One of the random static cases above (the ninth) stalls near 1.5e-6 with single Euler steps of
// the task-weighted law; the stall trigger sub-steps it below 1e-6 (docs/solver.md).
TEST(SolverStall, TriggerSubStepsAStalledStaticCase) {
  using S = eacik::PaperEacIk;
  const PaperRobot& robot = PaperRobot::get();
  std::mt19937 rng(71);
  const S probe(robot.model, robot.topo);
  Scenario<S> sc = random_scenario(probe, rng, 0.05, 0.1);
  for (int c = 1; c <= 8; ++c) sc = random_scenario(probe, rng, 0.05, 0.1);
  sc.in.torso_velocity.setZero();
  for (auto& r : sc.in.reference) {
    r.linear_velocity.setZero();
    r.angular_velocity.setZero();
  }
  double final_eps[2] = {0, 0}, t_conv[2] = {-1, -1};
  int stall_substepped[2] = {0, 0};
  for (int with = 0; with < 2; ++with) {
    SolverParams p = SolverParams::recommended();
    if (!with) p.integration.substep_stall_error = 0;
    S ik(robot.model, robot.topo, p);
    ik.reset(sc.q1, sc.q2);
    auto out = ik.make_output();
    for (int i = 0; i < 500; ++i) {
      const double before = i == 0 ? 1.0 : out.diagnostics.eps.maxCoeff();
      ik.step(sc.in, out);
      const double eps = out.diagnostics.eps.maxCoeff();
      if (out.diagnostics.substeps > 1 && eps < 1e-5 && before < 1e-5) ++stall_substepped[with];
      if (t_conv[with] < 0 && eps < 1e-6) t_conv[with] = (i + 1) * 1e-3;
      final_eps[with] = eps;
    }
  }
  std::cout << "[ figures  ] stalled case: without the stall trigger max eps " << std::scientific
            << std::setprecision(2) << final_eps[0] << " after 0.5 s; with it below 1e-6 after "
            << std::defaultfloat << t_conv[1] << " s, " << stall_substepped[1]
            << " periods sub-stepped below 1e-5\n";
  EXPECT_EQ(stall_substepped[0], 0);
  EXPECT_GT(stall_substepped[1], 0);
  EXPECT_GT(t_conv[1], 0);
  EXPECT_LE(t_conv[1], 0.5);
}

// Steady tracking whose small error does not fall is not a stall: the references move further
// in a period than the error is large, and sub-steps would not lower it. Mirrored 3 cm circles at
// 0.5 Hz (0.094 m/s) from the Section 4 start, noise-free, with the Section 4 torso motion: the
// error settles near 1e-6 m, inside the stall band, where the stall trigger once sub-stepped
// every period ten times for no lower error.
TEST(SolverStall, SteadyTrackingIsNotSubStepped) {
  using S = eacik::PaperEacIk;
  const auto circles = [](int k, double t) {
    eacik::paper::RpyReference r = eacik::paper::section4(k, 0.0);
    r.rpy_rate.setZero();
    const double w = M_PI, radius = 0.03, sign = k == eacik::kLeft ? 1.0 : -1.0;
    r.position += sign * radius * Eigen::Vector3d(0, std::sin(w * t), 1 - std::cos(w * t));
    r.velocity = sign * radius * w * Eigen::Vector3d(0, std::cos(w * t), std::sin(w * t));
    return r;
  };
  const S::JointVector posture = eacik::paper::comfort_posture();
  const SolverParams rec = SolverParams::recommended();
  SolverParams fixed = rec;  // every period split as the stall trigger would split it
  fixed.integration.substeps = fixed.integration.max_substeps;
  const auto adaptive = eacik_test::run_path<S>(rec, circles, 4.0, nullptr, &posture);
  const auto split = eacik_test::run_path<S>(fixed, circles, 4.0, nullptr, &posture);
  std::cout << std::scientific << std::setprecision(3)
            << "[ figures  ] mirrored 3 cm circles at 0.5 Hz: mean |e1p|, |e2p| at theta "
            << adaptive.e1p_theta << ", " << adaptive.e2p_theta << " m with " << std::defaultfloat
            << adaptive.substeps << " sub-steps/period; " << std::scientific << split.e1p_theta
            << ", " << split.e2p_theta << " m with " << std::defaultfloat << split.substeps << "\n";
  EXPECT_LE(adaptive.substeps, 1.1);
  // What the sub-steps would have bought: the error without them is within a tenth of theirs.
  EXPECT_LE(adaptive.e1p_theta, 1.1 * split.e1p_theta);
  EXPECT_LE(adaptive.e2p_theta, 1.1 * split.e2p_theta);
  EXPECT_LE(adaptive.e1p_theta, 1e-5);
  EXPECT_TRUE(adaptive.finite && split.finite);
}

// The Section 4 path, noise-free: with feedforward the mean position error at theta is below
// 1e-5 m; with u = 0 (the paper's setting) the figure is reported.
TYPED_TEST(Solver, Section4PathNoiseFree) {
  using S = TypeParam;
  SolverParams ff = SolverParams::recommended();
  const typename S::JointVector posture = eacik::paper::comfort_posture();
  const auto rec = eacik_test::run_path<S>(ff, eacik::paper::section4, 40.0, nullptr, &posture);
  const auto pap = eacik_test::run_path<S>(SolverParams::paper(), eacik::paper::section4, 40.0,
                                           nullptr, &posture);
  std::cout << std::scientific << std::setprecision(2) << "[ figures  ] Section 4 noise-free, "
            << "mean |e1p|, |e2p| at theta: recommended " << rec.e1p_theta << ", " << rec.e2p_theta
            << " m; paper (u = 0) " << pap.e1p_theta << ", " << pap.e2p_theta
            << " m; at theta_c: " << rec.e1p << ", " << pap.e1p << " m; sub-steps/period "
            << std::defaultfloat << rec.substeps << "\n";
  EXPECT_LE(rec.e1p_theta, 1e-5);
  EXPECT_LE(rec.e2p_theta, 1e-5);
  // Steady tracking near rank loss (most of this path) needs no sub-steps: the adaptive rule
  // adds them only in transients, so the mean stays close to one kinematics pass per period.
  EXPECT_LE(rec.substeps, 1.1);
  EXPECT_TRUE(rec.finite && pap.finite);
}

// 40 s of the Section 4 path with SNR 15 dB noise: the limits hold at every step, nothing NaN.
TYPED_TEST(Solver, LimitsHoldUnderHeavyNoise) {
  using S = TypeParam;
  for (const SolverParams& p : {SolverParams::recommended(), SolverParams::paper()}) {
    eacik::paper::ReferenceNoise noise(eacik::paper::section4, 40.0, p.dt, 15.0, 2026);
    const typename S::JointVector posture = eacik::paper::comfort_posture();
    const auto m = eacik_test::run_path<S>(p, eacik::paper::section4, 40.0, &noise, &posture);
    EXPECT_TRUE(m.finite);
    EXPECT_EQ(m.rejected, 0);
    EXPECT_LE(m.max_speed_ratio, 1.0 + 1e-12);
    EXPECT_LE(m.max_position_violation, 0.0);
    std::cout << std::scientific << std::setprecision(2) << "[ figures  ] SNR 15 dB, "
              << (p.secondary.feedforward ? "recommended" : "paper") << ": mean e1p " << m.e1p
              << " m, e1a " << m.e1a << " rad, eps3 " << m.eps3 << ", max |thd|/limit "
              << m.max_speed_ratio << "\n"
              << std::defaultfloat;
  }
}

// The paper's law on explicit Euler tracks the Section 4 path better than on the paper's ABM,
// which evaluates it twice per period (docs/results.md, "The paper's integrator against explicit
// Euler"): at 40 s with SNR 55 dB (seed 1), eps3 2.17e-3 against 2.47e-3. Also with Euler's gain
// lowered to ABM's per-period decay, (1 - e^(-k dt)) / dt: 2.24e-3, so it is not a faster law.
TEST(PaperIntegrator, EulerTracksSection4BetterThanAbm) {
  using S = eacik::PaperEacIk;
  const SolverParams abm = SolverParams::paper();
  SolverParams euler = abm;
  euler.integration.scheme = eacik::Integrator::Euler;
  SolverParams matched = euler;
  matched.task.gain = (1.0 - std::exp(-abm.task.gain * abm.dt)) / abm.dt;
  const S::JointVector posture = eacik::paper::comfort_posture();
  std::vector<eacik_test::RunMetrics> m;
  for (const SolverParams& p : {abm, euler, matched}) {
    eacik::paper::ReferenceNoise noise(eacik::paper::section4, 40.0, p.dt, 55.0, 1);
    m.push_back(eacik_test::run_path<S>(p, eacik::paper::section4, 40.0, &noise, &posture));
  }
  std::cout << std::scientific << std::setprecision(3)
            << "[ figures  ] Section 4, SNR 55 dB, paper's law, mean e1p / e2p [m] / eps3 at "
               "theta_c: ABM "
            << m[0].e1p << " / " << m[0].e2p << " / " << m[0].eps3 << "; Euler " << m[1].e1p
            << " / " << m[1].e2p << " / " << m[1].eps3 << "; Euler at ABM's decay " << m[2].e1p
            << " / " << m[2].e2p << " / " << m[2].eps3 << "\n"
            << std::defaultfloat;
  for (std::size_t i = 1; i < m.size(); ++i) {
    EXPECT_TRUE(m[i].finite);
    EXPECT_EQ(m[i].rejected, 0);
    // The measured margins are 9-17 %; 5 % keeps the claim without resting on the last digit.
    EXPECT_LT(m[i].eps3, 0.95 * m[0].eps3) << i;
    EXPECT_LT(m[i].e1p, 0.95 * m[0].e1p) << i;
    EXPECT_LT(m[i].e2p, 0.95 * m[0].e2p) << i;
  }
}

}  // namespace

namespace {

TEST(StaticSolve, ReachesThePathStartAndFailsClearlyOutOfReach) {
  const auto& robot = eacik_test::PaperRobot::get();
  const eacik::PaperEacIk ik(robot.model, robot.topo);
  const eacik::PaperEacIk::JointVector posture = eacik::paper::comfort_posture();
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  auto left = eacik::paper::to_pose_reference(eacik::paper::section4(0, 0.0));
  auto right = eacik::paper::to_pose_reference(eacik::paper::section4(1, 0.0));
  eacik::PaperEacIk::ArmVector q1 = posture.head<8>(), q2 = posture.tail<8>();
  const auto ok = ik.solve_static(qb, left, right, q1, q2);
  EXPECT_TRUE(ok.converged) << ok.message;
  EXPECT_LT(std::max(ok.error[0], ok.error[1]), 1e-9);
  // Within the limits, and the solver itself untouched.
  for (int i = 0; i < 8; ++i) {
    EXPECT_GE(q1[i], ik.lower_limit()[i]);
    EXPECT_LE(q1[i], ik.upper_limit()[i]);
  }
  EXPECT_MAT_NEAR(ik.position(), eacik::PaperEacIk::JointVector::Zero().cwiseMax(ik.lower_limit()),
                  0.0);
  // Two metres away: no convergence, and the message says why.
  right.position += Eigen::Vector3d(2.0, 0.0, 0.0);
  q1 = posture.head<8>();
  q2 = posture.tail<8>();
  const auto far = ik.solve_static(qb, left, right, q1, q2);
  EXPECT_FALSE(far.converged);
  EXPECT_NE(far.message.find("out of reach"), std::string::npos) << far.message;
  EXPECT_GT(far.error[1], 1.0);
  EXPECT_TRUE(q2.allFinite());
  // The errors are printed as figures (they were fixed-point, "0.000000" for the arm that had
  // converged), with the tolerance.
  EXPECT_NE(far.message.find("tolerance 1e-10"), std::string::npos) << far.message;
  EXPECT_EQ(far.message.find("0.000000"), std::string::npos) << far.message;
  // A tolerance below double's rounding: the message says so, not "out of reach".
  {
    eacik::StaticSolveOptions tight;
    tight.tolerance = 1e-20;
    tight.max_iterations = 50;
    auto l = left, r = right;
    r.position -= Eigen::Vector3d(2.0, 0.0, 0.0);
    q1 = posture.head<8>();
    q2 = posture.tail<8>();
    const auto below = ik.solve_static(qb, l, r, q1, q2, tight);
    EXPECT_FALSE(below.converged);
    EXPECT_NE(below.message.find("within 16 rounding units of double"), std::string::npos)
        << below.message;
    EXPECT_EQ(below.message.find("out of reach"), std::string::npos) << below.message;
  }
  // Bad options: a NaN tolerance made every error "within" it, a false success at iteration 0.
  right.position -= Eigen::Vector3d(2.0, 0.0, 0.0);
  for (const auto& [change, needle] :
       std::vector<std::pair<std::function<void(eacik::StaticSolveOptions&)>, std::string>>{
           {[](auto& o) { o.tolerance = std::nan(""); }, "options.tolerance"},
           {[](auto& o) { o.max_iterations = -5; }, "options.max_iterations"},
           {[](auto& o) { o.damping = std::nan(""); }, "options.damping"},
           {[](auto& o) { o.max_step = 0; }, "options.max_step"}}) {
    eacik::StaticSolveOptions options;
    change(options);
    q1 = posture.head<8>();
    q2 = posture.tail<8>();
    const auto bad = ik.solve_static(qb, left, right, q1, q2, options);
    EXPECT_FALSE(bad.converged);
    EXPECT_NE(bad.message.find(needle), std::string::npos) << bad.message;
    EXPECT_EQ(q1, posture.head<8>());  // untouched
  }
  // Bad references and positions: the message names the field and the side.
  {
    auto l = left, r = right;
    r.linear_velocity[1] = std::nan("");
    auto bad = ik.solve_static(qb, l, r, q1, q2);
    EXPECT_NE(bad.message.find("right reference linear_velocity"), std::string::npos)
        << bad.message;
    r = right;
    l.rotation(2, 0) += 1e-3;
    bad = ik.solve_static(qb, l, r, q1, q2);
    EXPECT_NE(bad.message.find("left reference rotation: non-finite, not orthonormal"),
              std::string::npos)
        << bad.message;
    const eacik::DynamicEacIk dyn(robot.model, robot.topo);
    Eigen::VectorXd qbd_dyn = qb, ql_dyn = posture.head<7>(), qr_dyn = posture.tail<8>();
    bad = dyn.solve_static(qbd_dyn, left, right, ql_dyn, qr_dyn);
    EXPECT_EQ(bad.message, "solve_static: q_left has 7 values, the left arm has 8 joints");
    ql_dyn = posture.head<8>();
    qbd_dyn.resize(2);
    bad = dyn.solve_static(qbd_dyn, left, right, ql_dyn, qr_dyn);
    EXPECT_EQ(bad.message, "solve_static: the torso position has 2 values, the torso has 3 joints");
  }
  // A torso outside its limits (it is given, not solved) is pointed out when the arms fail.
  {
    Eigen::Vector3d turned = qb;
    turned[0] = 3.0;
    ASSERT_GT(turned[0], ik.kinematics().torso_upper()[0]);
    q1 = posture.head<8>();
    q2 = posture.tail<8>();
    const auto behind = ik.solve_static(turned, left, right, q1, q2);
    ASSERT_FALSE(behind.converged);
    const std::string note =
        "torso joint '" + ik.kinematics().torso_names()[0] + "' is at 3, outside its limits [";
    EXPECT_NE(behind.message.find(note), std::string::npos) << behind.message;
    EXPECT_EQ(far.message.find("torso joint"), std::string::npos) << far.message;
  }
}

TEST(SolverPosture, TargetsOutsideTheLimitsAreRefusedByName) {
  const auto& robot = eacik_test::PaperRobot::get();
  eacik::PaperEacIk ik(robot.model, robot.topo, eacik::SolverParams::recommended());
  eacik::PaperEacIk::JointVector target = eacik::paper::comfort_posture();
  EXPECT_NO_THROW(ik.set_posture(target));
  target[10] = 100.0;
  try {
    ik.set_posture(target);
    ADD_FAILURE() << "expected ParameterError";
  } catch (const eacik::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + robot.topo.arm_names(robot.model, 1)[2] + "'"),
              std::string::npos)
        << e.what();
  }
  // A position a rounding beyond its limit is refused, and the message shows it outside: with
  // six decimals it read "1.570796 is ... outside [-1.570796, 1.570796]".
  const eacik::PaperEacIk::JointVector start = eacik::paper::comfort_posture();
  eacik::PaperEacIk::ArmVector q1 = start.head<8>(), q2 = start.tail<8>();
  q1[3] = std::nextafter(ik.upper_limit()[3], 10.0);
  try {
    ik.reset(q1, q2);
    ADD_FAILURE() << "expected ParameterError";
  } catch (const eacik::ParameterError& e) {
    // The two figures printed read back as the position and the limit, and differ.
    const std::string what = e.what();
    const std::size_t at = what.find("position "), end = what.find(" is not finite");
    const std::size_t comma = what.rfind(", "), close = what.rfind(']');
    ASSERT_TRUE(at != std::string::npos && end != std::string::npos && comma != std::string::npos &&
                close != std::string::npos)
        << what;
    const std::string value = what.substr(at + 9, end - at - 9);
    const std::string limit = what.substr(comma + 2, close - comma - 2);
    EXPECT_NE(value, limit) << what;
    EXPECT_EQ(std::strtod(value.c_str(), nullptr), q1[3]) << what;
    EXPECT_EQ(std::strtod(limit.c_str(), nullptr), ik.upper_limit()[3]) << what;
  }
  eacik::DynamicEacIk dyn(robot.model, robot.topo);
  try {
    dyn.set_posture(Eigen::VectorXd::Zero(3));
    ADD_FAILURE() << "expected ParameterError";
  } catch (const eacik::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("got 3"), std::string::npos) << e.what();
  }
}

// The posture objective on a continuous joint pulls toward the nearest turn of its target: a
// start four turns away tracks exactly as the start itself does, instead of being pulled back
// through four turns in the null space.
using eacik_test::continuous_shoulder_model;

// The Section 4 references at t = 0, held, and the static solution for them from the comfort
// posture into q1, q2; false if it did not converge.
bool held_section4_start(const eacik::PaperEacIk& ik, eacik::PaperEacIk::Input& in,
                         eacik::PaperEacIk::ArmVector& q1, eacik::PaperEacIk::ArmVector& q2) {
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  in = ik.make_input();
  in.torso_position = qb;
  for (int k = 0; k < 2; ++k) {
    in.reference[k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, 0.0));
    in.reference[k].linear_velocity.setZero();
    in.reference[k].angular_velocity.setZero();
  }
  const eacik::PaperEacIk::JointVector posture = eacik::paper::comfort_posture();
  q1 = posture.head<8>();
  q2 = posture.tail<8>();
  return ik.solve_static(qb, in.reference[0], in.reference[1], q1, q2).converged;
}

TEST(SolverPosture, ContinuousJointGoesToTheNearestTurn) {
  const eacik::Model model = continuous_shoulder_model();
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  const eacik::PaperEacIk ik0(model, topo, SolverParams::recommended());
  ASSERT_FALSE(std::isfinite(ik0.upper_limit()[1]));  // the joint is continuous now
  eacik::PaperEacIk::Input in;
  eacik::PaperEacIk::ArmVector q1, q2;
  ASSERT_TRUE(held_section4_start(ik0, in, q1, q2));
  const double turns = 4 * M_PI;
  std::array<eacik::PaperEacIk::JointVector, 2> final;
  for (int run = 0; run < 2; ++run) {
    eacik::PaperEacIk ik(model, topo, SolverParams::recommended());
    eacik::PaperEacIk::ArmVector start = q1;
    start[1] += run * turns;
    ik.reset(start, q2);
    auto out = ik.make_output();
    for (int i = 0; i < 1000; ++i) ik.step(in, out);
    EXPECT_LT(out.diagnostics.eps.maxCoeff(), 1e-6) << "run " << run;
    final[run] = ik.position();
  }
  final[1][1] -= turns;
  std::cout << "[ figures  ] continuous joint: moved " << final[0][1] - q1[1]
            << " rad toward its posture target, runs four turns apart differ by "
            << (final[1] - final[0]).cwiseAbs().maxCoeff() << " rad\n";
  // Four turns apart, the same rates round differently (ulp 1.8e-15 rad against 1.1e-16); the
  // limit-aware solve holds joints at their speed bounds in the first periods of this transient,
  // and which side of a bound a rate rounds to is where the runs part: 2e-9 rad after 1 s. A
  // joint that unwound would be 4 pi off.
  EXPECT_MAT_NEAR(final[1], final[0], 1e-8);
}

// A continuous joint is never wrapped, so after many turns ulp(theta) is no longer small against
// a step of v_max h: the rounded sum theta + h rate moved such a joint up to 1.7 % beyond its
// speed limit (double at 1e11 rad; float at 5e3 rad went 1.63x). Steps and commands stay within
// the limit (up to speed_slack(), 1 + 1.5e-8), however far the joint has turned.
TEST(SolverLimits, FarTurnedContinuousJointKeepsTheSpeedLimit) {
  const eacik::Model model = continuous_shoulder_model();
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  const SolverParams params = SolverParams::recommended();  // sub-steps of 1e-4 s
  eacik::PaperEacIk ik(model, topo, params);
  eacik::PaperEacIk::Input in;
  eacik::PaperEacIk::ArmVector q1, q2;
  ASSERT_TRUE(held_section4_start(ik, in, q1, q2));
  // 1.6e10 turns on, and 0.6 rad off the solution: the joint runs at its speed limit, and
  // ulp(theta) = 1.5e-5 rad is 1/20 of a sub-step of 3e-4 rad.
  q1[1] += 2 * M_PI * std::round(1e11 / (2 * M_PI)) + 0.6;
  ik.reset(q1, q2);
  auto out = ik.make_output();
  const double vmax = ik.speed_limit()[1], dt = params.dt;
  double sent = q1[1], max_ik = 0, max_command = 0;
  for (int i = 0; i < 300; ++i) {
    ik.step(in, out);
    max_ik = std::max(max_ik, std::abs(out.ik_velocity[1]) / vmax);
    max_command = std::max(max_command, std::abs(out.command_position[1] - sent) / dt / vmax);
    max_command = std::max(max_command, std::abs(out.command_velocity[1]) / vmax);
    sent = out.command_position[1];
  }
  const double moved = std::abs(ik.position()[1] - q1[1]);
  std::cout << "[ figures  ] joint at 1e11 rad: max |ik_velocity| / v_max = " << max_ik
            << ", max command speed / v_max = " << max_command << ", moved " << moved << " rad\n";
  EXPECT_LE(max_ik, 1 + 2e-8);  // 1.017 before
  EXPECT_LE(max_command, 1 + 2e-8);
  // It did run at the limit: at 1e11 rad a sub-step of v_max h is 19.7 ulps of theta, and only
  // 19 of them stay within the limit (19 / 19.7 = 0.966), unless a period takes one full step.
  EXPECT_GT(max_ik, 0.95);
  EXPECT_GT(moved, 0.5);
}

}  // namespace

namespace {

// The certificate of the smallest eigenvalue (eac.exact_min_eigenvalue = false, the default)
// changes only the reported value: along 4 s of the Section 4 path, with the paper's law on Euler
// and with the recommended parameters (adaptive sub-steps), every command, status and sub-step
// count is the same as with the exact value, which is reported unchanged below the certified bound
// sigma_c = max(sigma_0, substep_singular) and as sigma_c^2 above it.
TEST(SolverDiagnostics, CertifiedEigenvalueChangesOnlyTheReport) {
  using S = eacik::PaperEacIk;
  const PaperRobot& robot = PaperRobot::get();
  SolverParams euler = SolverParams::paper();
  euler.integration.scheme = eacik::Integrator::Euler;
  for (const SolverParams& base : {euler, SolverParams::recommended()}) {
    SolverParams exact_params = base;
    exact_params.eac.exact_min_eigenvalue = true;
    const bool adaptive = base.integration.max_substeps > base.integration.substeps;
    const double sigma_c =
        adaptive ? std::max(base.eac.singular_threshold, base.integration.substep_singular)
                 : base.eac.singular_threshold;
    S certified(robot.model, robot.topo, base), exact(robot.model, robot.topo, exact_params);
    const S::JointVector posture = eacik::paper::comfort_posture();
    S::ArmVector q1 = posture.head<8>(), q2 = posture.tail<8>();
    Eigen::Vector3d qb, qbd;
    eacik::paper::torso(0.0, qb, qbd);
    const auto ref = [](int k, double t) {
      return eacik::paper::to_pose_reference(eacik::paper::section4(k, t));
    };
    ASSERT_TRUE(certified.solve_static(qb, ref(0, 0.0), ref(1, 0.0), q1, q2).converged);
    for (S* ik : {&certified, &exact}) {
      ik->set_posture(posture);
      ik->reset(q1, q2);
    }
    S::Input in = certified.make_input();
    S::Output a = certified.make_output(), b = exact.make_output();
    int below = 0, above = 0;
    for (int i = 0; i < 4000; ++i) {
      const double t = i * base.dt;
      eacik::paper::torso(t, in.torso_position, in.torso_velocity);
      in.reference = {ref(0, t), ref(1, t)};
      const StepStatus sa = certified.step(in, a), sb = exact.step(in, b);
      ASSERT_EQ(sa, sb) << i;
      ASSERT_EQ(a.command_position, b.command_position) << i;
      ASSERT_EQ(a.diagnostics.substeps, b.diagnostics.substeps) << i;
      ASSERT_EQ(a.diagnostics.damping, b.diagnostics.damping) << i;
      const double lmin = b.diagnostics.min_eigenvalue;
      if (a.diagnostics.min_eigenvalue == sigma_c * sigma_c &&
          lmin != a.diagnostics.min_eigenvalue) {
        EXPECT_GT(lmin, sigma_c * sigma_c * (1 - 1e-9)) << i;
        ++above;
      } else {
        EXPECT_EQ(a.diagnostics.min_eigenvalue, lmin) << i;
        ++below;
      }
    }
    EXPECT_GT(above, 0);
    std::cout << "[ figures  ] sigma_c = " << sigma_c << ": " << above << " periods certified, "
              << below << " exact\n";
  }
}

}  // namespace
