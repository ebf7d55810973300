// Orientation conventions: SO(3) log/exp, roll-pitch-yaw, and the Euler ZYX analytic Jacobian.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "test_util.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Vector3d(n(rng), n(rng), n(rng)).normalized();
}

TEST(Orientation, LogInvertsExpIncludingNearIdentityAndPi) {
  std::mt19937 rng(1);
  for (double angle : {0.0, 1e-12, 1e-8, 1e-4, 0.3, 1.0, 2.0, 3.0, M_PI - 1e-3, M_PI - 1e-7}) {
    for (int i = 0; i < 20; ++i) {
      const Vector3d w = angle * random_unit(rng);
      const Vector3d back = eacik::so3_log<double>(eacik::so3_exp<double>(w));
      EXPECT_MAT_NEAR(back, w, 1e-9) << "angle " << angle;
    }
  }
  // Exactly pi: the axis up to sign.
  const Vector3d axis = Vector3d(1, 2, -0.5).normalized();
  const Vector3d w = eacik::so3_log<double>(eacik::so3_exp<double>(Vector3d(M_PI * axis)));
  EXPECT_NEAR(w.norm(), M_PI, 1e-9);
  EXPECT_NEAR(std::abs(w.normalized().dot(axis)), 1.0, 1e-9);
}

// Units in the last place of the double nearest to `ref` (ulp(1) below 1, where absolute error is
// what a pose sees).
double ulp_error(double got, long double ref) {
  const double r = std::max(std::abs(double(ref)), 1.0 / 64);
  const double ulp = std::nextafter(r, 2 * r) - r;
  return double(std::abs((long double)got - ref) / ulp);
}

TEST(Trig, SinCosWithinTwoUlpOfLongDoubleReference) {
  std::mt19937 rng(3);
  for (const double range : {1.0, 4.0, 100.0, eacik::detail::kSinCosRange}) {
    std::uniform_real_distribution<double> u(-range, range);
    double worst = 0;
    for (int i = 0; i < 100000; ++i) {
      const double x = u(rng);
      double s = 0, c = 0;
      eacik::detail::sincos(x, s, c);
      worst = std::max(
          {worst, ulp_error(s, std::sin((long double)x)), ulp_error(c, std::cos((long double)x))});
    }
    // 1.56 ulp measured up to |x| = 100, 2.41 ulp at 1e5 (the reduction's rounding grows with k).
    EXPECT_LE(worst, range <= 100 ? 2.0 : 3.0) << "range " << range;
  }
  // Quadrant boundaries and exact values.
  for (int k = -8; k <= 8; ++k) {
    const double x = k * M_PI / 4;
    double s = 0, c = 0;
    eacik::detail::sincos(x, s, c);
    EXPECT_LE(ulp_error(s, std::sin((long double)x)), 2.0) << x;
    EXPECT_LE(ulp_error(c, std::cos((long double)x)), 2.0) << x;
  }
  double s = 1, c = 0;
  eacik::detail::sincos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_EQ(c, 1.0);
}

TEST(Trig, OutOfRangeAndNonFiniteGoToLibm) {
  const double big = 1e7 + 0.3;
  double x[3] = {0.5, big, -2.0}, s[3], c[3];
  eacik::detail::sincos_batch(x, s, c, 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s[i], std::sin(x[i]));
    EXPECT_EQ(c[i], std::cos(x[i]));
  }
  double sn = 0, cs = 0;
  eacik::detail::sincos(std::numeric_limits<double>::quiet_NaN(), sn, cs);
  EXPECT_TRUE(std::isnan(sn) && std::isnan(cs));
  eacik::detail::sincos(std::numeric_limits<double>::infinity(), sn, cs);
  EXPECT_TRUE(std::isnan(sn) && std::isnan(cs));
  float fs = 0, fc = 0;
  eacik::detail::sincos(1.0f, fs, fc);
  EXPECT_EQ(fs, float(std::sin(1.0)));
  EXPECT_EQ(fc, float(std::cos(1.0)));
}

TEST(Orientation, LogSmallAngleSeriesMatchesAtan2Form) {
  // Below t = tan(angle) = 1e-2 the log uses atan's series instead of atan2.
  std::mt19937 rng(5);
  for (double angle : {1e-9, 1e-6, 1e-4, 1e-3, 5e-3, 9.99e-3, 1.001e-2, 2e-2}) {
    for (int i = 0; i < 20; ++i) {
      const Vector3d w = angle * random_unit(rng);
      const Matrix3d R = Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix();
      const Vector3d v(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
      const double s = 0.5 * v.norm(), c = 0.5 * (R.trace() - 1);
      const Vector3d expected = (std::atan2(s, c) / (2 * s)) * v;
      const Vector3d got = eacik::so3_log<double>(R);
      EXPECT_LE((got - expected).norm(), 4e-16 * angle) << "angle " << angle;
      EXPECT_LE((got - w).norm(), 1e-15 * std::max(angle, 1e-3)) << "angle " << angle;
    }
  }
  EXPECT_EQ(eacik::so3_log<double>(Matrix3d::Identity()), Vector3d::Zero());
}

TEST(Orientation, ExpMatchesAngleAxis) {
  // Both sides round (and recover the axis from w): a few ulp of 1 apart, up to 1.3e-15 seen.
  std::mt19937 rng(6);
  for (double angle : {1e-10, 1e-6, 0.1, 1.0, 3.0, M_PI, 10.0}) {
    for (int i = 0; i < 20; ++i) {
      const Vector3d a = random_unit(rng);
      EXPECT_MAT_NEAR(eacik::so3_exp<double>(Vector3d(angle * a)),
                      Eigen::AngleAxisd(angle, a).toRotationMatrix(), 4e-15);
    }
  }
}

TEST(Orientation, RpyRoundTripAndConvention) {
  const Vector3d rpy(0.3, -0.4, 2.5);
  const Matrix3d R = eacik::rpy_to_rotation<double>(rpy);
  const Matrix3d expected =
      (Eigen::AngleAxisd(2.5, Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.4, Vector3d::UnitY()) *
       Eigen::AngleAxisd(0.3, Vector3d::UnitX()))
          .toRotationMatrix();
  EXPECT_MAT_NEAR(R, expected, 1e-15);
  EXPECT_MAT_NEAR(eacik::rotation_to_rpy<double>(R), rpy, 1e-14);
}

TEST(Orientation, RpyAtGimbalLockRebuildsTheRotation) {
  // At pitch = +-pi/2 only yaw - roll (or yaw + roll) is defined; the angles returned must still
  // give R back (taken from rounding-level entries they were off by 0.38).
  for (const double pitch : {M_PI / 2, -M_PI / 2}) {
    for (const double roll : {0.3, -2.0, 3.0}) {
      const Matrix3d R = eacik::rpy_to_rotation<double>(Vector3d(roll, pitch, 0.7));
      const Vector3d rpy = eacik::rotation_to_rpy<double>(R);
      EXPECT_DOUBLE_EQ(rpy[0], 0.0);
      EXPECT_MAT_NEAR(eacik::rpy_to_rotation<double>(rpy), R, 1e-15);
    }
  }
  // Just off it, the ordinary formulas: the rotation is rebuilt to cos(pitch)-level accuracy.
  const Matrix3d R = eacik::rpy_to_rotation<double>(Vector3d(0.3, M_PI / 2 - 1e-7, 0.7));
  EXPECT_MAT_NEAR(eacik::rpy_to_rotation<double>(eacik::rotation_to_rpy<double>(R)), R, 1e-9);
}

TEST(Orientation, EulerErrorIsSmallAcrossPitchHalfPi) {
  // Two rotations 2 mrad apart on either side of pitch = pi/2 (|cos(pitch)| = 1e-3, not flagged
  // singular): measured to the standard angles of R_ref, the error read (pi, 0, pi).
  const Matrix3d R_ref = eacik::rpy_to_rotation<double>(Vector3d(0.3, M_PI / 2 - 1e-3, 0.7));
  const Matrix3d R = eacik::rpy_to_rotation<double>(Vector3d(0.3, M_PI / 2 + 1e-3, 0.7));
  EXPECT_NEAR(eacik::so3_log<double>(Matrix3d(R_ref * R.transpose())).norm(), 2e-3, 1e-12);
  const Vector3d e = eacik::EulerZYX::orientation_error<double>(R_ref, R);
  EXPECT_MAT_NEAR(e, Vector3d(0, 2e-3, 0), 1e-9);
  // Where the standard angles are the nearer, they are used, unchanged.
  const Matrix3d R2 = eacik::rpy_to_rotation<double>(Vector3d(0.31, 0.5, 0.69));
  const Vector3d d = eacik::rotation_to_rpy<double>(R_ref) - eacik::rotation_to_rpy<double>(R2);
  EXPECT_EQ(eacik::EulerZYX::orientation_error<double>(R_ref, R2), d);
}

TEST(Orientation, EulerReferenceRateIsTheErrorRateOnBothAngleTriples) {
  // d/dt of orientation_error(R_ref(t), R) with R_ref' = [w]x R_ref must be reference_rate(),
  // whether the error is measured to R_ref's standard angles or to its second triple.
  const Vector3d w(0.1, 0.2, -0.3);
  const Matrix3d R_ref = eacik::rpy_to_rotation<double>(Vector3d(0.3, M_PI / 2 - 0.3, 0.7));
  for (const double current_pitch : {M_PI / 2 - 0.5, M_PI / 2 + 0.3}) {
    const Matrix3d R = eacik::rpy_to_rotation<double>(Vector3d(0.2, current_pitch, 0.6));
    const double h = 1e-6;
    const auto error_at = [&](double t) {
      return eacik::EulerZYX::orientation_error<double>(
          Matrix3d(eacik::so3_exp<double>(Vector3d(t * w)) * R_ref), R);
    };
    const Vector3d fd = (error_at(h) - error_at(-h)) / (2 * h);
    Vector3d rate;
    ASSERT_TRUE(eacik::EulerZYX::reference_rate<double>(R_ref, R, w, rate));
    EXPECT_MAT_NEAR(rate, fd, 1e-8) << "current pitch " << current_pitch;
  }
}

TEST(Orientation, WrapAngle) {
  EXPECT_NEAR(eacik::wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(eacik::wrap_angle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(eacik::wrap_angle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(eacik::wrap_angle(0.25), 0.25, 1e-15);
  EXPECT_NEAR(eacik::wrap_angle(2 * M_PI + 0.25), 0.25, 1e-12);
}

TEST(Orientation, RateMatrixMatchesFiniteDifferences) {
  // w = T(phi) dphi/dt: check by differentiating R(phi(t)) along a random direction.
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int i = 0; i < 50; ++i) {
    const Vector3d phi(u(rng), u(rng), u(rng)), dphi(u(rng), u(rng), u(rng));
    const double h = 1e-6;
    const Matrix3d Rp = eacik::rpy_to_rotation<double>(Vector3d(phi + h * dphi));
    const Matrix3d Rm = eacik::rpy_to_rotation<double>(Vector3d(phi - h * dphi));
    const Vector3d w = eacik::so3_log<double>(Matrix3d(Rp * Rm.transpose())) / (2 * h);
    EXPECT_MAT_NEAR(Vector3d(eacik::rpy_rate_matrix<double>(phi) * dphi), w, 1e-8);
    Matrix3d Tinv;
    ASSERT_TRUE(eacik::EulerZYX::rate_matrix_inverse<double>(phi, Tinv));
    EXPECT_MAT_NEAR(Matrix3d(Tinv * eacik::rpy_rate_matrix<double>(phi)), Matrix3d::Identity(),
                    1e-12);
  }
}

TEST(Orientation, EulerSingularityIsDetected) {
  Matrix3d Tinv;
  EXPECT_FALSE(eacik::EulerZYX::rate_matrix_inverse<double>(Vector3d(0.1, M_PI / 2, 0.2), Tinv));
  Eigen::Matrix<double, 6, 4> J = Eigen::Matrix<double, 6, 4>::Random();
  const Matrix3d R = eacik::rpy_to_rotation<double>(Vector3d(0.0, -M_PI / 2, 0.0));
  EXPECT_FALSE(eacik::EulerZYX::to_task_jacobian(R, J));
  Vector3d rate;
  EXPECT_FALSE(eacik::EulerZYX::reference_rate<double>(R, R, Vector3d(0.1, 0.2, 0.3), rate));
}

TEST(Orientation, EulerTaskJacobianMatchesFiniteDifferencesOnThePaperModel) {
  const auto model = eacik::load_urdf_file(eacik_test::model_path(eacik_test::kPaperModel));
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  const eacik::PaperKinematics kin(model, topo);
  std::mt19937 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const auto qb = eacik_test::random_within(kin.torso_lower(), kin.torso_upper(), rng);
    const auto q1 = eacik_test::random_within(kin.arm_lower(0), kin.arm_upper(0), rng);
    const auto q2 = eacik_test::random_within(kin.arm_lower(1), kin.arm_upper(1), rng);
    auto l = kin.make_tip(0), r = kin.make_tip(1), lp = l, rp = r, lm = l, rm = r;
    kin.compute(qb, q1, q2, l, r);
    if (std::abs(eacik::rotation_to_rpy<double>(l.rotation)[1]) > 1.4) continue;  // near singular
    auto J = l.jacobian;
    ASSERT_TRUE(eacik::EulerZYX::to_task_jacobian(l.rotation, J));
    const double h = 1e-6;
    for (int i = 0; i < 8; ++i) {
      auto a = q1, b = q1;
      a[i] += h;
      b[i] -= h;
      kin.forward(qb, a, q2, lp, rp);
      kin.forward(qb, b, q2, lm, rm);
      const Vector3d d =
          eacik::EulerZYX::orientation_error<double>(lp.rotation, lm.rotation) / (2 * h);
      EXPECT_MAT_NEAR(Vector3d(J.block<3, 1>(3, 3 + i)), d, 1e-6);
    }
    ++checked;
  }
  EXPECT_GE(checked, 50);
}

TEST(Orientation, PoseErrorIsZeroAtTheReferenceAndHasTheRightSign) {
  const Matrix3d R = eacik::rpy_to_rotation<double>(Vector3d(0.2, 0.1, -0.3));
  const Vector3d p(0.5, 0.2, 0.1);
  EXPECT_MAT_NEAR((eacik::pose_error<eacik::RotationVector>(p, R, p, R)),
                  (Eigen::Matrix<double, 6, 1>::Zero()), 1e-15);
  // Reference rotated by +0.01 about z relative to R: error +0.01 z (base frame).
  const Matrix3d Rr = Eigen::AngleAxisd(0.01, Vector3d::UnitZ()).toRotationMatrix() * R;
  const auto e =
      eacik::pose_error<eacik::RotationVector>(Vector3d(p + Vector3d(0.1, 0, 0)), Rr, p, R);
  EXPECT_MAT_NEAR(e, (Eigen::Matrix<double, 6, 1>() << 0.1, 0, 0, 0, 0, 0.01).finished(), 1e-12);
}

}  // namespace
