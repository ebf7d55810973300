// Solver parameters, split by stage; each stage's struct validates itself. Default-constructed
// parameters are the configuration this project recommends; paper() gives the paper's Section 4.
#pragma once

#include <limits>
#include <sstream>
#include <string>

#include "eacik/errors.hpp"
#include "eacik/shaper.hpp"
#include "eacik/stages/integrator.hpp"
#include "eacik/stages/law_dls.hpp"
#include "eacik/stages/law_eac.hpp"
#include "eacik/stages/law_sync.hpp"
#include "eacik/stages/law_znn.hpp"
#include "eacik/stages/limits.hpp"
#include "eacik/stages/recovery.hpp"
#include "eacik/stages/secondary.hpp"
#include "eacik/stages/task.hpp"

namespace eacik {

/// The command shaper (eq. 31).
struct ShaperParams {
  double damping = 2.0;     ///< xi [-]
  double frequency = 30.0;  ///< omega [rad/s]

  /// Throws ParameterError naming the first bad field; dt [s] is the period.
  template <typename Scalar = double>
  void validate(double dt) const {
    detail::require_positive<Scalar>("shaper.damping", damping);
    detail::require_positive<Scalar>("shaper.frequency", frequency);
    // The shaper's exact discretization over dt (shaper.hpp) must hold its equilibria; it does
    // not for omega * dt beyond about 1e3 (and overflows, to NaN commands, for huge values).
    if (const double e = CommandShaper<double>(damping, frequency, dt).discretization_error();
        !(e <= 1e-6)) {
      std::ostringstream why = detail::message_stream(3);
      why << "with shaper.damping = " << damping << " and dt = " << dt
          << ", the shaper's discretization is off by " << e
          << " (more than 1e-6); keep shaper.frequency * dt well below 1e3";
      detail::fail_parameter("shaper.frequency", frequency, why.str());
    }
    // Resolution: the shaper's slowest decay in one period, w_slow dt, must exceed Scalar's
    // rounding by far (1000 rounding units), else the command freezes. Slowest pole of eq. 31:
    // w (xi - sqrt(xi^2 - 1)) when overdamped (written without the cancellation), xi w otherwise.
    const double resolution = 1e3 * double(std::numeric_limits<Scalar>::epsilon());
    const double slow = damping >= 1.0 ? frequency / (damping + std::sqrt(damping * damping - 1.0))
                                       : damping * frequency;
    if (!(slow * dt >= resolution)) {
      std::ostringstream why = detail::message_stream(4);
      why << "with shaper.frequency = " << frequency << " and shaper.damping = " << damping
          << ", the shaper's slowest decay per period (" << slow << " rad/s * dt = " << slow * dt
          << ") is below " << resolution
          << " (1000 rounding units of the solver's scalar type); use a longer dt or a faster "
             "shaper";
      detail::fail_parameter("dt", dt, why.str());
    }
  }
};

/// Every tunable of the solvers, by stage. Units: metres, radians, seconds; [w] is the unit of
/// the weighted error norm (eq. 7). A solver reads the law parameters of its own law only.
struct SolverParams {
  double dt = 1e-3;  ///< control period [s]
  /// Damped solve with max eps above this = StepStatus::Degraded (inf: never) [w].
  double degraded_error = 1e-3;
  /// step() rejects an input coefficient (reference position or velocity, torso position or
  /// rate, secondary rate) above this in magnitude [m], [rad], [m/s], [rad/s]: beyond any robot's
  /// scale, and far from where the error norms overflow.
  double input_limit = 1e6;

  TaskParams task;                ///< errors, weights, competition, gain
  SecondaryParams secondary;      ///< posture, limit avoidance, feedforward
  EacParams eac;                  ///< the EAC-IK law
  ZnnParams znn;                  ///< the ZNN law
  DlsParams dls;                  ///< the DLS law
  SyncParams sync;                ///< the synchronization-priority law
  LimitParams limits;             ///< limits and how they act
  RecoveryParams recovery;        ///< the retreat out of limit traps
  IntegrationParams integration;  ///< integrator and sub-steps
  ShaperParams shaper;            ///< command shaper

  /// The configuration this project recommends (the defaults; docs/solver.md explains each).
  static SolverParams recommended() { return SolverParams{}; }
  /// The paper's settings (Section 4): Adams-Bashforth-Moulton, minimum-norm inverse, no
  /// feedforward, no posture, the stacked 12-row baselines, no retreat from limit traps. Limits act
  /// inside the solve, as in every configuration: where none binds, that is the paper's law.
  static SolverParams paper() {
    SolverParams p;
    p.integration.scheme = Integrator::AdamsBashforthMoulton;
    p.integration.max_substeps = 1;
    p.integration.substep_stall_error = 0.0;
    p.integration.matched_decay = false;
    p.eac.inverse = ReducedInverse::MinimumNorm;
    p.secondary.feedforward = false;
    p.secondary.posture_gain = 0.0;
    p.znn.block_diagonal = false;
    p.dls.block_diagonal = false;
    p.recovery.enabled = false;
    return p;
  }

  /// Throws ParameterError naming the first bad field of the stages every method has
  /// ("SolverParams:: task.gamma = -1: must be positive and finite"); the law's own are checked by
  /// the law. Scalar: the solver's scalar type, in which every value must stay finite.
  template <typename Scalar = double>
  void validate() const {
    detail::require_positive<Scalar>("dt", dt);
    if (dt > 1.0) detail::fail_parameter("dt", dt, "must be at most 1 s");
    task.validate<Scalar>();
    integration.validate<Scalar>(task.gain, dt);
    shaper.validate<Scalar>(dt);
    secondary.validate<Scalar>();
    limits.validate<Scalar>();
    recovery.validate<Scalar>();
    detail::require_threshold<Scalar>("degraded_error", degraded_error);
    detail::require_limit<Scalar>("input_limit", input_limit);
  }
  /// validate(), and every law's parameters too.
  template <typename Scalar = double>
  void validate_all() const {
    validate<Scalar>();
    eac.validate<Scalar>();
    znn.validate<Scalar>();
    dls.validate<Scalar>();
    sync.validate<Scalar>();
  }
};

}  // namespace eacik
