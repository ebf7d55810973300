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
  // Mimic joints on the chains move with their source.
  for (const auto& m : topo.mimics) q[m.joint] = m.multiplier * q[m.source] + m.offset;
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

// Copies share the robot's description (one description, the same results), and a moved-from
// kinematics still computes: a move copies.
TEST_F(PaperModel, CopiesShareTheDescriptionAndAMovedFromOneStillComputes) {
  eacik::DynamicKinematics original(model, topo);
  const eacik::DynamicKinematics copy = original;
  EXPECT_EQ(&copy.topology(), &original.topology());
  const eacik::DynamicKinematics moved = std::move(original);
  EXPECT_EQ(&moved.topology(), &copy.topology());
  const Eigen::VectorXd qb = Eigen::VectorXd::Constant(3, 0.1);
  const Eigen::VectorXd q1 = Eigen::VectorXd::Constant(8, 0.2), q2 = -q1;
  auto al = original.make_tip(0), ar = original.make_tip(1);  // NOLINT(bugprone-use-after-move)
  auto ml = moved.make_tip(0), mr = moved.make_tip(1);
  ASSERT_TRUE(original.compute(qb, q1, q2, al, ar));  // NOLINT(bugprone-use-after-move)
  ASSERT_TRUE(moved.compute(qb, q1, q2, ml, mr));
  EXPECT_EQ(al.jacobian, ml.jacobian);
  EXPECT_EQ(ar.position, mr.position);
  EXPECT_EQ(original.torso_names(), moved.torso_names());  // NOLINT(bugprone-use-after-move)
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

// A joint of a test URDF: origin, axis, limits and an optional <mimic>.
std::string urdf_joint(const std::string& name, const std::string& type, const std::string& parent,
                       const std::string& child, const std::string& axis, const std::string& limit,
                       const std::string& mimic = "") {
  std::ostringstream o;
  o << "<link name=\"" << child << "\"/><joint name=\"" << name << "\" type=\"" << type
    << "\"><parent link=\"" << parent << "\"/><child link=\"" << child
    << "\"/><origin xyz=\"0.05 -0.1 0.2\" rpy=\"0.3 -0.2 0.4\"/><axis xyz=\"" << axis << "\"/>"
    << limit;
  if (!mimic.empty()) o << "<mimic " << mimic << "/>";
  o << "</joint>\n";
  return o.str();
}

std::string limit(double lower, double upper, double velocity) {
  std::ostringstream o;
  o.precision(17);
  o << "<limit lower=\"" << lower << "\" upper=\"" << upper << "\" effort=\"1\" velocity=\""
    << velocity << "\"/>";
  return o.str();
}

// Mimic joints on every kind of chain position: a torso mimic of a torso joint, arm mimics of
// an arm joint (before and after it), of a torso joint, of a mimic, and across joint types.
std::string coupled_robot() {
  const std::string cont = "<limit effort=\"1\" velocity=\"5\"/>";
  std::string x = "<?xml version=\"1.0\"?><robot name=\"coupled\"><link name=\"base_link\"/>";
  x += urdf_joint("t1", "revolute", "base_link", "t1_link", "0 0 1", limit(-2, 2, 2));
  x += urdf_joint("t2", "revolute", "t1_link", "split", "0.3 1 0.2", limit(-3, 3, 3),
                  "joint=\"t1\" multiplier=\"-0.5\" offset=\"0.1\"");
  // Left: l1, l2 = 2 l1 + 0.2, l3 (prismatic), l4 = 0.7 t1 (prismatic), l5 (continuous),
  // l6 = -1 l3 (prismatic), l7 = 3 l3 (revolute following a slide).
  x += urdf_joint("l1", "revolute", "split", "l1_link", "1 0 0", limit(-2, 2, 2));
  x += urdf_joint("l2", "revolute", "l1_link", "l2_link", "0 1 0", limit(-1, 3, 3),
                  "joint=\"l1\" multiplier=\"2\" offset=\"0.2\"");
  x += urdf_joint("l3", "prismatic", "l2_link", "l3_link", "0 0 1", limit(-0.3, 0.4, 1));
  x += urdf_joint("l4", "prismatic", "l3_link", "l4_link", "1 1 0", limit(-2, 2, 1),
                  "joint=\"t1\" multiplier=\"0.7\"");
  x += urdf_joint("l5", "continuous", "l4_link", "l5_link", "0 0 -1", cont);
  x += urdf_joint("l6", "prismatic", "l5_link", "l6_link", "0 1 1", limit(-1, 1, 1),
                  "joint=\"l3\" multiplier=\"-1\"");
  x += urdf_joint("l7", "revolute", "l6_link", "l7_link", "1 0 1", limit(-2, 2, 2),
                  "joint=\"l3\" multiplier=\"3\" offset=\"-0.1\"");
  x += "<link name=\"l_tool\"/><joint name=\"l_tool_joint\" type=\"fixed\"><parent "
       "link=\"l7_link\"/><child link=\"l_tool\"/><origin xyz=\"0 0 0.1\"/></joint>";
  // Right: r1, r2 = -1.5 r3 (a mimic before its source), r3, r4 = -0.5 r2 (a mimic of a mimic).
  x += urdf_joint("r1", "revolute", "split", "r1_link", "0 1 0", limit(-2, 2, 2));
  x += urdf_joint("r2", "revolute", "r1_link", "r2_link", "0 0 1", limit(-1.5, 0.75, 3),
                  "joint=\"r3\" multiplier=\"-1.5\"");
  x += urdf_joint("r3", "revolute", "r2_link", "r3_link", "1 0 0", limit(-2, 2, 2));
  x += urdf_joint("r4", "continuous", "r3_link", "r_tool", "0.2 0.3 1", cont,
                  "joint=\"r2\" multiplier=\"-0.5\" offset=\"0.3\"");
  return x + "</robot>";
}

TEST(Mimic, CoupledJointsMoveWithTheirSourceAndAreNoArmJoints) {
  const Model model = eacik::load_urdf_string(coupled_robot());
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "l_tool", "r_tool");
  EXPECT_EQ(topo.torso_names(model), (std::vector<std::string>{"t1"}));
  EXPECT_EQ(topo.arm_names(model, 0), (std::vector<std::string>{"l1", "l3", "l5"}));
  EXPECT_EQ(topo.arm_names(model, 1), (std::vector<std::string>{"r1", "r3"}));
  ASSERT_EQ(topo.mimics.size(), 7u);
  const eacik::DynamicKinematics kin(model, topo);
  EXPECT_EQ(kin.nb(), 1);
  EXPECT_EQ(kin.na(0), 3);
  EXPECT_EQ(kin.na(1), 2);
  // The mimic of a mimic follows the joint that moves by itself: r4 = -0.5 (-1.5 r3) + 0.3.
  const auto r4 = std::find_if(topo.mimics.begin(), topo.mimics.end(),
                               [&](const auto& m) { return m.joint == model.find_joint("r4"); });
  ASSERT_NE(r4, topo.mimics.end());
  EXPECT_EQ(r4->source, model.find_joint("r3"));
  EXPECT_DOUBLE_EQ(r4->multiplier, 0.75);
  EXPECT_DOUBLE_EQ(r4->offset, 0.3);
  // Jacobians against central differences of the forward kinematics, and poses against the
  // model's own link poses with every mimic joint set from its source.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd qb = eacik_test::random_within(kin.torso_lower(), kin.torso_upper(), rng);
    const Eigen::VectorXd q1 = eacik_test::random_within(kin.arm_lower(0), kin.arm_upper(0), rng);
    const Eigen::VectorXd q2 = eacik_test::random_within(kin.arm_lower(1), kin.arm_upper(1), rng);
    check_configuration(model, kin, qb, q1, q2, 1e-7);
  }
}

// The Jacobian of the mimic-reduced chain against central differences of Model::link_pose, a
// code path that knows nothing of mimics: each source column is the derivative of the tip pose
// with the mimic joints moved by q = m q_source + offset.
TEST(Mimic, JacobianMatchesDifferencesOfTheModelsLinkPoses) {
  const Model model = eacik::load_urdf_string(coupled_robot());
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "l_tool", "r_tool");
  const eacik::DynamicKinematics kin(model, topo);
  std::mt19937 rng(5);
  const Eigen::VectorXd qb = eacik_test::random_within(kin.torso_lower(), kin.torso_upper(), rng);
  const std::array<Eigen::VectorXd, 2> q{
      eacik_test::random_within(kin.arm_lower(0), kin.arm_upper(0), rng),
      eacik_test::random_within(kin.arm_lower(1), kin.arm_upper(1), rng)};
  auto left = kin.make_tip(0), right = kin.make_tip(1);
  ASSERT_TRUE(kin.compute(qb, q[0], q[1], left, right));
  const double h = 1e-6;
  for (int k = 0; k < 2; ++k) {
    const auto& J = k == 0 ? left.jacobian : right.jacobian;
    for (int c = 0; c < kin.nb() + kin.na(k); ++c) {
      Eigen::VectorXd b1 = qb, b2 = qb;
      std::array<Eigen::VectorXd, 2> p = q, m = q;
      if (c < kin.nb()) {
        b1[c] += h;
        b2[c] -= h;
      } else {
        p[k][c - kin.nb()] += h;
        m[k][c - kin.nb()] -= h;
      }
      const auto plus = model_pose(model, topo, b1, p[0], p[1], k);
      const auto minus = model_pose(model, topo, b2, m[0], m[1], k);
      const Eigen::Vector3d v = (plus.translation - minus.translation) / (2 * h);
      const Eigen::Vector3d w =
          eacik::so3_log<double>(plus.rotation * minus.rotation.transpose()) / (2 * h);
      SCOPED_TRACE("arm " + std::to_string(k) + " column " + std::to_string(c));
      const Eigen::Vector3d jv = J.block<3, 1>(0, c), jw = J.block<3, 1>(3, c);
      EXPECT_MAT_NEAR(jv, v, 1e-7);
      EXPECT_MAT_NEAR(jw, w, 1e-7);
    }
  }
}

// Mimic joints narrow their source's range and speed: [lower, upper] of the mimic mapped back
// through q = m q_source + offset (swapped for m < 0), its velocity limit divided by |m|.
TEST(Mimic, LimitsOfTheMimicBoundTheSource) {
  const Model model = eacik::load_urdf_string(coupled_robot());
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "l_tool", "r_tool");
  const eacik::DynamicKinematics kin(model, topo);
  // t1 in [-2, 2] (2 rad/s); t2 = -0.5 t1 + 0.1 in [-3, 3] maps to [-5.8, 6.2] (6 rad/s);
  // l4 = 0.7 t1 in [-2, 2] maps to [-2.857, 2.857] (1 / 0.7 = 1.43 m/s): t1 keeps [-2, 2], 1.43.
  EXPECT_DOUBLE_EQ(kin.torso_lower()[0], -2.0);
  EXPECT_DOUBLE_EQ(kin.torso_upper()[0], 2.0);
  EXPECT_DOUBLE_EQ(kin.torso_velocity_limit()[0], 1.0 / 0.7);
  // l1 in [-2, 2]; l2 = 2 l1 + 0.2 in [-1, 3]: l1 in [-0.6, 1.4]; 3 / 2 = 1.5 rad/s.
  EXPECT_DOUBLE_EQ(kin.arm_lower(0)[0], -0.6);
  EXPECT_DOUBLE_EQ(kin.arm_upper(0)[0], 1.4);
  EXPECT_DOUBLE_EQ(kin.arm_velocity_limit(0)[0], 1.5);
  // l3 in [-0.3, 0.4]; l6 = -l3 in [-1, 1] leaves it; l7 = 3 l3 - 0.1 in [-2, 2]: [-0.633, 0.7]
  // leaves it too; speeds 1 / 1 and 2 / 3.
  EXPECT_DOUBLE_EQ(kin.arm_lower(0)[1], -0.3);
  EXPECT_DOUBLE_EQ(kin.arm_upper(0)[1], 0.4);
  EXPECT_DOUBLE_EQ(kin.arm_velocity_limit(0)[1], 2.0 / 3.0);
  // l5 continuous, followed by nothing.
  EXPECT_EQ(kin.arm_lower(0)[2], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(kin.arm_velocity_limit(0)[2], 5.0);
  // r3 in [-2, 2]; r2 = -1.5 r3 in [-1.5, 0.75]: r3 in [-0.5, 1]; 3 / 1.5 = 2 rad/s;
  // r4 = 0.75 r3 + 0.3 continuous at 5 rad/s: 5 / 0.75.
  EXPECT_DOUBLE_EQ(kin.arm_lower(1)[1], -0.5);
  EXPECT_DOUBLE_EQ(kin.arm_upper(1)[1], 1.0);
  EXPECT_DOUBLE_EQ(kin.arm_velocity_limit(1)[1], 2.0);
  // Negative multiplier: the mimic's lower limit becomes the source's upper one.
  std::string tight = coupled_robot();
  const std::string from = limit(-1.5, 0.75, 3);
  tight.replace(tight.find(from), from.size(), limit(-0.3, 0.6, 9));
  const Model m2 = eacik::load_urdf_string(tight);
  const eacik::DynamicKinematics k2(
      m2, eacik::make_dual_arm_topology(m2, "base_link", "l_tool", "r_tool"));
  EXPECT_DOUBLE_EQ(k2.arm_lower(1)[1], -0.4);
  EXPECT_DOUBLE_EQ(k2.arm_upper(1)[1], 0.2);
  EXPECT_DOUBLE_EQ(k2.arm_velocity_limit(1)[1], 2.0);  // r3's own 2 rad/s is below 9 / 1.5
}

// Chains of more than 16 segments with mimic joints among them: the sines and cosines of the
// coupled pass are taken in chunks of segments, not of joints.
TEST(Mimic, LongCoupledChainsMatchFiniteDifferences) {
  std::string x = "<?xml version=\"1.0\"?><robot name=\"long\"><link name=\"base_link\"/>";
  x += urdf_joint("t", "revolute", "base_link", "split", "0 0 1", limit(-2, 2, 2));
  for (const std::string side : {"l", "r"}) {
    std::string parent = "split";
    for (int i = 0; i < 21; ++i) {
      const std::string name = side + std::to_string(i);
      const std::string child = name + "_link";
      const std::string axis = i % 3 == 0 ? "1 0 0" : (i % 3 == 1 ? "0 1 0.5" : "0 0 1");
      // Every third joint follows the one before it, every seventh the torso.
      const std::string mimic = i % 7 == 6
                                    ? "joint=\"t\" multiplier=\"0.3\""
                                    : (i % 3 == 2 ? "joint=\"" + side + std::to_string(i - 1) +
                                                        "\" multiplier=\"-0.8\" offset=\"0.05\""
                                                  : "");
      x += urdf_joint(name, "revolute", parent, child, axis, limit(-3, 3, 2), mimic);
      parent = child;
    }
    x += "<link name=\"" + side + "_tool\"/><joint name=\"" + side +
         "_tj\" type=\"fixed\"><parent link=\"" + parent + "\"/><child link=\"" + side +
         "_tool\"/></joint>";
  }
  const Model model = eacik::load_urdf_string(x + "</robot>");
  const auto topo = eacik::make_dual_arm_topology(model, "base_link", "l_tool", "r_tool");
  const eacik::DynamicKinematics kin(model, topo);
  EXPECT_EQ(kin.na(0), 21 - 7 - 3 + 1);  // 7 follow their neighbour, 3 the torso (i = 20 both)
  std::mt19937 rng(2);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd qb = eacik_test::random_within(kin.torso_lower(), kin.torso_upper(), rng);
    const Eigen::VectorXd q1 = eacik_test::random_within(kin.arm_lower(0), kin.arm_upper(0), rng);
    const Eigen::VectorXd q2 = eacik_test::random_within(kin.arm_lower(1), kin.arm_upper(1), rng);
    check_configuration(model, kin, qb, q1, q2, 1e-6);
  }
}

}  // namespace
