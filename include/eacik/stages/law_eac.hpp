// The EAC-IK law (eq. 24): the 3-row reduced system N thd = k V + W of the competing error
// norms, solved with a right inverse of N.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <limits>

#include "eacik/eac.hpp"
#include "eacik/errors.hpp"
#include "eacik/stages/law.hpp"

namespace eacik {

/// Right inverse of N in the EAC-IK law (eq. 24).
enum class ReducedInverse {
  MinimumNorm,   ///< N+ = N^T (N N^T)^-1, the paper's: least joint speed
  TaskWeighted,  ///< P N^T (N P N^T)^-1, P = blkdiag(J1k+ M^-1 J1k+^T): each hand moves along its
                 ///< error direction (an extension, docs/solver.md)
};

/// Parameters of the EAC-IK law.
struct EacParams {
  ReducedInverse inverse = ReducedInverse::TaskWeighted;  ///< the paper's: MinimumNorm
  double singular_threshold = 1e-2;  ///< sigma_0 on sigma_min(N) for damping [-]
  double max_damping = 1e-2;         ///< mu_max of the 3x3 solve (N N^T + mu^2 I) [-]
  /// Diagnostics report the exact sigma_min(N)^2 every period (false: only where it is below the
  /// certified bound, max(sigma_0, integration.substep_singular), else that bound squared) [-]
  bool exact_min_eigenvalue = false;

  /// Throws ParameterError naming the first bad field.
  template <typename Scalar = double>
  void validate() const {
    detail::require_enum("eac.inverse", inverse, 2, "ReducedInverse");
    detail::require_positive<Scalar>("eac.singular_threshold", singular_threshold);
    detail::require_non_negative<Scalar>("eac.max_damping", max_damping);
  }
};

/// EAC-IK: the error-adaptive competition on a 3-row reduced system (eqs. 17-24).
struct EacLaw {
  static constexpr const char* kName = "eac";  ///< short name
  static constexpr int kGroups = 1;            ///< one task couples both arms (eps3)
  static constexpr int kTaskRows = 3;          ///< rows of the reduced system
  static constexpr bool kRankSignals = true;   ///< sub-steps near rank loss of N and in stalls

  template <int NA, typename Scalar>
  class Impl {
   public:
    using Terms = LawTerms<NA, Scalar>;
    using JointVector = typename Terms::JointVector;
    using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
    using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
    using Vector6 = Eigen::Matrix<Scalar, 6, 1>;

    /// Throws ParameterError on bad `params.eac`.
    template <typename Params>
    Impl(const Params& params, int na1, int na2) : p_(params.eac) {
      p_.template validate<Scalar>();
      // The reported evaluation's eigenvalue is certified above sigma_0 (the damping's threshold)
      // and, where the near-rank-loss sub-steps may apply, above their threshold too: a matrix
      // certified above both needs neither the value nor a decision on it.
      certify_ = Scalar(p_.singular_threshold);
      const double singular = params.integration.substep_singular;
      if (params.integration.max_substeps > params.integration.substeps &&
          Scalar(singular) > certify_) {
        certify_ = Scalar(singular);
        // The sub-step test reads sqrt(certify_^2) in double: rounded up until that is not below
        // substep_singular (a float's square can round down).
        using std::nextafter;
        while (std::sqrt(double(certify_ * certify_)) < singular) {
          certify_ = nextafter(certify_, std::numeric_limits<Scalar>::infinity());
        }
      }
      N_.setZero(3, na1 + na2);
      Nw_.setZero(3, na1 + na2);
      B_.setZero(na1 + na2, 3);
    }
    /// The per-arm inverses: the task-weighted inverse uses them.
    bool needs_inverses() const { return p_.inverse == ReducedInverse::TaskWeighted; }

    /// rate = u + B (N B + mu^2 I)^-1 (k V + W - N u), B = N^T or P N^T (eq. 24).
    void solve(const Terms& t, const JointVector& u, JointVector& rate, LawReport<Scalar>& r) {
      const TaskState<Scalar>& s = *t.task;
      const Scalar mp = s.position_weight, ma = s.orientation_weight;
      const Matrix3 C = cost_gradient<Scalar>(s.lambda, s.eps, s.gamma);       // eq. (17)
      const Vector6 n1 = normalized_gradient<Scalar>(s.e1, s.eps[0], mp, ma);  // eq. (18)
      const Vector6 n2 = normalized_gradient<Scalar>(s.e2, s.eps[1], mp, ma);
      const Vector6 n12 = normalized_gradient<Scalar>(s.e12, s.eps[2], mp, ma);
      reduced_system<Scalar>(C, n1, n2, n12, *t.jacobian[0], *t.jacobian[1], (*t.motion)[0],
                             (*t.motion)[1], N_, W_);  // eq. (23)
      // The inverse sees only the joints in the solve.
      const auto& N = N_;
      const Eigen::Matrix<Scalar, 3, Terms::kJoints>* Nw = &N_;
      if (t.free) {
        Nw_ = N_ * t.free->asDiagonal();
        Nw = &Nw_;
      }
      const Scalar sigma_0 = Scalar(p_.singular_threshold), mu_max = Scalar(p_.max_damping);
      ReducedSolve<Scalar> solve;
      // Exact only where asked; the reported evaluation certifies against certify_, the others
      // (not reported) against sigma_0.
      const bool exact = t.diagnose && p_.exact_min_eigenvalue;
      const Scalar certify = t.diagnose ? certify_ : sigma_0;
      task_rate_ = t.gain * s.cost + W_;
      Vector3 rhs = task_rate_;
      rhs.noalias() -= N * u;
      if (p_.inverse == ReducedInverse::TaskWeighted) {
        // B = P N^T, P = blkdiag(J1k+ M^-1 J1k+^T), J1k+ = J1k^T (J1k J1k^T + l^2 I)^-1: the hands
        // move along M^-1 N_E^T C^T x, in the span of [E1; 0], [0; E2] and [E12; -E12].
        for (int k = 0; k < 2; ++k) {
          const auto& J1 = *t.free_jacobian[k];
          Eigen::Matrix<Scalar, 6, 3> T;
          T.noalias() = J1 * rows(Nw->transpose(), t, k);
          t.inverses->solve(k, T);
          T.template topRows<3>() /= mp;
          T.template bottomRows<3>() /= ma;
          t.inverses->solve(k, T);
          rows(B_, t, k).noalias() = J1.transpose() * T;
        }
        A_.noalias() = N.lazyProduct(B_);
        A_ = (Scalar(0.5) * (A_ + A_.transpose())).eval();  // N P N^T, symmetric up to rounding
        solve = reduced_damping<Scalar>(A_, sigma_0, mu_max, exact, certify);
        A_.diagonal().array() += solve.damping;
        const Vector3 x = solve_symmetric3<Scalar>(A_, rhs);
        rate = u;
        rate.noalias() += B_ * x;
        weighted_ = true;
      } else {
        A_ = gram3(*Nw);
        solve = reduced_damping<Scalar>(A_, sigma_0, mu_max, exact, certify);
        A_.diagonal().array() += solve.damping;
        const Vector3 x = solve_symmetric3<Scalar>(A_, rhs);
        rate = u;
        rate.noalias() += Nw->transpose() * x;
        weighted_ = false;
        last_nw_ = Nw;
      }
      r.min_eigenvalue = solve.min_singular;
      r.damping = solve.damping;
      r.damped = solve.damping > Scalar(0);
    }

    /// The part of the last solve's rate that scales with the task rate k V + W.
    void task_part(const Terms& /*t*/, JointVector& task) const {
      const Vector3 x = solve_symmetric3<Scalar>(A_, task_rate_);
      if (weighted_) {
        task.noalias() = B_ * x;
      } else {
        task.noalias() = last_nw_->transpose() * x;
      }
    }

   private:
    template <typename Mat>
    static auto rows(Mat&& m, const Terms& t, int k) {
      if constexpr (NA == Eigen::Dynamic) {
        return m.middleRows(k == 0 ? 0 : t.na[0], t.na[k]);
      } else {
        return m.template middleRows<NA>(k == 0 ? 0 : NA);
      }
    }

    EacParams p_;
    Scalar certify_ = 0;  // the reported evaluation's certified bound on sigma_min(N) [-]
    Eigen::Matrix<Scalar, 3, Terms::kJoints> N_, Nw_;
    Eigen::Matrix<Scalar, Terms::kJoints, 3> B_;  // P N^T of the task-weighted right inverse
    Vector3 W_ = Vector3::Zero(), task_rate_ = Vector3::Zero();
    Matrix3 A_ = Matrix3::Identity();  // the damped matrix of the last solve
    bool weighted_ = false;
    const Eigen::Matrix<Scalar, 3, Terms::kJoints>* last_nw_ = nullptr;
  };
};

}  // namespace eacik
