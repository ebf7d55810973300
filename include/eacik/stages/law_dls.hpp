// The damped-least-squares baseline: J1k thd_k = a_k + k E_k per arm, with a constant or a
// singular-value-adaptive damping.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "eacik/decompositions.hpp"
#include "eacik/eac.hpp"
#include "eacik/errors.hpp"
#include "eacik/stages/arm_solve.hpp"
#include "eacik/stages/law.hpp"

namespace eacik {

/// Damping of the damped-least-squares baseline.
enum class DampingMode {
  Constant,  ///< mu = damping
  Adaptive,  ///< mu^2 = damping^2 (1 - (sigma_min/singular_threshold)^2) below the threshold
};

/// Parameters of the DLS law.
struct DlsParams {
  DampingMode mode = DampingMode::Adaptive;  ///< damping
  double damping = 1e-2;                     ///< mu (constant) or mu_max (adaptive) [-]
  double singular_threshold = 5e-2;          ///< sigma_0 [m]
  bool block_diagonal = true;  ///< solve the two 6 x na blocks apart (the paper's: stacked 12 rows)

  /// Throws ParameterError naming the first bad field.
  template <typename Scalar = double>
  void validate() const {
    detail::require_enum("dls.mode", mode, 2, "DampingMode");
    detail::require_non_negative<Scalar>("dls.damping", damping);
    detail::require_positive<Scalar>("dls.singular_threshold", singular_threshold);
  }
};

/// The DLS law on both hands' errors.
struct DlsLaw {
  static constexpr const char* kName = "dls";  ///< short name
  static constexpr int kGroups = 2;            ///< the arms' tasks are apart (torso given)
  static constexpr int kTaskRows = 6;          ///< rows of one arm's task
  static constexpr bool kRankSignals = false;  ///< no rank-loss sub-steps

  template <int NA, typename Scalar>
  class Impl : public ArmLaw<NA, Scalar> {
   public:
    using Terms = LawTerms<NA, Scalar>;
    using JointVector = typename Terms::JointVector;

    /// Throws ParameterError on bad `params.dls`.
    template <typename Params>
    Impl(const Params& params, int na1, int na2)
        : ArmLaw<NA, Scalar>(na1 + na2, params.dls.block_diagonal), p_(params.dls) {
      p_.template validate<Scalar>();
      symmetric_eigen<Scalar, 12>(Eigen::Matrix<Scalar, 12, 12>::Identity(), Eigen::EigenvaluesOnly,
                                  eig_);
    }

    /// J1k thd_k = a_k + k E_k per arm, thd = u + its damped least-squares correction.
    void solve(const Terms& t, const JointVector& u, JointVector& rate, LawReport<Scalar>& r) {
      Eigen::Matrix<Scalar, 12, 1> rhs;
      rhs.template head<6>() = (*t.motion)[0] + t.gain * t.task->e1;
      rhs.template tail<6>() = (*t.motion)[1] + t.gain * t.task->e2;
      r.min_eigenvalue = 0;
      const auto damping = [&](const auto& A, int arm) {
        if (p_.mode == DampingMode::Constant) return Scalar(p_.damping * p_.damping);
        const Scalar mu = Scalar(p_.damping);
        using std::max;
        using std::sqrt;
        Scalar smin;
        if constexpr (std::decay_t<decltype(A)>::RowsAtCompileTime == 12) {
          symmetric_eigen<Scalar, 12>(A, Eigen::EigenvaluesOnly, eig_);
          smin = max(eig_.eigenvalues()[0], Scalar(0));
        } else {
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, 6, 6>> es;
          symmetric_eigen<Scalar, 6>(A, Eigen::EigenvaluesOnly, es);
          smin = max(es.eigenvalues()[0], Scalar(0));
        }
        r.min_eigenvalue = arm <= 0 ? smin : std::min(r.min_eigenvalue, smin);
        return adaptive_damping<Scalar>(sqrt(smin), Scalar(p_.singular_threshold), mu);
      };
      r.damping = this->ls_.solve(t, rhs, u, damping, rate);
      // A constant damping is part of the law itself: only the adaptive one says rank loss.
      r.damped = r.damping > Scalar(0) && p_.mode == DampingMode::Adaptive;
    }

   private:
    DlsParams p_;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, 12, 12>> eig_;
  };
};

}  // namespace eacik
