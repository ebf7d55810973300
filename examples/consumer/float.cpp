// A float solver from the installed library: <eacik/float.hpp> declares the float instances that
// libeacik precompiles, so this file compiles none of the pipeline and links them (a missing
// instance fails the link). Runs a run-time-size ZNN with Euler ZYX in float for 100 periods
// holding the pose of a mid-range configuration.
#include <eacik/float.hpp>

#include <iostream>

int main() {
  using Solver = eacik::ZnnIk<Eigen::Dynamic, Eigen::Dynamic, eacik::EulerZYX, float>;
  const eacik::Model model = eacik::load_urdf_file(EACIK_MODEL);
  const eacik::DualArmTopology topo =
      eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  Solver ik(model, topo);
  const Eigen::VectorXf mid = (ik.lower_limit() + ik.upper_limit()) / 2;
  const Eigen::VectorXf q1 = mid.head(8), q2 = mid.tail(8);
  auto left = ik.kinematics().make_tip(eacik::kLeft),
       right = ik.kinematics().make_tip(eacik::kRight);
  if (!ik.kinematics().compute(Eigen::VectorXf::Zero(3), q1, q2, left, right)) return 1;
  auto in = ik.make_input();
  auto out = ik.make_output();
  for (int k = 0; k < 2; ++k) {
    const auto& tip = k == 0 ? left : right;
    in.reference[k].position = tip.position;
    in.reference[k].rotation = tip.rotation;
  }
  ik.reset(q1, q2);
  for (int i = 0; i < 100; ++i) {
    if (ik.step(in, out) == eacik::StepStatus::RejectedInput) return 1;
  }
  const float moved = (out.ik_position - mid).cwiseAbs().maxCoeff();
  std::cout << "float ZNN, Euler ZYX, after 100 periods: max eps " << out.diagnostics.eps.maxCoeff()
            << ", joints moved " << moved << " rad (" << eacik::to_string(out.status) << ")\n";
  return out.command_position.allFinite() && moved < 1e-3f ? 0 : 1;
}
