// Immutable kinematic model of a robot tree, built once from a URDF.
#pragma once

#include <Eigen/Core>
#ifndef EACIK_DYNAMIC_ONLY  // see eacik/dynamic.hpp
#include <Eigen/Geometry>
#endif

#include <optional>
#include <string>
#include <vector>

namespace eacik {

/// Bound on placements [m]: every joint origin (and link placement) is at most this far from its
/// parent frame, and every link at most this far from the root link along its path (origins plus
/// prismatic travel), so that tip positions and pose errors stay finite with a wide margin.
constexpr double kMaxPlacement = 1e4;

/// Rigid transform a_T_b: rotation and translation of frame b expressed in frame a.
template <typename Scalar = double>
struct FrameTransform {
  Eigen::Matrix<Scalar, 3, 3> rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();  ///< a_R_b
  Eigen::Matrix<Scalar, 3, 1> translation =
      Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< origin of b in a [m]

  /// Composition a_T_c = (a_T_b)(b_T_c).
  FrameTransform operator*(const FrameTransform& b_T_c) const {
    FrameTransform out;
    out.rotation.noalias() = rotation * b_T_c.rotation;
    out.translation.noalias() = rotation * b_T_c.translation;
    out.translation += translation;
    return out;
  }
  /// Inverse b_T_a.
  FrameTransform inverse() const {
    FrameTransform out;
    out.rotation = rotation.transpose();
    out.translation.noalias() = -(out.rotation * translation);
    return out;
  }
  template <typename Other>
  FrameTransform<Other> cast() const {
    FrameTransform<Other> out;
    out.rotation = rotation.template cast<Other>();
    out.translation = translation.template cast<Other>();
    return out;
  }
};

/// Joint types of the tree; fixed joints are folded away and never appear in a Model.
enum class JointType {
  Revolute,    ///< rotation about `axis` within [lower, upper] [rad]
  Continuous,  ///< unbounded rotation about `axis` [rad]
  Prismatic,   ///< translation along `axis` within [lower, upper] [m]
  Floating,    ///< 6-DOF joint: kept in the tree, rejected where a chain would use it
  Planar,      ///< 3-DOF joint: kept in the tree, rejected where a chain would use it
};

/// Human-readable name of a joint type ("revolute", ...).
const char* to_string(JointType type);

/// A mimic relation q = multiplier * q_source + offset, as declared in the URDF.
struct Mimic {
  std::string joint;        ///< name of the source joint
  double multiplier = 1.0;  ///< [-]
  double offset = 0.0;      ///< [rad] or [m]
};

/// One movable joint of the flat, depth-first joint array.
struct Joint {
  std::string name;                      ///< URDF joint name
  JointType type = JointType::Revolute;  ///< motion type
  int parent = -1;          ///< index of the nearest movable ancestor joint, -1 = root link
  std::string parent_link;  ///< URDF parent link
  std::string child_link;   ///< URDF child link
  FrameTransform<double> placement;  ///< parent-joint frame (after its motion) to this joint frame
                                     ///< at q = 0, with fixed joints in between folded in
  Eigen::Vector3d axis = Eigen::Vector3d(1.0, 0.0, 0.0);  ///< unit axis in this joint's frame
  double lower = 0.0;           ///< position limit [rad] or [m]; -inf for continuous
  double upper = 0.0;           ///< position limit [rad] or [m]; +inf for continuous
  double velocity_limit = 0.0;  ///< [rad/s] or [m/s] (> 0; +inf when the URDF gives none)
  std::optional<Mimic> mimic;   ///< set when the URDF declares the joint a mimic
};

/// A link, located relative to the movable joint that carries it.
struct Link {
  std::string name;                  ///< URDF link name
  int joint = -1;                    ///< index of the movable joint that moves it, -1 = root link
  FrameTransform<double> placement;  ///< that joint's frame (or the root link frame) to this link
  std::string parent_link;           ///< URDF parent link (empty for the root)
};

/// The whole tree as a flat, depth-first array of movable joints (Pinocchio-style model).
/// Immutable after construction; build it with load_urdf_file() / load_urdf_string().
class Model {
 public:
  Model() = default;
  /// Assemble a model; joints and links must be depth-first with parents first (the loader's job).
  /// Throws ModelError naming the joint or link whose indices, axis, placement (non-finite, or
  /// beyond kMaxPlacement), range, velocity limit or mimic is invalid.
  Model(std::string name, std::string root_link, std::vector<Joint> joints, std::vector<Link> links,
        std::vector<std::string> fixed_joints = {});
  // Copies, moves and destruction as the compiler would define them, compiled in libeacik rather
  // than in every file that holds a Model.
  Model(const Model&);
  Model(Model&&) noexcept;
  Model& operator=(const Model&);
  Model& operator=(Model&&) noexcept;
  ~Model();

  const std::string& name() const { return name_; }                    ///< URDF robot name
  const std::string& root_link() const { return root_link_; }          ///< URDF root link
  const std::vector<Joint>& joints() const { return joints_; }         ///< depth-first order
  const std::vector<Link>& links() const { return links_; }            ///< depth-first order
  int num_joints() const { return static_cast<int>(joints_.size()); }  ///< movable joints

  /// Index of a movable joint, or -1.
  int find_joint(const std::string& name) const;
  /// Index of a link, or -1.
  int find_link(const std::string& name) const;
  /// True when `name` is a fixed joint of the URDF (folded into the tree).
  bool is_fixed_joint(const std::string& name) const;
  /// The movable joints on the path from `ancestor_link` down to `link`, top-down.
  /// Returns false when `link` does not descend from `ancestor_link`.
  bool joint_path(const std::string& ancestor_link, const std::string& link,
                  std::vector<int>& joints) const;
  /// Pose of `link` relative to the root link at configuration q (all movable joints, model order;
  /// mimic joints take q of their own entry). Run-time size, allocates: for tests and tools.
  FrameTransform<double> link_pose(const std::string& link, const Eigen::VectorXd& q) const;

 private:
  std::string name_;
  std::string root_link_;
  std::vector<Joint> joints_;
  std::vector<Link> links_;
  std::vector<std::string> fixed_joints_;
};

/// Motion of one joint at position q: its frame before motion to its frame after motion.
template <typename Scalar>
FrameTransform<Scalar> joint_motion(JointType type, const Eigen::Matrix<Scalar, 3, 1>& axis,
                                    Scalar q) {
  FrameTransform<Scalar> m;
  if (type == JointType::Prismatic) {
    m.translation = axis * q;
  } else {
    m.rotation = Eigen::AngleAxis<Scalar>(q, axis).toRotationMatrix();
  }
  return m;
}

}  // namespace eacik
