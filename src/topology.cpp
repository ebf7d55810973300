#include "eacik/topology.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "eacik/errors.hpp"
#include "text.hpp"

namespace eacik {
namespace {

using detail::quoted;
using detail::round_trip;

// Links from `base` down to `tip`, both included; empty when `tip` does not descend from `base`.
std::vector<std::string> link_chain(const Model& model, const std::string& base,
                                    const std::string& tip) {
  std::vector<std::string> chain;
  int li = model.find_link(tip);
  while (li >= 0) {
    const Link& l = model.links()[li];
    chain.push_back(l.name);
    if (l.name == base) {
      std::reverse(chain.begin(), chain.end());
      return chain;
    }
    li = l.parent_link.empty() ? -1 : model.find_link(l.parent_link);
  }
  return {};
}

bool contains(const std::vector<int>& v, int x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}

void check_chain_joint(const Model& model, int index, const std::string& chain) {
  const Joint& j = model.joints()[index];
  if (j.type == JointType::Floating || j.type == JointType::Planar) {
    throw ModelError("joint " + quoted(j.name) + " on the " + chain + " is " + to_string(j.type) +
                     ": only revolute, continuous and prismatic joints are supported in a chain "
                     "(lock it or leave it out of the chain)");
  }
  if ((j.type == JointType::Revolute || j.type == JointType::Prismatic) && !(j.lower < j.upper)) {
    throw ModelError("joint " + quoted(j.name) + " on the " + chain + " has an empty range [" +
                     round_trip(j.lower) + ", " + round_trip(j.upper) +
                     "] (a <limit> without lower and upper reads as [0, 0]): give it a range, "
                     "or lock it");
  }
  if (j.mimic) {
    throw ModelError("joint " + quoted(j.name) + " on the " + chain + " mimics joint " +
                     quoted(j.mimic->joint) +
                     ": mimic joints inside a chain are not supported (lock it instead)");
  }
}

int movable_joint_or_throw(const Model& model, const std::string& name, const std::string& role) {
  const int index = model.find_joint(name);
  if (index >= 0) return index;
  if (model.is_fixed_joint(name)) {
    throw ModelError(role + " " + quoted(name) + " is a fixed joint");
  }
  throw ModelError(role + " " + quoted(name) + " is not a joint of model " + quoted(model.name()));
}

}  // namespace

std::vector<std::string> DualArmTopology::torso_names(const Model& model) const {
  std::vector<std::string> names;
  for (int i : torso) names.push_back(model.joints().at(i).name);
  return names;
}

std::vector<std::string> DualArmTopology::arm_names(const Model& model, int arm) const {
  std::vector<std::string> names;
  for (int i : arms.at(arm)) names.push_back(model.joints().at(i).name);
  return names;
}

DualArmTopology make_dual_arm_topology(const Model& model, const std::string& base_link,
                                       const std::string& left_tip, const std::string& right_tip,
                                       const DualArmOptions& options) {
  for (const auto& [role, name] : {std::pair<std::string, std::string>{"base link", base_link},
                                   {"left tip link", left_tip},
                                   {"right tip link", right_tip}}) {
    if (model.find_link(name) < 0) {
      throw ModelError(role + " " + quoted(name) + " is not a link of model " +
                       quoted(model.name()));
    }
  }
  if (left_tip == right_tip) {
    throw ModelError("left and right tip are the same link " + quoted(left_tip));
  }
  const std::array<std::string, 2> tips{left_tip, right_tip};
  std::array<std::vector<std::string>, 2> chains;
  for (int k = 0; k < 2; ++k) {
    chains[k] = link_chain(model, base_link, tips[k]);
    if (chains[k].empty()) {
      throw ModelError(std::string(k == 0 ? "left" : "right") + " tip link " + quoted(tips[k]) +
                       " does not descend from base link " + quoted(base_link));
    }
  }
  size_t common = 0;
  while (common < chains[0].size() && common < chains[1].size() &&
         chains[0][common] == chains[1][common]) {
    ++common;
  }
  DualArmTopology topo;
  topo.base_link = base_link;
  topo.tip_links = tips;
  topo.split_link = chains[0][common - 1];
  for (int k = 0; k < 2; ++k) {
    if (topo.split_link == tips[k]) {
      throw ModelError("tips on one branch: " + std::string(k == 0 ? "left" : "right") +
                       " tip link " + quoted(tips[k]) + " lies on the chain from " +
                       quoted(base_link) + " to " + quoted(tips[1 - k]));
    }
  }

  for (const auto& [name, value] : options.locked_joints) {
    const int index = movable_joint_or_throw(model, name, "locked joint");
    const Joint& j = model.joints()[index];
    if (j.type == JointType::Floating || j.type == JointType::Planar) {
      throw ModelError("locked joint " + quoted(name) + " is " + to_string(j.type) +
                       ": only a revolute, continuous or prismatic joint can be locked at a value");
    }
    if (!std::isfinite(value) || value < j.lower || value > j.upper) {
      throw ModelError("locked joint " + quoted(name) + " position " + round_trip(value) +
                       " is outside its limits [" + round_trip(j.lower) + ", " +
                       round_trip(j.upper) + "]");
    }
    topo.locked[index] = value;
  }
  const auto is_locked = [&](int index) { return topo.locked.count(index) != 0; };

  std::vector<int> shared;
  model.joint_path(base_link, topo.split_link, shared);
  std::array<std::vector<int>, 2> own;
  for (int k = 0; k < 2; ++k) model.joint_path(topo.split_link, tips[k], own[k]);
  // A lock elsewhere would have no effect on the chains: say so rather than ignore it.
  for (const auto& [index, value] : topo.locked) {
    if (!contains(shared, index) && !contains(own[0], index) && !contains(own[1], index)) {
      throw ModelError("locked joint " + quoted(model.joints()[index].name) +
                       " is on neither arm chain nor the torso chain from " + quoted(base_link) +
                       " to " + quoted(topo.split_link) + ": locking it would have no effect");
    }
  }
  for (int k = 0; k < 2; ++k) {
    const std::string chain =
        std::string(k == 0 ? "left" : "right") + " arm chain to " + quoted(tips[k]);
    for (int index : own[k]) {
      if (!is_locked(index)) {
        check_chain_joint(model, index, chain);
        topo.arms[k].push_back(index);
      }
    }
    if (topo.arms[k].empty()) {
      throw ModelError("the " + chain + " has no movable joint below the split link " +
                       quoted(topo.split_link));
    }
  }

  const std::string torso_chain =
      "torso chain from " + quoted(base_link) + " to " + quoted(topo.split_link);
  if (options.torso_joints.empty()) {
    for (int index : shared) {
      if (!is_locked(index)) {
        check_chain_joint(model, index, torso_chain);
        topo.torso.push_back(index);
      }
    }
  } else {
    for (const std::string& name : options.torso_joints) {
      const int index = movable_joint_or_throw(model, name, "torso joint");
      if (!contains(shared, index)) {
        throw ModelError("torso joint " + quoted(name) +
                         " is not shared by both arms: it is not "
                         "on the " +
                         torso_chain);
      }
      if (is_locked(index)) throw ModelError("torso joint " + quoted(name) + " is also locked");
      if (contains(topo.torso, index)) {
        throw ModelError("torso joint " + quoted(name) + " is named twice");
      }
      if (!topo.torso.empty() && std::find(shared.begin(), shared.end(), index) <
                                     std::find(shared.begin(), shared.end(), topo.torso.back())) {
        throw ModelError("torso joint " + quoted(name) + " is named out of base-to-split order");
      }
      check_chain_joint(model, index, torso_chain);
      topo.torso.push_back(index);
    }
    for (int index : shared) {
      if (!is_locked(index) && !contains(topo.torso, index)) {
        throw ModelError("joint " + quoted(model.joints()[index].name) + " on the " + torso_chain +
                         " is shared by both arms but is neither a named torso joint nor locked");
      }
    }
  }
  return topo;
}

}  // namespace eacik
