// Shared machinery of the reproduction programs (reproduction.hpp).
#include "reproduction.hpp"

#include "run_json.hpp"

#include <eacik/eacik.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace repro {
namespace {

const char* name(MethodId m) {
  switch (m) {
    case MethodId::EacPaper:
      return "eac_paper";
    case MethodId::EacPaperSubsteps:
      return "eac_paper_substeps";
    case MethodId::EacRecommended:
      return "eac_recommended";
    case MethodId::Znn:
      return "znn";
    case MethodId::ZnnRecommended:
      return "znn_recommended";
    case MethodId::Dls:
      return "dls";
  }
  return "unknown";
}

/// Parses `--key value` options listed in `allowed`; prints `usage` on --help (returns false,
/// exit code 0) and on errors (exit code 2).
bool parse_options(int argc, char** argv, const std::set<std::string>& allowed,
                   const std::string& usage, Options& o, int& exit_code) {
  exit_code = 0;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string key = argv[i];
      if (key == "--help" || key == "-h") {
        std::printf("%s", usage.c_str());
        return false;
      }
      if (!allowed.count(key)) throw std::invalid_argument("unknown option " + key);
      if (i + 1 >= argc) throw std::invalid_argument(key + " needs a value");
      const std::string v = argv[++i];
      if (key == "--duration") o.duration = std::stod(v);
      if (key == "--snr") o.snr = std::stod(v);
      if (key == "--seed") o.seed = static_cast<unsigned>(std::stoul(v));
      if (key == "--gamma") o.gamma = std::stod(v);
      if (key == "--gain") o.gain = std::stod(v);
      if (key == "--integrator") o.integrator = v;
      if (key == "--eac-inverse") o.eac_inverse = v;
      if (key == "--limits") o.limits = v;
      if (key == "--repeats") o.repeats = std::stoi(v);
      if (key == "--threads") o.threads = std::stoi(v);
      if (key == "--out") o.out = v;
    }
    if (!(o.duration > 0)) throw std::invalid_argument("--duration must be positive");
    if (o.repeats < 1) throw std::invalid_argument("--repeats must be at least 1");
    if (o.threads < 1) throw std::invalid_argument("--threads must be at least 1");
    if (!o.integrator.empty() && o.integrator != "euler" && o.integrator != "abm") {
      throw std::invalid_argument("--integrator must be euler or abm");
    }
    if (!o.eac_inverse.empty() && o.eac_inverse != "min_norm" && o.eac_inverse != "task_weighted") {
      throw std::invalid_argument("--eac-inverse must be min_norm or task_weighted");
    }
    if (o.limits != "in_solve" && o.limits != "after") {
      throw std::invalid_argument("--limits must be in_solve or after");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n\n%s", e.what(), usage.c_str());
    exit_code = 2;
    return false;
  }
  return true;
}

/// Solver parameters of a method, with the options' gamma, gain and integrator.
eacik::SolverParams params_for(MethodId m, const Options& o) {
  const bool recommended = m == MethodId::EacRecommended || m == MethodId::ZnnRecommended;
  eacik::SolverParams p =
      recommended ? eacik::SolverParams::recommended() : eacik::SolverParams::paper();
  if (m == MethodId::EacPaperSubsteps) p.integration.substeps = p.integration.max_substeps = 10;
  p.task.gamma = o.gamma;
  p.task.gain = o.gain;
  if (o.integrator == "euler") p.integration.scheme = eacik::Integrator::Euler;
  if (o.integrator == "abm") {
    p.integration.scheme = eacik::Integrator::AdamsBashforthMoulton;
    p.integration.max_substeps = p.integration.substeps;  // a multistep method needs a fixed step
  }
  if (o.eac_inverse == "task_weighted") p.eac.inverse = eacik::ReducedInverse::TaskWeighted;
  if (o.eac_inverse == "min_norm") p.eac.inverse = eacik::ReducedInverse::MinimumNorm;
  p.limits.saturate_in_solve = o.limits == "in_solve";
  return p;
}

/// The paper's 22-DOF model and its dual-arm topology, loaded once.
struct Robot {
  eacik::Model model;
  eacik::DualArmTopology topo;
  static const Robot& get() {
    static const Robot robot = [] {
      Robot r;
      r.model =
          eacik::load_urdf_file(std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf");
      r.topo = eacik::make_dual_arm_topology(r.model, "base_link", "left_tool", "right_tool");
      return r;
    }();
    return robot;
  }
};

/// Mean errors over a run against the clean reference [m], [rad], [w].
struct Errors {
  double e1p = 0, e1a = 0, e2p = 0, e2a = 0, eps3 = 0;
};

/// One recorded sample (every `record_every` periods).
struct Sample {
  double t = 0;                    ///< time the command is for [s]
  Eigen::Vector3d ref[2], pos[2];  ///< clean reference and actual (at theta_c) positions [m]
  double e[4] = {0, 0, 0, 0};      ///< |e1p|, |e1a|, |e2p|, |e2a| at theta_c
  double eps3 = 0;                 ///< at theta_c [w]
  double rel_p = 0, rel_a = 0;     ///< relative-pose drift at theta_c [m], [rad]
  Eigen::Matrix<double, 16, 1> q;  ///< arm joint commands theta_c [rad]
};

/// Everything a run measures.
struct RunResult {
  std::string method;
  Errors at_command, at_ik;              ///< at theta_c and at theta
  double rel_p_max = 0, rel_p_mean = 0;  ///< |p1-p2 - (p1r-p2r)| at theta_c [m]
  double rel_a_max = 0, rel_a_mean = 0;  ///< |log((R1r^T R2r)^T (R1^T R2))| at theta_c [rad]
  double runtime_ms = 0;                 ///< mean wall time of one step() [ms]
  int repeats = 0;                       ///< runs the step time is averaged over
  long status_count[4] = {0, 0, 0, 0};   ///< ok, limited, degraded, rejected (first run)
  long velocity_limited = 0, position_limited = 0, damped = 0;  ///< steps with these flags
  long substeps = 0;  ///< integration sub-steps summed over the run
  bool finite = true;
  std::vector<Sample> samples;
};

/// What to run.
struct RunSpec {
  MethodId method = MethodId::EacPaper;
  PathFn path = nullptr;
  Options options;
  int record_every = 10;  ///< 0 = no time series
};

template <typename Solver>
RunResult run_once(const RunSpec& spec, bool record) {
  const Robot& robot = Robot::get();
  const eacik::SolverParams params = params_for(spec.method, spec.options);
  Solver ik(robot.model, robot.topo, params);
  const Eigen::Matrix<double, 16, 1> posture = eacik::paper::comfort_posture();
  ik.set_posture(posture);
  using TV = typename Solver::TorsoVector;
  using AV = typename Solver::ArmVector;
  const double dt = params.dt;
  const PathFn path = spec.path;
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  AV q1 = posture.head<8>(), q2 = posture.tail<8>();
  const auto start = ik.solve_static(TV(qb), eacik::paper::to_pose_reference(path(0, 0.0)),
                                     eacik::paper::to_pose_reference(path(1, 0.0)), q1, q2);
  if (!start.converged) throw std::runtime_error("static solve at t = 0: " + start.message);
  ik.reset(q1, q2);

  std::unique_ptr<eacik::paper::ReferenceNoise> noise;
  if (std::isfinite(spec.options.snr)) {
    noise = std::make_unique<eacik::paper::ReferenceNoise>(path, spec.options.duration, dt,
                                                           spec.options.snr, spec.options.seed);
  }
  auto in = ik.make_input();
  auto out = ik.make_output();
  const auto& kin = ik.kinematics();
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  const double mp = params.task.position_weight, ma = params.task.orientation_weight;
  RunResult r;
  r.method = name(spec.method);
  const long n = static_cast<long>(std::llround(spec.options.duration / dt));
  double step_s = 0;
  for (long i = 0; i < n; ++i) {
    const double t = i * dt;
    eacik::paper::torso(t, qb, qbd);
    in.torso_position = TV(qb);
    in.torso_velocity = TV(qbd);
    for (int k = 0; k < 2; ++k) {
      eacik::paper::RpyReference ref = path(k, t);
      if (noise) noise->apply(k, ref);
      in.reference[k] = eacik::paper::to_pose_reference(ref);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const eacik::StepStatus status = ik.step(in, out);
    step_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++r.status_count[static_cast<int>(status)];
    r.velocity_limited += out.diagnostics.flags.velocity_limited;
    r.position_limited += out.diagnostics.flags.position_limited;
    r.damped += out.diagnostics.flags.damped;
    r.substeps += out.diagnostics.substeps;
    if (!record) continue;
    // step() at t returns the command for t + dt: measure against the clean reference there.
    eacik::paper::torso(t + dt, qb, qbd);
    const eacik::PoseReference<double> ref[2] = {eacik::paper::to_pose_reference(path(0, t + dt)),
                                                 eacik::paper::to_pose_reference(path(1, t + dt))};
    Sample s;
    for (int which = 0; which < 2; ++which) {
      const auto& q = which == 0 ? out.command_position : out.ik_position;
      kin.forward(TV(qb), AV(q.template head<8>()), AV(q.template tail<8>()), tl, tr);
      Eigen::Matrix<double, 6, 1> E[2];
      for (int k = 0; k < 2; ++k) {
        const auto& tip = k == 0 ? tl : tr;
        E[k] = eacik::pose_error<eacik::RotationVector, double>(ref[k].position, ref[k].rotation,
                                                                tip.position, tip.rotation);
      }
      Errors& m = which == 0 ? r.at_command : r.at_ik;
      const double e[4] = {E[0].head<3>().norm(), E[0].tail<3>().norm(), E[1].head<3>().norm(),
                           E[1].tail<3>().norm()};
      const double eps3 =
          eacik::weighted_norm<double>(Eigen::Matrix<double, 6, 1>(E[0] - E[1]), mp, ma);
      m.e1p += e[0];
      m.e1a += e[1];
      m.e2p += e[2];
      m.e2a += e[3];
      m.eps3 += eps3;
      if (which != 0) continue;
      // Relative pose of the hands, the quantity that matters for a rigid object.
      const Eigen::Vector3d dp = (tl.position - tr.position) - (ref[0].position - ref[1].position);
      const Eigen::Matrix3d rel_ref = ref[0].rotation.transpose() * ref[1].rotation;
      const Eigen::Matrix3d rel = tl.rotation.transpose() * tr.rotation;
      s.rel_p = dp.norm();
      s.rel_a = eacik::so3_log<double>(Eigen::Matrix3d(rel_ref.transpose() * rel)).norm();
      r.rel_p_max = std::max(r.rel_p_max, s.rel_p);
      r.rel_a_max = std::max(r.rel_a_max, s.rel_a);
      r.rel_p_mean += s.rel_p;
      r.rel_a_mean += s.rel_a;
      if (spec.record_every > 0 && i % spec.record_every == 0) {
        s.t = t + dt;
        for (int k = 0; k < 2; ++k) s.ref[k] = ref[k].position;
        s.pos[0] = tl.position;
        s.pos[1] = tr.position;
        for (int j = 0; j < 4; ++j) s.e[j] = e[j];
        s.eps3 = eps3;
        s.q = out.command_position;
        r.samples.push_back(s);
      }
    }
    r.finite = r.finite && out.command_position.allFinite() && out.ik_position.allFinite();
  }
  for (Errors* m : {&r.at_command, &r.at_ik}) {
    for (double* v : {&m->e1p, &m->e1a, &m->e2p, &m->e2a, &m->eps3}) *v /= double(n);
  }
  r.rel_p_mean /= double(n);
  r.rel_a_mean /= double(n);
  r.runtime_ms = 1e3 * step_s / double(n);
  r.repeats = 1;
  return r;
}

template <typename Solver>
RunResult run_repeated(const RunSpec& spec) {
  RunResult r = run_once<Solver>(spec, true);
  double total_ms = r.runtime_ms;
  for (int i = 1; i < spec.options.repeats; ++i)
    total_ms += run_once<Solver>(spec, false).runtime_ms;
  r.repeats = spec.options.repeats;
  r.runtime_ms = total_ms / r.repeats;
  return r;
}

/// Runs one method along spec.path from a static solve at t = 0 (comfort posture as the initial
/// guess and posture target), the Section 4 torso motion, noise on the pose references only
/// (same seed for every method), `repeats` times for the step time; errors from the first run.
RunResult run(const RunSpec& spec) {
  using eacik::RotationVector;
  switch (spec.method) {
    case MethodId::EacPaper:
    case MethodId::EacPaperSubsteps:
    case MethodId::EacRecommended:
      return run_repeated<eacik::EacIk<3, 8, RotationVector>>(spec);
    case MethodId::Znn:
    case MethodId::ZnnRecommended:
      return run_repeated<eacik::ZnnIk<3, 8, RotationVector>>(spec);
    case MethodId::Dls:
      return run_repeated<eacik::DlsIk<3, 8, RotationVector>>(spec);
  }
  throw std::logic_error("unknown method");
}

/// Runs every spec on `threads` worker threads; prints one progress line per finished case
/// (`label(i)` names case i) with the elapsed time. Results in the order of `specs`.
std::vector<RunResult> run_all(const std::vector<RunSpec>& specs, int threads,
                               const std::function<std::string(size_t)>& label) {
  std::vector<RunResult> results(specs.size());
  std::vector<std::string> errors(specs.size());
  std::atomic<size_t> next{0};
  std::mutex print;
  const auto begin = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (size_t i = next++; i < specs.size(); i = next++) {
      try {
        results[i] = run(specs[i]);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
      std::lock_guard<std::mutex> lock(print);
      std::printf("[%6.1f s] done %s%s%s\n", s, label(i).c_str(), errors[i].empty() ? "" : ": ",
                  errors[i].c_str());
      std::fflush(stdout);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  for (size_t i = 0; i < specs.size(); ++i) {
    if (!errors[i].empty()) throw std::runtime_error(label(i) + ": " + errors[i]);
  }
  return results;
}

/// Opens `dir/file` for writing, creating the directory; throws on failure.
std::ofstream open_csv(const std::string& dir, const std::string& file) {
  std::filesystem::create_directories(dir);
  std::ofstream f(dir + "/" + file);
  if (!f) throw std::runtime_error("cannot write " + dir + "/" + file);
  f.precision(6);
  f << std::scientific;
  return f;
}

/// The error columns e1p,e1a,e2p,e2a,eps3 of one row.
void write_errors(std::ostream& f, const Errors& e) {
  f << e.e1p << ',' << e.e1a << ',' << e.e2p << ',' << e.e2a << ',' << e.eps3;
}

/// Table-1-style CSV: method,e1p,e1a,e2p,e2a,eps3,runtime_ms (+ drift columns if asked).
void write_table(const std::string& dir, const std::string& file,
                 const std::vector<RunResult>& rows, bool at_command, bool drift = false) {
  std::ofstream f = open_csv(dir, file);
  f << "method,e1p,e1a,e2p,e2a,eps3,runtime_ms";
  if (drift) f << ",rel_p_max,rel_p_mean,rel_a_max,rel_a_mean";
  f << '\n';
  for (const RunResult& r : rows) {
    f << r.method << ',';
    write_errors(f, at_command ? r.at_command : r.at_ik);
    f << ',' << r.runtime_ms;
    if (drift)
      f << ',' << r.rel_p_max << ',' << r.rel_p_mean << ',' << r.rel_a_max << ',' << r.rel_a_mean;
    f << '\n';
  }
}

/// Time series of one run: t, reference and actual positions, errors, drift, joint commands.
void write_series(const std::string& dir, const RunResult& r) {
  std::ofstream f = open_csv(dir, "series_" + r.method + ".csv");
  f << "t";
  for (const char* h : {"1", "2"}) {
    for (const char* w : {"r", ""}) {
      for (const char* a : {"x", "y", "z"}) f << ",p" << h << w << '_' << a;
    }
  }
  f << ",e1p,e1a,e2p,e2a,eps3,rel_p,rel_a";
  for (int j = 1; j <= 16; ++j) f << ",q" << j;
  f << '\n';
  for (const Sample& s : r.samples) {
    f << s.t;
    for (int k = 0; k < 2; ++k) {
      for (const Eigen::Vector3d* p : {&s.ref[k], &s.pos[k]}) {
        for (int a = 0; a < 3; ++a) f << ',' << (*p)[a];
      }
    }
    for (double e : s.e) f << ',' << e;
    f << ',' << s.eps3 << ',' << s.rel_p << ',' << s.rel_a;
    for (int j = 0; j < 16; ++j) f << ',' << s.q[j];
    f << '\n';
  }
}

/// Prints a Table-1-style table (errors at theta_c or theta) to stdout.
void print_table(const std::string& title, const std::vector<RunResult>& rows, bool at_command) {
  std::printf("\n%s\n%-19s %10s %10s %10s %10s %10s %12s\n", title.c_str(), "method", "e1p [m]",
              "e1a [rad]", "e2p [m]", "e2a [rad]", "eps3", "step [ms]");
  for (const RunResult& r : rows) {
    const Errors& e = at_command ? r.at_command : r.at_ik;
    std::printf("%-19s %10.3e %10.3e %10.3e %10.3e %10.3e %12.5f\n", r.method.c_str(), e.e1p, e.e1a,
                e.e2p, e.e2a, e.eps3, r.runtime_ms);
  }
}

/// Prints the step statuses of each run (first run).
void print_statuses(const std::vector<RunResult>& rows) {
  std::printf(
      "\nstep statuses ok / limited / degraded / rejected; steps velocity-limited, "
      "position-limited, damped; mean sub-steps per step:\n");
  for (const RunResult& r : rows) {
    const long n = r.status_count[0] + r.status_count[1] + r.status_count[2] + r.status_count[3];
    std::printf("%-19s %ld / %ld / %ld / %ld; %ld, %ld, %ld; %.2f%s\n", r.method.c_str(),
                r.status_count[0], r.status_count[1], r.status_count[2], r.status_count[3],
                r.velocity_limited, r.position_limited, r.damped,
                double(r.substeps) / double(std::max(n, 1L)),
                r.finite ? "" : "  NON-FINITE OUTPUT");
  }
}

/// The options text shared by the usage messages.
std::string options_help(const Options& d) {
  char buf[1024];
  std::snprintf(
      buf, sizeof buf,
      "  --duration S      run length [s] (default %g)\n"
      "  --seed N          noise seed (default %u; every method gets the same noise)\n"
      "  --gain K          gain k [1/s] (default %g)\n"
      "  --integrator I    euler | abm for every method (default: each method's own:\n"
      "                    abm for eac_paper/znn/dls (eac_paper_substeps: 10 sub-steps),\n"
      "                    euler+substeps for eac_recommended/znn_recommended)\n"
      "  --eac-inverse I   min_norm (the paper's N+) | task_weighted: right inverse of N\n"
      "                    in both EAC-IK methods (default: each method's own: min_norm\n"
      "                    for eac_paper, task_weighted for eac_recommended; docs/solver.md)\n"
      "  --limits L        in_solve (default: the limit-aware solve, every method) | after\n"
      "                    (rates clamped after the solve, as the paper does)\n"
      "  --threads N       worker threads (default %d)\n"
      "  --out DIR         output directory (default %s)\n",
      d.duration, d.seed, d.gain, d.threads, d.out.c_str());
  return buf;
}

/// A number as %g prints it.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

/// main() of a TableProgram.
int table_main(int argc, char** argv, const TableProgram& p) {
  Options o = p.defaults;
  const std::string usage =
      std::string("usage: ") + p.name + " [options]\n" + p.description +
      "  --snr DB          SNR of the pose-reference noise [dB] (default " + num(p.defaults.snr) +
      "; inf = none)\n" + "  --gamma G         competition intensity [1/w] (default " +
      num(p.defaults.gamma) + ")\n" +
      "  --repeats N       runs per method averaged for the step time (default " +
      std::to_string(p.defaults.repeats) + ")\n" + options_help(o);
  int code = 0;
  if (!parse_options(argc, argv,
                     {"--duration", "--snr", "--seed", "--gamma", "--gain", "--integrator",
                      "--eac-inverse", "--limits", "--repeats", "--threads", "--out"},
                     usage, o, code)) {
    return code;
  }
  try {
    std::vector<RunSpec> specs;
    for (MethodId m : p.methods) {
      RunSpec s;
      s.method = m;
      s.path = p.path;
      s.options = o;
      specs.push_back(s);
    }
    std::printf("%s: %g s at 1 kHz, SNR %g dB, seed %u, gamma %g, k %g, %d repeat(s), %d threads\n",
                p.name, o.duration, o.snr, o.seed, o.gamma, o.gain, o.repeats, o.threads);
    const auto rows =
        run_all(specs, o.threads, [&](size_t i) { return std::string(name(specs[i].method)); });
    print_table("Errors at theta_c (the shaped command):", rows, true);
    print_table("Errors at theta (the IK state):", rows, false);
    if (p.drift) {
      std::printf("\nrelative pose of the hands at theta_c:\n%-19s %12s %12s %12s %12s\n", "method",
                  "max dp [m]", "mean dp [m]", "max da [rad]", "mean da [rad]");
      for (const RunResult& r : rows) {
        std::printf("%-19s %12.3e %12.3e %12.3e %12.3e\n", r.method.c_str(), r.rel_p_max,
                    r.rel_p_mean, r.rel_a_max, r.rel_a_mean);
      }
    }
    print_statuses(rows);
    std::printf("step time: mean wall time of one step() over %d run(s) of %g s, %d threads\n",
                o.repeats, o.duration, o.threads);
    write_table(o.out, p.table_file, rows, true, p.drift);
    write_table(o.out, p.theta_table_file, rows, false, p.drift);
    for (const auto& r : rows) {
      write_series(o.out, r);
      write_run_json(o.out, r.method, Robot::get().model, Robot::get().topo,
                     std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf");
    }
    std::printf("wrote %s/%s, %s, series_<method>.csv\n", o.out.c_str(), p.table_file,
                p.theta_table_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", p.name, e.what());
    return 1;
  }
  return 0;
}

/// main() of a SweepProgram (Section 4 path, errors at theta_c).
int sweep_main(int argc, char** argv, const SweepProgram& p) {
  Options o = p.defaults;
  const std::string usage =
      std::string("usage: ") + p.name + " [options]\n" + p.description + options_help(o);
  int code = 0;
  std::set<std::string> allowed{"--duration",    "--seed",   "--gain",    "--integrator",
                                "--eac-inverse", "--limits", "--threads", "--out"};
  allowed.insert(std::string(p.param) == "snr" ? "--gamma" : "--snr");
  if (!parse_options(argc, argv, allowed,
                     usage + (std::string(p.param) == "snr"
                                  ? "  --gamma G         competition intensity (default 100)\n"
                                  : "  --snr DB          SNR [dB] (default 15)\n"),
                     o, code)) {
    return code;
  }
  o.repeats = 1;
  try {
    std::vector<RunSpec> specs;
    for (double v : p.values) {
      for (MethodId m : p.methods) {
        RunSpec s;
        s.method = m;
        s.path = eacik::paper::section4;
        s.options = o;
        p.set(s.options, v);
        s.record_every = 0;
        specs.push_back(s);
      }
    }
    std::printf("%s: %zu cases of %g s, seed %u, %d threads\n", p.name, specs.size(), o.duration,
                o.seed, o.threads);
    const size_t per = p.methods.size();
    const auto rows = run_all(specs, o.threads, [&](size_t i) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "%s = %g, %s", p.param, p.values[i / per],
                    name(specs[i].method));
      return std::string(buf);
    });
    std::ofstream f = open_csv(o.out, p.csv_file);
    f << p.param << ",method,e1p,e1a,e2p,e2a,eps3\n";
    std::printf("\n%8s %-19s %10s %10s %10s %10s %10s %9s %9s %9s\n", p.param, "method", "e1p [m]",
                "e1a [rad]", "e2p [m]", "e2a [rad]", "eps3", "vel-lim", "pos-lim", "substeps");
    for (size_t i = 0; i < rows.size(); ++i) {
      const Errors& e = rows[i].at_command;
      f << std::defaultfloat << p.values[i / per] << std::scientific << ',' << rows[i].method
        << ',';
      write_errors(f, e);
      f << '\n';
      const RunResult& r = rows[i];
      const long n = r.status_count[0] + r.status_count[1] + r.status_count[2] + r.status_count[3];
      std::printf("%8g %-19s %10.3e %10.3e %10.3e %10.3e %10.3e %9ld %9ld %9.2f\n",
                  p.values[i / per], r.method.c_str(), e.e1p, e.e1a, e.e2p, e.e2a, e.eps3,
                  r.velocity_limited, r.position_limited,
                  double(r.substeps) / double(std::max(n, 1L)));
    }
    std::printf(
        "vel-lim, pos-lim: steps with a speed or position limit met; substeps: mean integration "
        "sub-steps per step\n");
    std::printf("wrote %s/%s (errors at theta_c)\n", o.out.c_str(), p.csv_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", p.name, e.what());
    return 1;
  }
  return 0;
}

}  // namespace repro
