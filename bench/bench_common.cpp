// Scenarios of the benchmarks (see bench_common.hpp).
#include "bench_common.hpp"

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

namespace eacik_bench {

namespace {

void torso_at(double t, PathSample& s) {
  eacik::paper::torso(t, s.torso_position, s.torso_velocity);
}

}  // namespace

const Scenario& paper_scenario() {
  static const Scenario scenario = [] {
    Scenario s;
    s.model =
        eacik::load_urdf_file(std::string(EACIK_MODEL_DIR) + "/humanoid_upper_body_22dof.urdf");
    s.topo = eacik::make_dual_arm_topology(s.model, "base_link", "left_tool", "right_tool");
    s.path.resize(kPathSteps);
    for (int i = 0; i < kPathSteps; ++i) {
      const double t = i * kDt;
      torso_at(t, s.path[i]);
      for (int k = 0; k < 2; ++k) {
        s.path[i].reference[k] = eacik::paper::to_pose_reference(eacik::paper::section4(k, t));
      }
    }
    s.start = eacik::paper::comfort_posture();
    s.posture = s.start;
    return s;
  }();
  return scenario;
}

std::string chain_urdf(int na) {
  std::ostringstream os;
  os.precision(17);
  const auto link = [&](const std::string& name) { os << "  <link name=\"" << name << "\"/>\n"; };
  const auto joint = [&](const std::string& name, const std::string& type,
                         const std::string& parent, const std::string& child, double x, double y,
                         double z, int axis) {
    os << "  <joint name=\"" << name << "\" type=\"" << type << "\">\n"
       << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n"
       << "    <origin xyz=\"" << x << ' ' << y << ' ' << z << "\" rpy=\"0 0 0\"/>\n";
    if (type != "fixed") {
      static const char* const kAxes[3] = {"0 0 1", "1 0 0", "0 1 0"};
      os << "    <axis xyz=\"" << kAxes[axis] << "\"/>\n"
         << "    <limit lower=\"-2.8\" upper=\"2.8\" effort=\"50\" velocity=\"3\"/>\n";
    }
    os << "  </joint>\n";
  };
  os << "<?xml version=\"1.0\"?>\n<robot name=\"chain_" << na << "\">\n";
  link("base_link");
  // Torso: yaw (z), pitch (y), roll (x), as the paper's waist.
  link("torso_yaw");
  link("torso_pitch");
  link("torso_link");
  joint("torso_j0", "revolute", "base_link", "torso_yaw", 0, 0, 0, 0);
  joint("torso_j1", "revolute", "torso_yaw", "torso_pitch", 0, 0, 0, 2);
  joint("torso_j2", "revolute", "torso_pitch", "torso_link", 0, 0, 0.1, 1);
  for (int k = 0; k < 2; ++k) {
    const std::string side = k == 0 ? "left" : "right";
    const double dir = k == 0 ? 1.0 : -1.0;
    std::string parent = "torso_link";
    double offset_y = 0.2 * dir, offset_z = 0.3;
    for (int i = 0; i < na; ++i) {
      const std::string child = side + "_l" + std::to_string(i);
      link(child);
      joint(side + "_j" + std::to_string(i), "revolute", parent, child, 0, offset_y, offset_z,
            i % 3);
      // Links from 0.15 m down to 0.10 m along the arm.
      offset_y = dir * (0.15 - 0.05 * i / std::max(na - 1, 1));
      offset_z = 0;
      parent = child;
    }
    link(side + "_tool");
    joint(side + "_tool_joint", "fixed", parent, side + "_tool", 0, offset_y, 0, 0);
  }
  os << "</robot>\n";
  return os.str();
}

const Scenario& chain_scenario(int na) {
  static std::mutex mutex;
  static std::map<int, std::unique_ptr<Scenario>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[na];
  if (slot) return *slot;
  auto s = std::make_unique<Scenario>();
  s->model = eacik::load_urdf_string(chain_urdf(na));
  s->topo = eacik::make_dual_arm_topology(s->model, "base_link", "left_tool", "right_tool");
  // A bent start posture (the zero configuration is stretched, hence singular).
  s->start.resize(2 * na);
  for (int i = 0; i < na; ++i) {
    s->start[i] = i % 2 == 0 ? 0.4 : -0.3;
    s->start[na + i] = -s->start[i];
  }
  s->posture = s->start;
  // References: the tool poses and twists of a joint trajectory around the start posture, each
  // joint swinging by 0.1 rad (period 4 s, phases spread along the arm), with the torso moving as
  // the paper's. Every chain, the 4-joint one too, can track them exactly and far inside its
  // limits, so that the cost of a period is that of free tracking at every arm length.
  const eacik::DynamicKinematics kin(s->model, s->topo);
  auto l = kin.make_tip(0), r = kin.make_tip(1);
  const std::array<eacik::TipState<Eigen::Dynamic>*, 2> tips{&l, &r};
  const double amplitude = 0.1, w = 2 * M_PI / 4.0;
  Eigen::VectorXd q(2 * na), qd(2 * na), rates(3 + na);
  s->path.resize(kPathSteps);
  for (int i = 0; i < kPathSteps; ++i) {
    const double t = i * kDt;
    torso_at(t, s->path[i]);
    for (int j = 0; j < 2 * na; ++j) {
      const double phase = 0.7 * j;
      q[j] = s->start[j] + amplitude * std::sin(w * t + phase);
      qd[j] = amplitude * w * std::cos(w * t + phase);
    }
    const PathSample& p = s->path[i];
    kin.compute(Eigen::VectorXd(p.torso_position), q.head(na), q.tail(na), l, r);
    for (int k = 0; k < 2; ++k) {
      rates << p.torso_velocity, qd.segment(k * na, na);
      const Eigen::Matrix<double, 6, 1> twist = tips[k]->jacobian * rates;
      auto& ref = s->path[i].reference[k];
      ref.position = tips[k]->position;
      ref.rotation = tips[k]->rotation;
      ref.linear_velocity = twist.head<3>();
      ref.angular_velocity = twist.tail<3>();
    }
  }
  slot = std::move(s);
  return *slot;
}

}  // namespace eacik_bench
