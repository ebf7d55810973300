// The ZNN baseline: a zeroing neural network on each hand's 6-D pose error, E_k' = -k Phi(E_k),
// solved as J1k thd_k = a_k + k Phi(E_k) (docs/method.md §5; not the inequality-constrained ZNN of
// the paper's ref. [31]).
#pragma once

#include <Eigen/Core>

#include <cmath>

#include "eacik/errors.hpp"
#include "eacik/stages/arm_solve.hpp"
#include "eacik/stages/law.hpp"

namespace eacik {

/// ZNN activation function Phi applied to each error coefficient.
enum class Activation {
  Linear,        ///< Phi(e) = e
  PowerSigmoid,  ///< Zhang's power-sigmoid: e^p for |e| >= 1, a scaled sigmoid inside
};

/// Parameters of the ZNN law.
struct ZnnParams {
  Activation activation = Activation::Linear;  ///< Phi
  double power_sigmoid_exponent = 3.0;  ///< p of the power-sigmoid (in [1, 15]; 3 in ZNN use) [-]
  double power_sigmoid_slope = 4.0;     ///< xi of the power-sigmoid (> 0) [-]
  bool block_diagonal = true;  ///< solve the two 6 x na blocks apart (the paper's: stacked 12 rows)

  /// Throws ParameterError naming the first bad field.
  template <typename Scalar = double>
  void validate() const {
    detail::require_enum("znn.activation", activation, 2, "Activation");
    // e^p must stay finite for any error a robot can have: 1e20 ^ 15 does.
    if (!(power_sigmoid_exponent >= 1.0 && power_sigmoid_exponent <= 15.0)) {
      detail::fail_parameter("znn.power_sigmoid_exponent", power_sigmoid_exponent,
                             "must be in [1, 15]");
    }
    detail::require_positive<Scalar>("znn.power_sigmoid_slope", power_sigmoid_slope);
  }

  /// Phi(e).
  template <typename Scalar>
  Scalar activate(Scalar e) const {
    if (activation == Activation::Linear) return e;
    using std::abs;
    using std::pow;
    const Scalar p = Scalar(power_sigmoid_exponent);
    if (abs(e) >= Scalar(1)) return (e < 0 ? Scalar(-1) : Scalar(1)) * pow(abs(e), p);
    // (1 + e^-x) / (1 - e^-x) (1 - e^-xe) / (1 + e^-xe), as tanh(x e / 2) / tanh(x / 2): the
    // exponential form is 0 / 0 for a small slope x and inf / inf for a large one.
    using std::tanh;
    const Scalar x = Scalar(power_sigmoid_slope);
    return tanh(Scalar(0.5) * x * e) / tanh(Scalar(0.5) * x);
  }
};

/// The ZNN law on both hands' errors (undamped).
struct ZnnLaw {
  static constexpr const char* kName = "znn";  ///< short name
  static constexpr int kGroups = 2;            ///< the arms' tasks are apart (torso given)
  static constexpr int kTaskRows = 6;          ///< rows of one arm's task
  static constexpr bool kRankSignals = false;  ///< no rank-loss sub-steps

  template <int NA, typename Scalar>
  class Impl : public ArmLaw<NA, Scalar> {
   public:
    using Terms = LawTerms<NA, Scalar>;
    using JointVector = typename Terms::JointVector;

    /// Throws ParameterError on bad `params.znn`.
    template <typename Params>
    Impl(const Params& params, int na1, int na2)
        : ArmLaw<NA, Scalar>(na1 + na2, params.znn.block_diagonal), p_(params.znn) {
      p_.template validate<Scalar>();
    }

    /// J1k thd_k = a_k + k Phi(E_k) per arm, thd = u + its least-squares correction.
    void solve(const Terms& t, const JointVector& u, JointVector& rate, LawReport<Scalar>& r) {
      Eigen::Matrix<Scalar, 12, 1> rhs;
      for (int i = 0; i < 6; ++i) {
        rhs[i] = (*t.motion)[0][i] + t.gain * p_.activate(t.task->e1[i]);
        rhs[6 + i] = (*t.motion)[1][i] + t.gain * p_.activate(t.task->e2[i]);
      }
      this->ls_.solve(
          t, rhs, u, [](const auto&, int) { return Scalar(0); }, rate);
      r.damping = 0;
      r.damped = false;
    }

   private:
    ZnnParams p_;
  };
};

}  // namespace eacik
