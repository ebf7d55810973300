#include "eacik/urdf.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "eacik/urdf_interface.hpp"
#include "text.hpp"
#include "xml_check.hpp"

namespace eacik {
namespace {

// urdfdom reports why a document failed only through console_bridge; capture those lines so that
// the exception can carry them instead of them going to stderr.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::mutex& parser_mutex() {
  static std::mutex m;
  return m;
}

urdf::ModelInterfaceSharedPtr parse_captured(const std::string& xml, std::string& messages) {
  std::lock_guard<std::mutex> lock(parser_mutex());
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr parsed;
  try {
    parsed = parse_urdfdom(xml);
  } catch (...) {
    console_bridge::restorePreviousOutputHandler();
    throw;
  }
  console_bridge::restorePreviousOutputHandler();
  messages = handler.messages;
  return parsed;
}

FrameTransform<double> to_transform(const urdf::Pose& pose) {
  FrameTransform<double> t;
  const Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  t.rotation = q.normalized().toRotationMatrix();
  t.translation = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

using detail::quoted;
using detail::round_trip;

std::string xyz(const Eigen::Vector3d& v) {
  return round_trip(v.x()) + " " + round_trip(v.y()) + " " + round_trip(v.z());
}

// Per-joint checks that urdfdom does not make; they apply to every joint of the tree.
void check_joint(const urdf::Joint& j) {
  const std::string who = "joint " + quoted(j.name);
  if (j.parent_link_name == j.child_link_name) {
    throw ModelError(who + " has link " + quoted(j.child_link_name) + " as both parent and child");
  }
  if (j.type == urdf::Joint::FIXED) return;
  if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS &&
      j.type != urdf::Joint::PRISMATIC && j.type != urdf::Joint::FLOATING &&
      j.type != urdf::Joint::PLANAR) {
    throw ModelError(who + " has an unknown type");
  }
  if (j.limits && !(j.limits->velocity > 0.0)) {
    throw ModelError(who + " has a non-positive velocity limit " + round_trip(j.limits->velocity));
  }
  if (j.limits && !(j.limits->effort >= 0.0)) {
    throw ModelError(who + " has a negative or non-finite effort limit " +
                     round_trip(j.limits->effort));
  }
  if (j.type == urdf::Joint::FLOATING) return;
  const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
  const double norm = axis.stableNorm();  // stable: a 1e155 component must not overflow
  if (!axis.allFinite() || !std::isfinite(norm) || norm < 1e-9) {
    throw ModelError(who + " has a zero or non-finite axis (" + round_trip(axis.x()) + " " +
                     round_trip(axis.y()) + " " + round_trip(axis.z()) +
                     "): an axis needs a finite direction of length 1e-9 or more");
  }
  if (j.type == urdf::Joint::PLANAR) return;
  if (j.limits) {
    const double lo = j.limits->lower, hi = j.limits->upper, v = j.limits->velocity;
    if (j.type != urdf::Joint::CONTINUOUS) {
      if (!std::isfinite(lo) || !std::isfinite(hi)) {
        throw ModelError(who + " has a non-finite position limit [" + round_trip(lo) + ", " +
                         round_trip(hi) + "]");
      }
      if (lo > hi) {
        throw ModelError(who + " has its lower limit " + round_trip(lo) +
                         " above its upper limit " + round_trip(hi));
      }
    }
    if (!(v > 0.0)) {
      throw ModelError(who + " has a non-positive velocity limit " + round_trip(v));
    }
  } else if (j.type != urdf::Joint::CONTINUOUS) {
    throw ModelError(who + " has no <limit> element");
  }
}

Joint make_joint(const urdf::Joint& uj, int parent, const FrameTransform<double>& placement) {
  Joint j;
  j.name = uj.name;
  j.parent = parent;
  j.parent_link = uj.parent_link_name;
  j.child_link = uj.child_link_name;
  j.placement = placement;
  switch (uj.type) {
    case urdf::Joint::REVOLUTE:
      j.type = JointType::Revolute;
      break;
    case urdf::Joint::CONTINUOUS:
      j.type = JointType::Continuous;
      break;
    case urdf::Joint::PRISMATIC:
      j.type = JointType::Prismatic;
      break;
    case urdf::Joint::FLOATING:
      j.type = JointType::Floating;
      break;
    case urdf::Joint::PLANAR:
      j.type = JointType::Planar;
      break;
    default:
      throw ModelError("joint " + quoted(uj.name) + " has an unknown type");
  }
  const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
  // URDF asks for unit axes; a non-unit one is read as its direction, as KDL and MoveIt read it
  // (docs/solver.md, "Types").
  j.axis = j.type == JointType::Floating ? Eigen::Vector3d::UnitX() : axis.stableNormalized();
  const double inf = std::numeric_limits<double>::infinity();
  j.lower = -inf;
  j.upper = inf;
  j.velocity_limit = inf;
  if (uj.limits) {
    if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
      j.lower = uj.limits->lower;
      j.upper = uj.limits->upper;
    }
    j.velocity_limit = uj.limits->velocity;
  }
  if (uj.mimic) j.mimic = Mimic{uj.mimic->joint_name, uj.mimic->multiplier, uj.mimic->offset};
  return j;
}

}  // namespace

Model model_from_urdf(const urdf::ModelInterface& urdf_model) {
  if (urdf_model.links_.empty())
    throw ModelError("URDF " + quoted(urdf_model.name_) + " has no link");

  // Our own adjacency from the joint list, so that loops and self-parented joints that urdfdom
  // lets through cannot send the traversal round in circles.
  std::map<std::string, const urdf::Joint*> parent_joint_of;               // child link -> joint
  std::map<std::string, std::vector<const urdf::Joint*>> child_joints_of;  // parent link -> joints
  for (const auto& [name, joint] : urdf_model.joints_) {
    if (!joint) continue;
    check_joint(*joint);
    if (urdf_model.links_.count(joint->parent_link_name) == 0) {
      throw ModelError("joint " + quoted(name) + " names the missing parent link " +
                       quoted(joint->parent_link_name));
    }
    if (urdf_model.links_.count(joint->child_link_name) == 0) {
      throw ModelError("joint " + quoted(name) + " names the missing child link " +
                       quoted(joint->child_link_name));
    }
    auto [it, inserted] = parent_joint_of.emplace(joint->child_link_name, joint.get());
    if (!inserted) {
      throw ModelError("link " + quoted(joint->child_link_name) + " is the child of both joint " +
                       quoted(it->second->name) + " and joint " + quoted(name));
    }
    child_joints_of[joint->parent_link_name].push_back(joint.get());
  }
  std::vector<std::string> roots;
  for (const auto& [name, link] : urdf_model.links_) {
    if (parent_joint_of.count(name) == 0) roots.push_back(name);
  }
  if (roots.size() != 1) {
    std::string list;
    for (const auto& r : roots) list += (list.empty() ? "" : ", ") + quoted(r);
    throw ModelError(
        "URDF " + quoted(urdf_model.name_) + " must have exactly one root link, found " +
        (roots.empty() ? std::string("none (every link has a parent: a loop)") : list));
  }

  std::vector<Joint> joints;
  std::vector<Link> links;
  std::vector<std::string> fixed;
  std::map<std::string, int> link_index;
  std::map<std::string, double> reach_of{{roots.front(), 0.0}};  // link -> bound on |position|

  // Depth-first pre-order, children in joint-name order (urdfdom keeps joints in a sorted map).
  links.push_back(Link{roots.front(), -1, FrameTransform<double>{}, ""});
  link_index[roots.front()] = 0;
  std::vector<const urdf::Joint*> stack;
  const auto push_children = [&](const std::string& link) {
    auto children = child_joints_of.find(link);
    if (children == child_joints_of.end()) return;
    // Reverse, so that the first child comes off the stack first.
    for (auto it = children->second.rbegin(); it != children->second.rend(); ++it) {
      stack.push_back(*it);
    }
  };
  push_children(roots.front());
  while (!stack.empty()) {
    const urdf::Joint& uj = *stack.back();
    stack.pop_back();
    if (link_index.count(uj.child_link_name) != 0) {
      throw ModelError("joint " + quoted(uj.name) + " closes a kinematic loop at link " +
                       quoted(uj.child_link_name));
    }
    const Link parent = links[link_index.at(uj.parent_link_name)];
    const FrameTransform<double> origin = to_transform(uj.parent_to_joint_origin_transform);
    if (!origin.rotation.allFinite() || !origin.translation.allFinite()) {
      throw ModelError("joint " + quoted(uj.name) + " has a non-finite origin (xyz " +
                       xyz(origin.translation) + ")");
    }
    // The bound on placements (kMaxPlacement): a robot is metres across; a far larger origin is
    // a unit mistake, and would overflow the positions and pose errors the solver computes.
    static_assert(kMaxPlacement == 1e4, "the messages name the bound");
    const char* const bound =
        " beyond the 1e4 m bound on placements; check units (mm instead of m?)";
    const double step = origin.translation.stableNorm();
    if (!(step <= kMaxPlacement)) {
      throw ModelError("joint " + quoted(uj.name) + " origin xyz=\"" + xyz(origin.translation) +
                       "\" is" + bound);
    }
    const double travel = uj.type == urdf::Joint::PRISMATIC && uj.limits
                              ? std::max(std::abs(uj.limits->lower), std::abs(uj.limits->upper))
                              : 0.0;
    const double reach = reach_of.at(uj.parent_link_name) + step + travel;
    if (!(reach <= kMaxPlacement)) {
      throw ModelError("link " + quoted(uj.child_link_name) + " can be " + round_trip(reach) +
                       " m from the root link " + quoted(roots.front()) + ": the joint origins" +
                       (travel > 0.0 ? " and prismatic travel" : "") + " on its path (last joint " +
                       quoted(uj.name) + ") add up to" + bound);
    }
    reach_of[uj.child_link_name] = reach;
    const FrameTransform<double> placement = parent.placement * origin;
    Link child{uj.child_link_name, parent.joint, placement, uj.parent_link_name};
    if (uj.type == urdf::Joint::FIXED) {
      fixed.push_back(uj.name);
    } else {
      joints.push_back(make_joint(uj, parent.joint, placement));
      child.joint = static_cast<int>(joints.size()) - 1;
      child.placement = FrameTransform<double>{};
    }
    link_index[child.name] = static_cast<int>(links.size());
    links.push_back(child);
    push_children(uj.child_link_name);
  }
  if (links.size() != urdf_model.links_.size()) {
    for (const auto& [name, link] : urdf_model.links_) {
      if (link_index.count(name) == 0) {
        throw ModelError("link " + quoted(name) + " is not connected to the root link " +
                         quoted(roots.front()) + " (a kinematic loop?)");
      }
    }
  }
  const auto movable = [&](const std::string& name) -> const Joint* {
    for (const Joint& s : joints) {
      if (s.name == name) return &s;
    }
    return nullptr;
  };
  for (const Joint& j : joints) {
    if (j.mimic) {
      if (j.mimic->joint == j.name) {
        throw ModelError("joint " + quoted(j.name) + " mimics itself");
      }
      const bool found = movable(j.mimic->joint) != nullptr;
      if (!found && std::find(fixed.begin(), fixed.end(), j.mimic->joint) != fixed.end()) {
        throw ModelError("joint " + quoted(j.name) + " mimics the fixed joint " +
                         quoted(j.mimic->joint) + " (a mimic needs a movable joint)");
      }
      if (!found) {
        throw ModelError("joint " + quoted(j.name) + " mimics the unknown joint " +
                         quoted(j.mimic->joint));
      }
      // A chain of mimics must end at a joint that moves by itself, not come back round.
      std::string path = quoted(j.name);
      const Joint* m = &j;
      for (std::size_t steps = 0; m->mimic; ++steps) {
        m = movable(m->mimic->joint);
        if (m == nullptr) break;  // an unknown joint further on: reported at its own mimic
        path += " -> " + quoted(m->name);
        if (m == &j || steps == joints.size()) {
          throw ModelError("the mimic joints from " + quoted(j.name) + " form a cycle: " + path);
        }
      }
    }
  }
  return Model(urdf_model.name_, roots.front(), std::move(joints), std::move(links),
               std::move(fixed));
}

std::shared_ptr<urdf::ModelInterface> parse_urdfdom(const std::string& xml) {
  std::string padded;
  padded.reserve(xml.size() + detail::kTinyXmlPadding);
  padded.append(xml).append(detail::kTinyXmlPadding, '\0');
  return urdf::parseURDF(padded);
}

Model load_urdf_string(const std::string& xml) {
  // XML has no NUL character (XML 1.0, 2.2); urdfdom would read the text only up to the first
  // one, or, after a multi-byte lead byte, skip over it into what follows.
  if (const std::size_t nul = xml.find('\0'); nul != std::string::npos) {
    throw ModelError("not a valid URDF document: a NUL byte at offset " + std::to_string(nul) +
                     " of " + std::to_string(xml.size()) + " (XML text has none)");
  }
  std::string messages;
  const urdf::ModelInterfaceSharedPtr parsed = parse_captured(xml, messages);
  if (!parsed) {
    // urdfdom's XML parser (TinyXML 2.6) gives no line or column and says nothing of truncation;
    // the document's first well-formedness problem does, and comes first.
    const std::string problem = detail::xml_problem(xml);
    std::string why = problem;
    if (!messages.empty())
      why += (why.empty() ? "" : " (urdfdom: ") + messages + (why.empty() ? "" : ")");
    throw ModelError("not a valid URDF document" + (why.empty() ? "" : ": " + why));
  }
  // urdfdom links hold their children by shared_ptr: a self-parented joint or a detached loop
  // makes a cycle that would never be freed. Break the links' child lists on every way out.
  struct CycleBreaker {
    const urdf::ModelInterface& m;
    ~CycleBreaker() {
      for (const auto& entry : m.links_) {
        if (entry.second) entry.second->child_links.clear();
      }
    }
  } breaker{*parsed};
  return model_from_urdf(*parsed);
}

Model load_urdf_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError("cannot open URDF file " + quoted(path));
  std::ostringstream content;
  content << in.rdbuf();
  try {
    return load_urdf_string(content.str());
  } catch (const ModelError& e) {
    throw ModelError(path + ": " + e.what());
  }
}

}  // namespace eacik
