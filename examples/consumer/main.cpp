// Loads the installed 22-DOF model and prints both tool poses at the zero configuration.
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
  return left.position.allFinite() && right.position.allFinite() ? 0 : 1;
}
