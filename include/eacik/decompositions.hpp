// The dense decompositions the solvers use (a symmetric eigen-decomposition, a pivoted LDL^T and
// its solve), as function templates over the matrix size. Instantiated from Eigen's headers, the
// eigen-decomposition of one size costs about 8 s of compile time and the LDL^T about 3 s, in
// every file that instantiates them: the sizes the solvers use (3, 6 and 12) are compiled once
// in libeacik for double and float (src/decompositions_eigen.cpp, src/decompositions_ldlt.cpp) and
// declared extern here. Other sizes and scalars instantiate from these definitions as usual.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#ifdef EACIK_DYNAMIC_ONLY  // see eacik/dynamic.hpp: declared only, for the laws' workspaces
namespace Eigen {
template <typename MatrixType>
class SelfAdjointEigenSolver;
}  // namespace Eigen
#else
#include <Eigen/Eigenvalues>
#endif

namespace eacik {

/// es <- the eigen-decomposition of the symmetric N x N matrix a (its lower triangle read):
/// eigenvalues ascending, eigenvectors too where options is Eigen::ComputeEigenvectors.
template <typename Scalar, int N>
void symmetric_eigen(const Eigen::Matrix<Scalar, N, N>& a, int options,
                     Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Scalar, N, N>>& es) {
  es.compute(a, options);
}

/// f <- the pivoted LDL^T factor of the symmetric N x N matrix a (semi-definite allowed).
template <typename Scalar, int N>
void ldlt_factor(const Eigen::Matrix<Scalar, N, N>& a,
                 Eigen::LDLT<Eigen::Matrix<Scalar, N, N>>& f) {
  f.compute(a);
}

/// x <- a^-1 b with f the factor of a (b and x: N x M; x may be b).
template <typename Scalar, int N, int M>
void ldlt_solve(const Eigen::LDLT<Eigen::Matrix<Scalar, N, N>>& f,
                const Eigen::Matrix<Scalar, N, M>& b, Eigen::Matrix<Scalar, N, M>& x) {
  x = f.solve(b);
}

/// a^-1 b from a's factor f, for use inside an expression (b: N x M).
template <typename Scalar, int N, int M>
Eigen::Matrix<Scalar, N, M> ldlt_solved(const Eigen::LDLT<Eigen::Matrix<Scalar, N, N>>& f,
                                        const Eigen::Matrix<Scalar, N, M>& b) {
  Eigen::Matrix<Scalar, N, M> x;
  ldlt_solve<Scalar, N, M>(f, b, x);
  return x;
}

#ifndef EACIK_DYNAMIC_ONLY
// What src/decompositions_*.cpp compile, in double and float: the eigen-decompositions (6 and 12:
// the damped laws), the LDL^T factors and solves (3: the reduced system's fallback; 6: one arm;
// 12: both arms stacked). EXTERN is `extern` here, empty there.
#define EACIK_EIGEN_DECOMPOSITIONS(EXTERN)  \
  EACIK_SYMMETRIC_EIGEN(EXTERN, double, 6)  \
  EACIK_SYMMETRIC_EIGEN(EXTERN, double, 12) \
  EACIK_SYMMETRIC_EIGEN(EXTERN, float, 6)   \
  EACIK_SYMMETRIC_EIGEN(EXTERN, float, 12)
#define EACIK_LDLT_DECOMPOSITIONS(EXTERN) \
  EACIK_LDLT(EXTERN, double, 3, 1)        \
  EACIK_LDLT(EXTERN, double, 6, 1)        \
  EACIK_LDLT_SOLVE(EXTERN, double, 6, 6)  \
  EACIK_LDLT(EXTERN, double, 12, 1)       \
  EACIK_LDLT(EXTERN, float, 3, 1)         \
  EACIK_LDLT(EXTERN, float, 6, 1)         \
  EACIK_LDLT_SOLVE(EXTERN, float, 6, 6)   \
  EACIK_LDLT(EXTERN, float, 12, 1)
#define EACIK_SYMMETRIC_EIGEN(EXTERN, S, N)   \
  EXTERN template void symmetric_eigen<S, N>( \
      const Eigen::Matrix<S, N, N>&, int, Eigen::SelfAdjointEigenSolver<Eigen::Matrix<S, N, N>>&);
#define EACIK_LDLT_SOLVE(EXTERN, S, N, M)                                              \
  EXTERN template void ldlt_solve<S, N, M>(const Eigen::LDLT<Eigen::Matrix<S, N, N>>&, \
                                           const Eigen::Matrix<S, N, M>&,              \
                                           Eigen::Matrix<S, N, M>&);
#define EACIK_LDLT(EXTERN, S, N, M)                                             \
  EXTERN template void ldlt_factor<S, N>(const Eigen::Matrix<S, N, N>&,         \
                                         Eigen::LDLT<Eigen::Matrix<S, N, N>>&); \
  EACIK_LDLT_SOLVE(EXTERN, S, N, M)
EACIK_EIGEN_DECOMPOSITIONS(extern)
EACIK_LDLT_DECOMPOSITIONS(extern)
#endif

}  // namespace eacik
