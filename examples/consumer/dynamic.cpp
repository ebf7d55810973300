// The same solver as main.cpp through the light header <eacik/dynamic.hpp>, which declares the
// run-time-size EAC-IK that the installed library precompiles and leaves out what this file does
// not need (docs/performance.md, "Compile cost for a user"). Runs 100 periods toward a fixed pair
// of references, which need not be reachable: the step's output stays finite.
#include <eacik/dynamic.hpp>

#include <iostream>

int main() {
  const eacik::Model model = eacik::load_urdf_file(EACIK_MODEL);
  const eacik::DualArmTopology topo =
      eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  eacik::DynamicEacIk ik(model, topo);  // default parameters: the recommended configuration
  auto in = ik.make_input();
  auto out = ik.make_output();
  in.reference[eacik::kLeft].position = Eigen::Vector3d(0.3, 0.2, 0.3);
  in.reference[eacik::kRight].position = Eigen::Vector3d(0.3, -0.2, 0.3);
  for (int i = 0; i < 100; ++i) {
    if (ik.step(in, out) == eacik::StepStatus::RejectedInput) return 1;
  }
  std::cout << "dynamic.hpp, after 100 periods: max eps " << out.diagnostics.eps.maxCoeff() << " ("
            << eacik::to_string(out.status) << ")\n";
  return out.command_position.allFinite() && out.command_velocity.allFinite() ? 0 : 1;
}
