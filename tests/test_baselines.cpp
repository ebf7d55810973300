// The ZNN and damped-least-squares baselines behind the same step interface.
#include <gtest/gtest.h>

#include <algorithm>
#include <iomanip>
#include <iostream>

#include "solver_fixture.hpp"

namespace {

using eacik::SolverParams;
using eacik::StepStatus;

template <typename S>
typename S::Input tracking_input(const S& ik, double t) {
  auto in = ik.make_input();
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(t, qb, qbd);
  in.torso_position = qb;
  in.torso_velocity = qbd;
  for (int k = 0; k < 2; ++k) {
    in.reference[k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, t));
  }
  return in;
}

// With the torso given, blkdiag(J11, J12)+ = blkdiag(J11+, J12+): solving the two blocks apart
// gives the same rates as the 12-row stacked solve.
TEST(Baselines, BlockDiagonalSolveEqualsTheStackedOne) {
  const auto& robot = eacik_test::PaperRobot::get();
  for (const auto mode : {eacik::DampingMode::Constant, eacik::DampingMode::Adaptive}) {
    SolverParams p = SolverParams::paper();
    p.integration.scheme = eacik::Integrator::Euler;
    p.dls.mode = mode;
    SolverParams pb = p;
    pb.znn.block_diagonal = pb.dls.block_diagonal = true;
    eacik::ZnnIk<3, 8> znn(robot.model, robot.topo, p), znn_b(robot.model, robot.topo, pb);
    eacik::DlsIk<3, 8> dls(robot.model, robot.topo, p), dls_b(robot.model, robot.topo, pb);
    const eacik::ZnnIk<3, 8>::JointVector q0 = eacik::paper::comfort_posture();
    for (auto* s : {&znn, &znn_b}) s->reset(q0.head<8>(), q0.tail<8>());
    for (auto* s : {&dls, &dls_b}) s->reset(q0.head<8>(), q0.tail<8>());
    auto a = znn.make_output(), b = znn_b.make_output();
    auto c = dls.make_output(), d = dls_b.make_output();
    const auto in = tracking_input(znn, 0.3);
    const auto in_dls = tracking_input(dls, 0.3);
    znn.step(in, a);
    znn_b.step(in, b);
    EXPECT_MAT_NEAR(a.ik_velocity, b.ik_velocity, 1e-9);
    dls.step(in_dls, c);
    dls_b.step(in_dls, d);
    if (mode == eacik::DampingMode::Constant) {
      EXPECT_MAT_NEAR(c.ik_velocity, d.ik_velocity, 1e-9);
    }
    EXPECT_TRUE(c.ik_velocity.allFinite() && d.ik_velocity.allFinite());
  }
}

// The ZNN law makes the stacked error obey E' = -k E: after one Euler step from a configuration
// with a small error and static references, each arm's error shrinks by about (1 - k dt).
TEST(Baselines, ZnnContractsTheStackedError) {
  const auto& robot = eacik_test::PaperRobot::get();
  SolverParams p = SolverParams::paper();
  p.integration.scheme = eacik::Integrator::Euler;
  eacik::ZnnIk<3, 8> znn(robot.model, robot.topo, p);
  const eacik::ZnnIk<3, 8>::JointVector q0 = eacik::paper::comfort_posture();
  znn.reset(q0.head<8>(), q0.tail<8>());
  const auto& kin = znn.kinematics();
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  auto in = znn.make_input();
  kin.forward(in.torso_position, q0.head<8>(), q0.tail<8>(), tl, tr);
  in.reference[0].position = tl.position + Eigen::Vector3d(1e-4, 0, 0);
  in.reference[0].rotation = tl.rotation;
  in.reference[1].position = tr.position;
  in.reference[1].rotation = eacik::so3_exp<double>(Eigen::Vector3d(0, 1e-4, 0)) * tr.rotation;
  auto out = znn.make_output();
  znn.step(in, out);  // error measured at the start
  const double e0 = out.diagnostics.eps[0], f0 = out.diagnostics.eps[1];
  znn.step(in, out);  // ... and after one step
  EXPECT_NEAR(out.diagnostics.eps[0] / e0, 1 - p.task.gain * p.dt, 0.01);
  EXPECT_NEAR(out.diagnostics.eps[1] / f0, 1 - p.task.gain * p.dt, 0.01);
}

// A constant DLS damping is the law itself, not a sign of rank loss: an ordinary 2 cm transient
// far from any singularity must not be reported as Degraded (it was, in 35 of 1000 periods).
TEST(Baselines, ConstantDlsDampingIsNotDegraded) {
  const auto& robot = eacik_test::PaperRobot::get();
  for (const auto mode : {eacik::DampingMode::Constant, eacik::DampingMode::Adaptive}) {
    SolverParams p = SolverParams::paper();
    p.dls.mode = mode;
    eacik::DlsIk<3, 8> dls(robot.model, robot.topo, p);
    const eacik::DlsIk<3, 8>::JointVector q0 = eacik::paper::comfort_posture();
    dls.reset(q0.head<8>(), q0.tail<8>());
    const auto& kin = dls.kinematics();
    auto tl = kin.make_tip(0), tr = kin.make_tip(1);
    auto in = dls.make_input();
    kin.forward(in.torso_position, q0.head<8>(), q0.tail<8>(), tl, tr);
    in.reference[0].position = tl.position + Eigen::Vector3d(0.02, 0, 0);
    in.reference[0].rotation = tl.rotation;
    in.reference[1].position = tr.position + Eigen::Vector3d(0, 0.02, 0.01);
    in.reference[1].rotation = tr.rotation;
    auto out = dls.make_output();
    int degraded = 0;
    for (int i = 0; i < 1000; ++i) degraded += dls.step(in, out) == StepStatus::Degraded;
    EXPECT_EQ(degraded, 0) << (mode == eacik::DampingMode::Constant ? "constant" : "adaptive");
    EXPECT_LT(out.diagnostics.eps.head<2>().maxCoeff(), 1e-4);
    // The damping is still reported as such.
    EXPECT_GT(out.diagnostics.damping, mode == eacik::DampingMode::Constant ? 0.0 : -1.0);
  }
}

// EAC-IK with the task-weighted right inverse, the per-arm feedforward, undamped J1k+ and a
// vanishing gamma (C -> diag(lambda), so V' = -k V means eps' = -k eps) moves each hand along its
// error at rate k: it is the ZNN law, to rounding, on the noisy Section 4 path. The 3x3 damping
// is off: it acts when E1 and E2 happen to be near parallel, and ZNN has no such rank loss.
TEST(Baselines, TaskWeightedEacIkWithVanishingGammaIsZnn) {
  const auto& robot = eacik_test::PaperRobot::get();
  SolverParams pe = SolverParams::paper();
  pe.eac.inverse = eacik::ReducedInverse::TaskWeighted;
  pe.secondary.feedforward = true;
  pe.secondary.arm_damping = 0.0;
  pe.task.gamma = 1e-9;
  pe.eac.max_damping = 0.0;
  eacik::EacIk<3, 8> eac(robot.model, robot.topo, pe);
  eacik::ZnnIk<3, 8> znn(robot.model, robot.topo, SolverParams::paper());
  eacik::EacIk<3, 8>::JointVector q0 = eacik::paper::comfort_posture();
  eacik::EacIk<3, 8>::ArmVector q1 = q0.head<8>(), q2 = q0.tail<8>();
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  const auto res =
      eac.solve_static(qb, eacik::paper::to_pose_reference(eacik::paper::section4(0, 0)),
                       eacik::paper::to_pose_reference(eacik::paper::section4(1, 0)), q1, q2);
  ASSERT_TRUE(res.converged) << res.message;
  eac.reset(q1, q2);
  znn.reset(q1, q2);
  eacik::paper::ReferenceNoise noise(eacik::paper::section4, 2.0, 1e-3, 55.0, 1);
  auto ie = eac.make_input();
  auto iz = znn.make_input();
  auto oe = eac.make_output();
  auto oz = znn.make_output();
  double worst = 0;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * 1e-3;
    eacik::paper::torso(t, qb, qbd);
    ie.torso_position = iz.torso_position = qb;
    ie.torso_velocity = iz.torso_velocity = qbd;
    for (int k = 0; k < 2; ++k) {
      auto r = eacik::paper::section4(k, t);
      noise.apply(k, r);
      ie.reference[k] = iz.reference[k] = eacik::paper::to_pose_reference(r);
    }
    eac.step(ie, oe);
    znn.step(iz, oz);
    worst = std::max(worst, (oe.command_position - oz.command_position).cwiseAbs().maxCoeff());
  }
  std::cout << "max |theta_c(EAC-IK task-weighted) - theta_c(ZNN)| over 2 s: " << worst << " rad\n";
  EXPECT_LT(worst, 1e-9);
}

TEST(Baselines, TrackTheSection4PathWithinTheLimits) {
  const eacik::ZnnIk<3, 8>::JointVector posture = eacik::paper::comfort_posture();
  SolverParams power = SolverParams::paper();
  power.znn.activation = eacik::Activation::PowerSigmoid;
  const auto znn = eacik_test::run_path<eacik::ZnnIk<3, 8>>(
      SolverParams::paper(), eacik::paper::section4, 10.0, nullptr, &posture);
  const auto znn_ps = eacik_test::run_path<eacik::ZnnIk<3, 8>>(power, eacik::paper::section4, 10.0,
                                                               nullptr, &posture);
  const auto dls = eacik_test::run_path<eacik::DlsIk<3, 8>>(
      SolverParams::paper(), eacik::paper::section4, 10.0, nullptr, &posture);
  const Eigen::VectorXd dyn_posture = posture;
  const auto dyn = eacik_test::run_path<eacik::DlsIk<Eigen::Dynamic, Eigen::Dynamic>>(
      SolverParams::paper(), eacik::paper::section4, 10.0, nullptr, &dyn_posture);
  for (const auto* m : {&znn, &znn_ps, &dls, &dyn}) {
    EXPECT_TRUE(m->finite);
    EXPECT_LE(m->max_speed_ratio, 1.0 + 1e-12);
    EXPECT_LE(m->max_position_violation, 0.0);
    // Noise-free, 10 s: the stacked methods track to well below a millimetre.
    EXPECT_LT(m->e1p, 1e-3);
    EXPECT_LT(m->e2p, 1e-3);
  }
  std::cout << std::scientific << std::setprecision(2)
            << "[ figures  ] Section 4, 10 s, no noise, at theta_c: ZNN e1p " << znn.e1p << " eps3 "
            << znn.eps3 << "; ZNN power-sigmoid e1p " << znn_ps.e1p << "; DLS e1p " << dls.e1p
            << " eps3 " << dls.eps3 << "\n";
}

}  // namespace
