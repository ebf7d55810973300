// Prints a URDF's dual-arm topology and both tool poses at a configuration.
// Usage: model_info [URDF] [BASE LEFT_TIP RIGHT_TIP]
#include <eacik/eacik.hpp>

#include <iostream>

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--help") {
    std::cout << "usage: model_info [URDF [BASE LEFT_TIP RIGHT_TIP]]\n"
                 "Loads a URDF (default: the 22-DOF model), derives the dual-arm topology and "
                 "prints both tool poses at the zero configuration.\n";
    return 0;
  }
  const std::string path =
      argc > 1 ? argv[1] : std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf";
  const std::string base = argc > 4 ? argv[2] : "base_link";
  const std::string left = argc > 4 ? argv[3] : "left_tool";
  const std::string right = argc > 4 ? argv[4] : "right_tool";
  try {
    const eacik::Model model = eacik::load_urdf_file(path);
    const auto topo = eacik::make_dual_arm_topology(model, base, left, right);
    const eacik::DynamicKinematics kin(model, topo);
    std::cout << "model '" << model.name() << "': " << model.num_joints() << " movable joints, "
              << model.links().size() << " links\n";
    std::cout << "torso (" << kin.nb() << "):";
    for (const auto& n : kin.torso_names()) std::cout << " " << n;
    for (int k = 0; k < 2; ++k) {
      std::cout << "\n" << (k == 0 ? "left" : "right") << " arm (" << kin.na(k) << "):";
      for (const auto& n : kin.arm_names(k)) std::cout << " " << n;
    }
    std::cout << "\nsplit link: " << topo.split_link << "\n";
    auto l = kin.make_tip(0), r = kin.make_tip(1);
    kin.compute(Eigen::VectorXd::Zero(kin.nb()), Eigen::VectorXd::Zero(kin.na(0)),
                Eigen::VectorXd::Zero(kin.na(1)), l, r);
    const Eigen::IOFormat row(4, 0, " ", " ", "", "", "[", "]");
    std::cout << "at q = 0, in frame '" << base << "':\n"
              << "  " << left << " position [m] " << l.position.transpose().format(row)
              << "  rpy [rad] "
              << eacik::rotation_to_rpy<double>(l.rotation).transpose().format(row) << "\n  "
              << right << " position [m] " << r.position.transpose().format(row) << "  rpy [rad] "
              << eacik::rotation_to_rpy<double>(r.rotation).transpose().format(row) << "\n";
  } catch (const eacik::ModelError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
