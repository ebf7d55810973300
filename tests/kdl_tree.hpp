// Orocos KDL tree straight from urdfdom's parse (not from eacik's Model), the usual
// URDF-to-KDL mapping: one segment per joint, the joint placed at the joint origin in the parent
// link frame with its axis expressed there. Shared by the KDL test and the KDL benchmark.
#pragma once

#include <urdf_parser/urdf_parser.h>
#include <kdl/tree.hpp>

#include <string>

namespace eacik_kdl {

inline KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
      KDL::Vector(p.position.x, p.position.y, p.position.z));
}

inline void add_children(KDL::Tree& tree, const urdf::LinkConstSharedPtr& link) {
  for (const auto& child : link->child_links) {
    const urdf::JointSharedPtr& j = child->parent_joint;
    const KDL::Frame origin = to_kdl(j->parent_to_joint_origin_transform);
    const KDL::Vector axis = origin.M * KDL::Vector(j->axis.x, j->axis.y, j->axis.z);
    KDL::Joint joint(j->name, KDL::Joint::None);
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        joint = KDL::Joint(j->name, origin.p, axis / axis.Norm(), KDL::Joint::RotAxis);
        break;
      case urdf::Joint::PRISMATIC:
        joint = KDL::Joint(j->name, origin.p, axis / axis.Norm(), KDL::Joint::TransAxis);
        break;
      default:
        break;
    }
    tree.addSegment(KDL::Segment(child->name, joint, origin), link->name);
    add_children(tree, child);
  }
}

/// The KDL tree of a parsed URDF.
inline KDL::Tree kdl_tree(const urdf::ModelInterface& m) {
  KDL::Tree tree(m.getRoot()->name);
  add_children(tree, m.getRoot());
  return tree;
}

/// Index of a movable joint in KDL's joint arrays, or -1.
inline int q_nr(const KDL::Tree& tree, const std::string& joint_name) {
  for (const auto& [name, element] : tree.getSegments()) {
    if (element.segment.getJoint().getName() == joint_name &&
        element.segment.getJoint().getType() != KDL::Joint::None) {
      return static_cast<int>(element.q_nr);
    }
  }
  return -1;
}

}  // namespace eacik_kdl
