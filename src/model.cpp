#include "eacik/model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "eacik/errors.hpp"
#include "text.hpp"

namespace eacik {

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
