// The solver in float: the contract of the double solver (tracking, limits, no allocation, bad
// input held), and a static solve whose default tolerance float can reach.
#include <cmath>
#include <iostream>
#include <limits>
#include <string>

#include "eacik/float.hpp"
#include "no_alloc_check.hpp"

namespace {

using FloatEac = eacik::EacIk<3, 8, eacik::RotationVector, float>;
using eacik::SolverParams;

// The Section 4 start (t = 0) for a float solver: torso position and both references.
struct Start {
  FloatEac::TorsoVector qb;
  FloatEac::Reference left, right;
  FloatEac::ArmVector q1, q2;  // the comfort posture, the static solve's initial guess
};

Start section4_start() {
  Start s;
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  s.qb = qb.cast<float>();
  s.left = eacik::paper::to_pose_reference(eacik::paper::section4(0, 0.0)).cast<float>();
  s.right = eacik::paper::to_pose_reference(eacik::paper::section4(1, 0.0)).cast<float>();
  const Eigen::Matrix<double, 16, 1> posture = eacik::paper::comfort_posture();
  s.q1 = posture.head<8>().cast<float>();
  s.q2 = posture.tail<8>().cast<float>();
  return s;
}

// With the double default tolerance (1e-10) a float solve ran all 500 iterations with its errors
// near 1e-8 and reported the pose "out of reach"; its own defaults converge.
TEST(FloatSolver, StaticSolveReachesItsDefaultTolerance) {
  const auto& robot = eacik_test::PaperRobot::get();
  const FloatEac ik(robot.model, robot.topo, SolverParams::recommended());
  Start s = section4_start();
  const double tolerance = eacik::StaticSolveOptions::defaults<float>().tolerance;
  EXPECT_GT(tolerance, 1e-6);
  EXPECT_LT(tolerance, 1e-5);
  EXPECT_EQ(eacik::StaticSolveOptions::defaults<double>().tolerance, 1e-10);
  const auto ok = ik.solve_static(s.qb, s.left, s.right, s.q1, s.q2);
  ASSERT_TRUE(ok.converged) << ok.message;
  EXPECT_LE(std::max(ok.error[0], ok.error[1]), tolerance);
  // The pose reached, measured in double.
  const eacik::PaperKinematics kin(robot.model, robot.topo);
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  kin.forward(qb, s.q1.cast<double>(), s.q2.cast<double>(), tl, tr);
  const auto l = eacik::paper::to_pose_reference(eacik::paper::section4(0, 0.0));
  const auto r = eacik::paper::to_pose_reference(eacik::paper::section4(1, 0.0));
  EXPECT_LT((tl.position - l.position).norm(), 1e-5);
  EXPECT_LT((tr.position - r.position).norm(), 1e-5);
  EXPECT_LT(Eigen::AngleAxisd(tl.rotation.transpose() * l.rotation).angle(), 1e-5);
  EXPECT_LT(Eigen::AngleAxisd(tr.rotation.transpose() * r.rotation).angle(), 1e-5);

  // A tolerance float cannot resolve: no success claimed, and the message says so with figures.
  Start t = section4_start();
  const auto tight =
      ik.solve_static(t.qb, t.left, t.right, t.q1, t.q2, eacik::StaticSolveOptions{});
  EXPECT_FALSE(tight.converged);
  EXPECT_NE(tight.message.find("within 16 rounding units of float"), std::string::npos)
      << tight.message;
  EXPECT_NE(tight.message.find("tolerance 1e-10"), std::string::npos) << tight.message;
  EXPECT_EQ(tight.message.find("out of reach"), std::string::npos) << tight.message;
  EXPECT_EQ(tight.message.find("0.000000"), std::string::npos) << tight.message;
}

// Errors above float's rounding floor (16 rounding units) are not blamed on rounding: a 4 um miss
// with no iteration left, below the 64 rounding units (7.6e-6) that the message once tested.
TEST(FloatSolver, StaticSolveMissAboveTheRoundingFloorIsNotBlamedOnRounding) {
  const auto& robot = eacik_test::PaperRobot::get();
  const FloatEac ik(robot.model, robot.topo, SolverParams::recommended());
  Start s = section4_start();
  ASSERT_TRUE(ik.solve_static(s.qb, s.left, s.right, s.q1, s.q2).converged);
  auto options = eacik::StaticSolveOptions::defaults<float>();
  options.max_iterations = 0;
  auto right = s.right;
  right.position.x() += 4e-6f;
  const auto miss = ik.solve_static(s.qb, s.left, right, s.q1, s.q2, options);
  EXPECT_FALSE(miss.converged);
  EXPECT_GT(miss.error[1], 2 * options.tolerance);
  EXPECT_LT(miss.error[1], 64 * double(std::numeric_limits<float>::epsilon()));
  EXPECT_EQ(miss.message.find("rounding"), std::string::npos) << miss.message;
  EXPECT_NE(miss.message.find("max_iterations too small"), std::string::npos) << miss.message;
}

// Along the Section 4 path, float tracks as double does. The paper's parameters run its arms into
// the speed limits in about 0.3 % of the periods, and rounding moves which: their errors differ
// by about a percent; the recommended ones agree to a few parts in 10^4 (measured).
TEST(FloatSolver, TracksTheSection4PathAsDoubleDoes) {
  SolverParams rec = SolverParams::recommended();
  const Eigen::Matrix<double, 16, 1> posture = eacik::paper::comfort_posture();
  const FloatEac::JointVector posture_f = posture.cast<float>();
  struct Case {
    const char* name;
    SolverParams params = SolverParams::paper();
    double tolerance;  // relative, on each mean error
  };
  for (const Case& c :
       {Case{"paper", SolverParams::paper(), 0.05}, Case{"recommended", rec, 0.01}}) {
    const auto d = eacik_test::run_path<eacik::PaperEacIk>(c.params, eacik::paper::section4, 10.0,
                                                           nullptr, &posture);
    const auto f =
        eacik_test::run_path<FloatEac>(c.params, eacik::paper::section4, 10.0, nullptr, &posture_f);
    std::cout << "[ figures  ] " << c.name << ": e1p " << d.e1p << " (double) " << f.e1p
              << " (float), e2p " << d.e2p << " / " << f.e2p << ", eps3 " << d.eps3 << " / "
              << f.eps3 << "\n";
    EXPECT_TRUE(f.finite) << c.name;
    EXPECT_EQ(f.rejected, 0) << c.name;
    EXPECT_LE(f.max_position_violation, 0.0) << c.name;
    // Speeds within the limit up to speed_slack(), 1 + sqrt(eps) = 1 + 3.5e-4 in float.
    EXPECT_LE(f.max_speed_ratio, 1 + std::sqrt(std::numeric_limits<float>::epsilon())) << c.name;
    EXPECT_NEAR(f.e1p, d.e1p, c.tolerance * d.e1p) << c.name;
    EXPECT_NEAR(f.e2p, d.e2p, c.tolerance * d.e2p) << c.name;
    EXPECT_NEAR(f.e1a, d.e1a, c.tolerance * d.e1a) << c.name;
    EXPECT_NEAR(f.e2a, d.e2a, c.tolerance * d.e2a) << c.name;
    EXPECT_NEAR(f.eps3, d.eps3, c.tolerance * d.eps3) << c.name;
  }
}

TEST(FloatSolver, DoesNotAllocate) {
  eacik_test::expect_no_allocation<FloatEac>();
}

// A NaN reference is rejected and the last command held, at rest, as in double.
TEST(FloatSolver, HoldsTheCommandOnANaNReference) {
  const auto& robot = eacik_test::PaperRobot::get();
  FloatEac ik(robot.model, robot.topo, SolverParams::recommended());
  Start s = section4_start();
  ASSERT_TRUE(ik.solve_static(s.qb, s.left, s.right, s.q1, s.q2).converged);
  ik.reset(s.q1, s.q2);
  FloatEac::Input in = ik.make_input();
  in.torso_position = s.qb;
  in.reference = {s.left, s.right};
  FloatEac::Output out = ik.make_output();
  for (int i = 0; i < 50; ++i) ASSERT_NE(ik.step(in, out), eacik::StepStatus::RejectedInput);
  const FloatEac::JointVector held = out.command_position;
  in.reference[1].position.y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(ik.step(in, out), eacik::StepStatus::RejectedInput);
  EXPECT_TRUE(out.diagnostics.flags.bad_input);
  EXPECT_EQ(out.command_position, held);
  EXPECT_EQ(out.command_velocity, FloatEac::JointVector::Zero());
}

}  // namespace
