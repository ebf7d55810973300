// Solver parameters: defaults are the paper's (Section 4), validate() names any bad field.
#pragma once

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>

#include "eacik/errors.hpp"
#include "eacik/shaper.hpp"

namespace eacik {

/// How the IK joint positions are integrated over one control period.
enum class Integrator {
  Euler,                  ///< explicit Euler: one kinematics pass per (sub-)step
  AdamsBashforthMoulton,  ///< PECE: Adams-Bashforth 5 predictor, Adams-Moulton 5 corrector (2
                          ///< passes)
};

/// Right inverse of N in the EAC-IK law (eq. 24).
enum class ReducedInverse {
  MinimumNorm,   ///< N+ = N^T (N N^T)^-1, the paper's: least joint speed
  TaskWeighted,  ///< P N^T (N P N^T)^-1, P = blkdiag(J1k+ M^-1 J1k+^T): each hand moves along its
                 ///< error direction (an extension, docs/solver.md)
};

/// ZNN activation function Phi applied to the stacked error (method.md §8).
enum class Activation {
  Linear,        ///< Phi(e) = e
  PowerSigmoid,  ///< Zhang's power-sigmoid: e^p for |e| >= 1, a scaled sigmoid inside
};

/// Damping of the stacked damped-least-squares baseline.
enum class DampingMode {
  Constant,  ///< mu = dls_damping
  Adaptive,  ///< mu^2 = dls_damping^2 (1 - (sigma_min/dls_singular_threshold)^2) below the
             ///< threshold
};

/// Every tunable of the solvers. Units: metres, radians, seconds. The error weights make the
/// weighted norm eps = sqrt(mp |e_p|^2 + ma |e_o|^2) (eq. 7), whose unit is written [w] below.
struct SolverParams {
  double position_weight = 1.0;     ///< mp of M = diag(mp I3, ma I3) (eq. 8) [-]
  double orientation_weight = 0.5;  ///< ma of M (eq. 8) [-]
  double gamma = 100.0;             ///< competition intensity of the softmax (eq. 10) [1/w]
  double gain = 150.0;              ///< k of V' = -k V (eq. 24), also the ZNN/DLS gain [1/s]
  double shaper_damping = 2.0;      ///< xi of the command shaper (eq. 31) [-]
  double shaper_frequency = 30.0;   ///< omega of the command shaper (eq. 31) [rad/s]
  double dt = 1e-3;                 ///< control period [s]

  Integrator integrator = Integrator::AdamsBashforthMoulton;  ///< the paper's multistep method
  int substeps = 1;      ///< integration sub-steps per period, each with fresh kinematics [-]
  int max_substeps = 1;  ///< > substeps: adaptive, this many in large transients or rank loss
  double substep_error = 1e-2;  ///< adaptive sub-steps when max eps exceeds this (inf: never) [w]
  double substep_singular = 0.15;      ///< ... or when sigma_min(N) is below this (EAC-IK only) [-]
  double substep_singular_step = 0.5;  ///< ... and its correction would move a hand by more
                                       ///< than this fraction of max eps in one period [-]
  double substep_stall_error = 0.0;    ///< ... or when max eps is below this (and above the floor)
                                       ///< and the last period did not reduce it by half the law's
                                       ///< decay; then until it leaves that band (0 = off) [w]
  double substep_singular_floor = 1e-6;  ///< ... and max eps is above this (1 um: no sub-steps
                                         ///< are spent on errors below any robot's precision) [w]

  double reduced_singular_threshold = 1e-2;  ///< sigma_0 on sigma_min(N) for damping [-]
  double reduced_max_damping = 1e-2;         ///< mu_max of the 3x3 solve (N N^T + mu^2 I) [-]
  ReducedInverse reduced_inverse = ReducedInverse::MinimumNorm;  ///< right inverse of N (eq. 24)

  bool matched_decay = false;  ///< Euler: gain (1 - e^(-k h))/h for a step of h [s], so that
                               ///< one step decays errors by e^(-k h) as V' = -kV (eq. 24) does
                               ///< (Adams-Bashforth-Moulton steps do already; not applied there)
  bool feedforward = false;    ///< u += blkdiag(J11+, J12+)(Yr' - J2 thb') (not in the paper)
  double arm_damping = 1e-3;   ///< damping of the per-arm J1k+ for u and its projector [-]
  double posture_gain =
      0.0;  ///< secondary: k_p (pi/range_i)^2 (q* - q)_i, projected [1/s]; 0 = off
  double limit_avoidance_gain = 0.0;  ///< secondary: -k_l grad H(q), projected [rad/s]; 0 = off

  double max_joint_speed = std::numeric_limits<double>::infinity();  ///< cap on every joint [rad/s]
  double degraded_error = 1e-3;  ///< damped solve with max eps above this = degraded (inf: never)
                                 ///< [w]
  /// step() rejects an input coefficient (reference position or velocity, torso position or
  /// rate, secondary rate) above this in magnitude [m], [rad], [m/s], [rad/s]: beyond any robot's
  /// scale, and far from where the error norms overflow.
  double input_limit = 1e6;

  Activation activation = Activation::Linear;  ///< ZNN activation
  double power_sigmoid_exponent = 3.0;  ///< p of the power-sigmoid (in [1, 15]; 3 in ZNN use) [-]
  double power_sigmoid_slope = 4.0;     ///< xi of the power-sigmoid (> 0) [-]
  DampingMode dls_mode = DampingMode::Adaptive;  ///< DLS baseline damping
  double dls_damping = 1e-2;                     ///< DLS mu (constant) or mu_max (adaptive) [-]
  double dls_singular_threshold = 5e-2;          ///< DLS sigma_0 [m]
  bool block_diagonal = false;  ///< baselines: solve the two 6 x na blocks apart (torso given)

  /// The paper's settings (Section 4): these defaults.
  static SolverParams paper() { return SolverParams{}; }
  /// The configuration this project recommends (docs/solver.md explains each choice).
  static SolverParams recommended() {
    SolverParams p;
    p.integrator = Integrator::Euler;
    p.matched_decay = true;
    p.max_substeps = 10;
    p.substep_stall_error = 1e-5;
    p.reduced_inverse = ReducedInverse::TaskWeighted;
    p.feedforward = true;
    p.posture_gain = 2.0;
    return p;
  }

  /// Largest gain * dt / substeps at which the integrator is stable on V' = -k V (eq. 24) without
  /// matched_decay: explicit Euler 2, Adams-Bashforth-Moulton 5 PECE 0.947
  /// (bench/abm_stability.py).
  static constexpr double kEulerStability = 2.0, kAbmStability = 0.947;

  /// Throws ParameterError naming the first bad field and its value. Scalar: the solver's scalar
  /// type, in which every value must stay finite (and positive ones non-zero).
  template <typename Scalar = double>
  void validate() const {
    const auto representable = [](const char* name, double v) {
      if constexpr (!std::is_same_v<Scalar, double>) {
        if (!std::isfinite(double(Scalar(v))) || (v != 0.0 && Scalar(v) == Scalar(0))) {
          fail(name, v, "is out of the range of the solver's scalar type");
        }
      }
    };
    const auto positive = [&](const char* name, double v) {
      if (!(v > 0.0) || !std::isfinite(v)) fail(name, v, "must be positive and finite");
      representable(name, v);
    };
    const auto non_negative = [&](const char* name, double v) {
      if (!(v >= 0.0) || !std::isfinite(v)) fail(name, v, "must be non-negative and finite");
      representable(name, v);
    };
    // A threshold that may be +inf, for "never".
    const auto threshold = [&](const char* name, double v) {
      if (!(v >= 0.0)) fail(name, v, "must be non-negative (inf: never)");
      if (std::isfinite(v)) representable(name, v);
    };
    if (integrator != Integrator::Euler && integrator != Integrator::AdamsBashforthMoulton) {
      fail("integrator", double(static_cast<int>(integrator)), "is not an Integrator");
    }
    if (reduced_inverse != ReducedInverse::MinimumNorm &&
        reduced_inverse != ReducedInverse::TaskWeighted) {
      fail("reduced_inverse", double(static_cast<int>(reduced_inverse)), "is not a ReducedInverse");
    }
    if (activation != Activation::Linear && activation != Activation::PowerSigmoid) {
      fail("activation", double(static_cast<int>(activation)), "is not an Activation");
    }
    if (dls_mode != DampingMode::Constant && dls_mode != DampingMode::Adaptive) {
      fail("dls_mode", double(static_cast<int>(dls_mode)), "is not a DampingMode");
    }
    positive("position_weight", position_weight);
    positive("orientation_weight", orientation_weight);
    positive("gamma", gamma);
    positive("gain", gain);
    positive("shaper_damping", shaper_damping);
    positive("shaper_frequency", shaper_frequency);
    positive("dt", dt);
    if (dt > 1.0) fail("dt", dt, "must be at most 1 s");
    // The shaper's exact discretization over dt (shaper.hpp) must hold its equilibria; it does
    // not for omega * dt beyond about 1e3 (and overflows, to NaN commands, for huge values).
    if (const double e =
            CommandShaper<double>(shaper_damping, shaper_frequency, dt).discretization_error();
        !(e <= 1e-6)) {
      std::ostringstream why = detail::message_stream(3);
      why << "with shaper_damping = " << shaper_damping << " and dt = " << dt
          << ", the shaper's discretization is off by " << e
          << " (more than 1e-6); keep shaper_frequency * dt well below 1e3";
      fail("shaper_frequency", shaper_frequency, why.str().c_str());
    }
    if (substeps < 1 || substeps > 1000) fail("substeps", substeps, "must be in [1, 1000]");
    if (max_substeps < substeps || max_substeps > 1000) {
      fail("max_substeps", max_substeps, "must be in [substeps, 1000]");
    }
    // Beyond the integrator's stability bound the errors grow instead of decaying. matched_decay
    // keeps every Euler step at a decay of e^(-k h), whatever k h is.
    if (!(matched_decay && integrator == Integrator::Euler)) {
      const double kh = gain * dt / substeps;
      const bool abm = integrator == Integrator::AdamsBashforthMoulton;
      const double bound = abm ? kAbmStability : kEulerStability;
      if (!(kh < bound)) {
        std::ostringstream why = detail::message_stream(4);
        why << "with dt = " << dt << " and substeps = " << substeps
            << ", gain * dt / substeps = " << kh << " is beyond the stability bound " << bound
            << " of " << (abm ? "Adams-Bashforth-Moulton" : "Euler")
            << ": lower the gain or dt, add substeps, or use Euler with matched_decay";
        fail("gain", gain, why.str().c_str());
      }
    }
    if (integrator == Integrator::AdamsBashforthMoulton && max_substeps != substeps) {
      fail(
          "max_substeps", max_substeps,
          "must equal substeps with AdamsBashforthMoulton (a multistep method needs a fixed step)");
    }
    // Resolution: the errors' decay in one (sub-)step, about k h, and the shaper's slowest decay
    // in one period, w_slow dt, must exceed Scalar's rounding by far. Else the joints stall at an
    // error of about eps |theta| / (2 k h), or freeze, with every period reported Ok. 1000
    // rounding units leave double any real loop (k dt / max_substeps >= 2.2e-13); float needs
    // k dt / max_substeps >= 1.2e-4 and w_slow dt >= 1.2e-4.
    const double resolution = 1e3 * double(std::numeric_limits<Scalar>::epsilon());
    if (const double kh = gain * dt / max_substeps; !(kh >= resolution)) {
      std::ostringstream why = detail::message_stream(4);
      why << "with gain = " << gain << " and max_substeps = " << max_substeps
          << ", gain * dt / max_substeps = " << kh << " is below " << resolution
          << " (1000 rounding units of the solver's scalar type): each step's decay of the "
             "errors would be lost to rounding; use a longer dt or fewer max_substeps";
      fail("dt", dt, why.str().c_str());
    }
    // Slowest pole of eq. 31: w (xi - sqrt(xi^2 - 1)) when overdamped (written without the
    // cancellation), xi w otherwise.
    const double slow =
        shaper_damping >= 1.0
            ? shaper_frequency / (shaper_damping + std::sqrt(shaper_damping * shaper_damping - 1.0))
            : shaper_damping * shaper_frequency;
    if (!(slow * dt >= resolution)) {
      std::ostringstream why = detail::message_stream(4);
      why << "with shaper_frequency = " << shaper_frequency
          << " and shaper_damping = " << shaper_damping << ", the shaper's slowest decay per "
          << "period (" << slow << " rad/s * dt = " << slow * dt << ") is below " << resolution
          << " (1000 rounding units of the solver's scalar type); use a longer dt or a faster "
             "shaper";
      fail("dt", dt, why.str().c_str());
    }
    threshold("substep_error", substep_error);
    non_negative("substep_singular", substep_singular);
    non_negative("substep_singular_step", substep_singular_step);
    non_negative("substep_singular_floor", substep_singular_floor);
    non_negative("substep_stall_error", substep_stall_error);
    positive("reduced_singular_threshold", reduced_singular_threshold);
    non_negative("reduced_max_damping", reduced_max_damping);
    non_negative("arm_damping", arm_damping);
    non_negative("posture_gain", posture_gain);
    non_negative("limit_avoidance_gain", limit_avoidance_gain);
    if (!(max_joint_speed > 0.0)) fail("max_joint_speed", max_joint_speed, "must be positive");
    if (std::isfinite(max_joint_speed)) representable("max_joint_speed", max_joint_speed);
    threshold("degraded_error", degraded_error);
    if (!(input_limit > 0.0)) fail("input_limit", input_limit, "must be positive");
    if (std::isfinite(input_limit)) representable("input_limit", input_limit);
    // e^p must stay finite for any error a robot can have: 1e20 ^ 15 does.
    if (!(power_sigmoid_exponent >= 1.0 && power_sigmoid_exponent <= 15.0)) {
      fail("power_sigmoid_exponent", power_sigmoid_exponent, "must be in [1, 15]");
    }
    positive("power_sigmoid_slope", power_sigmoid_slope);
    non_negative("dls_damping", dls_damping);
    positive("dls_singular_threshold", dls_singular_threshold);
  }

 private:
  [[noreturn]] static void fail(const char* name, double value, const char* why) {
    throw ParameterError("SolverParams::" + std::string(name) + " = " + detail::round_trip(value) +
                         ": " + why);
  }
};

}  // namespace eacik
