// Forward kinematics and geometric Jacobians of both arms in one pass.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "eacik/errors.hpp"
#include "eacik/model.hpp"
#include "eacik/topology.hpp"
#include "eacik/trig.hpp"

namespace eacik {

/// Combined size of two Eigen dimensions (Dynamic if either is).
constexpr int add_sizes(int a, int b) {
  return (a == Eigen::Dynamic || b == Eigen::Dynamic) ? Eigen::Dynamic : a + b;
}

/// Pose and Jacobian of one tool frame, all in the base frame of the topology.
template <int NQ, typename Scalar = double>
struct TipState {
  Eigen::Matrix<Scalar, 3, 1> position = Eigen::Matrix<Scalar, 3, 1>::Zero();  ///< tip point [m]
  Eigen::Matrix<Scalar, 3, 3> rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();  ///< base_R_tip
  /// Geometric Jacobian [J2k | J1k] (torso columns first): rows 0-2 the linear velocity of the tip
  /// point [m/s], rows 3-5 the angular velocity [rad/s], both in the base frame, per unit joint
  /// rate.
  Eigen::Matrix<Scalar, 6, NQ> jacobian;
};

/// Kinematics of a torso with NB joints shared by two arms of NA joints each, on a Model and a
/// DualArmTopology. Fixed sizes allocate nothing after construction; Eigen::Dynamic allows any
/// robot (arms may then differ in length). Construction copies what it needs from the model into
/// an immutable description that copies share (a copy allocates nothing and costs a reference
/// count); the object is const after construction, so copies may run on different threads.
template <int NB, int NA, typename Scalar = double>
class DualArmKinematics {
 public:
  static constexpr int kTorso = NB;                 ///< compile-time torso joints (or Dynamic)
  static constexpr int kArm = NA;                   ///< compile-time joints per arm (or Dynamic)
  static constexpr int kChain = add_sizes(NB, NA);  ///< columns of one arm's Jacobian
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using TorsoVector = Eigen::Matrix<Scalar, NB, 1>;  ///< torso joint positions [rad] or [m]
  using ArmVector = Eigen::Matrix<Scalar, NA, 1>;    ///< one arm's joint positions [rad] or [m]
  using Tip = TipState<kChain, Scalar>;

  /// Throws ModelError when the topology's joint counts do not match NB / NA.
  DualArmKinematics(const Model& model, const DualArmTopology& topology);
  DualArmKinematics(const DualArmKinematics&) = default;
  DualArmKinematics& operator=(const DualArmKinematics&) = default;
  /// A move copies (the description is shared, so that costs a reference count): a moved-from
  /// kinematics stays usable.
  DualArmKinematics(DualArmKinematics&& other) noexcept
      : DualArmKinematics(static_cast<const DualArmKinematics&>(other)) {}
  DualArmKinematics& operator=(DualArmKinematics&& other) noexcept {
    return *this = static_cast<const DualArmKinematics&>(other);
  }

  int nb() const { return nb_; }              ///< torso joints
  int na(int arm) const { return na_[arm]; }  ///< joints of arm kLeft or kRight
  const DualArmTopology& topology() const { return d_->topology; }  ///< the chains used

  /// A TipState sized for `arm` (allocates for Dynamic sizes: call before the control loop).
  Tip make_tip(int arm) const;

  /// Poses and Jacobians of both tips at torso position qb and arm positions q_left, q_right.
  /// Returns false (and leaves the outputs untouched) if a vector or output has the wrong size.
  bool compute(const TorsoVector& qb, const ArmVector& q_left, const ArmVector& q_right, Tip& left,
               Tip& right) const;
  /// Poses only (Jacobians left untouched); same sizes and return value as compute().
  bool forward(const TorsoVector& qb, const ArmVector& q_left, const ArmVector& q_right, Tip& left,
               Tip& right) const;

  const TorsoVector& torso_lower() const { return d_->torso_lower; }  ///< position limits [rad]/[m]
  const TorsoVector& torso_upper() const { return d_->torso_upper; }  ///< position limits [rad]/[m]
  const TorsoVector& torso_velocity_limit() const { return d_->torso_vmax; }  ///< [rad/s]/[m/s]
  const ArmVector& arm_lower(int arm) const { return d_->arm_lower[arm]; }    ///< [rad]/[m]
  const ArmVector& arm_upper(int arm) const { return d_->arm_upper[arm]; }    ///< [rad]/[m]
  const ArmVector& arm_velocity_limit(int arm) const {
    return d_->arm_vmax[arm];
  }  ///< [rad/s]/[m/s]
  const std::vector<std::string>& torso_names() const { return d_->torso_names; }  ///< in order
  const std::vector<std::string>& arm_names(int arm) const {
    return d_->arm_names[arm];
  }  ///< in order

 private:
  // How a joint moves; axis-aligned revolute joints get a cheaper rotation update.
  enum class Motion { RotX, RotY, RotZ, RotAxis, Slide };
  struct Segment {
    Matrix3 rotation;  // previous chain frame (after its motion) -> this joint frame
    Vector3 translation;
    Vector3 axis;  // unit, this joint's frame
    Motion motion;
    Scalar sign;     // -1 when an axis-aligned joint points along the negative axis
    bool rotated;    // rotation is not exactly the identity (most URDF placements are)
    bool displaced;  // translation is not exactly zero
  };
  struct Pose {
    Matrix3 R;
    Vector3 p;
  };
  // Which joint position drives a segment, on chains with mimic joints: q = multiplier *
  // (column `column` of the chain's joint vector, torso first) + offset.
  struct Drive {
    int column;
    Scalar multiplier;
    Scalar offset;
  };

  template <bool kWithJacobian>
  bool run(const TorsoVector& qb, const ArmVector& q_left, const ArmVector& q_right, Tip& left,
           Tip& right) const;
  // run() on chains with mimic joints (more segments than columns).
  template <bool kWithJacobian>
  void run_coupled(const TorsoVector& qb, const ArmVector& q_left, const ArmVector& q_right,
                   Tip& left, Tip& right) const;
  // Moves `pose` through segment s at position q (cq, sq its cosine and sine); returns the joint
  // axis in the base frame and writes the joint origin (before motion) to `origin`.
  static Vector3 advance(const Segment& s, Scalar q, Scalar cq, Scalar sq, Pose& pose,
                         Vector3& origin);
  static Segment make_segment(const FrameTransform<double>& placement, const Joint& joint);

  // The robot's description, built once and never changed: copies of the kinematics (and of a
  // solver) share it, so that a farm of solvers of one robot holds it once.
  struct Description {
    DualArmTopology topology;
    std::vector<Segment> torso;
    std::array<std::vector<Segment>, 2> arm;
    bool coupled = false;  // some segment is a mimic joint: run_coupled() with the drives below
    std::vector<Drive> torso_drive;
    std::array<std::vector<Drive>, 2> arm_drive;
    std::array<Pose, 2> tip;  // last arm joint frame -> tool frame
    TorsoVector torso_lower, torso_upper, torso_vmax;
    std::array<ArmVector, 2> arm_lower, arm_upper, arm_vmax;
    std::vector<std::string> torso_names;
    std::array<std::vector<std::string>, 2> arm_names;
  };

  int nb_ = 0;
  std::array<int, 2> na_{{0, 0}};
  std::shared_ptr<const Description> d_;
};

/// The paper's robot: 3 torso joints, two arms of 8.
using PaperKinematics = DualArmKinematics<3, 8>;
/// Any robot, sizes decided at run time.
using DynamicKinematics = DualArmKinematics<Eigen::Dynamic, Eigen::Dynamic>;

// ---------------------------------------------------------------------------------------------

template <int NB, int NA, typename Scalar>
typename DualArmKinematics<NB, NA, Scalar>::Segment DualArmKinematics<NB, NA, Scalar>::make_segment(
    const FrameTransform<double>& placement, const Joint& joint) {
  Segment s;
  s.rotation = placement.rotation.cast<Scalar>();
  s.translation = placement.translation.cast<Scalar>();
  s.axis = joint.axis.cast<Scalar>();
  s.sign = Scalar(1);
  // Exact comparisons: only a placement that is exactly the identity may be skipped.
  s.rotated = placement.rotation != Eigen::Matrix3d::Identity();
  s.displaced = placement.translation != Eigen::Vector3d::Zero();
  if (joint.type == JointType::Prismatic) {
    s.motion = Motion::Slide;
    return s;
  }
  s.motion = Motion::RotAxis;
  const Motion aligned[3] = {Motion::RotX, Motion::RotY, Motion::RotZ};
  for (int i = 0; i < 3; ++i) {
    // Exactly aligned only: a tilt of 1e-8 is a real axis and must not be rounded away.
    if (joint.axis[(i + 1) % 3] == 0.0 && joint.axis[(i + 2) % 3] == 0.0) {
      s.motion = aligned[i];
      s.sign = joint.axis[i] > 0 ? Scalar(1) : Scalar(-1);
    }
  }
  return s;
}

template <int NB, int NA, typename Scalar>
DualArmKinematics<NB, NA, Scalar>::DualArmKinematics(const Model& model,
                                                     const DualArmTopology& topology) {
  auto description = std::make_shared<Description>();
  Description& d = *description;
  d.topology = topology;
  nb_ = topology.nb();
  na_ = {topology.na(kLeft), topology.na(kRight)};
  if (NB != Eigen::Dynamic && nb_ != NB) {
    throw ModelError("kinematics: the topology has " + std::to_string(nb_) +
                     " torso joints, this instantiation needs " + std::to_string(NB));
  }
  for (int k = 0; k < 2; ++k) {
    if (NA != Eigen::Dynamic && na_[k] != NA) {
      throw ModelError(std::string("kinematics: the ") + (k == 0 ? "left" : "right") + " arm has " +
                       std::to_string(na_[k]) + " joints, this instantiation needs " +
                       std::to_string(NA));
    }
  }
  const int base = model.find_link(topology.base_link);
  if (base < 0) throw ModelError("kinematics: no base link '" + topology.base_link + "'");
  const auto is_locked = [&](int j) { return topology.locked.count(j) != 0; };

  // Column of a free joint in arm k's Jacobian (torso first), or -1.
  const auto column = [&](int k, int j) {
    const auto t = std::find(topology.torso.begin(), topology.torso.end(), j);
    if (t != topology.torso.end()) return static_cast<int>(t - topology.torso.begin());
    const auto& arm = topology.arms[k];
    const auto a = std::find(arm.begin(), arm.end(), j);
    return a != arm.end() ? nb_ + static_cast<int>(a - arm.begin()) : -1;
  };
  // Fold fixed and locked joints into the placement of the next joint used by the chain.
  // `acc` is the transform from the last chain frame to the current point of the walk.
  // k: the arm whose columns the chain's joints may use (0 for the torso chain, whose joints
  // have torso columns only).
  const auto walk = [&](const std::vector<int>& path, FrameTransform<double> acc,
                        std::vector<Segment>& segments, std::vector<Drive>& drives, int k,
                        bool torso) {
    for (int j : path) {
      const Joint& joint = model.joints()[j];
      acc = acc * joint.placement;
      if (is_locked(j)) {
        acc = acc * joint_motion<double>(joint.type, joint.axis, topology.locked.at(j));
        continue;
      }
      Drive drive{column(k, j), Scalar(1), Scalar(0)};
      if (drive.column < 0) {
        for (const ChainMimic& m : topology.mimics) {
          if (m.joint != j) continue;
          drive = Drive{column(k, m.source), Scalar(m.multiplier), Scalar(m.offset)};
          d.coupled = true;
        }
      }
      if (drive.column < 0 || (torso && drive.column >= nb_)) {
        throw ModelError("kinematics: joint '" + joint.name +
                         "' on a chain is neither one of its joints, nor locked, nor a mimic of "
                         "one of them in the topology");
      }
      segments.push_back(make_segment(acc, joint));
      drives.push_back(drive);
      acc = FrameTransform<double>{};
    }
    return acc;
  };
  std::vector<int> shared;
  model.joint_path(topology.base_link, topology.split_link, shared);
  // The first joint below the base is placed relative to the base's carrying joint frame.
  const FrameTransform<double> split_acc =
      walk(shared, model.links()[base].placement.inverse(), d.torso, d.torso_drive, 0, true);
  for (int k = 0; k < 2; ++k) {
    std::vector<int> own;
    model.joint_path(topology.split_link, topology.tip_links[k], own);
    const FrameTransform<double> tip_acc = walk(own, split_acc, d.arm[k], d.arm_drive[k], k, false);
    const FrameTransform<double> tip =
        tip_acc * model.links()[model.find_link(topology.tip_links[k])].placement;
    d.tip[k] = Pose{tip.rotation.cast<Scalar>(), tip.translation.cast<Scalar>()};
  }

  d.torso_lower.resize(nb_);
  d.torso_upper.resize(nb_);
  d.torso_vmax.resize(nb_);
  // Limits narrowed by those of the mimic joints that follow a joint.
  for (int i = 0; i < nb_; ++i) {
    const JointBounds b = topology.bounds(model, topology.torso[i]);
    d.torso_lower[i] = Scalar(b.lower);
    d.torso_upper[i] = Scalar(b.upper);
    d.torso_vmax[i] = Scalar(b.velocity);
    d.torso_names.push_back(model.joints()[topology.torso[i]].name);
  }
  for (int k = 0; k < 2; ++k) {
    d.arm_lower[k].resize(na_[k]);
    d.arm_upper[k].resize(na_[k]);
    d.arm_vmax[k].resize(na_[k]);
    for (int i = 0; i < na_[k]; ++i) {
      const JointBounds b = topology.bounds(model, topology.arms[k][i]);
      d.arm_lower[k][i] = Scalar(b.lower);
      d.arm_upper[k][i] = Scalar(b.upper);
      d.arm_vmax[k][i] = Scalar(b.velocity);
      d.arm_names[k].push_back(model.joints()[topology.arms[k][i]].name);
    }
  }
  d_ = std::move(description);
}

template <int NB, int NA, typename Scalar>
typename DualArmKinematics<NB, NA, Scalar>::Tip DualArmKinematics<NB, NA, Scalar>::make_tip(
    int arm) const {
  Tip tip;
  tip.jacobian.setZero(6, nb_ + na_[arm]);
  return tip;
}

template <int NB, int NA, typename Scalar>
typename DualArmKinematics<NB, NA, Scalar>::Vector3 DualArmKinematics<NB, NA, Scalar>::advance(
    const Segment& s, Scalar q, Scalar cq, Scalar sq, Pose& pose, Vector3& origin) {
  if (s.displaced) pose.p.noalias() += pose.R * s.translation;
  if (s.rotated) pose.R = pose.R * s.rotation;
  origin = pose.p;
  switch (s.motion) {
    case Motion::Slide: {
      const Vector3 axis = pose.R * s.axis;
      pose.p += axis * q;
      return axis;
    }
    case Motion::RotAxis: {
      const Vector3 axis = pose.R * s.axis;
      // Rodrigues: Rot(a, q) = c I + s [a]x + (1 - c) a a^T.
      const Vector3& a = s.axis;
      const Vector3 sa = sq * a, ca = (Scalar(1) - cq) * a;
      Matrix3 rot;
      rot << ca.x() * a.x() + cq, ca.x() * a.y() - sa.z(), ca.x() * a.z() + sa.y(),
          ca.y() * a.x() + sa.z(), ca.y() * a.y() + cq, ca.y() * a.z() - sa.x(),
          ca.z() * a.x() - sa.y(), ca.z() * a.y() + sa.x(), ca.z() * a.z() + cq;
      pose.R = pose.R * rot;
      return axis;
    }
    default: {
      // R * Rot_i(sign*q): column i stays, the other two rotate in their plane.
      const int i = s.motion == Motion::RotX ? 0 : (s.motion == Motion::RotY ? 1 : 2);
      const int a = (i + 1) % 3, b = (i + 2) % 3;
      const Scalar sn = s.sign * sq;
      const Vector3 ca = pose.R.col(a), cb = pose.R.col(b);
      pose.R.col(a) = cq * ca + sn * cb;
      pose.R.col(b) = cq * cb - sn * ca;
      return s.sign * pose.R.col(i);
    }
  }
}

template <int NB, int NA, typename Scalar>
template <bool kWithJacobian>
bool DualArmKinematics<NB, NA, Scalar>::run(const TorsoVector& qb, const ArmVector& q_left,
                                            const ArmVector& q_right, Tip& left, Tip& right) const {
  if (qb.size() != nb_ || q_left.size() != na_[0] || q_right.size() != na_[1]) return false;
  if (kWithJacobian &&
      (left.jacobian.cols() != nb_ + na_[0] || right.jacobian.cols() != nb_ + na_[1])) {
    return false;
  }
  const Description& d = *d_;
  if (d.coupled) {
    run_coupled<kWithJacobian>(qb, q_left, q_right, left, right);
    return true;
  }
  // The Jacobian itself is the scratch space: each column first holds the joint axis (angular
  // rows) and origin (linear rows) in the base frame, until the tip position is known.
  Pose torso_end{Matrix3::Identity(), Vector3::Zero()};
  Vector3 origin;
  std::array<Tip*, 2> out{&left, &right};
  const std::array<const ArmVector*, 2> q{&q_left, &q_right};
  // Sines and cosines of each chain's joint positions, in chunks on the stack: buffer 0 holds the
  // torso's, then the left arm's; buffer 1 the right arm's.
  constexpr int kTrig = 16;
  Scalar sn[2][kTrig], cs[2][kTrig];
  // Index in sn[b]/cs[b] of joint i of the chain of n joints at qc, its chunk computed when due.
  const auto trig = [&](int b, const Scalar* qc, int n, int i) {
    if (i % kTrig == 0) detail::sincos_batch(qc + i, sn[b], cs[b], std::min(kTrig, n - i));
    return i % kTrig;
  };
  for (int i = 0; i < nb_; ++i) {
    const int t = trig(0, qb.data(), nb_, i);
    const Vector3 axis = advance(d.torso[i], qb[i], cs[0][t], sn[0][t], torso_end, origin);
    if (kWithJacobian) {
      left.jacobian.template block<3, 1>(3, i) = axis;
      left.jacobian.template block<3, 1>(0, i) = origin;
    }
  }
  if (kWithJacobian) {
    right.jacobian.leftCols(nb_) = left.jacobian.leftCols(nb_);  // raw torso axes and origins
  }
  // The two arms walked side by side: independent chains, which the processor can overlap.
  std::array<Pose, 2> pose{{torso_end, torso_end}};
  for (int i = 0; i < std::max(na_[0], na_[1]); ++i) {
    for (int k = 0; k < 2; ++k) {
      if (i >= na_[k]) continue;
      const int t = trig(k, q[k]->data(), na_[k], i);
      const Vector3 axis = advance(d.arm[k][i], (*q[k])[i], cs[k][t], sn[k][t], pose[k], origin);
      if (kWithJacobian) {
        out[k]->jacobian.template block<3, 1>(3, nb_ + i) = axis;
        out[k]->jacobian.template block<3, 1>(0, nb_ + i) = origin;
      }
    }
  }
  for (int k = 0; k < 2; ++k) {
    out[k]->position.noalias() = pose[k].p + pose[k].R * d.tip[k].p;
    out[k]->rotation.noalias() = pose[k].R * d.tip[k].R;
  }
  if (kWithJacobian) {
    // Second pass: turn raw (axis, origin) columns into geometric columns. Torso columns of arm 1
    // were copied raw from arm 0 before arm 0 was converted.
    for (int k = 0; k < 2; ++k) {
      auto& J = out[k]->jacobian;
      const Vector3 tip_p = out[k]->position;
      const auto is_slide = [&](int col) {
        return col < nb_ ? d.torso[col].motion == Motion::Slide
                         : d.arm[k][col - nb_].motion == Motion::Slide;
      };
      for (int c = 0; c < nb_ + na_[k]; ++c) {
        const Vector3 axis = J.template block<3, 1>(3, c);
        if (is_slide(c)) {
          J.template block<3, 1>(0, c) = axis;
          J.template block<3, 1>(3, c).setZero();
        } else {
          const Vector3 o = J.template block<3, 1>(0, c);
          J.template block<3, 1>(0, c) = axis.cross(tip_p - o);
        }
      }
    }
  }
  return true;
}

template <int NB, int NA, typename Scalar>
template <bool kWithJacobian>
void DualArmKinematics<NB, NA, Scalar>::run_coupled(const TorsoVector& qb, const ArmVector& q_left,
                                                    const ArmVector& q_right, Tip& left,
                                                    Tip& right) const {
  // A column sums what each segment it drives contributes, times the segment's multiplier m: a
  // revolute segment of axis a through o gives a and a x o, a slide of axis a gives 0 and -a.
  // The linear rows hold the second sum until the tip p is known, then become A x p - M: the
  // geometric column a x (p - o), or a for a slide, summed with the same multipliers.
  const Description& desc = *d_;
  constexpr int kTrig = 16;
  Scalar qs[kTrig], sn[kTrig], cs[kTrig];
  Vector3 origin;
  const auto walk = [&](const std::vector<Segment>& segments, const std::vector<Drive>& drives,
                        const ArmVector& qa, Pose& pose, Tip& tip) {
    const int n = static_cast<int>(segments.size());
    for (int i = 0; i < n; ++i) {
      const int t = i % kTrig;
      if (t == 0) {
        const int len = std::min(kTrig, n - i);
        for (int c = 0; c < len; ++c) {
          const Drive& d = drives[i + c];
          qs[c] = d.multiplier * (d.column < nb_ ? qb[d.column] : qa[d.column - nb_]) + d.offset;
        }
        detail::sincos_batch(qs, sn, cs, len);
      }
      const Segment& s = segments[i];
      const Vector3 axis = advance(s, qs[t], cs[t], sn[t], pose, origin);
      if constexpr (kWithJacobian) {
        const Drive& d = drives[i];
        if (s.motion == Motion::Slide) {
          tip.jacobian.template block<3, 1>(0, d.column) -= d.multiplier * axis;
        } else {
          tip.jacobian.template block<3, 1>(3, d.column) += d.multiplier * axis;
          tip.jacobian.template block<3, 1>(0, d.column) += d.multiplier * axis.cross(origin);
        }
      }
    }
  };
  if constexpr (kWithJacobian) {
    left.jacobian.setZero();
    right.jacobian.setZero();
  }
  Pose torso_end{Matrix3::Identity(), Vector3::Zero()};
  walk(desc.torso, desc.torso_drive, q_left, torso_end,
       left);  // torso drives use torso columns only
  if constexpr (kWithJacobian) right.jacobian.leftCols(nb_) = left.jacobian.leftCols(nb_);
  std::array<Tip*, 2> out{&left, &right};
  const std::array<const ArmVector*, 2> q{&q_left, &q_right};
  for (int k = 0; k < 2; ++k) {
    Pose pose = torso_end;
    walk(desc.arm[k], desc.arm_drive[k], *q[k], pose, *out[k]);
    out[k]->position.noalias() = pose.p + pose.R * desc.tip[k].p;
    out[k]->rotation.noalias() = pose.R * desc.tip[k].R;
    if constexpr (kWithJacobian) {
      auto& J = out[k]->jacobian;
      const Vector3 tip_p = out[k]->position;
      for (int c = 0; c < nb_ + na_[k]; ++c) {
        const Vector3 a = J.template block<3, 1>(3, c);
        const Vector3 m = J.template block<3, 1>(0, c);
        J.template block<3, 1>(0, c) = a.cross(tip_p) - m;
      }
    }
  }
}

template <int NB, int NA, typename Scalar>
bool DualArmKinematics<NB, NA, Scalar>::compute(const TorsoVector& qb, const ArmVector& q_left,
                                                const ArmVector& q_right, Tip& left,
                                                Tip& right) const {
  return run<true>(qb, q_left, q_right, left, right);
}

template <int NB, int NA, typename Scalar>
bool DualArmKinematics<NB, NA, Scalar>::forward(const TorsoVector& qb, const ArmVector& q_left,
                                                const ArmVector& q_right, Tip& left,
                                                Tip& right) const {
  return run<false>(qb, q_left, q_right, left, right);
}

}  // namespace eacik
