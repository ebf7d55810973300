// The damped least-squares solve of the baselines' task J1k thd_k = rhs_k, for both arms: per arm
// (6 x na blocks: the torso is given, so the stacked system is block diagonal) or as the one
// 12-row stacked system of the paper's baselines.
#pragma once

#include <Eigen/Core>

#include <algorithm>

#include "eacik/decompositions.hpp"
#include "eacik/stages/law.hpp"

namespace eacik {

/// rate = u + blkdiag(Jw)^T (Jw Jw^T + mu^2 I)^-1 (rhs - J u), J = blkdiag(J11, J12) with Jw its
/// free columns; the damping mu^2 comes from a callable damping(A, arm), arm 0 or 1 per block, -1
/// for the stacked matrix, which may also set the report's smallest eigenvalue.
template <int NA, typename Scalar>
class ArmLeastSquares {
 public:
  using Terms = LawTerms<NA, Scalar>;
  using JointVector = typename Terms::JointVector;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  using Vector12 = Eigen::Matrix<Scalar, 12, 1>;
  using Matrix6 = Eigen::Matrix<Scalar, 6, 6>;
  using Matrix12 = Eigen::Matrix<Scalar, 12, 12>;

  /// Both arms' joints n, solved per arm (block_diagonal) or stacked.
  ArmLeastSquares(int n, bool block_diagonal) : block_(block_diagonal) {
    for (Eigen::LDLT<Matrix6>& f : arm_) ldlt_factor<Scalar, 6>(Matrix6::Identity(), f);
    if (!block_) {
      S_.setZero(12, n);
      ldlt_factor<Scalar, 12>(Matrix12::Identity(), ldlt_);
    }
  }

  /// The solve with the task rates rhs = [rhs_1; rhs_2]; returns the largest mu^2 added.
  template <typename Damping>
  Scalar solve(const Terms& t, const Vector12& rhs, const JointVector& u, Damping&& damping,
               JointVector& rate) {
    rhs_ = rhs;
    Scalar mu2 = 0;
    // With joints held (t.free), the arms are solved apart in any case: the same solution, and
    // the limit-aware solve's passes then do not depend on the stacked option's rounding.
    last_block_ = block_ || t.free != nullptr;
    if (last_block_) {
      rate = u;
      for (int k = 0; k < 2; ++k) {
        const auto& Jw = *t.free_jacobian[k];
        Matrix6 A;
        A.noalias() = Jw * Jw.transpose();
        const Scalar m2 = damping(A, k);
        A.diagonal().array() += m2;
        mu2 = std::max(mu2, m2);
        Vector6 rk = rhs.template segment<6>(6 * k);
        rk.noalias() -= *t.jacobian[k] * t.arm(u, k);
        ldlt_factor<Scalar, 6>(A, arm_[k]);
        t.arm(rate, k).noalias() += Jw.transpose() * ldlt_solved<Scalar, 6, 1>(arm_[k], rk);
      }
    } else {
      S_.setZero();
      S_.block(0, 0, 6, t.na[0]) = *t.free_jacobian[0];
      S_.block(6, t.na[0], 6, t.na[1]) = *t.free_jacobian[1];
      Matrix12 A;
      A.noalias() = S_ * S_.transpose();
      mu2 = damping(A, -1);
      A.diagonal().array() += mu2;
      Vector12 r = rhs;
      r.noalias() -= S_ * u;
      ldlt_factor<Scalar, 12>(A, ldlt_);
      rate = u;
      rate.noalias() += S_.transpose() * ldlt_solved<Scalar, 12, 1>(ldlt_, r);
    }
    return mu2;
  }

  /// The part of the last solve's rate that scales with the task rates rhs.
  void task_part(const Terms& t, JointVector& task) const {
    if (last_block_) {
      for (int k = 0; k < 2; ++k) {
        t.arm(task, k).noalias() =
            t.free_jacobian[k]->transpose() *
            ldlt_solved<Scalar, 6, 1>(arm_[k], rhs_.template segment<6>(6 * k));
      }
    } else {
      task.noalias() = S_.transpose() * ldlt_solved<Scalar, 12, 1>(ldlt_, rhs_);
    }
  }

 private:
  bool block_;
  bool last_block_ = false;                  // the last solve was per arm
  std::array<Eigen::LDLT<Matrix6>, 2> arm_;  // the last solve's factors of damped Jw Jw^T
  Vector12 rhs_ = Vector12::Zero();
  // The 12-row stacked system (it is costly to hold: only where it is asked for).
  Eigen::Matrix<Scalar, 12, Terms::kJoints> S_;
  Eigen::LDLT<Matrix12> ldlt_;
};

/// What the per-arm laws (ZNN, DLS) share: the least-squares solve and its task part; they need no
/// per-arm inverse of the secondary stage.
template <int NA, typename Scalar>
class ArmLaw {
 public:
  using Terms = LawTerms<NA, Scalar>;
  using JointVector = typename Terms::JointVector;
  /// Both arms' joints n, solved per arm (block_diagonal) or stacked.
  ArmLaw(int n, bool block_diagonal) : ls_(n, block_diagonal) {}
  bool needs_inverses() const { return false; }  ///< no per-arm inverse of its own
  /// The part of the last solve's rate that scales with the task rates.
  void task_part(const Terms& t, JointVector& task) const { ls_.task_part(t, task); }

 protected:
  ArmLeastSquares<NA, Scalar> ls_;
};

}  // namespace eacik
