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
}

int movable_joint_or_throw(const Model& model, const std::string& name, const std::string& role) {
  const int index = model.find_joint(name);
  if (index >= 0) return index;
  if (model.is_fixed_joint(name)) {
    throw ModelError(role + " " + quoted(name) + " is a fixed joint");
  }
  throw ModelError(role + " " + quoted(name) + " is not a joint of model " + quoted(model.name()));
}

// The mimic joints on the chains: each either follows a free joint (recorded in topo.mimics) or
// is refused. `chains` holds the torso chain's joints, then each arm's, as on the model; every
// refusal goes into one message.
void resolve_mimics(const Model& model, const std::array<std::vector<int>, 3>& chains,
                    const std::array<std::string, 3>& chain_names, DualArmTopology& topo) {
  const auto is_locked = [&](int index) { return topo.locked.count(index) != 0; };
  // Chain of a joint: 0 torso, 1 left arm, 2 right arm, -1 on none.
  const auto chain_of = [&](int index) {
    for (int c = 0; c < 3; ++c) {
      if (contains(chains[c], index)) return c;
    }
    return -1;
  };
  const auto is_free = [&](int index) {
    return contains(topo.torso, index) || contains(topo.arms[0], index) ||
           contains(topo.arms[1], index);
  };
  std::vector<std::string> problems;
  for (int c = 0; c < 3; ++c) {
    for (int index : chains[c]) {
      const Joint& j = model.joints()[index];
      if (!j.mimic) continue;
      // A mimic of a mimic follows the first joint that moves by itself (or is locked).
      double m = j.mimic->multiplier, offset = j.mimic->offset;
      int source = model.find_joint(j.mimic->joint);
      std::string via;
      for (int steps = 0; source >= 0 && model.joints()[source].mimic && !is_locked(source);
           ++steps) {
        const Mimic& next = *model.joints()[source].mimic;
        if (source == index || steps > model.num_joints()) {
          source = -1;
          break;
        }
        via += (via.empty() ? " through " : ", ") + quoted(model.joints()[source].name);
        offset = m * next.offset + offset;
        m *= next.multiplier;
        source = model.find_joint(next.joint);
      }
      const std::string who = quoted(j.name) + " on the " + chain_names[c];
      if (source < 0) {
        problems.push_back(who + " mimics " + quoted(j.mimic->joint) +
                           ", which does not lead to a joint that moves by itself");
        continue;
      }
      const Joint& src = model.joints()[source];
      const std::string follows = " follows " + quoted(src.name) + via;
      if (is_locked(index)) {
        if (is_locked(source)) {
          const double expected = m * topo.locked.at(source) + offset;
          if (std::abs(topo.locked.at(index) - expected) > 1e-9 * (1.0 + std::abs(expected))) {
            problems.push_back(who + " is locked at " + round_trip(topo.locked.at(index)) +
                               ", but its source " + quoted(src.name) + " is locked at " +
                               round_trip(topo.locked.at(source)) + ", which puts it at " +
                               round_trip(expected) + ": lock it there, or leave it unlocked");
          }
        } else if (chain_of(source) >= 0) {
          problems.push_back(who + " is locked, but" + follows +
                             ", which is free: leave it unlocked (it moves with its source), or "
                             "lock " +
                             quoted(src.name) + " too");
        }
        continue;  // locked, with a source that does not move the chains: folded as it is
      }
      if (m == 0.0) {
        problems.push_back(who + " has the mimic multiplier 0, so it never moves: lock it at " +
                           round_trip(offset));
      } else if (is_locked(source)) {
        const double at = m * topo.locked.at(source) + offset;
        problems.push_back(who + follows + ", which is locked at " +
                           round_trip(topo.locked.at(source)) + ": lock it too, at " +
                           round_trip(m) + " * " + round_trip(topo.locked.at(source)) + " + " +
                           round_trip(offset) + " = " + round_trip(at));
      } else if (!is_free(source)) {
        problems.push_back(who + follows + ", which is not a free joint of the chains: lock " +
                           quoted(j.name) + ", or put " + quoted(src.name) + " on its chain");
      } else if (c == 0 && chain_of(source) != 0) {
        problems.push_back(who + follows + ", a joint of the " + chain_names[chain_of(source)] +
                           ": a torso mimic may follow only a torso joint (lock it)");
      } else if (c > 0 && chain_of(source) != 0 && chain_of(source) != c) {
        problems.push_back(who + follows + ", a joint of the other arm (the " +
                           chain_names[chain_of(source)] +
                           "): an arm mimic may follow only a joint of its own arm or of the "
                           "torso (lock it)");
      } else if (j.type == JointType::Floating || j.type == JointType::Planar) {
        problems.push_back(who + " is " + to_string(j.type) +
                           ": only a revolute, continuous or prismatic joint can mimic (lock it)");
      } else if ((j.type == JointType::Revolute || j.type == JointType::Prismatic) &&
                 !(j.lower < j.upper)) {
        problems.push_back(who + " has the empty range [" + round_trip(j.lower) + ", " +
                           round_trip(j.upper) +
                           "] (a <limit> without lower and upper reads as [0, 0]), which would "
                           "hold " +
                           quoted(src.name) + " still: give it its range, or lock both");
      } else {
        topo.mimics.push_back(ChainMimic{index, source, m, offset});
      }
    }
  }
  // A source whose range its mimics' limits leave empty.
  for (const ChainMimic& cm : topo.mimics) {
    const JointBounds b = topo.bounds(model, cm.source);
    const Joint& src = model.joints()[cm.source];
    if (!(b.lower < b.upper) && (src.lower < src.upper)) {
      const Joint& j = model.joints()[cm.joint];
      problems.push_back(quoted(j.name) + " limits [" + round_trip(j.lower) + ", " +
                         round_trip(j.upper) + "] leave its source " + quoted(src.name) +
                         " the empty range [" + round_trip(b.lower) + ", " + round_trip(b.upper) +
                         "] within its own [" + round_trip(src.lower) + ", " +
                         round_trip(src.upper) +
                         "]: check the mimic's multiplier, offset and "
                         "limits");
    }
  }
  if (problems.empty()) return;
  std::string message = std::to_string(problems.size()) + " mimic joint" +
                        (problems.size() == 1 ? "" : "s") +
                        " on the chains cannot follow their source: ";
  for (std::size_t i = 0; i < problems.size(); ++i) message += (i ? "; " : "") + problems[i];
  message +=
      ". A mimic joint on a chain moves with its source, a free joint of its own arm or of the "
      "torso (of the torso, for a mimic on the torso chain), by a nonzero multiplier; a locked "
      "mimic needs a locked source, or one off the chains";
  throw ModelError(message);
}

}  // namespace

JointBounds DualArmTopology::bounds(const Model& model, int joint) const {
  const Joint& j = model.joints().at(joint);
  JointBounds b{j.lower, j.upper, j.velocity_limit};
  for (const ChainMimic& cm : mimics) {
    if (cm.source != joint) continue;
    const Joint& mj = model.joints().at(cm.joint);
    // q_mimic in [lower, upper] with q_mimic = m q + offset: q between the two mapped limits.
    double lo = (mj.lower - cm.offset) / cm.multiplier;
    double hi = (mj.upper - cm.offset) / cm.multiplier;
    if (cm.multiplier < 0.0) std::swap(lo, hi);
    b.lower = std::max(b.lower, lo);
    b.upper = std::min(b.upper, hi);
    b.velocity = std::min(b.velocity, mj.velocity_limit / std::abs(cm.multiplier));
  }
  return b;
}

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
      if (!is_locked(index) && !model.joints()[index].mimic) {
        check_chain_joint(model, index, chain);
        topo.arms[k].push_back(index);
      }
    }
  }

  const std::string torso_chain =
      "torso chain from " + quoted(base_link) + " to " + quoted(topo.split_link);
  if (options.torso_joints.empty()) {
    for (int index : shared) {
      if (!is_locked(index) && !model.joints()[index].mimic) {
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
      if (const auto& mimic = model.joints()[index].mimic) {
        throw ModelError("torso joint " + quoted(name) + " mimics " + quoted(mimic->joint) +
                         ": it moves with its source, so leave it out of torso_joints");
      }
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
      if (!is_locked(index) && !contains(topo.torso, index) && !model.joints()[index].mimic) {
        throw ModelError("joint " + quoted(model.joints()[index].name) + " on the " + torso_chain +
                         " is shared by both arms but is neither a named torso joint nor locked");
      }
    }
  }
  resolve_mimics(model, {shared, own[0], own[1]},
                 {torso_chain, "left arm chain to " + quoted(tips[0]),
                  "right arm chain to " + quoted(tips[1])},
                 topo);
  for (int k = 0; k < 2; ++k) {
    if (topo.arms[k].empty()) {
      throw ModelError("the " + std::string(k == 0 ? "left" : "right") + " arm chain to " +
                       quoted(tips[k]) + " has no free joint of its own below the split link " +
                       quoted(topo.split_link) + " (locked and mimic joints do not count)");
    }
  }
  return topo;
}

}  // namespace eacik
