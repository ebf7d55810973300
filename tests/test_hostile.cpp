// Hostile inputs: every non-finite field is rejected with the command held; unreachable and
// jumping references, extreme gamma, configurations at the limits and a straight arm give
// finite commands inside the limits.
#include <gtest/gtest.h>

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
using S = eacik::PaperEacIk;

// A solver at the static solution of the Section 4 start, with its input and output.
template <typename Solver = S>
struct RigOf {
  Solver ik;
  typename Solver::Input in;
  typename Solver::Output out;
  explicit RigOf(const SolverParams& p)
      : ik(eacik_test::PaperRobot::get().model, eacik_test::PaperRobot::get().topo, p),
        in(ik.make_input()),
        out(ik.make_output()) {
    const typename Solver::JointVector posture = eacik::paper::comfort_posture();
    typename Solver::ArmVector q1 = posture.template head<8>(), q2 = posture.template tail<8>();
    Eigen::Vector3d qb, qbd;
    eacik::paper::torso(0.0, qb, qbd);
    in.torso_position = qb;
    in.torso_velocity = qbd;
    for (int k = 0; k < 2; ++k) {
      in.reference[k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, 0.0));
    }
    EXPECT_TRUE(ik.solve_static(qb, in.reference[0], in.reference[1], q1, q2).converged);
    reset(q1, q2);
  }
  // Restarts the solver there, and `out` with it: out.command_position is the command last sent.
  void reset(const typename Solver::ArmVector& q1, const typename Solver::ArmVector& q2) {
    ik.reset(q1, q2);
    out = ik.make_output();
  }
  // Steps n times and checks that every command is finite and inside the limits.
  void run_checked(int n) {
    for (int i = 0; i < n; ++i) {
      const typename Solver::JointVector sent = out.command_position;
      ik.step(in, out);
      ASSERT_TRUE(out.command_position.allFinite() && out.command_velocity.allFinite());
      for (int j = 0; j < 16; ++j) {
        // The position stream keeps the speed limit too, as a drive following it sees it.
        ASSERT_LE(std::abs(out.command_position[j] - sent[j]),
                  ik.speed_limit()[j] * ik.params().dt * (1 + 1e-12))
            << "joint " << j << " period " << i;
        ASSERT_GE(out.command_position[j], ik.lower_limit()[j]);
        ASSERT_LE(out.command_position[j], ik.upper_limit()[j]);
        ASSERT_LE(std::abs(out.command_velocity[j]), ik.speed_limit()[j] * (1 + 1e-12));
        ASSERT_LE(std::abs(out.ik_velocity[j]), ik.speed_limit()[j] * (1 + 1e-12));
      }
    }
  }
};
using Rig = RigOf<>;

TEST(Hostile, EveryNonFiniteFieldIsRejectedAndTheCommandHeld) {
  Rig rig(SolverParams::recommended());
  rig.run_checked(10);
  const S::JointVector held = rig.out.command_position;
  // Each field with the fault that must name it.
  using eacik::InputFault;
  std::vector<std::pair<std::function<void(S::Input&, double)>, InputFault>> fields;
  for (int i = 0; i < 3; ++i) {
    fields.emplace_back([i](S::Input& in, double v) { in.torso_position[i] = v; },
                        InputFault::TorsoPosition);
    fields.emplace_back([i](S::Input& in, double v) { in.torso_velocity[i] = v; },
                        InputFault::TorsoVelocity);
  }
  for (int k = 0; k < 2; ++k) {
    const bool left = k == eacik::kLeft;
    for (int i = 0; i < 3; ++i) {
      fields.emplace_back([k, i](S::Input& in, double v) { in.reference[k].position[i] = v; },
                          left ? InputFault::LeftPosition : InputFault::RightPosition);
      fields.emplace_back(
          [k, i](S::Input& in, double v) { in.reference[k].linear_velocity[i] = v; },
          left ? InputFault::LeftLinearVelocity : InputFault::RightLinearVelocity);
      fields.emplace_back(
          [k, i](S::Input& in, double v) { in.reference[k].angular_velocity[i] = v; },
          left ? InputFault::LeftAngularVelocity : InputFault::RightAngularVelocity);
      for (int j = 0; j < 3; ++j) {
        fields.emplace_back(
            [k, i, j](S::Input& in, double v) { in.reference[k].rotation(i, j) = v; },
            left ? InputFault::LeftRotation : InputFault::RightRotation);
      }
    }
  }
  const S::JointVector ik_state = rig.ik.position();
  int rejected = 0;
  // Non-finite values, and finite ones beyond input_limit (1e6) whose squares would overflow the
  // error norms or that no robot could mean.
  for (const double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity(), 1.5e6, -1e200}) {
    for (const auto& [set, fault] : fields) {
      S::Input in = rig.in;
      set(in, bad);
      ASSERT_EQ(rig.ik.step(in, rig.out), StepStatus::RejectedInput);
      ASSERT_EQ(rig.out.diagnostics.input_fault, fault)
          << eacik::to_string(rig.out.diagnostics.input_fault) << " for a value of " << bad;
      ASSERT_EQ(rig.out.command_position, held);
      ASSERT_EQ(rig.out.command_velocity, S::JointVector::Zero());
      ++rejected;
    }
    S::JointVector secondary = S::JointVector::Zero();
    secondary[5] = bad;
    S::Input in = rig.in;
    in.secondary = secondary;
    in.use_secondary = true;
    ASSERT_EQ(rig.ik.step(in, rig.out), StepStatus::RejectedInput);
    ASSERT_EQ(rig.out.diagnostics.input_fault, InputFault::Secondary);
    ++rejected;
  }
  EXPECT_EQ(rejected, 5 * (6 + 2 * 3 * 3 + 2 * 9) + 5);
  // Nothing was integrated: the next valid period carries on from where the IK was.
  EXPECT_MAT_NEAR(rig.ik.position(), ik_state, 0.0);
  EXPECT_MAT_NEAR(rig.out.ik_position, ik_state, 0.0);
  rig.run_checked(10);
  EXPECT_EQ(rig.out.diagnostics.input_fault, InputFault::None);
  // A finite rotation that is not one, and a reflection, name the rotation too.
  S::Input in = rig.in;
  in.reference[1].rotation(0, 1) += 0.01;
  ASSERT_EQ(rig.ik.step(in, rig.out), StepStatus::RejectedInput);
  EXPECT_EQ(rig.out.diagnostics.input_fault, InputFault::RightRotation);
  in = rig.in;
  in.reference[0].rotation.col(2) *= -1.0;
  ASSERT_EQ(rig.ik.step(in, rig.out), StepStatus::RejectedInput);
  EXPECT_EQ(rig.out.diagnostics.input_fault, InputFault::LeftRotation);
  EXPECT_STREQ(eacik::to_string(InputFault::LeftRotation),
               "left reference rotation: non-finite, not orthonormal, or det < 0");
}

// A held period is a real stop: the command velocity sent was zero, and the shaper starts the
// next valid period from that, not from the velocity it had before.
TEST(Hostile, RejectedPeriodStopsTheShaper) {
  Rig rig(SolverParams::recommended());
  for (int i = 0; i < 200; ++i) {
    const double t = 1e-3 * i;
    for (int k = 0; k < 2; ++k) {
      rig.in.reference[k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, t));
    }
    Eigen::Vector3d qb, qbd;
    eacik::paper::torso(t, qb, qbd);
    rig.in.torso_position = qb;
    rig.in.torso_velocity = qbd;
    rig.ik.step(rig.in, rig.out);
  }
  const double moving = rig.out.command_velocity.cwiseAbs().maxCoeff();
  ASSERT_GT(moving, 1e-2);  // the path moves the joints at more than 1e-2 rad/s here
  S::Input bad = rig.in;
  bad.reference[0].position[0] = std::numeric_limits<double>::quiet_NaN();
  ASSERT_EQ(rig.ik.step(bad, rig.out), StepStatus::RejectedInput);
  ASSERT_NE(rig.ik.step(rig.in, rig.out), StepStatus::RejectedInput);
  // From rest, one period of the shaper (omega = 30, xi = 2) reaches about 2 xi omega dt = 12 %
  // of the IK's rate; carrying on from the old velocity would be about 100 %.
  EXPECT_LT(rig.out.command_velocity.cwiseAbs().maxCoeff(), 0.5 * moving);
  std::cout << "[ figures  ] command speed before the held period " << moving << " rad/s, after "
            << rig.out.command_velocity.cwiseAbs().maxCoeff() << " rad/s\n";
}

// An Output of the wrong size cannot be written, but the solver stops all the same: the next
// valid period starts from rest, as after any rejected input (it carried on at full speed). Only
// run-time sizes can be wrong.
TEST(Hostile, WrongSizedOutputStopsTheShaperToo) {
  const auto& robot = eacik_test::PaperRobot::get();
  using D = eacik::DynamicEacIk;
  D ik(robot.model, robot.topo, SolverParams::recommended());
  const Eigen::VectorXd posture = eacik::paper::comfort_posture();
  ik.reset(posture.head(8), posture.tail(8));
  D::Input in = ik.make_input();
  D::Output out = ik.make_output();
  const auto& kin = ik.kinematics();
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  kin.forward(in.torso_position, posture.head(8), posture.tail(8), tl, tr);
  in.reference[0].position = tl.position + Eigen::Vector3d(0.0, 0.05, 0.0);
  in.reference[0].rotation = tl.rotation;
  in.reference[1].position = tr.position + Eigen::Vector3d(0.0, 0.05, 0.0);
  in.reference[1].rotation = tr.rotation;
  for (int i = 0; i < 30; ++i) ik.step(in, out);
  const double moving = out.command_velocity.cwiseAbs().maxCoeff();
  ASSERT_GT(moving, 1e-2);
  D::Output wrong;  // empty vectors
  ASSERT_EQ(ik.step(in, wrong), StepStatus::RejectedInput);
  EXPECT_TRUE(wrong.diagnostics.flags.bad_input);
  EXPECT_EQ(wrong.diagnostics.input_fault, eacik::InputFault::OutputSize);
  ASSERT_NE(ik.step(in, out), StepStatus::RejectedInput);
  EXPECT_LT(out.command_velocity.cwiseAbs().maxCoeff(), 0.5 * moving);
  // A torso vector of the wrong size is named as such.
  D::Input short_torso = in;
  short_torso.torso_position.resize(2);
  ASSERT_EQ(ik.step(short_torso, out), StepStatus::RejectedInput);
  EXPECT_EQ(out.diagnostics.input_fault, eacik::InputFault::TorsoSize);
}

// A valid but extreme gamma (1e308) and a finite reference 10 km away overflow gamma * eps: the
// step rejects the period instead of writing NaN diagnostics.
TEST(Hostile, OverflowingErrorNormsAreRejected) {
  SolverParams p = SolverParams::paper();
  p.task.gamma = 1e308;
  Rig rig(p);
  const S::JointVector held = rig.ik.position();  // at rest there since reset()
  rig.in.reference[0].position += Eigen::Vector3d(1e4, 0.0, 0.0);
  ASSERT_EQ(rig.ik.step(rig.in, rig.out), StepStatus::RejectedInput);
  EXPECT_TRUE(rig.out.diagnostics.flags.bad_input);
  EXPECT_EQ(rig.out.diagnostics.input_fault, eacik::InputFault::ErrorOverflow);
  EXPECT_TRUE(rig.out.diagnostics.eps.allFinite() && rig.out.diagnostics.lambda.allFinite() &&
              rig.out.diagnostics.cost.allFinite());
  EXPECT_EQ(rig.out.command_position, held);
  EXPECT_EQ(rig.out.command_velocity, S::JointVector::Zero());
}

TEST(Hostile, UnreachableReferenceStretchesWithinTheLimitsAndSaysSo) {
  for (const SolverParams& p : {SolverParams::recommended(), SolverParams::paper()}) {
    Rig rig(p);
    rig.in.torso_velocity.setZero();
    for (auto& r : rig.in.reference) {
      r.linear_velocity.setZero();
      r.angular_velocity.setZero();
    }
    rig.in.reference[1].position += Eigen::Vector3d(1.0, -1.0, 0.5);  // ~1.5 m beyond reach
    rig.run_checked(3000);
    std::cout << "[ figures  ] unreachable, " << (p.secondary.feedforward ? "recommended" : "paper")
              << ": final status " << eacik::to_string(rig.out.status) << ", eps2 "
              << rig.out.diagnostics.eps[1] << ", damped " << rig.out.diagnostics.flags.damped
              << ", velocity-limited " << rig.out.diagnostics.flags.velocity_limited
              << ", position-limited " << rig.out.diagnostics.flags.position_limited << "\n";
    EXPECT_GT(rig.out.diagnostics.eps[1], 0.3);       // it cannot get there ...
    EXPECT_EQ(rig.out.status, StepStatus::Degraded);  // ... and the status says so
    EXPECT_NE(rig.out.status, StepStatus::RejectedInput);
  }
}

// One hand's target out of reach, the other's reachable and held: EAC-IK's synchronization error
// E12 = E1 - E2 couples the arms, so the reachable hand can be pulled off its target (it shares
// the error the other cannot remove); the stacked baselines solve the arms independently. The
// figures are those of docs/solver.md; the asserts pin the statuses that tell a caller and the
// baselines' independence.
template <typename Solver>
double reachable_hand_error(const SolverParams& p, double beyond, StepStatus& status,
                            double& far_error) {
  RigOf<Solver> rig(p);
  rig.in.torso_velocity.setZero();  // torso held, references at rest
  for (auto& r : rig.in.reference) {
    r.linear_velocity.setZero();
    r.angular_velocity.setZero();
  }
  rig.in.reference[1].position += Eigen::Vector3d(beyond, 0.0, 0.0);  // forward, past the reach
  rig.run_checked(3000);
  status = rig.out.status;
  far_error = rig.out.diagnostics.e2.template head<3>().norm();
  return rig.out.diagnostics.e1.template head<3>().norm();
}

TEST(Hostile, OneHandOutOfReachIsReportedAndTheBaselinesKeepTheOther) {
  std::cout << "[ figures  ] right target moved forward by 0.3 / 0.6 / 1 m, left reachable: left "
               "position error at theta after 3 s [m] (status), then the right one for each:";
  for (const double beyond : {0.3, 0.6, 1.0}) {
    StepStatus rec_status{}, pap_status{}, znn_status{}, dls_status{};
    double far[4] = {0, 0, 0, 0};
    const double rec =
        reachable_hand_error<S>(SolverParams::recommended(), beyond, rec_status, far[0]);
    const double pap = reachable_hand_error<S>(SolverParams::paper(), beyond, pap_status, far[1]);
    const double znn =
        reachable_hand_error<eacik::ZnnIk<3, 8>>(SolverParams::paper(), beyond, znn_status, far[2]);
    const double dls =
        reachable_hand_error<eacik::DlsIk<3, 8>>(SolverParams::paper(), beyond, dls_status, far[3]);
    std::cout << std::scientific << std::setprecision(2) << " " << beyond << " m: recommended "
              << rec << " (" << eacik::to_string(rec_status) << "), paper " << pap << " ("
              << eacik::to_string(pap_status) << "), ZNN " << znn << " ("
              << eacik::to_string(znn_status) << "), DLS " << dls << " ("
              << eacik::to_string(dls_status) << "), right " << far[0] << " / " << far[1] << " / "
              << far[2] << " / " << far[3] << ";";
    // A target a tenth of a metre or more away is reported: Degraded where the arm nears rank
    // loss, Limited where the limit-aware solve holds joints at their limits and scales the
    // task; never Ok. ZNN measures no rank loss (docs/solver.md, "Baselines"): never Degraded.
    const StepStatus statuses[4] = {rec_status, pap_status, znn_status, dls_status};
    for (int m = 0; m < 4; ++m) {
      if (far[m] < 0.1) continue;
      EXPECT_NE(statuses[m], StepStatus::Ok) << "method " << m << ", " << beyond;
      if (m == 2) {
        EXPECT_NE(statuses[m], StepStatus::Degraded) << beyond;
      }
    }
    // The stacked baselines keep the reachable hand on its target; EAC-IK's figures are printed.
    EXPECT_LT(znn, 1e-6) << beyond;
    EXPECT_LT(dls, 1e-6) << beyond;
  }
  std::cout << std::defaultfloat << "\n";
}

// The flags cover every evaluation of a period: with ten sub-steps, a joint that reaches a
// position limit in a later sub-step ends the period on it, and the period must say so. The left
// arm's ranges are narrowed to +-0.05 rad around the start, so the Section 4 path drives its
// joints onto their limits again and again.
TEST(Hostile, LimitMetInALaterSubStepIsFlagged) {
  const auto& robot = eacik_test::PaperRobot::get();
  SolverParams p = SolverParams::paper();  // no posture objective to keep the joints off limits
  p.integration.scheme = eacik::Integrator::Euler;
  p.integration.substeps = 10;
  p.integration.max_substeps = 10;
  const Rig start(p);
  std::ifstream file(eacik_test::model_path(eacik_test::kPaperModel));
  std::stringstream text;
  text << file.rdbuf();
  std::string urdf = text.str();
  const auto names = robot.topo.arm_names(robot.model, eacik::kLeft);
  for (int i = 0; i < 8; ++i) {
    const std::size_t at = urdf.find("<limit lower=", urdf.find("name=\"" + names[i] + "\""));
    const std::size_t end = urdf.find("effort=", at);
    ASSERT_TRUE(at != std::string::npos && end != std::string::npos) << names[i];
    const double q = start.ik.position()[i];
    std::ostringstream limit;
    limit.precision(17);
    limit << "<limit lower=\"" << q - 0.05 << "\" upper=\"" << q + 0.05 << "\" ";
    urdf.replace(at, end - at, limit.str());
  }
  const eacik::Model model = eacik::load_urdf_string(urdf);
  S ik(model, robot.topo, p);
  ik.reset(start.ik.position().head<8>(), start.ik.position().tail<8>());
  S::Input in = start.in;
  S::Output out = ik.make_output();
  int arrivals = 0;
  S::JointVector before = ik.position();
  for (int i = 0; i < 5000; ++i) {
    const double t = 1e-3 * i;
    for (int k = 0; k < 2; ++k) {
      in.reference[k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, t));
    }
    Eigen::Vector3d qb, qbd;
    eacik::paper::torso(t, qb, qbd);
    in.torso_position = qb;
    in.torso_velocity = qbd;
    ik.step(in, out);
    const S::JointVector& q = out.ik_position;
    for (int j = 0; j < 8; ++j) {
      const double lo = ik.lower_limit()[j], hi = ik.upper_limit()[j];
      // On the limit up to rounding (theta + h (limit - theta) / h need not be exact).
      const auto on = [](double a, double limit) { return std::abs(a - limit) <= 1e-12; };
      if ((on(q[j], lo) && !on(before[j], lo)) || (on(q[j], hi) && !on(before[j], hi))) {
        ++arrivals;
        EXPECT_TRUE(out.diagnostics.flags.position_limited) << "period " << i << ", joint " << j;
        EXPECT_NE(out.status, StepStatus::Ok) << "period " << i << ", joint " << j;
      }
    }
    before = q;
  }
  std::cout << "[ figures  ] narrowed left arm, 10 sub-steps: " << arrivals
            << " arrivals at a position limit in 5 s\n";
  EXPECT_GT(arrivals, 0);  // the case happens here
}

TEST(Hostile, ReferenceJumpingByAMetreInOnePeriod) {
  Rig rig(SolverParams::recommended());
  rig.run_checked(50);
  for (auto& r : rig.in.reference) r.position += Eigen::Vector3d(0.0, 0.0, 1.0);
  rig.run_checked(50);
  for (auto& r : rig.in.reference) r.position -= Eigen::Vector3d(0.0, 0.0, 1.0);
  rig.run_checked(2000);
  EXPECT_LT(rig.out.diagnostics.eps.maxCoeff(), 1e-2);  // back on the (moving-free) reference
}

TEST(Hostile, ExtremeGammaStaysFinite) {
  for (const double gamma : {1e-9, 1e6}) {
    SolverParams p = SolverParams::recommended();
    p.task.gamma = gamma;
    Rig rig(p);
    for (auto& r : rig.in.reference) r.position += Eigen::Vector3d(0.01, 0.02, -0.01);
    rig.run_checked(500);
    EXPECT_TRUE(rig.out.diagnostics.lambda.allFinite());
    EXPECT_NEAR(rig.out.diagnostics.lambda.sum(), 1.0, 1e-12);
  }
}

TEST(Hostile, ConfigurationsAtTheLimitsAndAStraightArm) {
  Rig rig(SolverParams::recommended());
  // Every joint exactly at its lower limit, then at its upper limit.
  for (const bool upper : {false, true}) {
    const S::JointVector q = upper ? rig.ik.upper_limit() : rig.ik.lower_limit();
    rig.reset(q.head<8>(), q.tail<8>());
    rig.run_checked(500);
  }
  // Zero configuration: both arms straight out (elbow at its limit 0, a singular pose), with the
  // references a few centimetres away.
  rig.reset(S::ArmVector::Zero(), S::ArmVector::Zero());
  const auto& kin = rig.ik.kinematics();
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  kin.forward(rig.in.torso_position, S::ArmVector::Zero(), S::ArmVector::Zero(), tl, tr);
  rig.in.reference[0].position = tl.position + Eigen::Vector3d(-0.05, 0.0, 0.02);
  rig.in.reference[0].rotation = tl.rotation;
  rig.in.reference[1].position = tr.position + Eigen::Vector3d(-0.05, 0.0, 0.02);
  rig.in.reference[1].rotation = tr.rotation;
  for (auto& r : rig.in.reference) {
    r.linear_velocity.setZero();
    r.angular_velocity.setZero();
  }
  rig.in.torso_velocity.setZero();
  rig.run_checked(1000);
  EXPECT_LT(rig.out.diagnostics.eps.maxCoeff(), 1e-3);  // it bends out of the singularity
}

TEST(Hostile, BadPeriodsAreRefusedAtConstruction) {
  const auto& robot = eacik_test::PaperRobot::get();
  for (const double dt : {0.0, -1e-3, 10.0, std::numeric_limits<double>::quiet_NaN()}) {
    SolverParams p = SolverParams::paper();
    p.dt = dt;
    EXPECT_THROW(S(robot.model, robot.topo, p), eacik::ParameterError) << dt;
  }
}

}  // namespace
