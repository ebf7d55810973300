// Dual-arm topology: which joints of a Model form the shared torso and each arm.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "eacik/model.hpp"

namespace eacik {

/// Arm index: the paper's k = 1 (left) and k = 2 (right).
enum Arm : int { kLeft = 0, kRight = 1 };

/// Choices when deriving a dual-arm topology from a tree.
struct DualArmOptions {
  /// Torso joints named explicitly, in base-to-split order. Empty: every movable joint from the
  /// base link to the link where the two chains split. Shared joints not named here must be locked.
  std::vector<std::string> torso_joints;
  /// Joints held fixed at the given position [rad] or [m] (must lie within the joint's limits).
  std::map<std::string, double> locked_joints;
};

/// A mimic joint on a chain, which moves with a free joint of its own chain or of the torso:
/// q[joint] = multiplier * q[source] + offset. It is neither a torso nor an arm joint of its own.
struct ChainMimic {
  int joint = -1;           ///< the mimic joint, index into Model::joints()
  int source = -1;          ///< the free torso or arm joint it follows, index into Model::joints()
  double multiplier = 1.0;  ///< [-], nonzero (composed along a mimic of a mimic)
  double offset = 0.0;      ///< [rad] or [m] (composed along a mimic of a mimic)
};

/// Position and velocity limits of one free joint of a topology.
struct JointBounds {
  double lower = 0.0;     ///< [rad] or [m]
  double upper = 0.0;     ///< [rad] or [m]
  double velocity = 0.0;  ///< [rad/s] or [m/s]
};

/// The joints of a Model that the dual-arm kinematics use, as indices into Model::joints().
struct DualArmTopology {
  std::string base_link;                 ///< frame every pose and Jacobian is expressed in
  std::array<std::string, 2> tip_links;  ///< tool links of the left and right arm
  std::string split_link;                ///< last link the two chains share
  std::vector<int> torso;                ///< shared joints, base-to-split order (nb of them)
  std::array<std::vector<int>, 2> arms;  ///< each arm's joints, split-to-tip order (na_k)
  std::map<int, double> locked;          ///< locked joint index -> position [rad] or [m]
  std::vector<ChainMimic> mimics;        ///< free mimic joints on the chains, in chain order

  int nb() const { return static_cast<int>(torso.size()); }                ///< torso joints
  int na(int arm) const { return static_cast<int>(arms.at(arm).size()); }  ///< arm joints
  /// Names of the torso joints, in order.
  std::vector<std::string> torso_names(const Model& model) const;
  /// Names of one arm's joints, in order.
  std::vector<std::string> arm_names(const Model& model, int arm) const;
  /// Limits of the free joint `joint` (a Model index): its own, narrowed by those of the mimic
  /// joints that follow it (their ranges mapped back through q = m q_source + offset, their
  /// velocity limits divided by |m|).
  JointBounds bounds(const Model& model, int joint) const;
};

/// Derive the topology for tool links `left_tip` and `right_tip` below `base_link`.
/// A mimic joint on a chain follows its source: the source must be a free joint of the same arm
/// chain or of the torso chain (a torso mimic: of the torso chain), with a nonzero multiplier.
/// Throws ModelError naming the culprit: a missing link, tips on one branch, a tip not below the
/// base, an unsupported joint (floating, planar) on a chain, a bad torso or locked joint; one
/// message lists every mimic joint on the chains that cannot follow its source.
DualArmTopology make_dual_arm_topology(const Model& model, const std::string& base_link,
                                       const std::string& left_tip, const std::string& right_tip,
                                       const DualArmOptions& options = {});

}  // namespace eacik
