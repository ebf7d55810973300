// Forward kinematics and Jacobians against Orocos KDL on the same URDF. The KDL tree is built
// straight from urdfdom's parse (not from eacik's Model), so the two paths share only the file.
#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>

#include <fstream>
#include <random>
#include <sstream>

#include "kdl_tree.hpp"
#include "test_util.hpp"

namespace {

using eacik_kdl::kdl_tree;

void compare_with_kdl(const std::string& xml, const std::string& base, const std::string& left,
                      const std::string& right, unsigned seed, int samples) {
  const auto parsed = urdf::parseURDF(xml);
  ASSERT_TRUE(parsed);
  KDL::Tree tree = kdl_tree(*parsed);
  KDL::TreeFkSolverPos_recursive fk(tree);
  KDL::TreeJntToJacSolver jac(tree);

  const eacik::Model model = eacik::load_urdf_string(xml);
  const auto topo = eacik::make_dual_arm_topology(model, base, left, right);
  const eacik::DynamicKinematics kin(model, topo);
  std::mt19937 rng(seed);
  const auto q_nr = [&](const std::string& joint_name) {
    return eacik_kdl::q_nr(tree, joint_name);
  };
  for (int s = 0; s < samples; ++s) {
    const Eigen::VectorXd qb = eacik_test::random_within(kin.torso_lower(), kin.torso_upper(), rng);
    const Eigen::VectorXd q1 = eacik_test::random_within(kin.arm_lower(0), kin.arm_upper(0), rng);
    const Eigen::VectorXd q2 = eacik_test::random_within(kin.arm_lower(1), kin.arm_upper(1), rng);
    KDL::JntArray q(tree.getNrOfJoints());
    q.data.setZero();
    std::vector<int> torso_cols, arm_cols[2];
    for (int i = 0; i < kin.nb(); ++i) {
      torso_cols.push_back(q_nr(kin.torso_names()[i]));
      q(torso_cols.back()) = qb[i];
    }
    for (int k = 0; k < 2; ++k) {
      for (int i = 0; i < kin.na(k); ++i) {
        arm_cols[k].push_back(q_nr(kin.arm_names(k)[i]));
        q(arm_cols[k].back()) = (k == 0 ? q1 : q2)[i];
      }
    }
    auto l = kin.make_tip(0), r = kin.make_tip(1);
    ASSERT_TRUE(kin.compute(qb, q1, q2, l, r));
    KDL::Frame base_pose;
    ASSERT_GE(fk.JntToCart(q, base_pose, base), 0);
    for (int k = 0; k < 2; ++k) {
      const auto& tip = k == 0 ? l : r;
      KDL::Frame tip_pose;
      ASSERT_GE(fk.JntToCart(q, tip_pose, k == 0 ? left : right), 0);
      const KDL::Frame rel = base_pose.Inverse() * tip_pose;
      Eigen::Matrix3d R;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) R(a, b) = rel.M(a, b);
      }
      EXPECT_MAT_NEAR(tip.position, Eigen::Vector3d(rel.p.x(), rel.p.y(), rel.p.z()), 1e-12);
      EXPECT_MAT_NEAR(tip.rotation, R, 1e-12);
      // KDL: reference point at the tip, expressed in the root frame; bring it to the base frame.
      KDL::Jacobian J(tree.getNrOfJoints());
      ASSERT_GE(jac.JntToJac(q, J, k == 0 ? left : right), 0);
      J.changeBase(base_pose.M.Inverse());
      Eigen::MatrixXd expected(6, kin.nb() + kin.na(k));
      for (int i = 0; i < kin.nb(); ++i) expected.col(i) = J.data.col(torso_cols[i]);
      for (int i = 0; i < kin.na(k); ++i) expected.col(kin.nb() + i) = J.data.col(arm_cols[k][i]);
      EXPECT_MAT_NEAR(tip.jacobian, expected, 1e-12);
    }
  }
}

TEST(Kdl, PaperModelMatchesKdl) {
  std::ifstream in(eacik_test::model_path(eacik_test::kPaperModel));
  std::stringstream xml;
  xml << in.rdbuf();
  compare_with_kdl(xml.str(), "base_link", "left_tool", "right_tool", 5, 120);
}

TEST(Kdl, RandomTreesMatchKdl) {
  for (unsigned seed = 200; seed < 225; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto tree = eacik_test::random_tree(seed);
    compare_with_kdl(tree.xml, "base_link", "tip_left", "tip_right", seed, 5);
  }
}

}  // namespace
