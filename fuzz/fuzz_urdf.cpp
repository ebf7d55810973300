// libFuzzer harness: URDF bytes -> eacik::load_urdf_string -> make_dual_arm_topology ->
// DynamicKinematics::compute. Build and run it with scripts/fuzz.sh; see docs/fuzzing.md.
//
// A finding is reported with __builtin_trap() after one line on stderr saying which check failed:
//   - any exception other than eacik::ModelError escaping the loader or the topology,
//   - any exception at all from the kinematics once a topology was accepted,
//   - a Model that breaks the contract documented in model.hpp (non-finite placement, non-unit
//     axis, unordered or non-finite limits, non-positive velocity limit, bad parent index),
//   - a topology that disagrees with itself (tips swapped, torso named explicitly) or accepts a
//     joint locked outside its limits,
//   - kinematics outputs (zero configuration, lower and upper limits, +-pi where unbounded)
//     that are not finite, not a rotation, differ between compute() and forward(), differ from
//     Model::link_pose(), or differ between a locked joint and the same joint unlocked there.
//     Finiteness and agreement are only asked of models whose summed translations and prismatic
//     travel stay below 1e150 (magnitude_bound()): beyond that, overflow is legitimate.
// Leaks are findings too, except those urdfdom makes on its own (see urdfdom_accepts()).
// Everything is deterministic: no clock, no random numbers, no global state between inputs.
#include <console_bridge/console.h>
#include <sanitizer/lsan_interface.h>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "eacik/errors.hpp"
#include "eacik/kinematics.hpp"
#include "eacik/model.hpp"
#include "eacik/topology.hpp"
#include "eacik/urdf.hpp"
#include "eacik/urdf_interface.hpp"

namespace {

using eacik::DualArmTopology;
using eacik::DynamicKinematics;
using eacik::JointType;
using eacik::Model;

[[noreturn]] void finding(const char* what, const std::string& detail = "") {
  std::fprintf(stderr, "fuzz_urdf finding: %s%s%s\n", what, detail.empty() ? "" : ": ",
               detail.c_str());
  std::fflush(stderr);
  __builtin_trap();
}

class SilentHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string&, console_bridge::LogLevel, const char*, int) override {}
};

// Whether urdfdom itself returns a model for `xml`. urdfdom leaks the link graph of a document it
// rejects after linking it (a loop with no root link): an upstream bug, out of eacik's reach. So
// this pre-parse, and eacik's own parse of a document urdfdom rejects, run with LeakSanitizer
// off; a document urdfdom returns is eacik's to release, and a leak there is a finding.
bool urdfdom_accepts(const std::string& xml) {
  __lsan::ScopedDisabler no_leak_reports;
  SilentHandler silent;
  console_bridge::useOutputHandler(&silent);
  bool accepted = true;  // if urdfdom throws, let eacik's call below report it
  try {
    accepted = eacik::parse_urdfdom(xml) != nullptr;  // as eacik's loader parses it
  } catch (...) {
  }
  console_bridge::restorePreviousOutputHandler();
  return accepted;
}

constexpr double kPi = 3.14159265358979323846;

bool orthonormal(const Eigen::Matrix3d& r) {
  return r.allFinite() &&
         (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         r.determinant() > 0.0;
}

// The loader's promises (model.hpp): checked on every model it returns.
void check_model(const Model& m) {
  const auto& joints = m.joints();
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m.num_joints(); ++i) {
    const eacik::Joint& j = joints[i];
    if (j.parent < -1 || j.parent >= i) finding("joint parent index out of order", j.name);
    if (!orthonormal(j.placement.rotation) || !j.placement.translation.allFinite()) {
      finding("joint placement is not a finite rigid transform", j.name);
    }
    if (j.type != JointType::Floating &&
        (!j.axis.allFinite() || std::abs(j.axis.norm() - 1.0) > 1e-9)) {
      finding("joint axis is not a unit vector", j.name);
    }
    if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
      if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || !(j.lower <= j.upper)) {
        finding("joint limits are not finite and ordered", j.name);
      }
    } else if (j.lower != -inf || j.upper != inf) {
      finding("unbounded joint has finite limits", j.name);
    }
    if (!(j.velocity_limit > 0.0)) finding("joint velocity limit is not positive", j.name);
    if (m.find_link(j.child_link) < 0 || m.find_link(j.parent_link) < 0) {
      finding("joint names a link that is not in the model", j.name);
    }
    if (j.mimic && m.find_joint(j.mimic->joint) < 0) finding("mimic of unknown joint", j.name);
  }
  const auto& links = m.links();
  if (links.empty() || links.front().name != m.root_link()) finding("root link is not first");
  for (const eacik::Link& l : links) {
    if (l.joint < -1 || l.joint >= m.num_joints()) finding("link joint index out of range", l.name);
    if (!orthonormal(l.placement.rotation) || !l.placement.translation.allFinite()) {
      finding("link placement is not a finite rigid transform", l.name);
    }
    if (l.name != m.root_link() && m.find_link(l.parent_link) < 0) {
      finding("link has an unknown parent link", l.name);
    }
  }
}

// An upper bound on any coordinate the kinematics can reach: sum of all translations and of the
// largest prismatic travel. Outputs must be finite whenever this is far from overflowing.
double magnitude_bound(const Model& m) {
  double b = 1.0;
  for (const eacik::Joint& j : m.joints()) {
    b += j.placement.translation.cwiseAbs().sum();
    if (j.type == JointType::Prismatic) b += std::max(std::abs(j.lower), std::abs(j.upper)) + kPi;
  }
  for (const eacik::Link& l : m.links()) b += l.placement.translation.cwiseAbs().sum();
  return b;
}

struct Choice {
  std::string base, left, right;
};

// Base/tip candidates: root and "base_link" as bases; pairs among the first leaf links, the
// first with the last leaf, and the conventional tool names.
std::vector<Choice> valid_choices(const Model& m) {
  std::set<std::string> parents;
  for (const eacik::Link& l : m.links()) {
    if (!l.parent_link.empty()) parents.insert(l.parent_link);
  }
  std::vector<std::string> leaves;
  for (const eacik::Link& l : m.links()) {
    if (parents.count(l.name) == 0) leaves.push_back(l.name);
  }
  std::vector<std::string> bases{m.root_link()};
  if (m.root_link() != "base_link" && m.find_link("base_link") >= 0) bases.push_back("base_link");
  const std::size_t n = std::min<std::size_t>(leaves.size(), 4);
  std::vector<Choice> out;
  for (const std::string& b : bases) {
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = i + 1; k < n; ++k) out.push_back({b, leaves[i], leaves[k]});
    }
    if (leaves.size() > n) out.push_back({b, leaves.front(), leaves.back()});
    if (m.find_link("left_tool") >= 0 && m.find_link("right_tool") >= 0) {
      out.push_back({b, "left_tool", "right_tool"});
    }
  }
  return out;
}

// Choices that must be rejected with ModelError (or accepted, but never crash).
std::vector<Choice> odd_choices(const Model& m) {
  const std::string& root = m.root_link();
  const std::string& last = m.links().back().name;
  const std::string& above = m.links().back().parent_link;
  return {{root, root, last}, {root, last, last},     {last, root, last},
          {last, last, root}, {root, above, last},    {"", root, last},
          {root, "", last},   {root, last, "\x01no"}, {above.empty() ? root : above, last, root}};
}

// Calls f, accepting ModelError; anything else thrown is a finding. Returns whether f completed.
template <typename F>
bool model_error_ok(const char* stage, F&& f) {
  try {
    f();
    return true;
  } catch (const eacik::ModelError&) {
    return false;
  } catch (const std::exception& e) {
    finding(stage, std::string("non-ModelError exception: ") + e.what());
  } catch (...) {
    finding(stage, "non-std exception");
  }
}

bool same_topology(const DualArmTopology& a, const DualArmTopology& b) {
  return a.base_link == b.base_link && a.tip_links == b.tip_links && a.split_link == b.split_link &&
         a.torso == b.torso && a.arms == b.arms && a.locked == b.locked &&
         std::equal(a.mimics.begin(), a.mimics.end(), b.mimics.begin(), b.mimics.end(),
                    [](const eacik::ChainMimic& x, const eacik::ChainMimic& y) {
                      return x.joint == y.joint && x.source == y.source &&
                             x.multiplier == y.multiplier && x.offset == y.offset;
                    });
}

Eigen::VectorXd pick(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, int which) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(lower.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (which < 0) q[i] = std::isfinite(lower[i]) ? lower[i] : -kPi;
    if (which > 0) q[i] = std::isfinite(upper[i]) ? upper[i] : kPi;
  }
  return q;
}

struct Output {
  DynamicKinematics::Tip left, right;
};

// base_T_tip from Model::link_pose (generic joint_motion, an independent implementation) at the
// configuration the kinematics see: torso/arm positions, locked values, mimic joints on the
// chains moved with their source, every other joint at 0.
// False when link_pose cannot tell (a floating or planar joint above the base link).
bool reference_tip(const Model& m, const DualArmTopology& topo, const Eigen::VectorXd& qb,
                   const Eigen::VectorXd& ql, const Eigen::VectorXd& qr, int arm,
                   eacik::FrameTransform<double>& base_T_tip) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.num_joints());
  for (const auto& [index, value] : topo.locked) q[index] = value;
  for (int i = 0; i < topo.nb(); ++i) q[topo.torso[i]] = qb[i];
  for (int i = 0; i < topo.na(0); ++i) q[topo.arms[0][i]] = ql[i];
  for (int i = 0; i < topo.na(1); ++i) q[topo.arms[1][i]] = qr[i];
  for (const auto& mm : topo.mimics) q[mm.joint] = mm.multiplier * q[mm.source] + mm.offset;
  return model_error_ok("Model::link_pose", [&] {
    base_T_tip = m.link_pose(topo.base_link, q).inverse() * m.link_pose(topo.tip_links[arm], q);
  });
}

// Builds the kinematics and checks compute()/forward() at zero, lower and upper limits.
// Returns the outputs at zero (arm vectors zero, torso zero) for the caller's comparisons.
Output run_kinematics(const Model& m, const DualArmTopology& topo, double bound) {
  Output zero_out;
  try {
    const DynamicKinematics kin(m, topo);
    if (kin.nb() != topo.nb() || kin.na(0) != topo.na(0) || kin.na(1) != topo.na(1)) {
      finding("kinematics sizes differ from the topology");
    }
    const bool check_finite = bound < 1e150;
    for (int which = 0; which < 3; ++which) {
      const int w = which == 0 ? 0 : (which == 1 ? -1 : 1);
      const Eigen::VectorXd qb = pick(kin.torso_lower(), kin.torso_upper(), w);
      const Eigen::VectorXd ql = pick(kin.arm_lower(0), kin.arm_upper(0), w);
      const Eigen::VectorXd qr = pick(kin.arm_lower(1), kin.arm_upper(1), w);
      Output out{kin.make_tip(0), kin.make_tip(1)};
      if (!kin.compute(qb, ql, qr, out.left, out.right)) finding("compute() returned false");
      for (const auto* tip : {&out.left, &out.right}) {
        if (check_finite && (!tip->position.allFinite() || !tip->jacobian.allFinite())) {
          finding("compute() output is not finite",
                  topo.base_link + " -> " + topo.tip_links[0] + ", " + topo.tip_links[1]);
        }
        if (!orthonormal(tip->rotation)) finding("compute() rotation is not a rotation");
      }
      Output fwd{kin.make_tip(0), kin.make_tip(1)};
      if (!kin.forward(qb, ql, qr, fwd.left, fwd.right)) finding("forward() returned false");
      const double tol = 1e-9 * bound;
      for (int k = 0; k < 2; ++k) {
        const auto& a = k == 0 ? out.left : out.right;
        const auto& b = k == 0 ? fwd.left : fwd.right;
        if (check_finite && (!((a.position - b.position).cwiseAbs().maxCoeff() <= tol) ||
                             !((a.rotation - b.rotation).cwiseAbs().maxCoeff() <= 1e-9))) {
          finding("forward() and compute() disagree");
        }
      }
      for (int k = 0; k < 2; ++k) {
        eacik::FrameTransform<double> ref;
        const auto& a = k == 0 ? out.left : out.right;
        if (check_finite && reference_tip(m, topo, qb, ql, qr, k, ref) &&
            (!((a.position - ref.translation).cwiseAbs().maxCoeff() <= tol) ||
             !((a.rotation - ref.rotation).cwiseAbs().maxCoeff() <= 1e-9))) {
          finding("compute() disagrees with Model::link_pose", topo.tip_links[k]);
        }
      }
      if (which == 0) zero_out = out;
    }
  } catch (const std::exception& e) {
    finding("kinematics threw after the topology was accepted", e.what());
  } catch (...) {
    finding("kinematics threw a non-std exception");
  }
  return zero_out;
}

// With topo accepted: the same topology with tips swapped and with the torso named explicitly,
// then one locked joint, whose kinematics must match the unlocked ones at that position.
void check_topology(const Model& m, const Choice& c, const DualArmTopology& topo, double bound) {
  (void)run_kinematics(m, topo, bound);

  DualArmTopology swapped;
  if (!model_error_ok("topology (tips swapped)",
                      [&] { swapped = make_dual_arm_topology(m, c.base, c.right, c.left); })) {
    finding("topology rejects the tips swapped", c.base + " -> " + c.right + ", " + c.left);
  }
  if (swapped.split_link != topo.split_link || swapped.torso != topo.torso ||
      swapped.arms[0] != topo.arms[1] || swapped.arms[1] != topo.arms[0]) {
    finding("topology with tips swapped is not the mirror image");
  }

  if (topo.nb() > 0) {
    eacik::DualArmOptions named;
    named.torso_joints = topo.torso_names(m);
    DualArmTopology again;
    if (!model_error_ok(
            "topology (torso named)",
            [&] { again = make_dual_arm_topology(m, c.base, c.left, c.right, named); }) ||
        !same_topology(again, topo)) {
      finding("topology with its own torso named explicitly differs");
    }
  }

  // Lock the first torso joint (or the first left-arm joint) at 0 clamped into its limits.
  const int locked = topo.nb() > 0 ? topo.torso.front() : topo.arms[0].front();
  const eacik::Joint& lj = m.joints()[locked];
  const double value = std::min(std::max(0.0, lj.lower), lj.upper);
  eacik::DualArmOptions lock;
  lock.locked_joints[lj.name] = value;
  DualArmTopology locked_topo;
  if (model_error_ok("topology (locked joint)", [&] {
        locked_topo = make_dual_arm_topology(m, c.base, c.left, c.right, lock);
      })) {
    if (locked_topo.locked.size() != 1 || locked_topo.locked.begin()->first != locked) {
      finding("locked joint is not recorded in the topology", lj.name);
    }
    const Output locked_out = run_kinematics(m, locked_topo, bound);
    // The unlocked kinematics with that joint at `value` and everything else at zero.
    const DynamicKinematics kin(m, topo);
    Eigen::VectorXd qb = Eigen::VectorXd::Zero(topo.nb());
    Eigen::VectorXd ql = Eigen::VectorXd::Zero(topo.na(0));
    const Eigen::VectorXd qr = Eigen::VectorXd::Zero(topo.na(1));
    if (topo.nb() > 0) {
      qb[0] = value;
    } else {
      ql[0] = value;
    }
    Output ref{kin.make_tip(0), kin.make_tip(1)};
    if (!kin.forward(qb, ql, qr, ref.left, ref.right)) finding("forward() returned false");
    const double tol = 1e-9 * (bound + std::abs(value));
    for (int k = 0; k < 2; ++k) {
      const auto& a = k == 0 ? locked_out.left : locked_out.right;
      const auto& b = k == 0 ? ref.left : ref.right;
      if (bound < 1e150 && (!((a.position - b.position).cwiseAbs().maxCoeff() <= tol) ||
                            !((a.rotation - b.rotation).cwiseAbs().maxCoeff() <= 1e-9))) {
        finding("locked joint moves the tip differently from the unlocked joint", lj.name);
      }
    }
  }

  // Locking outside finite limits must be refused.
  if (std::isfinite(lj.upper)) {
    eacik::DualArmOptions bad;
    bad.locked_joints[lj.name] = lj.upper + 1.0 + std::abs(lj.upper);
    if (bad.locked_joints[lj.name] > lj.upper &&
        model_error_ok("topology (lock outside limits)",
                       [&] { (void)make_dual_arm_topology(m, c.base, c.left, c.right, bad); })) {
      finding("locking a joint outside its limits was accepted", lj.name);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  Model model;
  const auto load = [&] { model = eacik::load_urdf_string(xml); };
  if (urdfdom_accepts(xml)) {
    if (!model_error_ok("load_urdf_string", load)) return 0;
  } else {
    __lsan::ScopedDisabler no_leak_reports;
    if (model_error_ok("load_urdf_string", load)) finding("loaded a document urdfdom rejects");
    return 0;
  }
  check_model(model);
  const double bound = magnitude_bound(model);

  for (const Choice& c : valid_choices(model)) {
    DualArmTopology topo;
    if (model_error_ok("make_dual_arm_topology",
                       [&] { topo = make_dual_arm_topology(model, c.base, c.left, c.right); })) {
      check_topology(model, c, topo, bound);
    }
  }
  for (const Choice& c : odd_choices(model)) {
    DualArmTopology topo;
    if (model_error_ok("make_dual_arm_topology (odd choice)",
                       [&] { topo = make_dual_arm_topology(model, c.base, c.left, c.right); })) {
      (void)run_kinematics(model, topo, bound);
    }
  }
  return 0;
}
