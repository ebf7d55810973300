// Stage 2, the secondary input u: posture and limit-avoidance objectives projected into each
// arm's task null space, the caller's own rates, and the per-arm reference feedforward. It also
// factors the per-arm damped inverses, which it hands on to the law as a value.
#pragma once

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <vector>

#include "eacik/decompositions.hpp"
#include "eacik/eac.hpp"
#include "eacik/errors.hpp"
#include "eacik/orientation.hpp"

namespace eacik {

/// Secondary objectives and the feedforward of the reference motion.
struct SecondaryParams {
  /// u += blkdiag(J11+, J12+)(Yr' - J2 thb') (not in the paper; not for SyncLaw, whose tasks
  /// carry the reference motion)
  bool feedforward = true;
  double arm_damping = 1e-3;  ///< damping lambda of the per-arm J1k+ of u and its projector [-]
  double posture_gain = 2.0;  ///< k_p of k_p (pi/range_i)^2 (q* - q)_i, projected [1/s]; 0 = off
  double limit_avoidance_gain = 0.0;  ///< k_l of -k_l grad H(q), projected [rad/s]; 0 = off

  /// Throws ParameterError naming the first bad field.
  template <typename Scalar = double>
  void validate() const {
    detail::require_non_negative<Scalar>("secondary.arm_damping", arm_damping);
    detail::require_non_negative<Scalar>("secondary.posture_gain", posture_gain);
    detail::require_non_negative<Scalar>("secondary.limit_avoidance_gain", limit_avoidance_gain);
  }
  /// True when any objective is on (the caller's rates aside).
  bool objective() const { return posture_gain > 0 || limit_avoidance_gain > 0; }
};

/// (J1k J1k^T + lambda^2 I)^-1 of both arms at one evaluation: factored once, shared by the
/// feedforward, the projector and the law's task-weighted inverse.
template <typename Scalar>
struct ArmInverses {
  using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
  std::array<Matrix6, 2> inverse{{Matrix6::Identity(), Matrix6::Identity()}};  ///< per arm [-]

  /// (J J^T + lambda2 I)^-1 of arm k's J (6 x na), from a Cholesky factor (SPD for lambda > 0),
  /// or from an LDLT when lambda = 0 and J loses rank.
  template <typename J>
  void factor(int k, const Eigen::MatrixBase<J>& jac, Scalar lambda2) {
    Matrix6 A;
    A.noalias() = jac.lazyProduct(jac.transpose());  // coefficient-based: Eigen's GEMM costs more
    A.diagonal().array() += lambda2;
    Matrix6 L;
    Eigen::Matrix<Scalar, 6, 1> inv_diag;
    if (cholesky_factor<6, Scalar>(A, L, inv_diag)) {
      inverse[k].setIdentity();
      cholesky_solve_in_place<6, Scalar>(L, inv_diag, inverse[k]);
    } else {
      Eigen::LDLT<Matrix6> f;
      ldlt_factor<Scalar, 6>(A, f);
      ldlt_solve<Scalar, 6, 6>(f, Matrix6::Identity(), inverse[k]);
    }
  }

  /// x <- (J1k J1k^T + lambda^2 I)^-1 x: a product has no chain of dependent operations, as a
  /// substitution has, and up to 16 solves an evaluation share the inverse.
  template <typename Rhs>
  void solve(int k, Eigen::MatrixBase<Rhs>& x) const {
    const typename Rhs::PlainObject y = inverse[k].lazyProduct(x.derived());
    x.derived() = y;
  }
};

/// The secondary stage of both arms (NA joints each, Dynamic allowed): the posture target and
/// its weights, and the workspace of u.
/// The default posture objective over joints with limits [lower, upper]: each joint's target
/// mid-range (0 for a continuous joint), weighted (pi / range)^2 so that a short-range joint does
/// not take up the null-space motion and run into its limits; a continuous joint counts as a
/// range of 2 pi. `posture` and `weight` are resized to the joints' count.
template <typename Limits, typename Vector>
void default_posture(const Limits& lower, const Limits& upper, Vector& posture, Vector& weight) {
  using Scalar = typename Vector::Scalar;
  constexpr double kPi = 3.14159265358979323846;
  const Eigen::Index n = lower.size();
  posture.resize(n);
  weight.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const bool bounded = std::isfinite(double(lower[i])) && std::isfinite(double(upper[i]));
    posture[i] = bounded ? Scalar(0.5) * (lower[i] + upper[i]) : Scalar(0);
    const Scalar range = bounded ? upper[i] - lower[i] : Scalar(2 * kPi);
    weight[i] = range > Scalar(0) ? Scalar(kPi * kPi) / (range * range) : Scalar(0);
  }
}

template <int NA, typename Scalar>
class SecondaryStage {
 public:
  static constexpr int kJoints = (NA == Eigen::Dynamic) ? Eigen::Dynamic : 2 * NA;
  using JointVector = Eigen::Matrix<Scalar, kJoints, 1>;
  using ArmJacobian = Eigen::Matrix<Scalar, 6, NA>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;

  SecondaryStage() = default;
  /// Limits of both arms (left first) [rad] or [m]; `continuous` lists the continuous joints.
  SecondaryStage(const SecondaryParams& params, int na1, int na2, const JointVector& lower,
                 const JointVector& upper, std::vector<int> continuous)
      : params_(params), na_{na1, na2}, lower_(lower), upper_(upper) {
    default_posture(lower, upper, posture_, posture_weight_);
    z_.setZero(na1 + na2);
    continuous_.setZero(na1 + na2);
    for (int i : continuous) continuous_[i] = Scalar(1);
    any_continuous_ = !continuous.empty();
  }

  /// True when u needs the per-arm inverses (feedforward or an objective this period).
  bool needs_inverses(bool user_rates) const {
    return params_.feedforward || params_.objective() || user_rates;
  }
  /// The posture target q* (both arms, left first) [rad] or [m].
  void set_posture(const JointVector& q) { posture_ = q; }
  const JointVector& posture() const { return posture_; }  ///< q* [rad] or [m]

  /// u at IK state theta: the objectives (and `user`, may be null) projected through each arm's
  /// null space (I - Jw+ Jw), plus Jw+ (a_k - J1k fixed_k) with the feedforward, plus `fixed`
  /// itself. Jw: the arm Jacobians with the saturated joints' columns zeroed (`free` 0 there; the
  /// plain J1k when nothing is saturated), `fixed`: their rates (0 elsewhere). `inv` must hold
  /// Jw's inverses when needs_inverses().
  template <typename JA>
  void compute(const JointVector& theta, const std::array<const JA*, 2>& J,
               const std::array<const JA*, 2>& Jw, const std::array<Vector6, 2>& a,
               const JointVector* user, const JointVector* free, const JointVector* fixed,
               const ArmInverses<Scalar>& inv, JointVector& u) {
    if (fixed) {
      u = *fixed;
    } else {
      u.setZero();
    }
    if (params_.objective() || user) {
      // N's own null space holds hand motions (docs/method.md §4), so unprojected the objectives
      // would move the hands.
      z_.setZero();
      if (params_.posture_gain > 0) {
        // A continuous joint goes to the nearest turn of its target, not back through every turn.
        offset(theta, posture_, z_);
        z_ = Scalar(params_.posture_gain) * posture_weight_.cwiseProduct(z_);
      }
      if (params_.limit_avoidance_gain > 0) {
        for (Eigen::Index i = 0; i < z_.size(); ++i) {
          const Scalar range = upper_[i] - lower_[i];
          if (std::isfinite(double(range)) && range > Scalar(0)) {
            const Scalar mid = Scalar(0.5) * (upper_[i] + lower_[i]);
            // -grad of H = sum ((q - mid) / range)^2
            z_[i] -= Scalar(params_.limit_avoidance_gain) * Scalar(2) * (theta[i] - mid) /
                     (range * range);
          }
        }
      }
      if (user) z_ += *user;
      if (free) z_ = z_.cwiseProduct(*free);
      for (int k = 0; k < 2; ++k) {
        auto zk = arm(z_, k);
        Vector6 r;
        r.noalias() = *Jw[k] * zk;
        inv.solve(k, r);
        zk.noalias() -= Jw[k]->transpose() * r;
      }
      u += z_;
    }
    if (params_.feedforward) {
      // Per-arm reference feedforward blkdiag(J11+, J12+)(Yr' - J2 thb') (damped), less the
      // motion the saturated joints make.
      for (int k = 0; k < 2; ++k) {
        Vector6 r = a[k];
        if (fixed) r.noalias() -= *J[k] * arm(*fixed, k);
        inv.solve(k, r);
        arm(u, k).noalias() += Jw[k]->transpose() * r;
      }
    }
  }

  /// v = target - theta, a continuous joint toward the nearest turn of its target (the retreat out
  /// of a limit trap, recovery.hpp) [rad] or [m].
  void offset(const JointVector& theta, const JointVector& target, JointVector& v) const {
    v = target - theta;
    if (!any_continuous_) return;
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (continuous_[i] != Scalar(0)) v[i] = wrap_angle(v[i]);
    }
  }

  /// Arm k's part of a joint vector (compile-time sized when NA is).
  template <typename Vec>
  auto arm(Vec& v, int k) const {
    if constexpr (NA == Eigen::Dynamic) {
      return v.segment(k == 0 ? 0 : na_[0], na_[k]);
    } else {
      return v.template segment<NA>(k == 0 ? 0 : NA);
    }
  }

 private:
  SecondaryParams params_;
  std::array<int, 2> na_{{0, 0}};
  JointVector lower_, upper_, posture_, posture_weight_, z_;
  // 1 for a continuous joint, 0 otherwise (in the object, so that a copy of a fixed-size solver
  // allocates nothing).
  JointVector continuous_;
  bool any_continuous_ = false;
};

}  // namespace eacik
