// The pieces of EAC-IK one by one: softmax (eq. 10), C (eq. 17), normalized gradients (eq. 18),
// the reduced pair N, W (eq. 23), the control law (eq. 24), the command shaper (eq. 31-36), and
// parameter validation; the precompiled decompositions (decompositions.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "test_util.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vector6d = Eigen::Matrix<double, 6, 1>;

Vector3d cost_of(const Vector3d& eps, double gamma) {
  return eacik::cost_vector<double>(eacik::softmax_weights<double>(eps, gamma), eps);
}

TEST(Softmax, SumsToOneAndStaysFiniteForHugeArguments) {
  for (double g_eps : {0.0, 1.0, 10.0, 100.0, 1e3, 1e4, 1e6, 1e300}) {
    const Vector3d eps(1.0, 0.5, 0.0);
    const Vector3d l = eacik::softmax_weights<double>(eps, g_eps);
    EXPECT_TRUE(l.allFinite()) << g_eps;
    EXPECT_NEAR(l.sum(), 1.0, 1e-15) << g_eps;
    EXPECT_GE(l.minCoeff(), 0.0);
  }
  // The largest error wins as gamma grows.
  const Vector3d l = eacik::softmax_weights<double>(Vector3d(0.01, 0.03, 0.02), 1e4);
  EXPECT_NEAR(l[1], 1.0, 1e-12);
  // Matches the naive formula where that is finite.
  const Vector3d eps(0.01, 0.02, 0.005);
  const Vector3d e(std::exp(100 * eps[0]), std::exp(100 * eps[1]), std::exp(100 * eps[2]));
  EXPECT_MAT_NEAR(eacik::softmax_weights<double>(eps, 100.0), Vector3d(e / e.sum()), 1e-15);
}

TEST(CostGradient, MatchesFiniteDifferencesOfV) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.0, 0.05);
  for (double gamma : {1.0, 100.0, 1000.0}) {
    for (int trial = 0; trial < 20; ++trial) {
      const Vector3d eps(u(rng), u(rng), u(rng));
      const Matrix3d C =
          eacik::cost_gradient<double>(eacik::softmax_weights<double>(eps, gamma), eps, gamma);
      Matrix3d fd;
      const double h = 1e-7;
      for (int j = 0; j < 3; ++j) {
        Vector3d a = eps, b = eps;
        a[j] += h;
        b[j] -= h;
        fd.col(j) = (cost_of(a, gamma) - cost_of(b, gamma)) / (2 * h);
      }
      EXPECT_MAT_NEAR(C, fd, 1e-6 * std::max(1.0, gamma * 0.05));
    }
  }
}

TEST(NormalizedGradient, IsTheDerivativeOfTheWeightedNorm) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 20; ++trial) {
    Vector6d E, dE;
    for (int i = 0; i < 6; ++i) {
      E[i] = 0.01 * n(rng);
      dE[i] = n(rng);
    }
    const double eps = eacik::weighted_norm<double>(E, 1.0, 0.5);
    const Vector6d g = eacik::normalized_gradient<double>(E, eps, 1.0, 0.5);
    const double h = 1e-8;
    const double fd = (eacik::weighted_norm<double>(Vector6d(E + h * dE), 1.0, 0.5) -
                       eacik::weighted_norm<double>(Vector6d(E - h * dE), 1.0, 0.5)) /
                      (2 * h);
    EXPECT_NEAR(g.dot(dE), fd, 1e-6);
  }
}

TEST(NormalizedGradient, IsZeroAtZeroErrorAndContinuousNearIt) {
  const Vector6d zero = Vector6d::Zero();
  EXPECT_MAT_NEAR(eacik::normalized_gradient<double>(zero, 0.0, 1.0, 0.5), zero, 0.0);
  Vector6d tiny = Vector6d::Zero();
  tiny[0] = 1e-14;  // below the floor: M E / floor, small
  const Vector6d g = eacik::normalized_gradient<double>(
      tiny, eacik::weighted_norm<double>(tiny, 1.0, 0.5), 1.0, 0.5);
  EXPECT_TRUE(g.allFinite());
  EXPECT_LE(g.norm(), 1.0);
}

TEST(ReducedSystem, EqualsTheExplicitProductWithNE) {
  std::mt19937 rng(8);
  std::normal_distribution<double> n;
  const auto rnd = [&](auto m) {
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = n(rng);
    return m;
  };
  for (int trial = 0; trial < 10; ++trial) {
    const Matrix3d C = rnd(Matrix3d());
    const Vector6d n1 = rnd(Vector6d()), n2 = rnd(Vector6d()), n12 = rnd(Vector6d());
    const Vector6d a1 = rnd(Vector6d()), a2 = rnd(Vector6d());
    const Eigen::Matrix<double, 6, 8> J11 = rnd(Eigen::Matrix<double, 6, 8>());
    const Eigen::Matrix<double, 6, 8> J12 = rnd(Eigen::Matrix<double, 6, 8>());
    Eigen::Matrix<double, 3, 16> N;
    Vector3d W;
    eacik::reduced_system<double>(C, n1, n2, n12, J11, J12, a1, a2, N, W);
    Eigen::Matrix<double, 12, 16> blk = Eigen::Matrix<double, 12, 16>::Zero();
    blk.topLeftCorner<6, 8>() = J11;
    blk.bottomRightCorner<6, 8>() = J12;
    Eigen::Matrix<double, 12, 1> a;
    a << a1, a2;
    const Eigen::Matrix<double, 3, 12> NE = eacik::error_map<double>(n1, n2, n12);
    EXPECT_MAT_NEAR(N, (C * NE * blk).eval(), 1e-12);
    EXPECT_MAT_NEAR(W, (C * NE * a).eval(), 1e-12);
  }
}

TEST(ControlLaw, SolvesTheReducedSystemAndKeepsNullSpaceInputOutOfIt) {
  std::mt19937 rng(9);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 3, 16> N;
    for (int i = 0; i < N.size(); ++i) N.data()[i] = n(rng);
    const Vector3d V(0.01, 0.02, 0.003), W(n(rng), n(rng), n(rng));
    Eigen::Matrix<double, 16, 1> u, rate, rate2;
    for (int i = 0; i < 16; ++i) u[i] = n(rng);
    const auto s = eacik::reduced_control_law<double>(N, V, W, u, 150.0, 1e-2, 1e-2, rate);
    ASSERT_EQ(s.damping, 0.0) << "well-conditioned N must not be damped";
    EXPECT_MAT_NEAR((N * rate).eval(), (150.0 * V + W).eval(), 1e-10);
    // Null-space motion: u + v with N v = 0 gives the same N thd.
    const Eigen::FullPivLU<Eigen::Matrix<double, 3, 16>> lu(N);
    const Eigen::MatrixXd K = lu.kernel();
    ASSERT_EQ(K.cols(), 13);
    Eigen::Matrix<double, 16, 1> v = K * Eigen::VectorXd::Random(13);
    const Eigen::Matrix<double, 16, 1> uv = u + v;
    eacik::reduced_control_law<double>(N, V, W, uv, 150.0, 1e-2, 1e-2, rate2);
    EXPECT_MAT_NEAR((N * rate2).eval(), (N * rate).eval(), 1e-10);
    // ... and the null-space component of the rate follows u (Theorem 1, last part).
    EXPECT_MAT_NEAR((rate2 - rate).eval(), v, 1e-9);
  }
}

// The weighted right inverse B (N B)^-1, B = P N^T: the same reduced system is solved (V' = -k V),
// with B = N^T it is the minimum-norm law, and the correction is the least in the P^-1 norm.
TEST(ControlLaw, WeightedRightInverseSolvesTheSameReducedSystem) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 3, 16> N;
    Eigen::Matrix<double, 16, 16> G;
    for (int i = 0; i < N.size(); ++i) N.data()[i] = n(rng);
    for (int i = 0; i < G.size(); ++i) G.data()[i] = n(rng);
    const Eigen::Matrix<double, 16, 16> P = G * G.transpose() / 16.0;
    const Vector3d V(0.01, 0.02, 0.003), W(n(rng), n(rng), n(rng));
    Eigen::Matrix<double, 16, 1> u, rate, rate_nt, rate_mn;
    for (int i = 0; i < 16; ++i) u[i] = n(rng);
    const Eigen::Matrix<double, 16, 3> B = P * N.transpose();
    const auto s =
        eacik::weighted_reduced_control_law<double>(N, B, V, W, u, 150.0, 1e-2, 1e-2, rate);
    ASSERT_EQ(s.damping, 0.0) << "well-conditioned N P N^T must not be damped";
    EXPECT_MAT_NEAR((N * rate).eval(), (150.0 * V + W).eval(), 1e-9);
    // Least P^-1 norm: the correction is P^-1-orthogonal to every null-space direction of N.
    const Eigen::FullPivLU<Eigen::Matrix<double, 3, 16>> lu(N);
    const Eigen::MatrixXd K = lu.kernel();
    const Eigen::Matrix<double, 16, 1> c = rate - u;
    EXPECT_LT((K.transpose() * P.ldlt().solve(c)).cwiseAbs().maxCoeff(), 1e-9 * c.norm());
    // B = N^T: the minimum-norm law of eq. (24).
    const Eigen::Matrix<double, 16, 3> Nt = N.transpose();
    eacik::weighted_reduced_control_law<double>(N, Nt, V, W, u, 150.0, 1e-2, 1e-2, rate_nt);
    eacik::reduced_control_law<double>(N, V, W, u, 150.0, 1e-2, 1e-2, rate_mn);
    EXPECT_MAT_NEAR(rate_nt, rate_mn, 1e-10);
  }
}

TEST(ControlLaw, SurvivesRankLossAndZeroError) {
  Eigen::Matrix<double, 3, 16> N = Eigen::Matrix<double, 3, 16>::Random();
  N.row(2) = N.row(0) - N.row(1);  // E1 || E2 makes rows dependent
  Eigen::Matrix<double, 16, 1> u = Eigen::Matrix<double, 16, 1>::Zero(), rate;
  auto s = eacik::reduced_control_law<double>(N, Vector3d(0.01, 0.01, 0.02), Vector3d::Zero(), u,
                                              150.0, 1e-2, 1e-2, rate);
  EXPECT_TRUE(rate.allFinite());
  EXPECT_GT(s.damping, 0.0);
  EXPECT_LT(s.min_singular, 1e-12);
  // Zero error: N = 0, V = W = 0 -> the rate is u.
  N.setZero();
  u.setConstant(0.1);
  s = eacik::reduced_control_law<double>(N, Vector3d::Zero(), Vector3d::Zero(), u, 150.0, 1e-2,
                                         1e-2, rate);
  EXPECT_MAT_NEAR(rate, u, 0.0);
  EXPECT_NEAR(s.damping, 1e-4, 1e-18);
}

// The eigenvalue certificate agrees with the eigen-decomposition on either side of the threshold,
// and the law without `exact` takes the same step (it only skips the decomposition).
TEST(ControlLaw, EigenvalueCertificateAndInexactDiagnostics) {
  std::mt19937 rng(21);
  std::normal_distribution<double> n;
  int above = 0, below = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::Matrix<double, 3, 16> N;
    for (int i = 0; i < N.size(); ++i) N.data()[i] = n(rng);
    // Shrink one direction so that the smallest eigenvalue spans 1e-8 ... 10 around 1e-4.
    const Vector3d d = Vector3d(n(rng), n(rng), n(rng)).normalized();
    N -= (1.0 - std::pow(10.0, -4.5 * (trial % 10) / 9.0 + 0.5)) * d * (d.transpose() * N);
    const Matrix3d G = eacik::gram3(N);
    EXPECT_MAT_NEAR(G, (N * N.transpose()).eval(), 1e-12);
    const double lmin = Eigen::SelfAdjointEigenSolver<Matrix3d>(G).eigenvalues()[0];
    const double t = 1e-4;
    if (std::abs(lmin - t) > 1e-9) {
      EXPECT_EQ(eacik::smallest_eigenvalue_exceeds<double>(G, t), lmin > t) << lmin;
      (lmin > t ? above : below)++;
    }
    const Vector3d V(0.01, 0.02, 0.003), W(n(rng), n(rng), n(rng));
    Eigen::Matrix<double, 16, 1> u, exact_rate, fast_rate;
    for (int i = 0; i < 16; ++i) u[i] = n(rng);
    const auto e =
        eacik::reduced_control_law<double>(N, V, W, u, 150.0, 1e-2, 1e-2, exact_rate, true);
    const auto f =
        eacik::reduced_control_law<double>(N, V, W, u, 150.0, 1e-2, 1e-2, fast_rate, false);
    EXPECT_NEAR(e.min_singular, lmin, 1e-12 * std::max(1.0, lmin));
    if (lmin > t * (1 + 1e-9)) {
      EXPECT_EQ(f.damping, 0.0);
      EXPECT_EQ(f.min_singular, t);
      EXPECT_EQ(e.damping, 0.0);
    } else if (lmin < t * (1 - 1e-9)) {
      EXPECT_EQ(f.min_singular, e.min_singular);
      EXPECT_EQ(f.damping, e.damping);
      EXPECT_GT(f.damping, 0.0);
    }
    EXPECT_MAT_NEAR(fast_rate, exact_rate, 0.0);
  }
  EXPECT_GT(above, 50);
  EXPECT_GT(below, 50);
  // Semi-definite and zero matrices are not certified.
  EXPECT_FALSE(eacik::smallest_eigenvalue_exceeds<double>(Matrix3d::Zero(), 1e-4));
  Matrix3d S = Matrix3d::Identity();
  S(2, 2) = 0;
  EXPECT_FALSE(eacik::smallest_eigenvalue_exceeds<double>(S, 0.0));
  EXPECT_TRUE(eacik::smallest_eigenvalue_exceeds<double>(Matrix3d::Identity(), 0.999));
}

// The fixed-size Cholesky of the per-arm 6 x 6 systems agrees with Eigen's LLT, for one and for
// several right-hand sides, and refuses matrices that are not positive definite.
TEST(Cholesky6, MatchesEigenLltAndRefusesIndefinite) {
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  std::mt19937 rng(17);
  std::normal_distribution<double> n;
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Matrix<double, 6, 8> J;
    for (int i = 0; i < J.size(); ++i) J.data()[i] = n(rng);
    Matrix6d A = J * J.transpose();
    A.diagonal().array() += std::pow(10.0, -(trial % 7));  // condition up to ~1e7
    Matrix6d L = Matrix6d::Zero();
    Vector6d inv_diag;
    ASSERT_TRUE((eacik::cholesky_factor<6, double>(A, L, inv_diag)));
    const Eigen::LLT<Matrix6d> llt(A);
    EXPECT_MAT_NEAR(Matrix6d(L.triangularView<Eigen::Lower>()), Matrix6d(llt.matrixL()),
                    1e-12 * A.norm());
    Eigen::Matrix<double, 6, 3> X, B;
    for (int i = 0; i < X.size(); ++i) B.data()[i] = n(rng);
    X = B;
    eacik::cholesky_solve_in_place<6, double>(L, inv_diag, X);
    EXPECT_LE((A * X - B).norm(), 1e-12 * A.norm() * X.norm());
    Vector6d x = B.col(1);
    eacik::cholesky_solve_in_place<6, double>(L, inv_diag, x);
    EXPECT_MAT_NEAR(x, X.col(1), 0.0);
  }
  Matrix6d L, S = Matrix6d::Identity();
  Vector6d inv_diag;
  S(3, 3) = 0;
  EXPECT_FALSE((eacik::cholesky_factor<6, double>(S, L, inv_diag)));
  S(3, 3) = -1;
  EXPECT_FALSE((eacik::cholesky_factor<6, double>(S, L, inv_diag)));
  S(3, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE((eacik::cholesky_factor<6, double>(S, L, inv_diag)));
}

// The closed-form 3x3 Cholesky agrees with Eigen's LDLT on random SPD matrices, and hands
// semi-definite or indefinite ones to LDLT (same answer as LDLT, finite).
TEST(SolveSymmetric3, MatchesLdltAndFallsBackOnSemiDefinite) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int c = 0; c < 200; ++c) {
    Eigen::Matrix<double, 3, 5> B;
    for (int i = 0; i < 15; ++i) B.data()[i] = u(rng);
    Matrix3d A = B * B.transpose();
    A.diagonal().array() += std::pow(10.0, -6.0 * (c % 4) / 3.0);  // condition up to ~1e6
    const Vector3d r(u(rng), u(rng), u(rng));
    const Vector3d x = eacik::solve_symmetric3<double>(A, r);
    EXPECT_LE((A * x - r).norm(), 1e-9 * (1.0 + x.norm() * A.norm())) << "case " << c;
  }
  Eigen::Matrix<double, 3, 2> B = Eigen::Matrix<double, 3, 2>::Random();
  const Matrix3d S = B * B.transpose();  // rank 2
  const Vector3d r = S * Vector3d(0.3, -0.2, 0.1);
  const Vector3d x = eacik::solve_symmetric3<double>(S, r);
  EXPECT_TRUE(x.allFinite());
  EXPECT_MAT_NEAR(x, Vector3d(S.ldlt().solve(r)), 1e-12);
  EXPECT_TRUE(eacik::solve_symmetric3<double>(Matrix3d::Zero(), r).allFinite());
}

TEST(AllFinite, AgreesWithEigenOnEveryKindOfValue) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double big = std::numeric_limits<double>::max();
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double values[] = {0.0, -0.0, 1.0, -big, big, tiny, inf, -inf, nan};
  for (double v : values) {
    for (int i = 0; i < 16; ++i) {
      Eigen::Matrix<double, 16, 1> x = Eigen::Matrix<double, 16, 1>::Constant(big);
      x[i] = v;
      EXPECT_EQ(eacik::detail::all_finite(x), x.allFinite()) << "value " << v << " at " << i;
    }
  }
  Eigen::VectorXd empty;
  EXPECT_TRUE(eacik::detail::all_finite(empty));
  Eigen::VectorXf f = Eigen::VectorXf::Constant(7, std::numeric_limits<float>::max());
  EXPECT_TRUE(eacik::detail::all_finite(f));
  f[3] = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(eacik::detail::all_finite(f));
  const Matrix3d R = Matrix3d::Identity();
  EXPECT_TRUE(eacik::detail::all_finite(R));
}

TEST(AdaptiveDamping, ZeroAboveThresholdAndMaximalAtRankLoss) {
  EXPECT_EQ(eacik::adaptive_damping(0.02, 0.01, 0.01), 0.0);
  EXPECT_NEAR(eacik::adaptive_damping(0.0, 0.01, 0.01), 1e-4, 1e-18);
  EXPECT_NEAR(eacik::adaptive_damping(0.005, 0.01, 0.01), 0.75e-4, 1e-18);
}

// ---- Command shaper -------------------------------------------------------------------------

// Closed-form response of G(s) to a unit ramp r(t) = t (overdamped, xi > 1).
double ramp_response(double t, double xi, double w) {
  if (t <= 0) return 0;
  const double r = w * std::sqrt(xi * xi - 1);
  const double p1 = -xi * w + r, p2 = -xi * w - r;
  // Y = G(s)/s^2: residues at the poles, plus t (G(0) = 1) and no constant (1 - G has a double
  // zero at s = 0).
  const double A = (w * w + 2 * xi * w * p1) / (p1 * p1 * (p1 - p2));
  const double B = (w * w + 2 * xi * w * p2) / (p2 * p2 * (p2 - p1));
  return t + A * (std::exp(p1 * t) - 1) + B * (std::exp(p2 * t) - 1);
}

TEST(Shaper, StepResponseMatchesTheClosedForm) {
  const double xi = 2, w = 30, dt = 1e-3;
  const eacik::CommandShaper<double> shaper(xi, w, dt);
  double x1 = 0, x2 = 0;
  // Unit step in theta over the first period (theta moves linearly 0 -> 1), then held.
  // The slow pole is at -xi w + w sqrt(xi^2 - 1) = -8.04 1/s: 2 s settle it to ~1e-7.
  double peak = 0;
  for (int n = 1; n <= 2000; ++n) {
    const double theta0 = n == 1 ? 0.0 : 1.0, rate = n == 1 ? 1.0 / dt : 0.0;
    shaper.advance(x1, x2, theta0, rate);
    const double t = n * dt;
    const double expected = (ramp_response(t, xi, w) - ramp_response(t - dt, xi, w)) / dt;
    ASSERT_NEAR(x1, expected, 1e-10) << "n = " << n;
    peak = std::max(peak, x1);
  }
  EXPECT_NEAR(x1, 1.0, 1e-6);  // DC gain 1
  // The numerator zero makes it overshoot (4.8 % for xi = 2, w = 30): why the shaped commands are
  // clamped to the joint limits.
  EXPECT_GT(peak, 1.04);
  EXPECT_LT(peak, 1.06);
}

TEST(Shaper, UnitDcGainAndNoSteadyLagOnARamp) {
  const eacik::CommandShaper<double> shaper(2.0, 30.0, 1e-3);
  double x1 = 0, x2 = 0;
  for (int n = 0; n < 6000; ++n) shaper.advance(x1, x2, 0.7, 0.0);  // slow pole: 8.04 1/s
  EXPECT_NEAR(x1, 0.7, 1e-12);
  EXPECT_NEAR(x2, 0.0, 1e-10);  // [rad/s]: rounding of 6000 steps through omega^2 = 900
  // Ramp theta = 0.2 + 0.5 t: after the transient, theta_c = theta and theta_c' = 0.5.
  x1 = 0.2;
  x2 = 0.0;
  double theta = 0.2;
  for (int n = 0; n < 6000; ++n) {
    shaper.advance(x1, x2, theta, 0.5);
    theta += 0.5e-3;
  }
  EXPECT_NEAR(x1, theta, 1e-10);
  EXPECT_NEAR(x2, 0.5, 1e-10);
}

TEST(Shaper, SinusoidGainMatchesTheTransferFunction) {
  const double xi = 2, w = 30, dt = 1e-3;
  const eacik::CommandShaper<double> shaper(xi, w, dt);
  for (double omega : {1.0, 10.0, 30.0, 100.0, 300.0}) {
    double x1 = 0, x2 = 0, peak = 0;
    const int n_total = static_cast<int>(std::ceil((20.0 + 20 * 2 * M_PI / omega) / dt));
    for (int n = 0; n < n_total; ++n) {
      const double t0 = n * dt, t1 = t0 + dt;
      // The input moves linearly between samples, as the IK's theta does.
      shaper.advance(x1, x2, std::sin(omega * t0),
                     (std::sin(omega * t1) - std::sin(omega * t0)) / dt);
      if (t1 > 10.0) peak = std::max(peak, std::abs(x1));
    }
    // Sampling at 1 kHz sees the peak to within 1 - cos(omega dt / 2); the piecewise-linear input
    // has the gain sinc-like factor of linear interpolation, (omega dt)^2 / 12 to first order.
    const double tol = 1e-4 + 0.25 * (omega * dt) * (omega * dt);
    EXPECT_NEAR(peak, shaper.gain(omega), tol * shaper.gain(omega) + 1e-6) << "omega " << omega;
  }
  EXPECT_NEAR(shaper.gain(0.0), 1.0, 1e-15);
}

// A shaper far faster than the loop: the exact discretization first loses accuracy (scaling and
// squaring a stiff 6x6 exponential), then overflows. Once, omega^2 * dt = inf made expm convert
// an infinite log2 to int (undefined; NaN commands in practice). Now expm returns NaN there and
// discretization_error() says so, which validate() turns into a ParameterError.
TEST(Shaper, DiscretizationErrorIsSmallInRangeAndNaNOnOverflow) {
  EXPECT_LT(eacik::CommandShaper<double>(2.0, 30.0, 1e-3).discretization_error(), 1e-12);
  EXPECT_LT(eacik::CommandShaper<double>(2.0, 3e4, 1e-3).discretization_error(), 1e-6);
  EXPECT_GT(eacik::CommandShaper<double>(2.0, 1e8, 1e-3).discretization_error(), 1e-4);
  for (double w : {1e100, 1e154, 1e200, 1.7e308}) {
    const eacik::CommandShaper<double> s(2.0, w, 1e-3);
    EXPECT_TRUE(std::isnan(s.discretization_error())) << w;
  }
  EXPECT_TRUE(std::isnan(eacik::CommandShaper<double>(1e300, 1e3, 1e-3).discretization_error()));
}

// In float, Phi theta_c + G0 theta with theta_c = theta does not round back to theta: the shaper
// settled up to 1.9e-5 rad off a held input, with a constant 1.4e-4 rad/s. In the deviation form
// a held input is an exact equilibrium.
TEST(Shaper, FloatCommandsRestExactlyOnAHeldInput) {
  const eacik::CommandShaper<float> shaper(2.0f, 30.0f, 1e-3f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-2.5f, 2.5f);
  for (int trial = 0; trial < 1000; ++trial) {
    const float theta = u(rng);
    float x1 = theta, x2 = 0;
    for (int n = 0; n < 1000; ++n) shaper.advance(x1, x2, theta, 0.0f);
    ASSERT_EQ(x1, theta) << trial;
    ASSERT_EQ(x2, 0.0f) << trial;
  }
  // After a step, a state kept as theta_c stalls where its moves fall below half a float
  // rounding unit of theta_c (3.5e-6 rad off 0.7 here); kept as theta_c - theta, as the solver
  // keeps it, it settles onto the input like the double shaper (slow pole 8.04 1/s: e^-32 in 4 s).
  float dev = -0.7f, vdev = 0;
  for (int n = 0; n < 4000; ++n) shaper.advance_deviation(dev, vdev);
  EXPECT_LT(std::abs(dev), 1e-12f);
  EXPECT_LT(std::abs(vdev), 1e-11f);
  const eacik::CommandShaper<double> twin(2.0, 30.0, 1e-3);
  double ddev = -0.7, dvdev = 0;
  for (int n = 0; n < 4000; ++n) twin.advance_deviation(ddev, dvdev);
  EXPECT_NEAR(dev, ddev, 1e-3 * std::abs(ddev));  // float rounding over 4000 steps
}

// ---- Parameters -----------------------------------------------------------------------------

template <typename Scalar = double>
void expect_invalid(const eacik::SolverParams& p, const std::string& needle) {
  try {
    p.validate_all<Scalar>();
    ADD_FAILURE() << "expected ParameterError naming " << needle;
  } catch (const eacik::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Params, PaperSettingsAreThePapersAndValid) {
  const eacik::SolverParams p = eacik::SolverParams::paper();
  EXPECT_EQ(p.task.position_weight, 1.0);
  EXPECT_EQ(p.task.orientation_weight, 0.5);
  EXPECT_EQ(p.task.gamma, 100.0);
  EXPECT_EQ(p.task.gain, 150.0);
  EXPECT_EQ(p.shaper.damping, 2.0);
  EXPECT_EQ(p.shaper.frequency, 30.0);
  EXPECT_EQ(p.dt, 1e-3);
  EXPECT_NO_THROW(p.validate());
  EXPECT_NO_THROW(eacik::SolverParams::recommended().validate());
  EXPECT_EQ(p.integration.scheme, eacik::Integrator::AdamsBashforthMoulton);
  EXPECT_EQ(p.eac.inverse, eacik::ReducedInverse::MinimumNorm);
  EXPECT_FALSE(p.secondary.feedforward);
  EXPECT_EQ(p.secondary.posture_gain, 0.0);
}

// Default-constructed parameters are the recommended configuration; the paper's are explicit.
TEST(Params, DefaultsAreTheRecommendedConfiguration) {
  const eacik::SolverParams d, r = eacik::SolverParams::recommended();
  EXPECT_EQ(d.integration.scheme, eacik::Integrator::Euler);
  EXPECT_TRUE(d.integration.matched_decay);
  EXPECT_EQ(d.integration.max_substeps, 10);
  EXPECT_EQ(d.eac.inverse, eacik::ReducedInverse::TaskWeighted);
  EXPECT_TRUE(d.secondary.feedforward);
  EXPECT_EQ(d.secondary.posture_gain, 2.0);
  EXPECT_TRUE(d.limits.saturate_in_solve);
  EXPECT_EQ(d.integration.scheme, r.integration.scheme);
  EXPECT_NO_THROW(d.validate_all());
}

TEST(Params, ValidateNamesTheBadFieldAndValue) {
  const auto with = [](auto change) {
    eacik::SolverParams p = eacik::SolverParams::paper();
    change(p);
    return p;
  };
  expect_invalid(with([](auto& p) { p.task.gamma = 0; }), "task.gamma = 0");
  expect_invalid(with([](auto& p) { p.integration.substep_stall_error = -1e-5; }),
                 "substep_stall_error = -1e-05");
  expect_invalid(with([](auto& p) { p.integration.substep_stall_error = std::nan(""); }),
                 "substep_stall_error = nan");
  expect_invalid(with([](auto& p) { p.task.gamma = -1; }), "gamma = -1");
  expect_invalid(with([](auto& p) { p.task.gain = 0; }), "gain = 0");
  expect_invalid(with([](auto& p) { p.shaper.damping = -2; }), "shaper.damping = -2");
  expect_invalid(with([](auto& p) { p.shaper.frequency = 0; }), "shaper.frequency = 0");
  expect_invalid(with([](auto& p) { p.task.position_weight = 0; }), "position_weight = 0");
  expect_invalid(with([](auto& p) { p.task.orientation_weight = -0.5; }),
                 "orientation_weight = -0.5");
  expect_invalid(with([](auto& p) { p.dt = 0; }), "dt = 0");
  expect_invalid(with([](auto& p) { p.dt = -1e-3; }), "dt = -0.001");
  expect_invalid(with([](auto& p) { p.dt = 10; }), "dt = 10");
  // One rounding above 1 s, not "dt = 1: must be at most 1 s" (ten digits were printed).
  expect_invalid(with([](auto& p) { p.dt = std::nextafter(1.0, 2.0); }),
                 "dt = 1.0000000000000002: must be at most 1 s");
  expect_invalid(with([](auto& p) { p.task.gamma = std::nan(""); }), "gamma = nan");
  expect_invalid(with([](auto& p) { p.integration.substeps = 0; }), "substeps = 0");
  expect_invalid(with([](auto& p) { p.integration.max_substeps = 8; }),
                 "integration.max_substeps = 8");
  expect_invalid(with([](auto& p) { p.limits.max_joint_speed = 0; }), "max_joint_speed = 0");
  expect_invalid(with([](auto& p) { p.input_limit = -1; }), "input_limit = -1");
  expect_invalid(with([](auto& p) { p.input_limit = std::nan(""); }), "input_limit = nan");
  // Positive and finite, but beyond what the shaper's discretization over dt can represent.
  expect_invalid(with([](auto& p) { p.shaper.frequency = 1e200; }), "shaper.frequency = 1e+200");
  expect_invalid(with([](auto& p) { p.shaper.frequency = 1e8; }), "shaper.frequency = 100000000");
  expect_invalid(with([](auto& p) {
                   p.shaper.damping = 1e300;
                   p.shaper.frequency = 1e3;
                 }),
                 "shaper's discretization");
  EXPECT_NO_THROW(with([](auto& p) { p.shaper.frequency = 3e4; }).validate());  // omega dt = 30
  // Enumerators that are not one of the enum's values (a cast from a bad integer).
  expect_invalid(with([](auto& p) { p.integration.scheme = static_cast<eacik::Integrator>(7); }),
                 "integration.scheme = 7");
  expect_invalid(with([](auto& p) { p.znn.activation = static_cast<eacik::Activation>(-1); }),
                 "znn.activation = -1");
  expect_invalid(with([](auto& p) { p.dls.mode = static_cast<eacik::DampingMode>(2); }),
                 "dls.mode = 2");
  expect_invalid(with([](auto& p) { p.eac.inverse = static_cast<eacik::ReducedInverse>(9); }),
                 "eac.inverse = 9");
  // e^p of a metre-scale error overflowed to a numerical failure in every period with p = 1e4.
  expect_invalid(with([](auto& p) { p.znn.power_sigmoid_exponent = 16; }),
                 "power_sigmoid_exponent = 16");
  EXPECT_NO_THROW(with([](auto& p) { p.znn.power_sigmoid_exponent = 15; }).validate());
  // "Never" is a valid threshold.
  EXPECT_NO_THROW(with([](auto& p) {
                    p.degraded_error = std::numeric_limits<double>::infinity();
                    p.integration.substep_error = std::numeric_limits<double>::infinity();
                  }).validate());
  expect_invalid(with([](auto& p) { p.degraded_error = std::nan(""); }), "degraded_error = nan");
}

// The paper's integrator at dt = 50 ms (k dt = 7.5) made the error grow from 0.04 to 0.2: a gain
// beyond the integrator's stability bound on V' = -k V is refused, with the way out.
TEST(Params, GainBeyondTheIntegratorsStabilityIsRefused) {
  eacik::SolverParams p = eacik::SolverParams::paper();
  p.dt = 0.05;
  expect_invalid(p, "gain = 150");
  expect_invalid(p, "stability bound 0.947");
  p.dt = 6e-3;  // k dt = 0.9
  EXPECT_NO_THROW(p.validate());
  p.integration.substeps = p.integration.max_substeps = 2;  // k h = 0.45 with h = dt / 2
  p.dt = 0.012;
  EXPECT_NO_THROW(p.validate());
  eacik::SolverParams e = eacik::SolverParams::paper();
  e.integration.scheme = eacik::Integrator::Euler;
  e.dt = 0.02;  // k dt = 3
  expect_invalid(e, "stability bound 2");
  e.integration.matched_decay = true;  // every step decays by e^(-k h), whatever k h
  EXPECT_NO_THROW(e.validate());
}

// A step whose decay is lost to rounding stalls or freezes the joints with every period reported
// Ok (a float solver at dt = 1e-9 moved no joint in 10 000 periods): refused, per scalar type.
TEST(Params, StepsBelowTheScalarsResolutionAreRefused) {
  eacik::SolverParams p = eacik::SolverParams::recommended();  // k = 150, max_substeps = 10
  ASSERT_EQ(p.task.gain, 150.0);
  ASSERT_EQ(p.integration.max_substeps, 10);
  EXPECT_NO_THROW(p.validate<float>());
  p.dt = 1e-7;  // k dt / 10 = 1.5e-6: 6.8e9 rounding units of double, 13 of float
  EXPECT_NO_THROW(p.validate<double>());
  expect_invalid<float>(p, "dt = 1e-07");
  expect_invalid<float>(p, "gain * dt / max_substeps = 1.5e-06");
  p.dt = 1e-15;  // 1.5e-14: 68 rounding units of double
  expect_invalid<double>(p, "1000 rounding units");
  // k dt / 10 = 1.5e-4 passes in float; the shaper's slowest pole, 30 / (2 + sqrt 3) = 8.04
  // rad/s, decays by 8.04e-5 per period: 675 rounding units of float.
  p.dt = 1e-5;
  EXPECT_NO_THROW(p.validate<double>());
  expect_invalid<float>(p, "shaper's slowest decay per period (8.038 rad/s");
  p.shaper.frequency = 60;  // 16.1 rad/s * 1e-5
  EXPECT_NO_THROW(p.validate<float>());
  // An underdamped shaper decays at xi w.
  p.dt = 1e-3;
  p.shaper.damping = 1e-3;
  p.shaper.frequency = 30;  // 0.03 rad/s * 1e-3 = 3e-5
  EXPECT_NO_THROW(p.validate<double>());
  expect_invalid<float>(p, "(0.03 rad/s");
}

// Parameters are validated in double; a float solver must also be able to hold them.
TEST(Params, FloatSolversRefuseValuesFloatCannotHold) {
  eacik::SolverParams p = eacik::SolverParams::paper();
  EXPECT_NO_THROW(p.validate<float>());
  p.task.gamma = 1e39;  // finite in double, inf in float: every period would be rejected
  EXPECT_NO_THROW(p.validate<double>());
  try {
    p.validate<float>();
    ADD_FAILURE() << "expected ParameterError";
  } catch (const eacik::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("gamma = 1e+39"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scalar type"), std::string::npos) << e.what();
  }
  p.task.gamma = 100;
  p.eac.singular_threshold = 1e-50;  // positive in double, 0 in float
  EXPECT_THROW(p.validate_all<float>(), eacik::ParameterError);
}

// The precompiled eigen-decomposition: ascending eigenvalues that rebuild the matrix with their
// eigenvectors, and the same eigenvalues without the eigenvectors.
TEST(Decompositions, SymmetricEigenRebuildsTheMatrix) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 12, 12> g;
    for (Eigen::Index i = 0; i < g.size(); ++i) g(i) = u(rng);
    const Eigen::Matrix<double, 12, 12> a = g * g.transpose();  // semi-definite, as the laws' are
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>> es, values;
    eacik::symmetric_eigen<double, 12>(a, Eigen::ComputeEigenvectors, es);
    eacik::symmetric_eigen<double, 12>(a, Eigen::EigenvaluesOnly, values);
    ASSERT_EQ(es.info(), Eigen::Success);
    const Eigen::Matrix<double, 12, 12> rebuilt =
        es.eigenvectors() * es.eigenvalues().asDiagonal() * es.eigenvectors().transpose();
    EXPECT_MAT_NEAR(rebuilt, a, 1e-12 * a.norm());
    EXPECT_MAT_NEAR(values.eigenvalues(), es.eigenvalues(), 1e-12 * a.norm());
    for (int i = 1; i < 12; ++i) EXPECT_LE(es.eigenvalues()[i - 1], es.eigenvalues()[i]);
  }
}

// The precompiled LDL^T: a solve that writes over its right-hand side gives the same bits as one
// into another vector, and solves the system; in float too, with a matrix right-hand side.
TEST(Decompositions, LdltSolvesInPlaceAsOutOfPlace) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Matrix<double, 12, 12> g;
    Eigen::Matrix<double, 12, 1> b;
    for (Eigen::Index i = 0; i < g.size(); ++i) g(i) = u(rng);
    for (Eigen::Index i = 0; i < b.size(); ++i) b(i) = u(rng);
    const Eigen::Matrix<double, 12, 12> a =
        g * g.transpose() + 1e-3 * Eigen::Matrix<double, 12, 12>::Identity();
    Eigen::LDLT<Eigen::Matrix<double, 12, 12>> f;
    eacik::ldlt_factor<double, 12>(a, f);
    const Eigen::Matrix<double, 12, 1> x = eacik::ldlt_solved<double, 12, 1>(f, b);
    Eigen::Matrix<double, 12, 1> y = b;
    eacik::ldlt_solve<double, 12, 1>(f, y, y);
    EXPECT_TRUE((x.array() == y.array()).all());
    EXPECT_MAT_NEAR(a * x, b, 1e-9);

    Eigen::Matrix<float, 6, 6> gf;
    for (Eigen::Index i = 0; i < gf.size(); ++i) gf(i) = float(u(rng));
    const Eigen::Matrix<float, 6, 6> af =
        gf * gf.transpose() + 0.1f * Eigen::Matrix<float, 6, 6>::Identity();
    Eigen::LDLT<Eigen::Matrix<float, 6, 6>> ff;
    eacik::ldlt_factor<float, 6>(af, ff);
    Eigen::Matrix<float, 6, 6> inverse;
    eacik::ldlt_solve<float, 6, 6>(ff, Eigen::Matrix<float, 6, 6>::Identity(), inverse);
    EXPECT_MAT_NEAR(af * inverse, (Eigen::Matrix<float, 6, 6>::Identity()), 1e-3);
  }
}

}  // namespace
