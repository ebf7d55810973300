// The smallest honest 1 kHz loop: load the URDF, build the solver, step it every period with the
// torso state and both hands' references, send the shaped commands on. Here the "robot" is the
// paper's Section 4 path and sending is printing a summary. Usage: controller_loop [seconds]
#include <eacik/eacik.hpp>
#include <eacik/paper.hpp>

#include <chrono>
#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--help") {
    std::printf(
        "usage: controller_loop [seconds=10]\nTracks the paper's Section 4 path with the "
        "recommended EAC-IK at 1 kHz and prints errors, statuses and step times.\n");
    return 0;
  }
  const double seconds = argc > 1 ? std::stod(argv[1]) : 10.0;
  const eacik::Model model =
      eacik::load_urdf_file(std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf");
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  eacik::PaperEacIk ik(model, topo, eacik::SolverParams::recommended());
  ik.set_posture(eacik::paper::comfort_posture());

  // Start where the references start (a real robot would read its encoders instead).
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  eacik::PaperEacIk::ArmVector ql = eacik::paper::comfort_posture().head<8>();
  eacik::PaperEacIk::ArmVector qr = eacik::paper::comfort_posture().tail<8>();
  const auto start =
      ik.solve_static(qb, eacik::paper::to_pose_reference(eacik::paper::section4(0, 0)),
                      eacik::paper::to_pose_reference(eacik::paper::section4(1, 0)), ql, qr);
  if (!start.converged) {
    std::fprintf(stderr, "%s\n", start.message.c_str());
    return 1;
  }
  ik.reset(ql, qr);

  auto in = ik.make_input();  // sized before the loop: the loop itself never allocates
  auto out = ik.make_output();
  int count[4] = {0, 0, 0, 0};
  double sum_eps = 0, max_eps = 0, worst_us = 0, total_us = 0;
  const long periods = static_cast<long>(seconds * 1000);
  for (long i = 0; i < periods; ++i) {
    const double t = i * 1e-3;
    eacik::paper::torso(t, qb, qbd);  // measured torso state
    in.torso_position = qb;
    in.torso_velocity = qbd;
    in.reference[eacik::kLeft] = eacik::paper::to_pose_reference(eacik::paper::section4(0, t));
    in.reference[eacik::kRight] = eacik::paper::to_pose_reference(eacik::paper::section4(1, t));
    const auto t0 = std::chrono::steady_clock::now();
    const eacik::StepStatus status = ik.step(in, out);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    // send(out.command_position, out.command_velocity) to the joint controllers here.
    ++count[static_cast<int>(status)];
    total_us += us;
    worst_us = std::max(worst_us, us);
    sum_eps += out.diagnostics.eps.maxCoeff();
    max_eps = std::max(max_eps, out.diagnostics.eps.maxCoeff());
  }
  std::printf("%ld periods: ok %d, limited %d, degraded %d, rejected %d\n", periods, count[0],
              count[1], count[2], count[3]);
  std::printf("max(eps1, eps2, eps3) at the IK state: mean %.2e, max %.2e (weighted norm, m/rad)\n",
              sum_eps / periods, max_eps);
  std::printf("step time: mean %.2f us, worst %.2f us (wall clock, this machine)\n",
              total_us / periods, worst_us);
  return count[3] == 0 ? 0 : 1;
}
