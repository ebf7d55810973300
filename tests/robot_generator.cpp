#include "robot_generator.hpp"

#include <cmath>
#include <sstream>

namespace eacik_test {

std::uint64_t SeededRandom::next() {
  // SplitMix64 (Steele, Lea, Flood 2014).
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double SeededRandom::uniform(double lo, double hi) {
  // The top 53 bits as a double in [0, 1).
  const double u = double(next() >> 11) * (1.0 / 9007199254740992.0);
  return lo + (hi - lo) * u;
}

int SeededRandom::integer(int lo, int hi) {
  const std::uint64_t span = std::uint64_t(hi - lo) + 1;
  return lo + int(next() % span);  // the modulo bias of a span below 2^16 is below 1e-14
}

bool SeededRandom::chance(double p) {
  return uniform(0.0, 1.0) < p;
}

namespace {

using Type = JointSpec::Type;

std::array<double, 3> unit_axis(SeededRandom& rng, int nominal, double tilt) {
  // The nominal axis, a few degrees off (tilt [rad] at most per component).
  std::array<double, 3> a{{0, 0, 0}};
  a[nominal] = 1.0;
  for (double& c : a) c += rng.uniform(-tilt, tilt);
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (double& c : a) c /= n;
  return a;
}

std::array<double, 3> small_rpy(SeededRandom& rng, double max) {
  return {{rng.uniform(-max, max), rng.uniform(-max, max), rng.uniform(-max, max)}};
}

double norm(const std::array<double, 3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

double joint_speed(SeededRandom& rng) {
  // Real arms: 1-3 rad/s, with a slow joint (0.5 rad/s) now and then.
  return rng.chance(0.12) ? 0.5 : rng.uniform(1.0, 3.0);
}

// One arm hanging along -z of its shoulder frame at q = 0. side = +1 left (+y), -1 right; joints
// about x or z have mirrored limits on the right.
ArmSpec make_arm(SeededRandom& rng, const std::string& side_name, double side, int joints,
                 double reach) {
  ArmSpec arm;
  const double upper_arm = reach * rng.uniform(0.38, 0.46);
  const double forearm = reach * rng.uniform(0.34, 0.40);
  const double shoulder_offset = rng.uniform(0.0, 0.06);
  const double elbow_offset = rng.uniform(0.0, 0.04);
  const double upper_split = rng.uniform(0.3, 0.6);
  const double fore_split = rng.uniform(0.3, 0.7);
  const double wrist_gap = rng.uniform(0.0, 0.03);
  const double tilt = 0.05;                 // about 3 degrees per axis component
  const bool roll_wrist = rng.chance(0.7);  // last axis along the hand (else a wrist yaw about x)
  const auto add = [&](const std::string& name, Type type, std::array<double, 3> xyz, int axis,
                       double lower, double upper, bool mirror) {
    JointSpec j;
    j.name = side_name + "_" + name;
    j.type = type;
    j.xyz = xyz;
    j.rpy = small_rpy(rng, 0.03);
    j.axis = unit_axis(rng, axis, tilt);
    if (mirror && side < 0) {
      j.lower = -upper;
      j.upper = -lower;
    } else {
      j.lower = lower;
      j.upper = upper;
    }
    j.velocity = joint_speed(rng);
    arm.joints.push_back(j);
  };
  add("shoulder_pitch", Type::Revolute, {{rng.uniform(-0.05, 0.05), 0, rng.uniform(-0.02, 0.05)}},
      1, -3.0, 1.0, false);
  add("shoulder_roll", Type::Revolute, {{0, side * shoulder_offset, 0}}, 0, -0.4, 2.6, true);
  if (joints == 7) {
    add("upper_arm_yaw", Type::Revolute, {{0, 0, -upper_split * upper_arm}}, 2, -2.6, 2.6, true);
  }
  const double elbow_drop = joints == 7 ? (1 - upper_split) * upper_arm : upper_arm;
  // The elbow bends forwards only (a negative angle about y), straight at its upper limit.
  add("elbow", Type::Revolute, {{elbow_offset, 0, -elbow_drop}}, 1, -2.6, 0.0, false);
  const bool forearm_continuous = rng.chance(0.15);
  add("forearm_yaw", forearm_continuous ? Type::Continuous : Type::Revolute,
      {{-elbow_offset, 0, -fore_split * forearm}}, 2, -2.8, 2.8, true);
  add("wrist_pitch", Type::Revolute, {{0, 0, -(1 - fore_split) * forearm}}, 1, -1.8, 1.8, false);
  if (roll_wrist) {
    add("wrist_roll", rng.chance(0.4) ? Type::Continuous : Type::Revolute, {{0, 0, -wrist_gap}}, 2,
        -2.9, 2.9, true);
  } else {
    add("wrist_yaw", Type::Revolute, {{0, 0, -wrist_gap}}, 0, -1.2, 1.2, true);
  }
  // A narrow joint now and then: a yaw along a link held to +-0.3 rad.
  if (rng.chance(0.3)) {
    for (JointSpec& j : arm.joints) {
      const bool yaw = j.name.find("_yaw") != std::string::npos && j.type == Type::Revolute;
      if (yaw) {
        j.lower = -0.3;
        j.upper = 0.3;
        break;
      }
    }
  }
  // The tool point: what is left of the reach below the wrist, offset and rotated.
  double links = 0.0;
  for (std::size_t i = 1; i < arm.joints.size(); ++i) links += norm(arm.joints[i].xyz);
  const double hand = std::max(0.06, reach - links);
  arm.tool_xyz = {{rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), -hand}};
  arm.tool_rpy = small_rpy(rng, 0.6);
  arm.reach = links + norm(arm.tool_xyz);
  arm.gripper = rng.chance(0.6);
  return arm;
}

void write_joint(std::ostringstream& xml, const JointSpec& j, const std::string& parent,
                 const std::string& child) {
  const char* type = j.type == Type::Prismatic    ? "prismatic"
                     : j.type == Type::Continuous ? "continuous"
                                                  : "revolute";
  xml << "  <link name=\"" << child << "\"/>\n";
  xml << "  <joint name=\"" << j.name << "\" type=\"" << type << "\">\n"
      << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n"
      << "    <origin xyz=\"" << j.xyz[0] << " " << j.xyz[1] << " " << j.xyz[2] << "\" rpy=\""
      << j.rpy[0] << " " << j.rpy[1] << " " << j.rpy[2] << "\"/>\n"
      << "    <axis xyz=\"" << j.axis[0] << " " << j.axis[1] << " " << j.axis[2] << "\"/>\n";
  if (j.type == Type::Continuous) {
    xml << "    <limit effort=\"50\" velocity=\"" << j.velocity << "\"/>\n";
  } else {
    xml << "    <limit lower=\"" << j.lower << "\" upper=\"" << j.upper
        << "\" effort=\"50\" velocity=\"" << j.velocity << "\"/>\n";
  }
  xml << "  </joint>\n";
}

void write_fixed(std::ostringstream& xml, const std::string& name, const std::string& parent,
                 const std::string& child, const std::array<double, 3>& xyz,
                 const std::array<double, 3>& rpy) {
  xml << "  <link name=\"" << child << "\"/>\n";
  xml << "  <joint name=\"" << name << "\" type=\"fixed\">\n"
      << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n"
      << "    <origin xyz=\"" << xyz[0] << " " << xyz[1] << " " << xyz[2] << "\" rpy=\"" << rpy[0]
      << " " << rpy[1] << " " << rpy[2] << "\"/>\n  </joint>\n";
}

const char* type_name(Type t) {
  return t == Type::Prismatic ? "prismatic" : t == Type::Continuous ? "continuous" : "revolute";
}

}  // namespace

RobotSpec random_robot_spec(std::uint64_t seed) {
  return random_robot_spec(seed, {});
}

RobotSpec random_robot_spec(std::uint64_t seed, const SpecConstraints& c) {
  SeededRandom rng(seed ^ 0x5EEDC0DE12345678ULL);
  RobotSpec s;
  s.seed = seed;
  const int nt = c.torso_joints >= 0 ? c.torso_joints : rng.integer(0, 3);
  // Which torso joints: a lift (mobile manipulators), a yaw, a pitch (humanoid waists).
  bool lift = false, yaw = false, pitch = false;
  if (nt == 1) (rng.chance(0.5) ? lift : yaw) = true;
  if (nt == 2) {
    yaw = true;
    (rng.chance(0.5) ? lift : pitch) = true;
  }
  if (nt == 3) lift = yaw = pitch = true;
  if (lift) {
    JointSpec j;
    j.name = "torso_lift";
    j.type = Type::Prismatic;
    j.xyz = {{0, 0, rng.uniform(0.2, 0.5)}};
    j.axis = unit_axis(rng, 2, 0.01);
    j.lower = 0.0;
    j.upper = rng.uniform(0.2, 0.4);
    j.velocity = rng.uniform(0.05, 0.15);
    s.torso.push_back(j);
  }
  if (yaw) {
    JointSpec j;
    j.name = "torso_yaw";
    j.xyz = {{0, 0, lift ? 0.05 : rng.uniform(0.2, 0.5)}};
    j.rpy = small_rpy(rng, 0.02);
    j.axis = unit_axis(rng, 2, 0.03);
    const double r = rng.uniform(0.8, 1.6);
    j.lower = -r;
    j.upper = r;
    j.velocity = rng.chance(0.3) ? 0.5 : rng.uniform(0.8, 1.5);
    s.torso.push_back(j);
  }
  if (pitch) {
    JointSpec j;
    j.name = "torso_pitch";
    j.xyz = {{0, 0, rng.uniform(0.05, 0.15)}};
    j.rpy = small_rpy(rng, 0.02);
    j.axis = unit_axis(rng, 1, 0.03);
    j.lower = -0.2;
    j.upper = rng.uniform(0.4, 0.8);
    j.velocity = rng.chance(0.3) ? 0.5 : 1.0;
    s.torso.push_back(j);
  }
  s.chest_xyz = {{rng.uniform(-0.05, 0.05), 0, rng.uniform(0.25, 0.45)}};
  s.shoulder_separation = rng.uniform(0.3, 0.5);
  const int left_joints = c.arm_joints > 0 ? c.arm_joints : rng.integer(6, 7);
  const bool equal_joints = c.arm_joints > 0 || rng.chance(0.7);
  const int right_joints = equal_joints ? left_joints : 13 - left_joints;
  const double left_reach = rng.uniform(0.55, 0.85);
  const double right_reach = std::min(0.9, std::max(0.5, left_reach * rng.uniform(0.88, 1.12)));
  s.arms[0] = make_arm(rng, "left", 1.0, left_joints, left_reach);
  s.arms[1] = make_arm(rng, "right", -1.0, right_joints, right_reach);
  s.head = rng.chance(0.5);
  return s;
}

std::vector<std::string> torso_joint_names(const RobotSpec& spec) {
  std::vector<std::string> names;
  for (const JointSpec& j : spec.torso) names.push_back(j.name);
  return names;
}

std::string generate_robot_urdf(const RobotSpec& spec) {
  std::ostringstream xml;
  xml.precision(17);
  xml << "<?xml version=\"1.0\"?>\n<robot name=\"generated_" << spec.seed << "\">\n";
  xml << "  <link name=\"base_link\"/>\n";
  std::string parent = "base_link";
  for (const JointSpec& j : spec.torso) {
    const std::string child = j.name + "_link";
    write_joint(xml, j, parent, child);
    parent = child;
  }
  write_fixed(xml, "chest_joint", parent, "chest", spec.chest_xyz, {{0, 0, 0}});
  if (spec.head) {
    JointSpec yaw;
    yaw.name = "head_yaw";
    yaw.xyz = {{0, 0, 0.25}};
    yaw.lower = -1.2;
    yaw.upper = 1.2;
    write_joint(xml, yaw, "chest", "neck");
    JointSpec pitch = yaw;
    pitch.name = "head_pitch";
    pitch.xyz = {{0, 0, 0.05}};
    pitch.axis = {{0, 1, 0}};
    pitch.lower = -0.5;
    pitch.upper = 0.8;
    write_joint(xml, pitch, "neck", "head");
  }
  for (int k = 0; k < 2; ++k) {
    const ArmSpec& arm = spec.arms[k];
    const std::string side = k == 0 ? "left" : "right";
    const double y = (k == 0 ? 0.5 : -0.5) * spec.shoulder_separation;
    parent = "chest";
    for (std::size_t i = 0; i < arm.joints.size(); ++i) {
      JointSpec j = arm.joints[i];
      if (i == 0) j.xyz[1] += y;  // the shoulder joint sits at the chest's side
      const std::string child = j.name + "_link";
      write_joint(xml, j, parent, child);
      parent = child;
    }
    const std::string wrist = parent;
    write_fixed(xml, side + "_tool_joint", wrist, side + "_tool", arm.tool_xyz, arm.tool_rpy);
    if (arm.gripper) {
      // Fingers below the wrist, beside the tool frame: off the chain, the second a mimic.
      JointSpec f;
      f.name = side + "_finger_1";
      f.type = Type::Prismatic;
      f.xyz = {{0, 0.01, 0.5 * arm.tool_xyz[2]}};
      f.axis = {{0, 1, 0}};
      f.lower = 0.0;
      f.upper = 0.04;
      f.velocity = 0.1;
      write_joint(xml, f, wrist, side + "_finger_1_link");
      f.name = side + "_finger_2";
      f.xyz[1] = -0.01;
      f.axis = {{0, -1, 0}};
      std::ostringstream finger;
      write_joint(finger, f, wrist, side + "_finger_2_link");
      std::string text = finger.str();
      const std::string mimic =
          "    <mimic joint=\"" + side + "_finger_1\" multiplier=\"1\" offset=\"0\"/>\n";
      text.insert(text.rfind("  </joint>"), mimic);
      xml << text;
    }
  }
  xml << "</robot>\n";
  return xml.str();
}

std::string describe(const RobotSpec& spec) {
  std::ostringstream o;
  o.precision(3);
  const auto joint = [&](const JointSpec& j) {
    o << j.name << " " << type_name(j.type);
    if (j.type != Type::Continuous) o << " [" << j.lower << ", " << j.upper << "]";
    o << " v " << j.velocity << "; ";
  };
  o << "robot seed " << spec.seed << ": torso " << spec.torso.size() << " (";
  for (const JointSpec& j : spec.torso) joint(j);
  o << "), shoulders " << spec.shoulder_separation << " m apart, head " << (spec.head ? 1 : 0)
    << "\n";
  for (int k = 0; k < 2; ++k) {
    const ArmSpec& a = spec.arms[k];
    o << "  " << (k == 0 ? "left" : "right") << " arm " << a.joints.size() << " joints, reach "
      << a.reach << " m, gripper " << (a.gripper ? 1 : 0) << ": ";
    for (const JointSpec& j : a.joints) joint(j);
    o << "tool xyz (" << a.tool_xyz[0] << ", " << a.tool_xyz[1] << ", " << a.tool_xyz[2]
      << ") rpy (" << a.tool_rpy[0] << ", " << a.tool_rpy[1] << ", " << a.tool_rpy[2] << ")\n";
  }
  return o.str();
}

}  // namespace eacik_test
