// Loads the installed 22-DOF model, prints both tool poses at the zero configuration, and runs a
// run-time-size EAC-IK (an instantiation the installed library precompiles) for 100 periods
// holding the start pose.
#include <eacik/eacik.hpp>

#include <iostream>

int main() {
  const eacik::Model model = eacik::load_urdf_file(EACIK_MODEL);
  const eacik::DualArmTopology topo =
      eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  const eacik::PaperKinematics kin(model, topo);
  eacik::PaperKinematics::Tip left = kin.make_tip(eacik::kLeft),
                              right = kin.make_tip(eacik::kRight);
  const eacik::PaperKinematics::ArmVector zero = eacik::PaperKinematics::ArmVector::Zero();
  if (!kin.compute(eacik::PaperKinematics::TorsoVector::Zero(), zero, zero, left, right)) return 1;
  std::cout << "left tool  [m]: " << left.position.transpose() << "\n"
            << "right tool [m]: " << right.position.transpose() << "\n";

  eacik::DynamicEacIk ik(model, topo);  // default parameters: the recommended configuration
  auto in = ik.make_input();
  auto out = ik.make_output();
  for (int k = 0; k < 2; ++k) {
    const auto& tip = k == 0 ? left : right;
    in.reference[k].position = tip.position;
    in.reference[k].rotation = tip.rotation;
  }
  ik.reset(Eigen::VectorXd::Zero(8)
               .cwiseMax(ik.lower_limit().head(8))
               .cwiseMin(ik.upper_limit().head(8)),
           Eigen::VectorXd::Zero(8)
               .cwiseMax(ik.lower_limit().tail(8))
               .cwiseMin(ik.upper_limit().tail(8)));
  for (int i = 0; i < 100; ++i) {
    if (ik.step(in, out) == eacik::StepStatus::RejectedInput) return 1;
  }
  std::cout << "after 100 periods: max eps " << out.diagnostics.eps.maxCoeff() << " ("
            << eacik::to_string(out.status) << ")\n";
  return left.position.allFinite() && right.position.allFinite() && out.command_position.allFinite()
             ? 0
             : 1;
}
