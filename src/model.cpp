#include "eacik/model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "eacik/errors.hpp"
#include "text.hpp"

namespace eacik {

namespace {

std::string xyz(const Eigen::Vector3d& v) {
  return detail::round_trip(v.x()) + " " + detail::round_trip(v.y()) + " " +
         detail::round_trip(v.z());
}

}  // namespace

const char* to_string(JointType type) {
  switch (type) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Floating:
      return "floating";
    case JointType::Planar:
      return "planar";
  }
  return "unknown";
}

Model::Model(const Model&) = default;
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(const Model&) = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

Model::Model(std::string name, std::string root_link, std::vector<Joint> joints,
             std::vector<Link> links, std::vector<std::string> fixed_joints)
    : name_(std::move(name)),
      root_link_(std::move(root_link)),
      joints_(std::move(joints)),
      links_(std::move(links)),
      fixed_joints_(std::move(fixed_joints)) {
  // The loader builds valid models; a model assembled by hand gets the same guarantees, as the
  // kinematics index joints and links by these fields without further checks.
  for (int i = 0; i < num_joints(); ++i) {
    const Joint& j = joints_[i];
    const std::string who = "model: joint '" + j.name + "'";
    if (j.parent >= i) throw ModelError(who + " is listed before its parent joint");
    if (j.parent < -1)
      throw ModelError(who + " has the invalid parent index " + std::to_string(j.parent));
    if (!j.axis.allFinite() || std::abs(j.axis.norm() - 1.0) > 1e-9) {
      throw ModelError(who + " has an axis that is not a unit vector");
    }
    if (!j.placement.rotation.allFinite() || !j.placement.translation.allFinite()) {
      throw ModelError(who + " has a non-finite placement");
    }
    if (std::isnan(j.lower) || std::isnan(j.upper) || j.lower > j.upper) {
      throw ModelError(who + " has an invalid range [" + detail::round_trip(j.lower) + ", " +
                       detail::round_trip(j.upper) + "]");
    }
    if (!(j.velocity_limit > 0.0)) {
      throw ModelError(who + " has a non-positive velocity limit " +
                       detail::round_trip(j.velocity_limit));
    }
  }
  // Reach of each joint frame from the root, after its motion: the sum of |translations| and
  // prismatic travel on the way, which bounds every position the kinematics can compute.
  std::vector<double> reach(joints_.size(), 0.0);
  const auto beyond = [](double r) { return !(r <= kMaxPlacement); };
  static_assert(kMaxPlacement == 1e4, "the messages name the bound");
  const std::string bound = " beyond the 1e4 m bound on placements; check units (mm instead of m?)";
  for (int i = 0; i < num_joints(); ++i) {
    const Joint& j = joints_[i];
    const std::string who = "model: joint '" + j.name + "'";
    const double step = j.placement.translation.stableNorm();
    if (beyond(step)) {
      throw ModelError(who + " placement translation (" + xyz(j.placement.translation) + ") is" +
                       bound);
    }
    const double travel =
        j.type == JointType::Prismatic ? std::max(std::abs(j.lower), std::abs(j.upper)) : 0.0;
    reach[i] = (j.parent < 0 ? 0.0 : reach[j.parent]) + step + travel;
    if (beyond(reach[i])) {
      throw ModelError(who + " can be " + detail::round_trip(reach[i]) +
                       " m from the root link along its placements" +
                       (travel > 0.0 ? " and prismatic travel" : "") + "," + bound);
    }
    if (j.mimic) {
      if (find_joint(j.mimic->joint) < 0 || j.mimic->joint == j.name) {
        throw ModelError(
            who + " mimics " +
            (j.mimic->joint == j.name
                 ? "itself"
                 : "'" + j.mimic->joint + "', which is not a movable joint of the model"));
      }
      if (!std::isfinite(j.mimic->multiplier) || !std::isfinite(j.mimic->offset)) {
        throw ModelError(who + " has a non-finite mimic multiplier " +
                         detail::round_trip(j.mimic->multiplier) + " or offset " +
                         detail::round_trip(j.mimic->offset));
      }
    }
  }
  if (find_link(root_link_) < 0) {
    throw ModelError("model: the root link '" + root_link_ + "' is not among its links");
  }
  for (const Link& l : links_) {
    const std::string who = "model: link '" + l.name + "'";
    if (l.joint < -1 || l.joint >= num_joints()) {
      throw ModelError(who + " names the invalid joint index " + std::to_string(l.joint));
    }
    if (l.name == root_link_ ? !l.parent_link.empty() : find_link(l.parent_link) < 0) {
      throw ModelError(who + " has the parent link '" + l.parent_link +
                       "', which is not among the links (only the root link has none)");
    }
    if (!l.placement.rotation.allFinite() || !l.placement.translation.allFinite()) {
      throw ModelError(who + " has a non-finite placement");
    }
    const double step = l.placement.translation.stableNorm();
    const double r = (l.joint < 0 ? 0.0 : reach[l.joint]) + step;
    if (beyond(step) || beyond(r)) {
      throw ModelError(who +
                       (beyond(step)
                            ? " placement translation (" + xyz(l.placement.translation) + ") is"
                            : " can be " + detail::round_trip(r) +
                                  " m from the root link along its placements,") +
                       bound);
    }
  }
}

int Model::find_joint(const std::string& name) const {
  for (int i = 0; i < num_joints(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return -1;
}

int Model::find_link(const std::string& name) const {
  for (int i = 0; i < static_cast<int>(links_.size()); ++i) {
    if (links_[i].name == name) return i;
  }
  return -1;
}

bool Model::is_fixed_joint(const std::string& name) const {
  return std::find(fixed_joints_.begin(), fixed_joints_.end(), name) != fixed_joints_.end();
}

bool Model::joint_path(const std::string& ancestor_link, const std::string& link,
                       std::vector<int>& joints) const {
  joints.clear();
  int li = find_link(link);
  if (li < 0 || find_link(ancestor_link) < 0) return false;
  // Walk up the parent links; a link whose carrying joint has it as child link is the child
  // of that movable joint, otherwise it hangs on a fixed joint.
  while (links_[li].name != ancestor_link) {
    const Link& l = links_[li];
    if (l.parent_link.empty()) {
      joints.clear();
      return false;
    }
    if (l.joint >= 0 && joints_[l.joint].child_link == l.name) joints.push_back(l.joint);
    li = find_link(l.parent_link);
  }
  std::reverse(joints.begin(), joints.end());
  return true;
}

FrameTransform<double> Model::link_pose(const std::string& link, const Eigen::VectorXd& q) const {
  const int li = find_link(link);
  if (li < 0) throw ModelError("model: no link named '" + link + "'");
  if (q.size() != num_joints()) {
    throw ModelError("model: link_pose needs " + std::to_string(num_joints()) +
                     " joint positions, got " + std::to_string(q.size()));
  }
  std::vector<int> path;
  joint_path(root_link_, link, path);
  // Along a root-to-link path each joint's parent is the previous one, so the frames chain.
  FrameTransform<double> pose;
  for (int i : path) {
    const Joint& j = joints_[i];
    if (j.type == JointType::Floating || j.type == JointType::Planar) {
      throw ModelError("model: link_pose does not support the " + std::string(to_string(j.type)) +
                       " joint '" + j.name + "'");
    }
    pose = pose * j.placement * joint_motion<double>(j.type, j.axis, q[i]);
  }
  return pose * links_[li].placement;
}

}  // namespace eacik
