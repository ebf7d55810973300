// The C++ side of the Python tests: steps every method (run-time sizes, through make_solver) along
// the Section 4 path from the static solve at t = 0, and evaluates the kinematics at a few
// configurations, writing every value with 17 significant digits (exact as read back).
// With --bench, times the C++ loop that Solver.run() wraps (python/bench_step.py).
// Usage: eacik_python_reference <urdf> <out_dir> <steps>
//        eacik_python_reference --bench <urdf> <steps> <repeats>   (repeats 0: one run per
//        line of stdin)
#include <eacik/eacik.hpp>
#include <eacik/paper.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

constexpr int Dyn = Eigen::Dynamic;

void write(std::ofstream& f, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) f << ',' << m(i, j);
  }
}

// The time per step [s] of EAC-IK (recommended) along the first `steps` periods of the Section 4
// path, references precomputed, from the static solve at t = 0: the median over `repeats` runs,
// or with repeats = 0 one run per line read from stdin, its time printed at once (so that a
// caller can pair each C++ run with a Python run made milliseconds later), either the bare loop
// or the loop that also keeps every period's outputs as Solver.run() does.
int bench(const char* urdf, long steps, int repeats) {
  const eacik::Model model = eacik::load_urdf_file(urdf);
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  eacik::DynamicEacIk ik(model, topo);
  const Eigen::VectorXd posture = eacik::paper::comfort_posture();
  ik.set_posture(posture);
  std::vector<eacik::DynamicEacIk::Input> path(steps, ik.make_input());
  for (long i = 0; i < steps; ++i) {
    Eigen::Vector3d qb, qbd;
    eacik::paper::torso(i * 1e-3, qb, qbd);
    path[i].torso_position = qb;
    path[i].torso_velocity = qbd;
    for (int k = 0; k < 2; ++k)
      path[i].reference[k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, i * 1e-3));
  }
  Eigen::VectorXd q1 = posture.head(8), q2 = posture.tail(8);
  ik.solve_static(path[0].torso_position, path[0].reference[0], path[0].reference[1], q1, q2);
  auto in = ik.make_input();
  auto out = ik.make_output();
  // What Solver.run() keeps of each period, in its layout: the four joint vectors, e1, e2, e12,
  // eps, lambda, cost, three scalars, two counts and two codes (allocated once, as run(out=)).
  const long n = ik.num_joints();
  std::vector<double> joints(4 * steps * n), tasks(18 * steps), weights(9 * steps),
      scalars(3 * steps);
  std::vector<std::int32_t> counts(2 * steps);
  std::vector<std::uint8_t> codes(2 * steps);
  const auto store = [&](long i, eacik::StepStatus st) {
    using Map = Eigen::Map<Eigen::VectorXd>;
    Map(&joints[(0 * steps + i) * n], n) = out.command_position;
    Map(&joints[(1 * steps + i) * n], n) = out.command_velocity;
    Map(&joints[(2 * steps + i) * n], n) = out.ik_position;
    Map(&joints[(3 * steps + i) * n], n) = out.ik_velocity;
    const auto& d = out.diagnostics;
    Eigen::Map<Eigen::Matrix<double, 6, 1>>(tasks.data() + (6 * i)) = d.e1;
    Eigen::Map<Eigen::Matrix<double, 6, 1>>(tasks.data() + (6 * (steps + i))) = d.e2;
    Eigen::Map<Eigen::Matrix<double, 6, 1>>(tasks.data() + (6 * (2 * steps + i))) = d.e12;
    Eigen::Map<Eigen::Vector3d>(weights.data() + (3 * i)) = d.eps;
    Eigen::Map<Eigen::Vector3d>(weights.data() + (3 * (steps + i))) = d.lambda;
    Eigen::Map<Eigen::Vector3d>(weights.data() + (3 * (2 * steps + i))) = d.cost;
    scalars[i] = d.min_eigenvalue;
    scalars[steps + i] = d.damping;
    scalars[2 * steps + i] = d.task_scale;
    counts[i] = d.substeps;
    counts[steps + i] = d.saturated;
    codes[i] = static_cast<std::uint8_t>(st);
    codes[steps + i] = static_cast<std::uint8_t>(d.input_fault);
  };
  double checksum = 0;
  const auto once = [&](bool keep) {
    ik.reset(q1, q2);
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < steps; ++i) {
      // As Solver.run(): the period's input copied into the solver's Input, then the step.
      in.torso_position = path[i].torso_position;
      in.torso_velocity = path[i].torso_velocity;
      in.reference = path[i].reference;
      const eacik::StepStatus st = ik.step(in, out);
      if (keep) store(i, st);
    }
    const double per_step =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / steps;
    // The kept outputs are read (and printed at the end), so that their stores stay.
    checksum += joints.back() + tasks.back() + weights.back() + scalars.back() + counts.back() +
                codes.back();
    return per_step;
  };
  if (repeats == 0) {
    // A line "keep" runs the loop that stores the outputs, any other line the bare loop.
    std::string line;
    while (std::getline(std::cin, line)) {
      std::printf("%.9e\n", once(line == "keep"));
      std::fflush(stdout);
    }
    std::fprintf(stderr, "checksum %g\n", checksum);
    return 0;
  }
  std::vector<double> per_step;
  for (int r = 0; r < repeats; ++r) per_step.push_back(once(false));
  std::sort(per_step.begin(), per_step.end());
  std::printf("%.9e\n", per_step[per_step.size() / 2]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--bench")
    return bench(argv[2], std::atol(argv[3]), std::atoi(argv[4]));
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s <urdf> <out_dir> <steps>\n", argv[0]);
    return 2;
  }
  const eacik::Model model = eacik::load_urdf_file(argv[1]);
  const eacik::DualArmTopology topo =
      eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  const std::string dir = argv[2];
  const long steps = std::atol(argv[3]);
  const Eigen::VectorXd posture = eacik::paper::comfort_posture();

  // Steps `ik` along the path into dir/steps_<file>.csv.
  const auto run = [&](eacik::DualArmSolver<Dyn, Dyn>& ik, const eacik::SolverParams& params,
                       const std::string& file) {
    ik.set_posture(posture);
    Eigen::Vector3d qb, qbd;
    eacik::paper::torso(0.0, qb, qbd);
    Eigen::VectorXd q1 = posture.head(8), q2 = posture.tail(8);
    const auto start =
        ik.solve_static(qb, eacik::paper::to_pose_reference(eacik::paper::section4(0, 0.0)),
                        eacik::paper::to_pose_reference(eacik::paper::section4(1, 0.0)), q1, q2);
    if (!start.converged) {
      std::fprintf(stderr, "static solve: %s\n", start.message.c_str());
      return false;
    }
    ik.reset(q1, q2);
    auto in = ik.make_input();
    auto out = ik.make_output();
    std::ofstream f(dir + "/steps_" + file + ".csv");
    f.precision(17);
    for (long i = 0; i < steps; ++i) {
      const double t = i * params.dt;
      eacik::paper::torso(t, qb, qbd);
      in.torso_position = qb;
      in.torso_velocity = qbd;
      for (int k = 0; k < 2; ++k) {
        in.reference[k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, t));
      }
      const eacik::StepStatus status = ik.step(in, out);
      // status, substeps, then command, command rate, IK state, eps
      f << static_cast<int>(status) << ',' << out.diagnostics.substeps;
      write(f, out.command_position);
      write(f, out.command_velocity);
      write(f, out.ik_position);
      write(f, out.diagnostics.eps);
      f << '\n';
    }
    return true;
  };
  const std::pair<const char*, eacik::Method> methods[] = {{"eac", eacik::Method::EacIk},
                                                           {"znn", eacik::Method::Znn},
                                                           {"dls", eacik::Method::Dls},
                                                           {"sync", eacik::Method::Sync}};
  for (const auto& [config, params] : {std::pair{"recommended", eacik::SolverParams::recommended()},
                                       std::pair{"paper", eacik::SolverParams::paper()}}) {
    for (const auto& [name, method] : methods) {
      if (method == eacik::Method::Sync && std::string(config) == "paper") continue;
      const std::string file = std::string(config) + "_" + name;
      if (!run(*eacik::make_solver<Dyn, Dyn>(method, model, topo, params), params, file)) return 1;
    }
  }
  // Every method with Euler ZYX, recommended parameters.
  for (const auto& [name, method] : methods) {
    const eacik::SolverParams params = eacik::SolverParams::recommended();
    auto ik = eacik::make_solver<Dyn, Dyn, eacik::EulerZYX>(method, model, topo, params);
    if (!run(*ik, params, std::string("recommended_") + name + "_euler")) return 1;
  }

  // Kinematics at configurations q = posture + 0.1 * s * (1, -1, 1, ...), s = 0 .. 4.
  const eacik::DynamicKinematics kin(model, topo);
  auto left = kin.make_tip(0), right = kin.make_tip(1);
  std::ofstream f(dir + "/kinematics.csv");
  f.precision(17);
  for (int s = 0; s < 5; ++s) {
    Eigen::VectorXd q = posture, qb(3);
    for (int j = 0; j < 16; ++j) q[j] += 0.1 * s * (j % 2 ? -1.0 : 1.0);
    qb << 0.05 * s, -0.03 * s, 0.02 * s;
    kin.compute(qb, q.head(8), q.tail(8), left, right);
    f << s;
    for (const auto* tip : {&left, &right}) {
      write(f, tip->position);
      write(f, tip->rotation);
      write(f, tip->jacobian);
    }
    f << '\n';
  }
  return 0;
}
