// Seeded generator of robot-like dual-arm URDF models (humanoid and mobile-manipulator upper
// bodies): 6- and 7-DOF arms with shoulder and elbow offsets, axes a few degrees off, arms that
// differ, torsos of 0-3 joints (a prismatic lift among them), continuous and slow joints, narrow
// ranges, tool frames on fixed joints, mimic-joint grippers and a head branch.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace eacik_test {

/// A deterministic random source: SplitMix64, with its own uniform draws, so that a seed gives
/// the same robot on every standard library.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : state_(seed) {}
  /// The next raw 64-bit value.
  std::uint64_t next();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform integer in [lo, hi] (inclusive).
  int integer(int lo, int hi);
  /// True with probability p.
  bool chance(double p);

 private:
  std::uint64_t state_;
};

/// One joint of a generated robot.
struct JointSpec {
  enum class Type { Revolute, Continuous, Prismatic };
  std::string name;                       ///< URDF joint name
  Type type = Type::Revolute;             ///< motion type
  std::array<double, 3> xyz{{0, 0, 0}};   ///< origin in the parent link frame [m]
  std::array<double, 3> rpy{{0, 0, 0}};   ///< origin rotation, URDF roll-pitch-yaw [rad]
  std::array<double, 3> axis{{0, 0, 1}};  ///< unit axis in the joint frame
  double lower = 0.0;                     ///< limit [rad] or [m] (unused when continuous)
  double upper = 0.0;                     ///< limit [rad] or [m] (unused when continuous)
  double velocity = 1.0;                  ///< velocity limit [rad/s] or [m/s]
};

/// One arm: joints from the shoulder to the wrist, then a tool frame on a fixed joint.
struct ArmSpec {
  std::vector<JointSpec> joints;              ///< shoulder to wrist, parent first
  std::array<double, 3> tool_xyz{{0, 0, 0}};  ///< tool frame in the last link [m]
  std::array<double, 3> tool_rpy{{0, 0, 0}};  ///< tool frame rotation [rad]
  double reach = 0.0;    ///< sum of the link lengths from the shoulder joint to the tool point [m]
  bool gripper = false;  ///< two prismatic fingers, the second a mimic of the first
};

/// A generated robot: base_link, torso joints, a fixed chest link where the arms split, arms.
struct RobotSpec {
  std::uint64_t seed = 0;                      ///< the seed it came from (0 for a hand-made spec)
  std::vector<JointSpec> torso;                ///< base-to-chest, parent first
  std::array<double, 3> chest_xyz{{0, 0, 0}};  ///< chest origin in the last torso link [m]
  double shoulder_separation = 0.4;            ///< distance between the shoulder joints [m]
  std::array<ArmSpec, 2> arms;                 ///< left (+y), right (-y)
  bool head = false;                           ///< a two-joint head branch on the chest
};

/// What random_robot_spec() may be held to (-1: drawn).
struct SpecConstraints {
  int torso_joints = -1;  ///< 0-3
  int arm_joints = -1;    ///< 6 or 7, both arms
};

/// A random robot-like spec from `seed` (same seed, same robot).
RobotSpec random_robot_spec(std::uint64_t seed);
/// As above, with the torso size and/or the arms' joint count held.
RobotSpec random_robot_spec(std::uint64_t seed, const SpecConstraints& constraints);

/// The URDF document of a spec: links base_link, chest, left_tool, right_tool (and others).
std::string generate_robot_urdf(const RobotSpec& spec);

/// Every joint of the spec, limits and speeds included, in a few lines (for failure messages).
std::string describe(const RobotSpec& spec);

/// Names of the torso joints, base to chest.
std::vector<std::string> torso_joint_names(const RobotSpec& spec);

}  // namespace eacik_test
