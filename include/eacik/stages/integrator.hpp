// Stage 5, the integration of the IK joint positions over one control period: the sub-steps,
// explicit Euler and the paper's Adams-Bashforth-Moulton PECE, each over an `evaluate` callable
// that returns the law's (limited) rate at a joint state.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "eacik/errors.hpp"
#include "eacik/stages/limits.hpp"
#include "eacik/types.hpp"

namespace eacik {

/// How the IK joint positions are integrated over one control period.
enum class Integrator {
  Euler,                  ///< explicit Euler: one kinematics pass per (sub-)step
  AdamsBashforthMoulton,  ///< PECE: Adams-Bashforth 5 predictor, Adams-Moulton 5 corrector (2
                          ///< passes)
};

/// The integration scheme and its sub-steps.
struct IntegrationParams {
  Integrator scheme = Integrator::Euler;  ///< the paper's: AdamsBashforthMoulton
  int substeps = 1;       ///< integration sub-steps per period, each with fresh kinematics [-]
  int max_substeps = 10;  ///< > substeps: adaptive, this many in large transients or rank loss
  double substep_error = 1e-2;  ///< adaptive sub-steps when max eps exceeds this (inf: never) [w]
  double substep_singular = 0.15;      ///< ... or when sigma_min(N) is below this (EAC-IK only) [-]
  double substep_singular_step = 0.5;  ///< ... and its correction would move a hand by more
                                       ///< than this fraction of max eps in one period [-]
  double substep_stall_error = 1e-5;   ///< ... or when max eps is below this (and above the floor)
                                       ///< and the last period did not reduce it by half the law's
                                       ///< decay; then until it leaves that band (0 = off) [w]
  double substep_singular_floor = 1e-6;  ///< ... and max eps is above this (1 um: no sub-steps
                                         ///< are spent on errors below any robot's precision) [w]
  bool matched_decay = true;  ///< Euler: gain (1 - e^(-k h))/h for a step of h [s], so that one
                              ///< step decays errors by e^(-k h) as V' = -kV (eq. 24) does
                              ///< (Adams-Bashforth-Moulton steps do already; not applied there)

  /// Largest gain * dt / substeps at which the integrator is stable on V' = -k V (eq. 24) without
  /// matched_decay: explicit Euler 2, Adams-Bashforth-Moulton 5 PECE 0.947
  /// (bench/abm_stability.py).
  static constexpr double kEulerStability = 2.0, kAbmStability = 0.947;

  /// Throws ParameterError naming the first bad field; gain [1/s] and dt [s] are the task's and
  /// the period's.
  template <typename Scalar = double>
  void validate(double gain, double dt) const {
    detail::require_enum("integration.scheme", scheme, 2, "Integrator");
    if (substeps < 1 || substeps > 1000) {
      detail::fail_parameter("integration.substeps", substeps, "must be in [1, 1000]");
    }
    if (max_substeps < substeps || max_substeps > 1000) {
      detail::fail_parameter("integration.max_substeps", max_substeps,
                             "must be in [substeps, 1000]");
    }
    // Beyond the integrator's stability bound the errors grow instead of decaying. matched_decay
    // keeps every Euler step at a decay of e^(-k h), whatever k h is.
    if (!(matched_decay && scheme == Integrator::Euler)) {
      const double kh = gain * dt / substeps;
      const bool abm = scheme == Integrator::AdamsBashforthMoulton;
      const double bound = abm ? kAbmStability : kEulerStability;
      if (!(kh < bound)) {
        std::ostringstream why = detail::message_stream(4);
        why << "with dt = " << dt << " and integration.substeps = " << substeps
            << ", gain * dt / substeps = " << kh << " is beyond the stability bound " << bound
            << " of " << (abm ? "Adams-Bashforth-Moulton" : "Euler")
            << ": lower the gain or dt, add substeps, or use Euler with matched_decay";
        detail::fail_parameter("task.gain", gain, why.str());
      }
    }
    if (scheme == Integrator::AdamsBashforthMoulton && max_substeps != substeps) {
      detail::fail_parameter(
          "integration.max_substeps", max_substeps,
          "must equal substeps with AdamsBashforthMoulton (a multistep method needs a fixed step)");
    }
    // Resolution: the errors' decay in one (sub-)step, about k h, must exceed Scalar's rounding
    // by far. Else the joints stall at an error of about eps |theta| / (2 k h), or freeze, with
    // every period reported Ok. 1000 rounding units leave double any real loop (k dt /
    // max_substeps >= 2.2e-13); float needs k dt / max_substeps >= 1.2e-4.
    const double resolution = 1e3 * double(std::numeric_limits<Scalar>::epsilon());
    if (const double kh = gain * dt / max_substeps; !(kh >= resolution)) {
      std::ostringstream why = detail::message_stream(4);
      why << "with gain = " << gain << " and integration.max_substeps = " << max_substeps
          << ", gain * dt / max_substeps = " << kh << " is below " << resolution
          << " (1000 rounding units of the solver's scalar type): each step's decay of the "
             "errors would be lost to rounding; use a longer dt or fewer max_substeps";
      detail::fail_parameter("dt", dt, why.str());
    }
    detail::require_threshold<Scalar>("integration.substep_error", substep_error);
    detail::require_non_negative<Scalar>("integration.substep_singular", substep_singular);
    detail::require_non_negative<Scalar>("integration.substep_singular_step",
                                         substep_singular_step);
    detail::require_non_negative<Scalar>("integration.substep_singular_floor",
                                         substep_singular_floor);
    detail::require_non_negative<Scalar>("integration.substep_stall_error", substep_stall_error);
  }

  /// The law's gain for a step of h [s]: k, or (1 - e^(-k h)) / h with matched_decay on Euler.
  template <typename Scalar>
  Scalar law_gain(Scalar k, Scalar h) const {
    using std::exp;
    return matched_decay && scheme == Integrator::Euler ? (Scalar(1) - exp(-k * h)) / h : k;
  }
};

/// What the first evaluation of a period tells the choice of sub-steps.
template <typename Scalar>
struct SubstepSignals {
  Scalar max_error = 0;             ///< max eps at the period's start [w]
  bool near_rank_loss = false;      ///< the law's correction near rank loss overshoots (EAC-IK)
  bool references_at_rest = false;  ///< every hand's asked motion in one period < max eps
  bool rank_signals = false;        ///< the law reports rank loss and stalls (EAC-IK)
};

/// Chooses each period's sub-steps: the fixed count, or max_substeps in large transients, near
/// rank loss and in stalls (docs/solver.md). Holds the stall state across periods.
template <typename Scalar>
class SubstepChoice {
 public:
  SubstepChoice() = default;
  /// gain [1/s], dt [s].
  SubstepChoice(const IntegrationParams& p, Scalar gain, Scalar dt) : p_(p) {
    using std::exp;
    stall_ratio_ = Scalar(1) - Scalar(0.5) * (Scalar(1) - exp(-gain * dt));
  }
  /// Forgets the stall state (after a stop or a reset).
  void restart() {
    stalled_ = false;
    eps_prev_ = 0;
  }
  /// Forgets the last period's error (after a stop: the next period has none to compare with).
  void forget_last() { eps_prev_ = 0; }
  /// The sub-steps of this period.
  int choose(const SubstepSignals<Scalar>& s) {
    const int m = p_.substeps;
    const bool adaptive = p_.max_substeps > m;
    // A stall: near convergence a single Euler step can balance the law's decrease with its own
    // second-order error, so small errors that the last period did not reduce by half the law's
    // decay are sub-stepped, and kept so until they leave the band: one step back would undo
    // what the sub-steps gained. Only with the references at rest relative to the error: where
    // they move further in one period than the error is large, a small error that does not fall
    // is steady tracking, which sub-steps hardly lower.
    const bool in_band = s.rank_signals && adaptive &&
                         s.max_error > Scalar(p_.substep_singular_floor) &&
                         s.max_error < Scalar(p_.substep_stall_error) && s.references_at_rest;
    stalled_ =
        in_band && (stalled_ || (eps_prev_ > Scalar(0) && s.max_error > stall_ratio_ * eps_prev_));
    eps_prev_ = s.max_error;
    if (adaptive && (s.max_error > Scalar(p_.substep_error) || s.near_rank_loss || stalled_)) {
      return p_.max_substeps;
    }
    return m;
  }
  /// True when near-rank-loss sub-steps may apply at this max eps and sigma_min (EAC-IK).
  bool rank_check(Scalar max_error, double min_eigenvalue) const {
    return p_.max_substeps > p_.substeps && max_error > Scalar(p_.substep_singular_floor) &&
           std::sqrt(min_eigenvalue) < p_.substep_singular;
  }

 private:
  IntegrationParams p_;
  Scalar stall_ratio_ = 1;  // the fraction of max eps a stalled period keeps [-]
  bool stalled_ = false;    // in a stall since an earlier period
  Scalar eps_prev_ = 0;     // max eps at the start of the previous period (0: none) [w]
};

/// Explicit Euler: theta += h f(theta).
template <int NJ, typename Scalar>
class EulerStep {
 public:
  using JointVector = Eigen::Matrix<Scalar, NJ, 1>;
  explicit EulerStep(int n) { start_.setZero(n); }
  void restart() {}  ///< a one-step method has no history
  /// One step of h [s] from theta at time offset tau [s]; `rate` holds f(theta) evaluated.
  template <typename Evaluate>
  void advance(JointVector& theta, Scalar /*tau*/, Scalar h, const JointVector& rate,
               Evaluate& /*evaluate*/, const JointLimits<NJ, Scalar>& limits, StepFlags& /*f*/) {
    limits.step(theta, h, rate, start_);
  }

 private:
  JointVector start_;
};

/// The paper's Adams-Bashforth-Moulton PECE, orders up to 5 (lower while the history fills):
/// Adams-Bashforth predictor, a fresh evaluation, Adams-Moulton corrector.
template <int NJ, typename Scalar>
class PeceStep {
 public:
  using JointVector = Eigen::Matrix<Scalar, NJ, 1>;
  static constexpr int kOrder = 5;
  static constexpr int kDen[kOrder] = {1, 2, 12, 24, 720};  ///< coefficient denominators

  explicit PeceStep(int n) {
    for (auto& f : history_) f.setZero(n);
    for (JointVector* v : {&predicted_, &corrected_, &rate_, &start_}) v->setZero(n);
  }
  /// Restarts the history: its slopes would be taken one period earlier than it assumes.
  void restart() { size_ = 0; }

  /// One step of h [s] from theta at time offset tau [s]; `rate` holds f(theta) evaluated;
  /// evaluate(theta, tau, rate) evaluates f at another state and time.
  template <typename Evaluate>
  void advance(JointVector& theta, Scalar tau, Scalar h, const JointVector& rate,
               Evaluate& evaluate, const JointLimits<NJ, Scalar>& limits, StepFlags& f) {
    // Shift the history and put f_n in front.
    for (int i = kOrder - 1; i > 0; --i) history_[i].swap(history_[i - 1]);
    history_[0] = rate;
    size_ = std::min(size_ + 1, kOrder);
    const int p = size_;
    predicted_ = theta;
    for (int j = 0; j < p; ++j) predicted_.noalias() += (h * ab(p - 1, j)) * history_[j];
    limits.clamp_position(predicted_);
    evaluate(predicted_, tau + h, rate_);
    const int q = std::min(p + 1, kOrder);
    corrected_ = theta;
    corrected_.noalias() += (h * am(q - 1, 0)) * rate_;
    for (int j = 1; j < q; ++j) corrected_.noalias() += (h * am(q - 1, j)) * history_[j - 1];
    // The corrector combines limited rates with weights of both signs: keep the step itself
    // inside the speed limits (uniformly) and the result inside the position limits.
    rate_ = (corrected_ - theta) / h;
    limits.clamp_rate(theta, h, rate_, f);
    limits.step(theta, h, rate_, start_);
  }

  /// Adams-Bashforth coefficient j of order o + 1 (numerator over denominator, in Scalar).
  static Scalar ab(int o, int j) {
    static constexpr int kNum[kOrder][kOrder] = {{1, 0, 0, 0, 0},
                                                 {3, -1, 0, 0, 0},
                                                 {23, -16, 5, 0, 0},
                                                 {55, -59, 37, -9, 0},
                                                 {1901, -2774, 2616, -1274, 251}};
    return Scalar(kNum[o][j]) / Scalar(kDen[o]);
  }
  /// Adams-Moulton coefficient j of order o + 1.
  static Scalar am(int o, int j) {
    static constexpr int kNum[kOrder][kOrder] = {{1, 0, 0, 0, 0},
                                                 {1, 1, 0, 0, 0},
                                                 {5, 8, -1, 0, 0},
                                                 {9, 19, -5, 1, 0},
                                                 {251, 646, -264, 106, -19}};
    return Scalar(kNum[o][j]) / Scalar(kDen[o]);
  }

 private:
  std::array<JointVector, kOrder> history_;  // f_n, f_{n-1}, ...
  int size_ = 0;
  JointVector predicted_, corrected_, rate_, start_;
};

/// The integrator SolverParams::integration names, chosen at run time: Euler or PECE.
template <int NJ, typename Scalar>
class ConfiguredIntegrator {
 public:
  using JointVector = Eigen::Matrix<Scalar, NJ, 1>;
  ConfiguredIntegrator(const IntegrationParams& p, int n)
      : scheme_(p.scheme), euler_(n), pece_(n) {}
  void restart() { pece_.restart(); }  ///< forgets the multistep history
  /// One step of h [s]: see EulerStep::advance and PeceStep::advance.
  template <typename Evaluate>
  void advance(JointVector& theta, Scalar tau, Scalar h, const JointVector& rate,
               Evaluate& evaluate, const JointLimits<NJ, Scalar>& limits, StepFlags& f) {
    if (scheme_ == Integrator::Euler) {
      euler_.advance(theta, tau, h, rate, evaluate, limits, f);
    } else {
      pece_.advance(theta, tau, h, rate, evaluate, limits, f);
    }
  }

 private:
  Integrator scheme_;
  EulerStep<NJ, Scalar> euler_;
  PeceStep<NJ, Scalar> pece_;
};

/// The period's first evaluation into its diagnostics `d`: its flags (the integration's later
/// evaluations add theirs), the law's smallest eigenvalue [-] and damping mu^2 [-], the
/// limit-aware solve's report, and the m sub-steps chosen.
template <typename Scalar>
void report_first_evaluation(const StepFlags& first, Scalar min_eigenvalue, Scalar damping,
                             const SaturationReport<Scalar>& saturation, int m,
                             StepDiagnostics<Scalar>& d) {
  d.flags.velocity_limited = first.velocity_limited;
  d.flags.position_limited = first.position_limited;
  d.flags.task_scaled = first.task_scaled;
  d.flags.damped = first.damped;
  d.flags.numerical_failure = first.numerical_failure;
  d.min_eigenvalue = min_eigenvalue;
  d.damping = damping;
  d.saturated = saturation.saturated;
  d.task_scale = saturation.scale;
  d.substeps = m;
}

/// The period's integration from theta over m sub-steps of h [s]: `rate` holds the rate at theta
/// for the first, f(theta, tau, rate) evaluates it for the others (tau [s] into the period) and
/// within a multistep or PECE step; the evaluations' flags go to `flags`.
template <typename Integrator, typename Vector, typename Scalar, typename Evaluate, typename Limits>
void integrate_substeps(Integrator& integrator, Vector& theta, Vector& rate, Scalar h, int m,
                        Evaluate&& f, const Limits& limits, StepFlags& flags) {
  for (int s = 0; s < m; ++s) {
    const Scalar tau = Scalar(s) * h;
    if (s > 0) f(theta, tau, rate);
    integrator.advance(theta, tau, h, rate, f, limits, flags);
  }
}

}  // namespace eacik
