// The robot-like generated models: they load, their topology derives with the spec's joint
// counts, the Jacobian is the derivative of the forward kinematics, and a pose inside the limits
// is reachable by the static solve from a perturbed start.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "episodes.hpp"

namespace {

using eacik_test::GeneratedRobot;
using eacik_test::RobotSpec;
using eacik_test::SeededRandom;

constexpr std::uint64_t kSeeds = 300;

// Same seed, same document; different seeds, different robots.
TEST(GeneratedRobots, AreDeterministic) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    EXPECT_EQ(eacik_test::generate_robot_urdf(eacik_test::random_robot_spec(seed)),
              eacik_test::generate_robot_urdf(eacik_test::random_robot_spec(seed)));
  }
  EXPECT_NE(eacik_test::generate_robot_urdf(eacik_test::random_robot_spec(1)),
            eacik_test::generate_robot_urdf(eacik_test::random_robot_spec(2)));
  // The raw draws do not depend on the standard library: SplitMix64's first value from 0.
  SeededRandom rng(0);
  EXPECT_EQ(rng.next(), 0xE220A8397B1DCDAFULL);
}

// The seeds cover what the generator promises: every torso size, a lift, 6- and 7-DOF arms,
// unequal arms, continuous, slow and narrow joints, grippers, heads.
TEST(GeneratedRobots, CoverTheRobotFeatures) {
  std::set<std::size_t> torso_sizes, arm_sizes;
  int lift = 0, unequal = 0, continuous = 0, slow = 0, narrow = 0, gripper = 0, head = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const RobotSpec s = eacik_test::random_robot_spec(seed);
    torso_sizes.insert(s.torso.size());
    for (const auto& j : s.torso) lift += j.type == eacik_test::JointSpec::Type::Prismatic;
    unequal += s.arms[0].joints.size() != s.arms[1].joints.size();
    head += s.head;
    for (const auto& a : s.arms) {
      arm_sizes.insert(a.joints.size());
      gripper += a.gripper;
      EXPECT_GE(a.reach, 0.5) << eacik_test::describe(s);
      EXPECT_LE(a.reach, 0.95) << eacik_test::describe(s);
      for (const auto& j : a.joints) {
        continuous += j.type == eacik_test::JointSpec::Type::Continuous;
        slow += j.velocity == 0.5;
        narrow += j.type == eacik_test::JointSpec::Type::Revolute && j.upper - j.lower <= 0.6;
      }
    }
    EXPECT_GE(s.shoulder_separation, 0.3);
    EXPECT_LE(s.shoulder_separation, 0.5);
  }
  EXPECT_EQ(torso_sizes, (std::set<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(arm_sizes, (std::set<std::size_t>{6, 7}));
  for (int count : {lift, unequal, continuous, slow, narrow, gripper, head}) EXPECT_GT(count, 10);
}

// Loads, derives the topology with default options and with the torso named, joint counts and
// types as in the spec, the limits and speeds read back.
TEST(GeneratedRobots, LoadAndDeriveTheirTopology) {
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const RobotSpec s = eacik_test::random_robot_spec(seed);
    SCOPED_TRACE(eacik_test::describe(s));
    const eacik::Model model = eacik::load_urdf_string(eacik_test::generate_robot_urdf(s));
    const auto topo = eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool");
    ASSERT_EQ(topo.nb(), int(s.torso.size()));
    EXPECT_EQ(topo.split_link, "chest");
    EXPECT_EQ(topo.torso_names(model), eacik_test::torso_joint_names(s));
    eacik::DualArmOptions named;
    named.torso_joints = eacik_test::torso_joint_names(s);
    const auto topo_named =
        eacik::make_dual_arm_topology(model, "base_link", "left_tool", "right_tool", named);
    EXPECT_EQ(topo_named.torso, topo.torso);
    for (int k = 0; k < 2; ++k) {
      ASSERT_EQ(topo.na(k), int(s.arms[k].joints.size()));
      for (int i = 0; i < topo.na(k); ++i) {
        const eacik::Joint& j = model.joints()[topo.arms[k][i]];
        const auto& js = s.arms[k].joints[i];
        EXPECT_EQ(j.name, js.name);
        EXPECT_EQ(j.velocity_limit, js.velocity);
        if (js.type == eacik_test::JointSpec::Type::Continuous) {
          EXPECT_EQ(j.type, eacik::JointType::Continuous);
        } else {
          EXPECT_EQ(j.lower, js.lower);
          EXPECT_EQ(j.upper, js.upper);
        }
      }
    }
  }
}

// Forward kinematics finite, and the Jacobian (torso and arm columns) equal to central
// differences of it: position rows, and angular rows through the rotation log.
TEST(GeneratedRobots, JacobianMatchesFiniteDifferences) {
  double worst = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const GeneratedRobot r(eacik_test::random_robot_spec(seed));
    SCOPED_TRACE(eacik_test::describe(r.spec));
    SeededRandom rng(seed + 1000);
    const int nb = r.kin.nb();
    for (int sample = 0; sample < 3; ++sample) {
      Eigen::VectorXd qb(nb);
      std::array<Eigen::VectorXd, 2> q;
      for (int i = 0; i < nb; ++i) {
        qb[i] = rng.uniform(r.kin.torso_lower()[i], r.kin.torso_upper()[i]);
      }
      for (int k = 0; k < 2; ++k) {
        q[k].resize(r.kin.na(k));
        for (int i = 0; i < r.kin.na(k); ++i) {
          const double lo = r.kin.arm_lower(k)[i], hi = r.kin.arm_upper(k)[i];
          q[k][i] = std::isfinite(lo) ? rng.uniform(lo, hi) : rng.uniform(-M_PI, M_PI);
        }
      }
      auto tl = r.kin.make_tip(0), tr = r.kin.make_tip(1);
      ASSERT_TRUE(r.kin.compute(qb, q[0], q[1], tl, tr));
      ASSERT_TRUE(tl.position.allFinite() && tr.position.allFinite());
      ASSERT_TRUE(tl.rotation.allFinite() && tr.rotation.allFinite());
      ASSERT_TRUE(tl.jacobian.allFinite() && tr.jacobian.allFinite());
      const double h = 1e-6;
      for (int k = 0; k < 2; ++k) {
        const auto& tip = k == 0 ? tl : tr;
        ASSERT_EQ(tip.jacobian.cols(), nb + r.kin.na(k));
        for (int c = 0; c < nb + r.kin.na(k); ++c) {
          Eigen::VectorXd qb_p = qb, qb_m = qb;
          std::array<Eigen::VectorXd, 2> q_p = q, q_m = q;
          if (c < nb) {
            qb_p[c] += h;
            qb_m[c] -= h;
          } else {
            q_p[k][c - nb] += h;
            q_m[k][c - nb] -= h;
          }
          const auto p = r.poses(qb_p, q_p[0], q_p[1]), m = r.poses(qb_m, q_m[0], q_m[1]);
          Eigen::Matrix<double, 6, 1> fd;
          fd.head<3>() = (p[k].position - m[k].position) / (2 * h);
          fd.tail<3>() =
              eacik::so3_log<double>(p[k].rotation * m[k].rotation.transpose()) / (2 * h);
          const double err = (fd - tip.jacobian.col(c)).cwiseAbs().maxCoeff();
          worst = std::max(worst, err);
          EXPECT_LT(err, 1e-7) << "arm " << k << " column " << c;
        }
      }
    }
  }
  std::cout << "[ figures  ] worst |J - finite differences| = " << worst << "\n";
}

// A start inside the limits (sampled as the episodes sample it) is reached by solve_static from a
// start 0.1-0.3 rad away in every joint (kept inside the limits).
TEST(GeneratedRobots, StartPoseReachableByStaticSolve) {
  int failed = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const GeneratedRobot r(eacik_test::random_robot_spec(seed));
    SCOPED_TRACE(eacik_test::describe(r.spec));
    SeededRandom rng(seed + 2000);
    const eacik_test::StartPose s = eacik_test::sample_start(r, rng);
    const eacik::DynamicEacIk ik(r.model, r.topo, eacik::SolverParams::recommended());
    std::array<Eigen::VectorXd, 2> q = s.q;
    for (int k = 0; k < 2; ++k) {
      for (int i = 0; i < q[k].size(); ++i) {
        const double d = rng.uniform(0.1, 0.3) * (rng.chance(0.5) ? 1 : -1);
        q[k][i] = std::clamp(q[k][i] + d, double(ik.lower_limit()[k * r.kin.na(0) + i]),
                             double(ik.upper_limit()[k * r.kin.na(0) + i]));
      }
    }
    const auto res = ik.solve_static(s.qb, s.poses[0], s.poses[1], q[0], q[1]);
    EXPECT_TRUE(res.converged) << res.message;
    failed += !res.converged;
    if (!res.converged) continue;
    const auto p = r.poses(s.qb, q[0], q[1]);
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT((p[k].position - s.poses[k].position).norm(), 1e-8);
      EXPECT_LT(eacik_test::rotation_angle(p[k].rotation, s.poses[k].rotation), 1e-8);
      for (int i = 0; i < q[k].size(); ++i) {
        EXPECT_GE(q[k][i], ik.lower_limit()[k * r.kin.na(0) + i]);
        EXPECT_LE(q[k][i], ik.upper_limit()[k * r.kin.na(0) + i]);
      }
    }
  }
  std::cout << "[ figures  ] static solves not converged: " << failed << " of " << kSeeds << "\n";
}

}  // namespace
