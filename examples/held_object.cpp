// Both hands of the 22-DOF robot hold one rigid object (a constant relative pose of the hands)
// along transports that stay reachable, drive an arm into its joint limits, leave the workspace,
// shake the object faster than the joints can follow, and turn the torso away from the object;
// each then goes back to the start. Per method and phase: the object's strain (the hands'
// relative pose error), each hand's absolute error, and the time to recover. Writes
// <out>/table.csv, <out>/series.csv (strain every 10 ms) and, with --gamma, <out>/gamma.csv
// (EAC-IK over the competition intensity). recover_s is -1 where the hands and the strain did not
// come back within 1e-4 m and 1e-3 rad in that phase. docs/results.md, "A held object".
#include <eacik/eacik.hpp>
#include <eacik/paper.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "common/held_object.hpp"

namespace {

using Vector16 = Eigen::Matrix<double, 16, 1>;

struct Case {
  std::string name;
  std::string what;  // what the excursion asks for
};

const std::vector<Case> kCases = {
    {"transport", "0.10 m sideways and 0.3 rad about the vertical: reachable"},
    {"joint_limit", "0.45 m sideways: the right arm into its joint limits"},
    {"out_of_reach", "0.60 m forward: out of both arms' reach"},
    {"speed", "shaken 0.30 m up and down at 3 Hz (2.8 m/s peak): past the joint speeds"},
    {"torso", "the torso turned 0.9 rad and leaned 0.5 rad forward, the object still"},
};

struct Method {
  std::string name;
  int law;  // 0 EAC-IK, 1 ZNN, 2 sync priority
  eacik::SolverParams params;
};

std::vector<Method> methods() {
  eacik::SolverParams weighted;
  weighted.sync.mode = eacik::SyncMode::Weighted;
  // Without the retreat out of limit traps (with it, the defaults: the retreat keeps the
  // relative pose, recovery.keep_relative).
  eacik::SolverParams carrying;
  carrying.recovery.enabled = false;
  return {{"eac_paper", 0, eacik::SolverParams::paper()},
          {"eac_recommended", 0, eacik::SolverParams{}},
          {"sync_strict", 2, carrying},
          {"sync_strict_retreat", 2, eacik::SolverParams{}},
          {"znn", 1, eacik::SolverParams{}},
          {"znn_relative_weighted", 2, weighted}};
}

struct Setup {
  eacik::Model model;
  eacik::DualArmTopology topo;
  Vector16 start;
  Eigen::Vector3d qb;
  held::Grasp grasp;
  Eigen::Vector3d object;  // object origin at the start [m]
  Eigen::Matrix3d rotation;
};

Setup setup() {
  Setup s;
  s.model = eacik::load_urdf_file(std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf");
  s.topo = eacik::make_dual_arm_topology(s.model, "base_link", "left_tool", "right_tool");
  s.start = eacik::paper::comfort_posture();
  Eigen::Vector3d qbd;
  eacik::paper::torso(0.0, s.qb, qbd);
  const eacik::PaperEacIk::Kinematics kin(s.model, s.topo);
  auto tl = kin.make_tip(0), tr = kin.make_tip(1);
  kin.forward(s.qb, s.start.head<8>(), s.start.tail<8>(), tl, tr);
  s.object = 0.5 * (tl.position + tr.position);
  s.rotation = tl.rotation;
  const std::array<const decltype(tl)*, 2> tips{{&tl, &tr}};
  for (int k = 0; k < 2; ++k) {
    s.grasp.position[k] = s.rotation.transpose() * (tips[k]->position - s.object);
    s.grasp.rotation[k] = s.rotation.transpose() * tips[k]->rotation;
  }
  return s;
}

constexpr double kHold = 0.2, kAway = 3.0, kRest = 2.0;

std::function<void(double, held::Motion&)> schedule(const Setup& s, const std::string& name) {
  return [&s, name](double t, held::Motion& m) {
    m.position = s.object;
    m.rotation = s.rotation;
    m.linear_velocity.setZero();
    m.angular_velocity.setZero();
    m.torso_position = s.qb;
    m.torso_velocity = Eigen::VectorXd::Zero(3);
    const double end = kHold + kAway;
    if (name == "speed") {
      if (t < kHold || t >= end) return;
      const double w = 2 * M_PI * 3.0, a = 0.30;
      m.position.z() += 0.5 * a * (1 - std::cos(w * (t - kHold)));
      m.linear_velocity.z() = 0.5 * a * w * std::sin(w * (t - kHold));
      return;
    }
    double u = 0, du = 0;
    held::excursion(t, kHold, 1.2, end, u, du);
    if (name == "torso") {
      // The torso's first joint turns, the second leans (within the model's limits).
      m.torso_position[0] += 0.9 * u;
      m.torso_velocity[0] = 0.9 * du;
      m.torso_position[1] += 0.5 * u;
      m.torso_velocity[1] = 0.5 * du;
      return;
    }
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    double yaw = 0;
    if (name == "transport") {
      d = Eigen::Vector3d(0, 0.10, 0);
      yaw = 0.3;
    } else if (name == "joint_limit") {
      d = Eigen::Vector3d(0, 0.45, 0);
    } else if (name == "out_of_reach") {
      d = Eigen::Vector3d(0.60, 0, 0);
    }
    m.position += u * d;
    m.linear_velocity = du * d;
    m.rotation =
        Eigen::AngleAxisd(u * yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * s.rotation;
    m.angular_velocity = Eigen::Vector3d(0, 0, du * yaw);
  };
}

template <typename Solver>
held::RunFigures run(const Setup& s, const std::string& name, const eacik::SolverParams& p) {
  Solver ik(s.model, s.topo, p);
  ik.set_posture(s.start);
  ik.reset(s.start.head<8>(), s.start.tail<8>());
  const std::vector<held::Phase> phases = {{"held", 0, kHold},
                                           {"away", kHold, kHold + kAway},
                                           {"rest", kHold + kAway, kHold + kAway + kRest}};
  return held::run(ik, s.grasp, schedule(s, name), phases, kHold + kAway + kRest, true);
}

held::RunFigures run(const Setup& s, const std::string& name, const Method& m) {
  switch (m.law) {
    case 1:
      return run<eacik::ZnnIk<3, 8>>(s, name, m.params);
    case 2:
      return run<eacik::SyncIk<3, 8>>(s, name, m.params);
    default:
      return run<eacik::EacIk<3, 8>>(s, name, m.params);
  }
}

// The recovery time in the CSV files: -1 where the hands did not recover within the phase.
double recover(const held::PhaseFigures& f) {
  return std::isfinite(f.recover) ? f.recover : -1.0;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = "results/held_object";
  bool gamma = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a == "--gamma") {
      gamma = true;
    } else {
      std::cerr << "usage: held_object [--out DIR] [--gamma]\n"
                   "  Both hands hold one object along five transports (docs/results.md).\n";
      return a == "--help" ? 0 : 2;
    }
  }
  try {
    std::filesystem::create_directories(out);
    const Setup s = setup();
    std::ofstream table(out + "/table.csv"), series(out + "/series.csv");
    table << "case,method,phase,strain_p_max,strain_p_mean,strain_a_max,strain_a_mean,"
             "command_strain_p_max,command_strain_a_max,left_p_max,left_p_mean,right_p_max,"
             "right_p_mean,left_a_max,right_a_max,limited,degraded,recover_s,finite,"
             "max_violation,max_speed_ratio\n";
    series << "case,method,t,strain_p,strain_a\n";
    std::printf("%-13s %-22s %-5s %10s %10s %10s %10s %9s\n", "case", "method", "phase",
                "strain_mm", "strain_mrad", "left_mm", "right_mm", "recover_s");
    for (const Case& c : kCases) {
      for (const Method& m : methods()) {
        const held::RunFigures r = run(s, c.name, m);
        for (const held::PhaseFigures& f : r.phases) {
          table << c.name << ',' << m.name << ',' << f.name << ',' << f.strain_max[0] << ','
                << f.strain_mean[0] << ',' << f.strain_max[1] << ',' << f.strain_mean[1] << ','
                << f.command_strain_max[0] << ',' << f.command_strain_max[1] << ','
                << f.position_max[0] << ',' << f.position_mean[0] << ',' << f.position_max[1] << ','
                << f.position_mean[1] << ',' << f.angle_max[0] << ',' << f.angle_max[1] << ','
                << f.limited << ',' << f.degraded << ',' << recover(f) << ',' << int(r.finite)
                << ',' << r.max_violation << ',' << r.max_speed_ratio << '\n';
          if (f.name == "held") continue;
          std::printf("%-13s %-22s %-5s %10s %10s %10s %10s %9s\n", c.name.c_str(), m.name.c_str(),
                      f.name.c_str(), fmt(1e3 * f.strain_max[0]).c_str(),
                      fmt(1e3 * f.strain_max[1]).c_str(), fmt(1e3 * f.position_max[0]).c_str(),
                      fmt(1e3 * f.position_max[1]).c_str(), fmt(f.recover).c_str());
        }
        for (std::size_t i = 0; i < r.series.size(); i += 10) {
          series << c.name << ',' << m.name << ',' << (double(i) + 1) * 1e-3 << ','
                 << r.series[i][0] << ',' << r.series[i][1] << '\n';
        }
      }
    }
    if (gamma) {
      std::ofstream g(out + "/gamma.csv");
      g << "case,method,gamma,phase,strain_p_max,strain_a_max,left_p_max,right_p_max,recover_s\n";
      for (const Case& c : kCases) {
        for (const char* base : {"eac_paper", "eac_recommended"}) {
          for (double gm : {1e-6, 1.0, 10.0, 100.0, 1000.0, 3000.0}) {
            Method m{base, 0,
                     std::string(base) == "eac_paper" ? eacik::SolverParams::paper()
                                                      : eacik::SolverParams{}};
            m.params.task.gamma = gm;
            const held::RunFigures r = run(s, c.name, m);
            for (const held::PhaseFigures& f : r.phases) {
              if (f.name == "held") continue;
              g << c.name << ',' << base << ',' << gm << ',' << f.name << ',' << f.strain_max[0]
                << ',' << f.strain_max[1] << ',' << f.position_max[0] << ',' << f.position_max[1]
                << ',' << recover(f) << '\n';
            }
          }
        }
      }
    }
    std::cout << "wrote " << out << "/table.csv, " << out << "/series.csv"
              << (gamma ? ", " + out + "/gamma.csv" : std::string()) << "\n";
  } catch (const std::exception& e) {
    std::cerr << "held_object: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
