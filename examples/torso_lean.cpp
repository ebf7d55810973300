// Both hands of the 22-DOF robot onto targets that only a torso motion makes reachable: with the
// torso given (held upright, as the paper has it) one hand's target lies beyond that arm's reach;
// with the torso in the solve (UpperBodyIk) the torso leans and both hands get there. Then the
// hands are pulled out of every joint's reach for 1 s, and brought back. Per method and phase:
// each hand's final error, the largest one, when the hands were back on target, the statuses, the
// limits' figures and where the torso ended. Writes <out>/table.csv. docs/results.md, "The torso
// in the solve".
// Usage: torso_lean [--out DIR]
#include <eacik/eacik.hpp>
#include <eacik/paper.hpp>
#include <eacik/upper_body.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "common/torso_lean.hpp"

namespace {

constexpr double kDt = 1e-3;

struct Setup {
  eacik::Model model;
  eacik::DualArmTopology topo;
  Eigen::VectorXd start, target;  // [torso; left; right]
  std::array<lean::Pose, 2> start_pose, target_pose, away;
  int hand = 0;
  double beyond = 0;
};

// The start: the paper's torso and comfort posture. The target: the torso turned and leaned
// forward, the arms drawn (seeded) until one hand's target lies at least 5 cm beyond that arm's
// reach from the upright torso.
Setup setup() {
  Setup s;
  s.model = eacik::load_urdf_file(std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf");
  s.topo = eacik::make_dual_arm_topology(s.model, "base_link", "left_tool", "right_tool");
  const eacik::DynamicKinematics kin(s.model, s.topo);
  Eigen::Vector3d qb, qbd;
  eacik::paper::torso(0.0, qb, qbd);
  s.start.resize(19);
  s.start << qb, eacik::paper::comfort_posture();
  s.start_pose = lean::poses(kin, s.start);
  std::mt19937 rng(7);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    Eigen::VectorXd q = s.start;
    for (int i = 0; i < 3; ++i) {
      const double lo = kin.torso_lower()[i], hi = kin.torso_upper()[i];
      q[i] = lo + 0.9 * (hi - lo);  // turned and leaned, inside the limits
    }
    for (int k = 0, at = 3; k < 2; ++k) {
      for (int i = 0; i < kin.na(k); ++i, ++at) {
        const double lo = kin.arm_lower(k)[i], hi = kin.arm_upper(k)[i];
        q[at] =
            std::uniform_real_distribution<double>(lo + 0.1 * (hi - lo), hi - 0.1 * (hi - lo))(rng);
      }
    }
    const auto target = lean::poses(kin, q);
    for (int k = 0; k < 2; ++k) {
      const double beyond = lean::beyond_reach(s.model, s.topo, k, s.start.head(3), target[k]);
      if (beyond > 0.05) {
        s.target = q;
        s.target_pose = target;
        s.hand = k;
        s.beyond = beyond;
        s.away = target;
        s.away[0].position.y() += 1.0;  // the hands 2 m further apart: out of everything's reach
        s.away[1].position.y() -= 1.0;
        return s;
      }
    }
  }
  throw std::runtime_error("torso_lean: no target beyond an arm's reach found");
}

struct Row {
  std::string method, phase;
  lean::PhaseResult r;
  Eigen::VectorXd torso;
};

std::string status_name(eacik::StepStatus s) {
  return eacik::to_string(s);
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = "results/torso_lean";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      std::cerr << "usage: torso_lean [--out DIR]\n";
      return 2;
    }
  }
  try {
    const Setup s = setup();
    std::printf("target: %s hand %.3f m beyond its reach from the upright torso\n",
                s.hand == 0 ? "left" : "right", s.beyond);
    // The ramps: every joint across its travel at two thirds of its speed limit; back from out of
    // reach, as the generated-robot test bounds it (twice the slowest range crossing, and 1 s).
    const eacik::DynamicUpperBodyIk probe(s.model, s.topo);
    double travel = 1.0, crossing = 0;
    for (int i = 0; i < probe.num_joints(); ++i) {
      const double v = probe.speed_limit()[i], lo = probe.lower_limit()[i],
                   hi = probe.upper_limit()[i];
      travel = std::max(travel, 1.5 * std::abs(s.target[i] - s.start[i]) / v);
      crossing = std::max(crossing, (std::isfinite(hi - lo) ? hi - lo : 2 * M_PI) / v);
    }
    const std::vector<lean::Phase> phases = {
        {"lean", s.start_pose, s.target_pose, travel, travel + 3.0},
        {"away", s.target_pose, s.away, 0.5, 1.0},
        {"back", s.away, s.target_pose, travel, travel + 2 * crossing + 1.0}};
    std::printf("phases: lean %.2f s, away 1 s, back %.2f s\n", phases[0].duration,
                phases[2].duration);
    std::vector<Row> rows;
    const auto record = [&](const std::string& method, const std::vector<lean::PhaseResult>& res) {
      for (const lean::PhaseResult& r : res) {
        Row row{method, r.name, r, Eigen::VectorXd(3)};
        for (int i = 0; i < 3; ++i)
          row.torso[i] = r.final_q.size() == 19 ? r.final_q[i] : s.start[i];
        rows.push_back(row);
      }
    };
    // The torso given, held where it starts (DualArmIk, recommended parameters).
    // (The precompiled instances, not make_solver: it would instantiate every method here.)
    std::unique_ptr<eacik::DualArmSolver<3, 8>> given[] = {
        std::make_unique<eacik::EacIk<3, 8>>(s.model, s.topo),
        std::make_unique<eacik::ZnnIk<3, 8>>(s.model, s.topo)};
    for (auto& ik : given) {
      ik->reset(s.start.segment<8>(3), s.start.tail<8>());
      const Eigen::Vector3d qb = s.start.head<3>();
      record(std::string(ik->method()) + "_torso_given", lean::run(*ik, phases, kDt, [&](auto& in) {
               in.torso_position = qb;
               in.torso_velocity.setZero();
             }));
    }
    // The torso in the solve (UpperBodyIk, recommended parameters).
    for (eacik::Method m : {eacik::Method::EacIk, eacik::Method::Znn, eacik::Method::Dls}) {
      eacik::DynamicUpperBodyIk ik(s.model, s.topo, m);
      ik.reset(s.start);
      const char* name = m == eacik::Method::EacIk ? "eac"
                         : m == eacik::Method::Znn ? "znn"
                                                   : "dls";
      record(std::string(name) + "_torso_solved", lean::run(ik, phases, kDt, [](auto&) {}));
    }
    std::filesystem::create_directories(out);
    std::ofstream csv(out + "/table.csv");
    csv << "method,phase,left_p,right_p,left_a,right_a,max_p,recover_s,limited,degraded,"
           "final_status,finite,max_violation,max_speed_ratio,torso_0,torso_1,torso_2\n";
    char line[512];
    for (const Row& w : rows) {
      std::snprintf(line, sizeof line,
                    "%s,%s,%.6e,%.6e,%.6e,%.6e,%.6e,%.3f,%d,%d,%s,%d,%.3e,%.6f,%.6f,%.6f,%.6f\n",
                    w.method.c_str(), w.phase.c_str(), w.r.final_p[0], w.r.final_p[1],
                    w.r.final_a[0], w.r.final_a[1], w.r.max_p, w.r.recover_s, w.r.limited,
                    w.r.degraded, status_name(w.r.final_status).c_str(), w.r.finite ? 1 : 0,
                    w.r.max_violation, w.r.max_speed_ratio, w.torso[0], w.torso[1], w.torso[2]);
      csv << line;
      std::printf("%-18s %-5s hands %.2e %.2e m  %.2e %.2e rad  back from %6.3f s  %s\n",
                  w.method.c_str(), w.phase.c_str(), w.r.final_p[0], w.r.final_p[1], w.r.final_a[0],
                  w.r.final_a[1], w.r.recover_s, status_name(w.r.final_status).c_str());
    }
    std::printf("wrote %s/table.csv\n", out.c_str());
  } catch (const std::exception& e) {
    std::cerr << "torso_lean: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
