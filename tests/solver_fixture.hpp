// Shared set-up for the solver tests: the paper's robot, the Section 4 run, and error metrics.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include "eacik/paper.hpp"
#include "test_util.hpp"

namespace eacik_test {

/// The paper's model and topology, loaded once per process.
struct PaperRobot {
  eacik::Model model;
  eacik::DualArmTopology topo;
  static const PaperRobot& get() {
    static const PaperRobot robot = [] {
      PaperRobot r;
      r.model = eacik::load_urdf_file(model_path(kPaperModel));
      r.topo = eacik::make_dual_arm_topology(r.model, "base_link", "left_tool", "right_tool");
      return r;
    }();
    return robot;
  }
};

/// The paper's model with the left shoulder yaw (left arm joint 1) made continuous.
inline eacik::Model continuous_shoulder_model() {
  std::ifstream file(model_path(kPaperModel));
  std::stringstream text;
  text << file.rdbuf();
  std::string urdf = text.str();
  const std::string revolute = "<joint name=\"left_shoulder_yaw\" type=\"revolute\">";
  EXPECT_NE(urdf.find(revolute), std::string::npos);
  urdf.replace(urdf.find(revolute), revolute.size(),
               "<joint name=\"left_shoulder_yaw\" type=\"continuous\">");
  return eacik::load_urdf_string(urdf);
}

/// Mean errors of a run (at the IK state theta and at the shaped command theta_c).
struct RunMetrics {
  double e1p = 0, e1a = 0, e2p = 0, e2a = 0, eps3 = 0;  ///< means at theta_c [m], [rad], [w]
  double e1p_theta = 0, e2p_theta = 0;                  ///< means at theta [m]
  double max_speed_ratio = 0;         ///< max |theta_c'| / limit over the run (<= 1 required)
  double max_position_violation = 0;  ///< max distance outside the position limits [rad]
  bool finite = true;                 ///< no NaN/inf anywhere
  int rejected = 0;                   ///< steps with RejectedInput
  int steps = 0;
  double substeps = 0;  ///< mean integration sub-steps per period
};

/// Runs `Solver` along `reference(arm, t)` with the Section 4 torso motion for `duration` [s]
/// from a static solve at t = 0; `noise` (may be null) perturbs the pose references. Inputs are
/// rounded to the solver's Scalar; the errors are measured in double.
template <typename Solver, typename RefFn>
RunMetrics run_path(const eacik::SolverParams& params, RefFn reference, double duration,
                    eacik::paper::ReferenceNoise* noise,
                    const typename Solver::JointVector* posture) {
  const PaperRobot& robot = PaperRobot::get();
  Solver ik(robot.model, robot.topo, params);
  if (posture) ik.set_posture(*posture);
  using Scalar = typename Solver::Vector3::Scalar;
  using TV = typename Solver::TorsoVector;
  using AV = typename Solver::ArmVector;
  using Kinematics = eacik::DualArmKinematics<Solver::Kinematics::kTorso, Solver::Kinematics::kArm>;
  const auto ref_at = [&](int k, double t) {
    return eacik::paper::to_pose_reference(reference(k, t)).template cast<Scalar>();
  };
  const double dt = params.dt;
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  const typename Solver::JointVector start = posture ? *posture : ik.position();
  AV q1 = start.head(ik.kinematics().na(0)), q2 = start.tail(ik.kinematics().na(1));
  const auto res = ik.solve_static(TV(qb.cast<Scalar>()), ref_at(0, 0.0), ref_at(1, 0.0), q1, q2);
  EXPECT_TRUE(res.converged) << res.message;
  ik.reset(q1, q2);
  auto in = ik.make_input();
  auto out = ik.make_output();
  const Kinematics kin(robot.model, robot.topo);
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  RunMetrics m;
  Eigen::Matrix<double, Solver::kJoints, 1> q(ik.num_joints());  // a period's joints, in double
  const long n = static_cast<long>(std::llround(duration / dt));
  const typename Solver::JointVector& lo = ik.lower_limit();
  const typename Solver::JointVector& hi = ik.upper_limit();
  const typename Solver::JointVector& vmax = ik.speed_limit();
  const double mp = params.task.position_weight, ma = params.task.orientation_weight;
  for (long i = 0; i < n; ++i) {
    const double t = i * dt;
    eacik::paper::torso(t, qb, qbd);
    in.torso_position = TV(qb.cast<Scalar>());
    in.torso_velocity = TV(qbd.cast<Scalar>());
    for (int k = 0; k < 2; ++k) {
      eacik::paper::RpyReference r = reference(k, t);
      if (noise) noise->apply(k, r);
      in.reference[k] = eacik::paper::to_pose_reference(r).template cast<Scalar>();
    }
    if (ik.step(in, out) == eacik::StepStatus::RejectedInput) ++m.rejected;
    // The command is for t + dt: compare with the clean reference there.
    eacik::paper::torso(t + dt, qb, qbd);
    for (int which = 0; which < 2; ++which) {
      q = (which == 0 ? out.command_position : out.ik_position).template cast<double>();
      kin.forward(typename Kinematics::TorsoVector(qb),
                  typename Kinematics::ArmVector(q.head(kin.na(0))),
                  typename Kinematics::ArmVector(q.tail(kin.na(1))), tl, tr);
      Eigen::Matrix<double, 6, 1> E[2];
      for (int k = 0; k < 2; ++k) {
        const auto ref = eacik::paper::to_pose_reference(reference(k, t + dt));
        const auto& tip = k == 0 ? tl : tr;
        E[k] = eacik::pose_error<eacik::RotationVector, double>(ref.position, ref.rotation,
                                                                tip.position, tip.rotation);
      }
      if (which == 0) {
        m.e1p += E[0].head<3>().norm();
        m.e1a += E[0].tail<3>().norm();
        m.e2p += E[1].head<3>().norm();
        m.e2a += E[1].tail<3>().norm();
        m.eps3 += eacik::weighted_norm<double>(Eigen::Matrix<double, 6, 1>(E[0] - E[1]), mp, ma);
      } else {
        m.e1p_theta += E[0].head<3>().norm();
        m.e2p_theta += E[1].head<3>().norm();
      }
    }
    m.substeps += out.diagnostics.substeps;
    m.finite = m.finite && out.command_position.allFinite() && out.command_velocity.allFinite() &&
               out.ik_position.allFinite() && out.diagnostics.eps.allFinite();
    for (int j = 0; j < ik.num_joints(); ++j) {
      const double v = vmax[j], low = lo[j], high = hi[j];
      const double c = out.command_position[j], theta = out.ik_position[j];
      m.max_speed_ratio =
          std::max(m.max_speed_ratio, std::abs(double(out.command_velocity[j])) / v);
      m.max_speed_ratio = std::max(m.max_speed_ratio, std::abs(double(out.ik_velocity[j])) / v);
      m.max_position_violation =
          std::max({m.max_position_violation, c - high, low - c, theta - high, low - theta});
    }
  }
  m.steps = static_cast<int>(n);
  for (double* v :
       {&m.e1p, &m.e1a, &m.e2p, &m.e2a, &m.eps3, &m.e1p_theta, &m.e2p_theta, &m.substeps}) {
    *v /= double(n);
  }
  return m;
}

}  // namespace eacik_test
