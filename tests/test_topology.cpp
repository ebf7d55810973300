// Dual-arm topology: automatic and explicit torso, locked joints, what is ignored and what is
// rejected (with the culprit named).
#include <gtest/gtest.h>

#include "test_util.hpp"

namespace {

using eacik::DualArmOptions;
using eacik::make_dual_arm_topology;
using eacik::Model;
using eacik::ModelError;

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  std::string limit;
  if (type == "revolute") limit = "<limit lower=\"-2\" upper=\"2\" effort=\"1\" velocity=\"2\"/>";
  if (type == "prismatic") limit = "<limit lower=\"0\" upper=\"0.5\" effort=\"1\" velocity=\"1\"/>";
  return "<link name=\"" + child + "\"/><joint name=\"" + name + "\" type=\"" + type +
         "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin xyz=\"0.1 0.05 0.2\" rpy=\"0.1 0.2 0.3\"/><axis xyz=\"0 1 0\"/>" + limit +
         extra + "</joint>";
}

// base_link -> waist_yaw -> waist_pitch -> chest; chest -> neck (head); chest -> 3-joint arms
// ending in l_tool / r_tool; a gripper with a mimic finger on the left tool.
std::string mini_robot(const std::string& torso_type = "revolute",
                       const std::string& arm_type = "revolute", const std::string& extra = "") {
  std::string x = "<?xml version=\"1.0\"?><robot name=\"mini\"><link name=\"base_link\"/>";
  x += joint("waist_yaw", torso_type, "base_link", "waist");
  x += joint("waist_pitch", "revolute", "waist", "chest_raw");
  x += joint("chest_mount", "fixed", "chest_raw", "chest");
  x += joint("neck", "revolute", "chest", "head");
  for (const std::string side : {"l", "r"}) {
    x += joint(side + "_j1", "revolute", "chest", side + "_1");
    x += joint(side + "_j2", arm_type, side + "_1", side + "_2");
    x += joint(side + "_j3", "revolute", side + "_2", side + "_3");
    x += joint(side + "_tool_joint", "fixed", side + "_3", side + "_tool");
  }
  x += joint("finger", "prismatic", "l_tool", "finger_a");
  x += joint("finger_mimic", "prismatic", "l_tool", "finger_b", "<mimic joint=\"finger\"/>");
  x += extra + "</robot>";
  return x;
}

void expect_topology_error(const Model& m, const std::string& base, const std::string& l,
                           const std::string& r, const DualArmOptions& options,
                           const std::vector<std::string>& needles) {
  try {
    (void)make_dual_arm_topology(m, base, l, r, options);
    ADD_FAILURE() << "expected ModelError";
  } catch (const ModelError& e) {
    for (const auto& n : needles) {
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos)
          << "message '" << e.what() << "' does not name '" << n << "'";
    }
  }
}

TEST(Topology, AutomaticTorsoIsTheSharedChain) {
  const Model m = eacik::load_urdf_string(mini_robot());
  const auto t = make_dual_arm_topology(m, "base_link", "l_tool", "r_tool");
  EXPECT_EQ(t.split_link, "chest");
  EXPECT_EQ(t.torso_names(m), (std::vector<std::string>{"waist_yaw", "waist_pitch"}));
  EXPECT_EQ(t.arm_names(m, eacik::kLeft), (std::vector<std::string>{"l_j1", "l_j2", "l_j3"}));
  EXPECT_EQ(t.arm_names(m, eacik::kRight), (std::vector<std::string>{"r_j1", "r_j2", "r_j3"}));
}

// A <limit> without lower and upper reads as [0, 0]: such a chain joint could never move, so the
// topology refuses it by name (and accepts it locked).
TEST(Topology, ChainJointWithAnEmptyRangeIsRejectedUnlessLocked) {
  std::string urdf = mini_robot();
  const std::string full = "<limit lower=\"-2\" upper=\"2\" effort=\"1\" velocity=\"2\"/>";
  const std::size_t at = urdf.find(full, urdf.find("\"r_j2\""));
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, full.size(), "<limit effort=\"1\" velocity=\"2\"/>");
  const Model m = eacik::load_urdf_string(urdf);
  expect_topology_error(m, "base_link", "l_tool", "r_tool", {},
                        {"'r_j2'", "empty range", "[0, 0]"});
  DualArmOptions locked;
  locked.locked_joints["r_j2"] = 0.0;
  EXPECT_EQ(make_dual_arm_topology(m, "base_link", "l_tool", "r_tool", locked).na(1), 2);
}

TEST(Topology, PaperModelHasThreeTorsoAndEightArmJoints) {
  const Model m = eacik::load_urdf_file(eacik_test::model_path(eacik_test::kPaperModel));
  const auto t = make_dual_arm_topology(m, "base_link", "left_tool", "right_tool");
  EXPECT_EQ(t.torso_names(m), (std::vector<std::string>{"waist_yaw", "waist_pitch", "waist_roll"}));
  EXPECT_EQ(t.na(0), 8);
  EXPECT_EQ(t.na(1), 8);
}

TEST(Topology, NoTorsoJointIsValid) {
  const Model m = eacik::load_urdf_string(mini_robot());
  // From the chest down there is no shared movable joint: nb = 0.
  const auto t = make_dual_arm_topology(m, "chest", "l_tool", "r_tool");
  EXPECT_EQ(t.nb(), 0);
  EXPECT_EQ(t.na(0), 3);
  const eacik::DynamicKinematics kin(m, t);
  EXPECT_EQ(kin.nb(), 0);
}

TEST(Topology, PrismaticTorsoAndContinuousArmJointsAreValid) {
  const Model m = eacik::load_urdf_string(mini_robot("prismatic", "continuous"));
  const auto t = make_dual_arm_topology(m, "base_link", "l_tool", "r_tool");
  EXPECT_EQ(m.joints()[t.torso[0]].type, eacik::JointType::Prismatic);
  EXPECT_EQ(m.joints()[t.arms[0][1]].type, eacik::JointType::Continuous);
}

TEST(Topology, ExplicitTorsoWithTheRestLocked) {
  const Model m = eacik::load_urdf_string(mini_robot());
  DualArmOptions o;
  o.torso_joints = {"waist_pitch"};
  o.locked_joints["waist_yaw"] = 0.3;
  const auto t = make_dual_arm_topology(m, "base_link", "l_tool", "r_tool", o);
  EXPECT_EQ(t.torso_names(m), std::vector<std::string>{"waist_pitch"});
  EXPECT_EQ(t.locked.size(), 1u);
}

TEST(Topology, LockedArmJointLeavesTheArm) {
  const Model m = eacik::load_urdf_string(mini_robot());
  DualArmOptions o;
  o.locked_joints["r_j2"] = -0.5;
  const auto t = make_dual_arm_topology(m, "base_link", "l_tool", "r_tool", o);
  EXPECT_EQ(t.arm_names(m, eacik::kRight), (std::vector<std::string>{"r_j1", "r_j3"}));
  EXPECT_EQ(t.na(0), 3);
}

TEST(Topology, RejectsMissingLinks) {
  const Model m = eacik::load_urdf_string(mini_robot());
  expect_topology_error(m, "pelvis", "l_tool", "r_tool", {}, {"base link", "'pelvis'"});
  expect_topology_error(m, "base_link", "left_hand", "r_tool", {}, {"left tip", "'left_hand'"});
  expect_topology_error(m, "base_link", "l_tool", "right_hand", {}, {"right tip", "'right_hand'"});
}

TEST(Topology, RejectsTipsOnOneBranch) {
  const Model m = eacik::load_urdf_string(mini_robot());
  expect_topology_error(m, "base_link", "l_2", "l_tool", {}, {"one branch", "'l_2'"});
  expect_topology_error(m, "base_link", "l_tool", "l_tool", {}, {"same link", "'l_tool'"});
}

TEST(Topology, RejectsTipNotBelowBase) {
  const Model m = eacik::load_urdf_string(mini_robot());
  expect_topology_error(m, "l_1", "l_tool", "r_tool", {},
                        {"right tip", "'r_tool'", "does not descend", "'l_1'"});
}

TEST(Topology, RejectsMimicJointInsideAnArm) {
  const Model m = eacik::load_urdf_string(mini_robot());
  // With the fingers as tips, the mimic finger joint sits inside the right "arm".
  expect_topology_error(m, "base_link", "finger_a", "finger_b", {},
                        {"'finger_mimic'", "mimic", "not supported"});
}

TEST(Topology, MimicJointOutsideTheChainsIsIgnored) {
  const Model m = eacik::load_urdf_string(mini_robot());
  EXPECT_NO_THROW((void)make_dual_arm_topology(m, "base_link", "l_tool", "r_tool"));
}

TEST(Topology, RejectsFloatingJointInAChain) {
  const std::string x = mini_robot();
  std::string floating = x;
  const std::string from = "name=\"l_j2\" type=\"revolute\"";
  floating.replace(floating.find(from), from.size(), "name=\"l_j2\" type=\"floating\"");
  const Model m = eacik::load_urdf_string(floating);
  expect_topology_error(m, "base_link", "l_tool", "r_tool", {}, {"'l_j2'", "floating"});
}

TEST(Topology, RejectsBadTorsoAndLockedNames) {
  const Model m = eacik::load_urdf_string(mini_robot());
  DualArmOptions o;
  o.torso_joints = {"l_j1"};
  expect_topology_error(m, "base_link", "l_tool", "r_tool", o, {"'l_j1'", "not shared"});
  o.torso_joints = {"waist_pitch"};
  expect_topology_error(m, "base_link", "l_tool", "r_tool", o,
                        {"'waist_yaw'", "neither a named torso joint nor locked"});
  o.torso_joints = {"waist_pitch", "waist_yaw"};
  expect_topology_error(m, "base_link", "l_tool", "r_tool", o, {"'waist_yaw'", "order"});
  o.torso_joints = {"chest_mount"};
  expect_topology_error(m, "base_link", "l_tool", "r_tool", o, {"'chest_mount'", "fixed"});
  o.torso_joints = {"ghost"};
  expect_topology_error(m, "base_link", "l_tool", "r_tool", o, {"'ghost'", "not a joint"});
  DualArmOptions lock;
  lock.locked_joints["l_j1"] = 5.0;
  expect_topology_error(m, "base_link", "l_tool", "r_tool", lock, {"'l_j1'", "outside its limits"});
  lock.locked_joints.clear();
  lock.locked_joints["l_j1"] = 0.0;
  lock.locked_joints["l_j2"] = 0.0;
  lock.locked_joints["l_j3"] = 0.0;
  expect_topology_error(m, "base_link", "l_tool", "r_tool", lock, {"left arm", "no movable joint"});
  // A lock off both chains (the head) or above the base would change nothing: refused.
  lock.locked_joints.clear();
  lock.locked_joints["neck"] = 0.0;
  expect_topology_error(m, "base_link", "l_tool", "r_tool", lock, {"'neck'", "no effect"});
  lock.locked_joints.clear();
  lock.locked_joints["waist_yaw"] = 0.0;
  expect_topology_error(m, "chest", "l_tool", "r_tool", lock, {"'waist_yaw'", "no effect"});
  EXPECT_NO_THROW((void)make_dual_arm_topology(m, "base_link", "l_tool", "r_tool", lock));
}

}  // namespace
