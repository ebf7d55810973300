// Stage 1, the tasks: both hands' pose errors, the synchronization error, their weighted norms
// and the softmax competition between them (eqs. 7-10).
#pragma once

#include <Eigen/Core>

#include <cmath>

#include "eacik/eac.hpp"
#include "eacik/errors.hpp"

namespace eacik {

/// How errors are weighed and how fast they decay. Units: metres, radians, seconds; the weighted
/// norm eps = sqrt(mp |e_p|^2 + ma |e_o|^2) (eq. 7) has the unit written [w].
struct TaskParams {
  double position_weight = 1.0;     ///< mp of M = diag(mp I3, ma I3) (eq. 8) [-]
  double orientation_weight = 0.5;  ///< ma of M (eq. 8) [-]
  double gamma = 100.0;             ///< competition intensity of the softmax (eq. 10) [1/w]
  double gain = 150.0;              ///< k of V' = -k V (eq. 24), the ZNN and DLS gain too [1/s]

  /// Throws ParameterError naming the first bad field ("SolverParams::task.gamma = ...").
  template <typename Scalar = double>
  void validate() const {
    detail::require_positive<Scalar>("task.position_weight", position_weight);
    detail::require_positive<Scalar>("task.orientation_weight", orientation_weight);
    detail::require_positive<Scalar>("task.gamma", gamma);
    detail::require_positive<Scalar>("task.gain", gain);
  }
};

/// The tasks' state at one evaluation: errors, their norms and the competition.
template <typename Scalar>
struct TaskState {
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vector6 = Eigen::Matrix<Scalar, 6, 1>;
  Vector6 e1 = Vector6::Zero();      ///< E1 = Y1r - Y1 ([m], [rad]; base frame)
  Vector6 e2 = Vector6::Zero();      ///< E2 = Y2r - Y2
  Vector6 e12 = Vector6::Zero();     ///< E12 = E1 - E2
  Vector3 eps = Vector3::Zero();     ///< eps1, eps2, eps3 (eq. 7) [w]
  Vector3 lambda = Vector3::Zero();  ///< softmax weights (eq. 10) [-]
  Vector3 cost = Vector3::Zero();    ///< V = [lambda_i eps_i] (eq. 9) [w]
  Scalar position_weight = 1;        ///< mp [-]
  Scalar orientation_weight = 1;     ///< ma [-]
  Scalar gamma = 0;                  ///< [1/w]

  /// Norms and competition of the errors e1, e2 (set by the caller): eqs. (7), (9), (10).
  void evaluate() {
    e12 = e1 - e2;
    const Scalar mp = position_weight, ma = orientation_weight;
    eps = Vector3(weighted_norm<Scalar>(e1, mp, ma), weighted_norm<Scalar>(e2, mp, ma),
                  weighted_norm<Scalar>(e12, mp, ma));
    lambda = softmax_weights<Scalar>(eps, gamma);  // eq. (10)
    cost = cost_vector<Scalar>(lambda, eps);       // eq. (9)
  }

  /// Largest of eps1, eps2, eps3 [w].
  Scalar max_error() const { return eps.maxCoeff(); }
};

}  // namespace eacik
