// The pieces of EAC-IK (Liu et al., Biomimetics 2026), each a small free function with the
// paper's equation number. See docs/method.md §1-3 for the restored equations.
#pragma once

#include <Eigen/Core>

#include <cmath>

#include "eacik/decompositions.hpp"

namespace eacik {

/// Below this weighted norm an error counts as zero: its normalized gradient (eq. 18) is taken
/// as M E / kEpsFloor, which is continuous and equals 0 at E = 0 exactly.
constexpr double kEpsFloor = 1e-12;

/// Weighted error norm eps = sqrt(E^T M E), M = diag(mp I3, ma I3) (eq. 7, square root restored).
template <typename Scalar>
Scalar weighted_norm(const Eigen::Matrix<Scalar, 6, 1>& E, Scalar mp, Scalar ma) {
  using std::sqrt;
  return sqrt(mp * E.template head<3>().squaredNorm() + ma * E.template tail<3>().squaredNorm());
}

/// Softmax competition weights lambda_i = exp(g eps_i) / sum_j exp(g eps_j) (eq. 10), computed
/// with the largest exponent subtracted so that g*eps up to any finite size stays finite.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> softmax_weights(const Eigen::Matrix<Scalar, 3, 1>& eps, Scalar gamma) {
  using std::exp;
  const Eigen::Matrix<Scalar, 3, 1> z = gamma * eps;
  const Scalar zmax = z.maxCoeff();
  const Eigen::Matrix<Scalar, 3, 1> e(exp(z[0] - zmax), exp(z[1] - zmax), exp(z[2] - zmax));
  return e / e.sum();
}

/// Cost vector V = [lambda_i eps_i] (eq. 9).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> cost_vector(const Eigen::Matrix<Scalar, 3, 1>& lambda,
                                        const Eigen::Matrix<Scalar, 3, 1>& eps) {
  return lambda.cwiseProduct(eps);
}

/// Gradient matrix C_ij = dV_i/deps_j = delta_ij lambda_i + g lambda_i (delta_ij - lambda_j) eps_i
/// (eq. 17).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 3> cost_gradient(const Eigen::Matrix<Scalar, 3, 1>& lambda,
                                          const Eigen::Matrix<Scalar, 3, 1>& eps, Scalar gamma) {
  Eigen::Matrix<Scalar, 3, 3> C;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Scalar delta = i == j ? Scalar(1) : Scalar(0);
      C(i, j) = delta * lambda[i] + gamma * lambda[i] * (delta - lambda[j]) * eps[i];
    }
  }
  return C;
}

/// Normalized gradient n = M E / eps of a weighted norm (eq. 18); M E / kEpsFloor below the floor.
template <typename Scalar>
Eigen::Matrix<Scalar, 6, 1> normalized_gradient(const Eigen::Matrix<Scalar, 6, 1>& E, Scalar eps,
                                                Scalar mp, Scalar ma) {
  using std::max;
  const Scalar d = max(eps, Scalar(kEpsFloor));
  Eigen::Matrix<Scalar, 6, 1> n;
  n.template head<3>() = (mp / d) * E.template head<3>();
  n.template tail<3>() = (ma / d) * E.template tail<3>();
  return n;
}

/// N_E = [[n1^T, 0], [0, n2^T], [n12^T, -n12^T]] in R^{3x12} (eq. 21), so eps_dot = N_E [E1'; E2'].
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 12> error_map(const Eigen::Matrix<Scalar, 6, 1>& n1,
                                       const Eigen::Matrix<Scalar, 6, 1>& n2,
                                       const Eigen::Matrix<Scalar, 6, 1>& n12) {
  Eigen::Matrix<Scalar, 3, 12> NE = Eigen::Matrix<Scalar, 3, 12>::Zero();
  NE.template block<1, 6>(0, 0) = n1.transpose();
  NE.template block<1, 6>(1, 6) = n2.transpose();
  NE.template block<1, 6>(2, 0) = n12.transpose();
  NE.template block<1, 6>(2, 6) = -n12.transpose();
  return NE;
}

/// Reduced pair of eq. (23): N = C N_E blkdiag(J11, J12) in R^{3 x 2na} and
/// W = C N_E ([Y1r'; Y2r'] - [J21; J22] thb') in R^3, given a_k = Ykr' - J2k thb' per arm.
/// Uses the block structure of N_E: no 3x12 or 12x2na matrix is formed.
template <typename Scalar, typename J1, typename J2, typename NOut>
void reduced_system(const Eigen::Matrix<Scalar, 3, 3>& C, const Eigen::Matrix<Scalar, 6, 1>& n1,
                    const Eigen::Matrix<Scalar, 6, 1>& n2, const Eigen::Matrix<Scalar, 6, 1>& n12,
                    const Eigen::MatrixBase<J1>& J11, const Eigen::MatrixBase<J2>& J12,
                    const Eigen::Matrix<Scalar, 6, 1>& a1, const Eigen::Matrix<Scalar, 6, 1>& a2,
                    Eigen::MatrixBase<NOut>& N, Eigen::Matrix<Scalar, 3, 1>& W) {
  const Eigen::Index na1 = J11.cols(), na2 = J12.cols();
  // Rows of N_E blkdiag(J11, J12): [n1^T J11, 0], [0, n2^T J12], [n12^T J11, -n12^T J12].
  for (Eigen::Index c = 0; c < na1; ++c) {
    const Scalar r1 = n1.dot(J11.col(c)), r3 = n12.dot(J11.col(c));
    N.col(c) = C.col(0) * r1 + C.col(2) * r3;
  }
  for (Eigen::Index c = 0; c < na2; ++c) {
    const Scalar r2 = n2.dot(J12.col(c)), r3 = -n12.dot(J12.col(c));
    N.col(na1 + c) = C.col(1) * r2 + C.col(2) * r3;
  }
  const Eigen::Matrix<Scalar, 3, 1> ne_a(n1.dot(a1), n2.dot(a2), n12.dot(a1 - a2));
  W.noalias() = C * ne_a;
}

/// Smallest eigenvalue of a symmetric positive semi-definite 3x3 matrix (closed form).
template <typename Scalar>
Scalar smallest_eigenvalue(const Eigen::Matrix<Scalar, 3, 3>& S) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, 3, 3>> es;
  es.computeDirect(S, Eigen::EigenvaluesOnly);
  using std::max;
  return max(es.eigenvalues()[0], Scalar(0));
}

/// True when the smallest eigenvalue of the symmetric 3x3 A exceeds t: A - t I has positive pivots
/// in an LDL^T (no square root, no eigen-decomposition).
template <typename Scalar>
bool smallest_eigenvalue_exceeds(const Eigen::Matrix<Scalar, 3, 3>& A, Scalar t) {
  const Scalar d0 = A(0, 0) - t;
  if (!(d0 > Scalar(0))) return false;
  const Scalar b21 = A(2, 1) - A(2, 0) * A(1, 0) / d0;
  const Scalar d1 = A(1, 1) - t - A(1, 0) * A(1, 0) / d0;
  if (!(d1 > Scalar(0))) return false;
  const Scalar d2 = A(2, 2) - t - A(2, 0) * A(2, 0) / d0 - b21 * b21 / d1;
  return d2 > Scalar(0);
}

/// N N^T of a 3 x n matrix, column by column (six sums; Eigen's product costs twice as much here).
template <typename NMat>
Eigen::Matrix<typename NMat::Scalar, 3, 3> gram3(const Eigen::MatrixBase<NMat>& N) {
  using Scalar = typename NMat::Scalar;
  Scalar s00 = 0, s01 = 0, s02 = 0, s11 = 0, s12 = 0, s22 = 0;
  for (Eigen::Index c = 0; c < N.cols(); ++c) {
    const Scalar a = N(0, c), b = N(1, c), d = N(2, c);
    s00 += a * a;
    s01 += a * b;
    s02 += a * d;
    s11 += b * b;
    s12 += b * d;
    s22 += d * d;
  }
  Eigen::Matrix<Scalar, 3, 3> G;
  G << s00, s01, s02, s01, s11, s12, s02, s12, s22;
  return G;
}

/// Singular-value-adaptive damping: mu^2 = mu_max^2 (1 - (sigma/sigma_0)^2) below sigma_0, else 0,
/// with sigma the smallest singular value of the matrix being inverted.
template <typename Scalar>
Scalar adaptive_damping(Scalar sigma_min, Scalar sigma_0, Scalar mu_max) {
  if (!(sigma_min < sigma_0)) return Scalar(0);
  const Scalar r = sigma_min / sigma_0;
  return mu_max * mu_max * (Scalar(1) - r * r);
}

/// Solves A x = r for a symmetric 3x3 A: closed-form Cholesky when A is positive definite (the
/// damped N N^T almost always is), pivoted LDLT otherwise (semi-definite, undamped).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> solve_symmetric3(const Eigen::Matrix<Scalar, 3, 3>& A,
                                             const Eigen::Matrix<Scalar, 3, 1>& r) {
  using std::sqrt;
  // Relative pivot floor: below it the factor loses every digit, so leave it to LDLT.
  const Scalar floor = Scalar(64) * Eigen::NumTraits<Scalar>::epsilon() * A.diagonal().maxCoeff();
  const Scalar l00 = A(0, 0) > floor ? sqrt(A(0, 0)) : Scalar(0);
  if (l00 > Scalar(0)) {
    const Scalar l10 = A(1, 0) / l00, l20 = A(2, 0) / l00;
    const Scalar d1 = A(1, 1) - l10 * l10;
    if (d1 > floor) {
      const Scalar l11 = sqrt(d1);
      const Scalar l21 = (A(2, 1) - l20 * l10) / l11;
      const Scalar d2 = A(2, 2) - l20 * l20 - l21 * l21;
      if (d2 > floor) {
        const Scalar l22 = sqrt(d2);
        // Forward then back substitution with L L^T.
        const Scalar y0 = r[0] / l00, y1 = (r[1] - l10 * y0) / l11;
        const Scalar y2 = (r[2] - l20 * y0 - l21 * y1) / l22;
        Eigen::Matrix<Scalar, 3, 1> x;
        x[2] = y2 / l22;
        x[1] = (y1 - l21 * x[2]) / l11;
        x[0] = (y0 - l10 * x[1] - l20 * x[2]) / l00;
        return x;
      }
    }
  }
  Eigen::LDLT<Eigen::Matrix<Scalar, 3, 3>> f;
  ldlt_factor<Scalar, 3>(A, f);
  return ldlt_solved<Scalar, 3, 1>(f, r);
}

/// Cholesky factor A = L L^T of a small symmetric N x N matrix (lower triangle of A read), with
/// the reciprocals of L's diagonal; false when a pivot is not positive (A not positive definite,
/// or not finite). Fixed-size loops: Eigen's LLT and its triangular solves cost several times
/// this at N = 6.
template <int N, typename Scalar>
bool cholesky_factor(const Eigen::Matrix<Scalar, N, N>& A, Eigen::Matrix<Scalar, N, N>& L,
                     Eigen::Matrix<Scalar, N, 1>& inv_diag) {
  using std::sqrt;
  for (int j = 0; j < N; ++j) {
    Scalar d = A(j, j);
    for (int m = 0; m < j; ++m) d -= L(j, m) * L(j, m);
    if (!(d > Scalar(0))) return false;
    const Scalar l = sqrt(d);
    L(j, j) = l;
    inv_diag[j] = Scalar(1) / l;
    for (int i = j + 1; i < N; ++i) {
      Scalar v = A(i, j);
      for (int m = 0; m < j; ++m) v -= L(i, m) * L(j, m);
      L(i, j) = v * inv_diag[j];
    }
  }
  return true;
}

/// x <- (L L^T)^-1 x for a factor from cholesky_factor(). The columns go through each row
/// together: substitution is a chain of dependent operations, and independent columns fill it.
template <int N, typename Scalar, typename Rhs>
void cholesky_solve_in_place(const Eigen::Matrix<Scalar, N, N>& L,
                             const Eigen::Matrix<Scalar, N, 1>& inv_diag,
                             Eigen::MatrixBase<Rhs>& x) {
  for (int i = 0; i < N; ++i) {  // L y = x
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      Scalar v = x(i, c);
      for (int m = 0; m < i; ++m) v -= L(i, m) * x(m, c);
      x(i, c) = v * inv_diag[i];
    }
  }
  for (int i = N - 1; i >= 0; --i) {  // L^T z = y
    for (Eigen::Index c = 0; c < x.cols(); ++c) {
      Scalar v = x(i, c);
      for (int m = i + 1; m < N; ++m) v -= L(m, i) * x(m, c);
      x(i, c) = v * inv_diag[i];
    }
  }
}

/// Result of reduced_control_law().
template <typename Scalar>
struct ReducedSolve {
  Scalar min_singular = 0;  ///< smallest eigenvalue of N N^T (= sigma_min(N)^2) [-]; without
                            ///< `exact`, the certified bound when it is larger than that
  Scalar damping = 0;       ///< mu^2 added to N N^T [-]
};

/// Smallest eigenvalue and adaptive damping of the symmetric positive semi-definite A (N N^T or
/// N P N^T). Without `exact`, a matrix whose smallest eigenvalue is certified above certify^2
/// (certify >= sigma_0; sigma_0 when not given) gets no damping and min_singular = certify^2,
/// without the eigen-decomposition.
template <typename Scalar>
ReducedSolve<Scalar> reduced_damping(const Eigen::Matrix<Scalar, 3, 3>& A, Scalar sigma_0,
                                     Scalar mu_max, bool exact, Scalar certify = Scalar(-1)) {
  using std::sqrt;
  ReducedSolve<Scalar> out;
  const Scalar c = certify < sigma_0 ? sigma_0 : certify;
  if (!exact && smallest_eigenvalue_exceeds<Scalar>(A, c * c)) {
    out.min_singular = c * c;
    return out;
  }
  out.min_singular = smallest_eigenvalue<Scalar>(A);
  out.damping = adaptive_damping<Scalar>(sqrt(out.min_singular), sigma_0, mu_max);
  return out;
}

/// Control law (eq. 24) computed as thd = u + N+ (k V + W - N u), N+ = N^T (N N^T + mu^2 I)^-1,
/// mu from adaptive_damping(sigma_min(N), sigma_0, mu_max): one 3x3 solve, no 2na x 2na matrix.
/// `exact`: see reduced_damping().
template <typename Scalar, typename NMat, typename UVec, typename RateVec>
ReducedSolve<Scalar> reduced_control_law(const Eigen::MatrixBase<NMat>& N,
                                         const Eigen::Matrix<Scalar, 3, 1>& V,
                                         const Eigen::Matrix<Scalar, 3, 1>& W,
                                         const Eigen::MatrixBase<UVec>& u, Scalar k, Scalar sigma_0,
                                         Scalar mu_max, Eigen::MatrixBase<RateVec>& rate,
                                         bool exact = true) {
  Eigen::Matrix<Scalar, 3, 3> NNt = gram3(N);
  const ReducedSolve<Scalar> out = reduced_damping<Scalar>(NNt, sigma_0, mu_max, exact);
  Eigen::Matrix<Scalar, 3, 1> r = k * V + W;
  r.noalias() -= N * u;
  NNt.diagonal().array() += out.damping;
  const Eigen::Matrix<Scalar, 3, 1> x = solve_symmetric3<Scalar>(NNt, r);
  rate = u;
  rate.noalias() += N.transpose() * x;
  return out;
}

/// Control law (eq. 24) with a weighted right inverse of N: thd = u + B (N B + mu^2 I)^-1 (k V + W
/// - N u), B = P N^T for a symmetric positive semi-definite joint metric P (P = I is
/// reduced_control_law()). Undamped, N thd = k V + W, so V' = -k V holds as with N+ (eq. 22, 24);
/// mu from adaptive_damping() on the smallest singular value of N B; `exact`: see
/// reduced_damping().
template <typename Scalar, typename NMat, typename BMat, typename UVec, typename RateVec>
ReducedSolve<Scalar> weighted_reduced_control_law(
    const Eigen::MatrixBase<NMat>& N, const Eigen::MatrixBase<BMat>& B,
    const Eigen::Matrix<Scalar, 3, 1>& V, const Eigen::Matrix<Scalar, 3, 1>& W,
    const Eigen::MatrixBase<UVec>& u, Scalar k, Scalar sigma_0, Scalar mu_max,
    Eigen::MatrixBase<RateVec>& rate, bool exact = true) {
  Eigen::Matrix<Scalar, 3, 3> A;
  A.noalias() = N.lazyProduct(B);
  A = (Scalar(0.5) * (A + A.transpose())).eval();  // N P N^T, symmetric up to rounding
  const ReducedSolve<Scalar> out = reduced_damping<Scalar>(A, sigma_0, mu_max, exact);
  Eigen::Matrix<Scalar, 3, 1> r = k * V + W;
  r.noalias() -= N * u;
  A.diagonal().array() += out.damping;
  const Eigen::Matrix<Scalar, 3, 1> x = solve_symmetric3<Scalar>(A, r);
  rate = u;
  rate.noalias() += B * x;
  return out;
}

}  // namespace eacik
