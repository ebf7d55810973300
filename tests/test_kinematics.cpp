// Forward kinematics and geometric Jacobians: against finite differences, against the model's
// own run-time link poses, fixed-size against run-time size.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "test_util.hpp"

namespace {

using eacik::DualArmTopology;
using eacik::Model;
using eacik_test::MatricesNear;

// Central differences of the tip pose of both arms; columns as in TipState::jacobian.
template <typename Kin>
void finite_difference_jacobians(const Kin& kin, const typename Kin::TorsoVector& qb,
                                 const typename Kin::ArmVector& q1,
                                 const typename Kin::ArmVector& q2, Eigen::MatrixXd& J1,
                                 Eigen::MatrixXd& J2, double h) {
  const int nb = kin.nb();
  J1.setZero(6, nb + kin.na(0));
  J2.setZero(6, nb + kin.na(1));
  auto lp = kin.make_tip(0), rp = kin.make_tip(1), lm = kin.make_tip(0), rm = kin.make_tip(1);
  const auto column = [&](const auto& plus, const auto& minus, Eigen::MatrixXd& J, int c) {
    J.block<3, 1>(0, c) = (plus.position - minus.position).template cast<double>() / (2 * h);
    const Eigen::Matrix3d dR = (plus.rotation * minus.rotation.transpose()).template cast<double>();
    J.block<3, 1>(3, c) = eacik::so3_log<double>(dR) / (2 * h);
  };
  for (int i = 0; i < nb; ++i) {
    auto a = qb, b = qb;
    a[i] += h;
    b[i] -= h;
    kin.forward(a, q1, q2, lp, rp);
    kin.forward(b, q1, q2, lm, rm);
    column(lp, lm, J1, i);
    column(rp, rm, J2, i);
  }
  for (int k = 0; k < 2; ++k) {
    for (int i = 0; i < kin.na(k); ++i) {
      auto a1 = q1, b1 = q1, a2 = q2, b2 = q2;
      (k == 0 ? a1 : a2)[i] += h;
      (k == 0 ? b1 : b2)[i] -= h;
      kin.forward(qb, a1, a2, lp, rp);
      kin.forward(qb, b1, b2, lm, rm);
      if (k == 0) {
        column(lp, lm, J1, nb + i);
      } else {
        column(rp, rm, J2, nb + i);
      }
    }
  }
}

// Pose of `tip` in the `base` frame through Model::link_pose, an independent code path.
eacik::FrameTransform<double> model_pose(const Model& model, const DualArmTopology& topo,
                                         const Eigen::VectorXd& qb, const Eigen::VectorXd& q1,
                                         const Eigen::VectorXd& q2, int arm) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_joints());
  for (const auto& [index, value] : topo.locked) q[index] = value;
  for (int i = 0; i < topo.nb(); ++i) q[topo.torso[i]] = qb[i];
  for (int i = 0; i < topo.na(0); ++i) q[topo.arms[0][i]] = q1[i];
  for (int i = 0; i < topo.na(1); ++i) q[topo.arms[1][i]] = q2[i];
  return model.link_pose(topo.base_link, q).inverse() * model.link_pose(topo.tip_links[arm], q);
}

template <typename Kin>
void check_configuration(const Model& model, const Kin& kin, const typename Kin::TorsoVector& qb,
                         const typename Kin::ArmVector& q1, const typename Kin::ArmVector& q2,
                         double fd_tol) {
  auto left = kin.make_tip(0), right = kin.make_tip(1);
  ASSERT_TRUE(kin.compute(qb, q1, q2, left, right));
  Eigen::MatrixXd J1, J2;
  finite_difference_jacobians(kin, qb, q1, q2, J1, J2, 1e-6);
  EXPECT_MAT_NEAR(left.jacobian, J1, fd_tol);
  EXPECT_MAT_NEAR(right.jacobian, J2, fd_tol);
  for (int k = 0; k < 2; ++k) {
    const auto& tip = k == 0 ? left : right;
    const auto pose = model_pose(model, kin.topology(), qb.template cast<double>(),
                                 q1.template cast<double>(), q2.template cast<double>(), k);
    EXPECT_MAT_NEAR(tip.position, pose.translation, 1e-12);
    EXPECT_MAT_NEAR(tip.rotation, pose.rotation, 1e-12);
  }
}

class PaperModel : public ::testing::Test {
 protected:
  void SetUp() override {
    model = eacik::load_urdf_file(eacik_test::model_path(eacik_test::kPaperModel));
    topo = eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
  }
  Model model;
  DualArmTopology topo;
};

TEST_F(PaperModel, FixedSizeJacobiansMatchFiniteDifferencesAtRandomConfigurations) {
  const eacik::PaperKinematics kin(model, topo);
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 150; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto qb = eacik_test::random_within(kin.torso_lower(), kin.torso_upper(), rng);
    const auto q1 = eacik_test::random_within(kin.arm_lower(0), kin.arm_upper(0), rng);
    const auto q2 = eacik_test::random_within(kin.arm_lower(1), kin.arm_upper(1), rng);
    check_configuration(model, kin, qb, q1, q2, 1e-7);
  }
}

TEST_F(PaperModel, HandPickedConfigurations) {
  const eacik::PaperKinematics kin(model, topo);
  using TV = eacik::PaperKinematics::TorsoVector;
  using AV = eacik::PaperKinematics::ArmVector;
  // Zero configuration (for this model: arms hanging straight, elbows straight).
  check_configuration(model, kin, TV::Zero(), AV::Zero(), AV::Zero(), 1e-7);
  // Straight elbow with the shoulder raised, torso turned.
  AV q = AV::Zero();
  q[1] = 0.5 * (kin.arm_lower(0)[1] + kin.arm_upper(0)[1]);
  check_configuration(model, kin, TV::Constant(0.1), q, q, 1e-7);
  // Every joint at a limit.
  check_configuration(model, kin, kin.torso_upper(), kin.arm_lower(0), kin.arm_upper(1), 1e-7);
}

TEST_F(PaperModel, FixedAndRunTimeSizesAgree) {
  const eacik::PaperKinematics fixed(model, topo);
  const eacik::DynamicKinematics dynamic(model, topo);
  const eacik::DualArmKinematics<3, 8, float> single(model, topo);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const auto qb = eacik_test::random_within(fixed.torso_lower(), fixed.torso_upper(), rng);
    const auto q1 = eacik_test::random_within(fixed.arm_lower(0), fixed.arm_upper(0), rng);
    const auto q2 = eacik_test::random_within(fixed.arm_lower(1), fixed.arm_upper(1), rng);
    auto fl = fixed.make_tip(0), fr = fixed.make_tip(1);
    auto dl = dynamic.make_tip(0), dr = dynamic.make_tip(1);
    auto sl = single.make_tip(0), sr = single.make_tip(1);
    ASSERT_TRUE(fixed.compute(qb, q1, q2, fl, fr));
    ASSERT_TRUE(dynamic.compute(qb, q1, q2, dl, dr));
    ASSERT_TRUE(single.compute(qb.cast<float>(), q1.cast<float>(), q2.cast<float>(), sl, sr));
    EXPECT_MAT_NEAR(fl.jacobian, dl.jacobian, 1e-14);
    EXPECT_MAT_NEAR(fr.position, dr.position, 1e-14);
    EXPECT_MAT_NEAR(fr.rotation, dr.rotation, 1e-14);
    // Single precision: a few ulps of 1 m scale per joint.
    EXPECT_MAT_NEAR(fl.jacobian, sl.jacobian, 2e-5);
    EXPECT_MAT_NEAR(fr.position, sr.position, 2e-5);
  }
}

// The base need not be the URDF's root: with a `world` link above base_link (placed off the
// origin and turned), poses and Jacobians are still those in base_link's frame, unchanged.
TEST_F(PaperModel, BaseBelowTheRootGivesTheSameBaseFrame) {
  std::ifstream file(eacik_test::model_path(eacik_test::kPaperModel));
  std::stringstream text;
  text << file.rdbuf();
  std::string urdf = text.str();
  const std::size_t robot = urdf.find("<robot");
  const std::size_t at = urdf.find('>', robot);
  ASSERT_TRUE(robot != std::string::npos && at != std::string::npos);
  urdf.insert(at + 1,
              "\n<link name=\"world\"/>\n<joint name=\"world_to_base\" type=\"fixed\">"
              "<parent link=\"world\"/><child link=\"base_link\"/>"
              "<origin xyz=\"1 -2 0.5\" rpy=\"0.3 -0.2 1.1\"/></joint>\n");
  const Model rooted = eacik::load_urdf_string(urdf);
  ASSERT_NE(rooted.find_link("world"), -1);
  const auto rooted_topo =
      eacik::make_dual_arm_topology(rooted, "base_link", "left_tool", "right_tool");
  const eacik::PaperKinematics kin(model, topo), below(rooted, rooted_topo);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const auto qb = eacik_test::random_within(kin.torso_lower(), kin.torso_upper(), rng);
    const auto q1 = eacik_test::random_within(kin.arm_lower(0), kin.arm_upper(0), rng);
    const auto q2 = eacik_test::random_within(kin.arm_lower(1), kin.arm_upper(1), rng);
    auto l = kin.make_tip(0), r = kin.make_tip(1), bl = below.make_tip(0), br = below.make_tip(1);
    ASSERT_TRUE(kin.compute(qb, q1, q2, l, r));
    ASSERT_TRUE(below.compute(qb, q1, q2, bl, br));
    EXPECT_MAT_NEAR(l.position, bl.position, 1e-14);
    EXPECT_MAT_NEAR(r.rotation, br.rotation, 1e-14);
    EXPECT_MAT_NEAR(l.jacobian, bl.jacobian, 1e-14);
    EXPECT_MAT_NEAR(r.jacobian, br.jacobian, 1e-14);
  }
}

TEST_F(PaperModel, WrongSizesAreReportedNotComputed) {
  const eacik::DynamicKinematics kin(model, topo);
  auto left = kin.make_tip(0), right = kin.make_tip(1);
  const Eigen::VectorXd qb = Eigen::VectorXd::Zero(3), qa = Eigen::VectorXd::Zero(8);
  EXPECT_TRUE(kin.compute(qb, qa, qa, left, right));
  left.position.setConstant(42.0);
  EXPECT_FALSE(kin.compute(Eigen::VectorXd::Zero(2), qa, qa, left, right));
  EXPECT_FALSE(kin.compute(qb, Eigen::VectorXd::Zero(7), qa, left, right));
  EXPECT_EQ(left.position, Eigen::Vector3d::Constant(42.0));  // untouched
  auto wrong = eacik::DynamicKinematics::Tip{};
  EXPECT_FALSE(kin.compute(qb, qa, qa, wrong, right));
}

TEST_F(PaperModel, InstantiationSizeMismatchThrows) {
  using Wrong = eacik::DualArmKinematics<2, 8>;
  EXPECT_THROW(Wrong(model, topo), eacik::ModelError);
  using WrongArm = eacik::DualArmKinematics<3, 7>;
  try {
    WrongArm kin(model, topo);
    FAIL() << "expected ModelError";
  } catch (const eacik::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("left arm has 8 joints"), std::string::npos) << e.what();
  }
}

TEST_F(PaperModel, LockedJointActsAsFixedAtItsValue) {
  eacik::DualArmOptions options;
  const std::string locked = topo.arm_names(model, 0)[3];
  options.locked_joints[locked] = 0.4;
  const auto locked_topo =
      eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool", options);
  ASSERT_EQ(locked_topo.na(0), 7);
  const eacik::DynamicKinematics kin(model, locked_topo);
  const eacik::PaperKinematics full(model, topo);
  std::mt19937 rng(3);
  const auto qb = eacik_test::random_within(full.torso_lower(), full.torso_upper(), rng);
  auto q1 = eacik_test::random_within(full.arm_lower(0), full.arm_upper(0), rng);
  const auto q2 = eacik_test::random_within(full.arm_lower(1), full.arm_upper(1), rng);
  q1[3] = 0.4;
  Eigen::VectorXd q1_short(7);
  q1_short << q1.head<3>(), q1.tail<4>();
  auto l = kin.make_tip(0), r = kin.make_tip(1);
  auto fl = full.make_tip(0), fr = full.make_tip(1);
  ASSERT_TRUE(kin.compute(qb, q1_short, q2, l, r));
  ASSERT_TRUE(full.compute(qb, q1, q2, fl, fr));
  EXPECT_MAT_NEAR(l.position, fl.position, 1e-14);
  EXPECT_MAT_NEAR(l.rotation, fl.rotation, 1e-14);
  Eigen::MatrixXd expected(6, 10);
  expected << fl.jacobian.leftCols<6>(), fl.jacobian.rightCols<4>();
  EXPECT_MAT_NEAR(l.jacobian, expected, 1e-14);
  check_configuration(model, kin, Eigen::VectorXd(qb), q1_short, Eigen::VectorXd(q2), 1e-7);
}

TEST(RandomTrees, JacobiansMatchFiniteDifferences) {
  int configurations = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const eacik_test::RandomTree tree = eacik_test::random_tree(seed);
    const Model model = eacik::load_urdf_string(tree.xml);
    const auto topo = eacik::make_dual_arm_topology(model, "base_link", "tip_left", "tip_right");
    ASSERT_EQ(topo.nb(), tree.nb);
    ASSERT_EQ(topo.na(0), tree.na_left);
    ASSERT_EQ(topo.na(1), tree.na_right);
    const eacik::DynamicKinematics kin(model, topo);
    std::mt19937 rng(seed);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd qb =
          eacik_test::random_within(kin.torso_lower(), kin.torso_upper(), rng);
      const Eigen::VectorXd q1 = eacik_test::random_within(kin.arm_lower(0), kin.arm_upper(0), rng);
      const Eigen::VectorXd q2 = eacik_test::random_within(kin.arm_lower(1), kin.arm_upper(1), rng);
      check_configuration(model, kin, qb, q1, q2, 1e-7);
      ++configurations;
    }
  }
  EXPECT_GE(configurations, 100);
}

TEST(RandomTrees, LongChainsMatchFiniteDifferences) {
  // Arms of more than 16 joints: the kinematics pass takes their sines and cosines in chunks.
  int long_ones = 0;
  for (unsigned seed = 100; seed < 120; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const eacik_test::RandomTree tree = eacik_test::random_tree(seed, 8, 40);
    const Model model = eacik::load_urdf_string(tree.xml);
    const auto topo = eacik::make_dual_arm_topology(model, "base_link", "tip_left", "tip_right");
    const eacik::DynamicKinematics kin(model, topo);
    if (std::max(kin.na(0), kin.na(1)) > 16) ++long_ones;
    std::mt19937 rng(seed);
    const Eigen::VectorXd qb = eacik_test::random_within(kin.torso_lower(), kin.torso_upper(), rng);
    const Eigen::VectorXd q1 = eacik_test::random_within(kin.arm_lower(0), kin.arm_upper(0), rng);
    const Eigen::VectorXd q2 = eacik_test::random_within(kin.arm_lower(1), kin.arm_upper(1), rng);
    check_configuration(model, kin, qb, q1, q2, 1e-6);
  }
  EXPECT_GE(long_ones, 3);
}

}  // namespace
