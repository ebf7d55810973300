// The 22-DOF model serves the paper's tasks: along the Section 4 path, the circle and the
// transport square (with the Section 4 torso motion), a damped-least-squares tracker with
// posture regulation in its null space keeps each arm's 6x8 Jacobian well conditioned
// (sigma_min >= 0.05) and every joint at least 5 % of its range from its limits.
// The numbers this prints are the ones quoted in models/README.md.
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <iomanip>
#include <iostream>

#include "solver_fixture.hpp"

namespace {

using Dls = eacik::DlsIk<3, 8>;

struct Margins {
  double sigma_min[2] = {1e9, 1e9};  // smallest sigma_min(J1k) over the path, per arm
  double limit_margin = 1e9;         // smallest distance to a limit / range
  std::string closest_joint;
  double max_error = 0;  // largest position error at theta [m]
};

template <typename RefFn>
Margins measure(RefFn reference, double duration) {
  const auto& robot = eacik_test::PaperRobot::get();
  eacik::SolverParams p = eacik::SolverParams::paper();
  p.integration.scheme = eacik::Integrator::Euler;
  p.znn.block_diagonal = p.dls.block_diagonal = true;  // a per-arm tracker: the torso is given
  p.dls.mode = eacik::DampingMode::Constant;
  p.dls.damping = 1e-3;
  p.secondary.posture_gain =
      2.0;  // x (pi/range)^2: the range-weighted criterion of models/README.md
  Dls ik(robot.model, robot.topo, p);
  ik.set_posture(eacik::paper::comfort_posture());
  using TV = Dls::TorsoVector;
  using AV = Dls::ArmVector;
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  AV q1 = eacik::paper::comfort_posture().head<8>(), q2 = eacik::paper::comfort_posture().tail<8>();
  const auto res = ik.solve_static(TV(qb), eacik::paper::to_pose_reference(reference(0, 0.0)),
                                   eacik::paper::to_pose_reference(reference(1, 0.0)), q1, q2);
  EXPECT_TRUE(res.converged) << res.message;
  ik.reset(q1, q2);
  auto in = ik.make_input();
  auto out = ik.make_output();
  // Settle: hold the t = 0 references for 3 s so that the posture regulation brings the
  // redundant arms from the static solution to their working posture before the path starts.
  in.torso_position = qb;
  in.torso_velocity.setZero();
  for (int k = 0; k < 2; ++k) {
    in.reference[k] = eacik::paper::to_pose_reference(reference(k, 0.0));
    in.reference[k].linear_velocity.setZero();
    in.reference[k].angular_velocity.setZero();
  }
  for (int i = 0; i < 3000; ++i) ik.step(in, out);
  const auto& kin = ik.kinematics();
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  Margins m;
  const long n = static_cast<long>(std::llround(duration / p.dt));
  for (long i = 0; i <= n; ++i) {
    const double t = i * p.dt;
    eacik::paper::torso(t, qb, qbd);
    in.torso_position = qb;
    in.torso_velocity = qbd;
    for (int k = 0; k < 2; ++k) in.reference[k] = eacik::paper::to_pose_reference(reference(k, t));
    const Dls::JointVector q = ik.position();
    kin.compute(TV(qb), AV(q.head<8>()), AV(q.tail<8>()), tl, tr);
    for (int k = 0; k < 2; ++k) {
      const auto& tip = k == 0 ? tl : tr;
      const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 8>> svd(tip.jacobian.rightCols<8>());
      m.sigma_min[k] = std::min(m.sigma_min[k], svd.singularValues()[5]);
      m.max_error = std::max(m.max_error, (in.reference[k].position - tip.position).norm());
    }
    for (int j = 0; j < 16; ++j) {
      const double range = ik.upper_limit()[j] - ik.lower_limit()[j];
      const double margin =
          std::min(q[j] - ik.lower_limit()[j], ik.upper_limit()[j] - q[j]) / range;
      if (margin < m.limit_margin) {
        m.limit_margin = margin;
        m.closest_joint = j < 8 ? kin.arm_names(0)[j] : kin.arm_names(1)[j - 8];
      }
    }
    ik.step(in, out);
  }
  return m;
}

void report_and_check(const char* name, const Margins& m) {
  std::cout << std::fixed << std::setprecision(3) << "[ margins  ] " << name << ": sigma_min(J11) "
            << m.sigma_min[0] << ", sigma_min(J12) " << m.sigma_min[1] << ", closest limit "
            << std::setprecision(1) << 100 * m.limit_margin << " % of range (" << m.closest_joint
            << "), max tracking error " << std::scientific << std::setprecision(1) << m.max_error
            << " m\n"
            << std::defaultfloat;
  EXPECT_GE(m.sigma_min[0], 0.05) << name;
  EXPECT_GE(m.sigma_min[1], 0.05) << name;
  EXPECT_GE(m.limit_margin, 0.05) << name;
  EXPECT_LE(m.max_error, 1e-3) << name << ": the tracker must actually follow the path";
}

TEST(ModelMargins, Section4Path) {
  report_and_check("Section 4", measure(eacik::paper::section4, 40.0));
}

TEST(ModelMargins, Circle) {
  report_and_check("circle",
                   measure([](int k, double t) { return eacik::paper::circle(k, t); }, 20.0));
}

TEST(ModelMargins, TransportSquare) {
  report_and_check("square",
                   measure([](int k, double t) { return eacik::paper::square(k, t); }, 10.0));
}

}  // namespace
