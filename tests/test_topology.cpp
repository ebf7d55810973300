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

TEST(Topology, RejectsMimicJointOfTheOtherArm) {
  const Model m = eacik::load_urdf_string(mini_robot());
  // With the fingers as tips, the mimic finger joint is the right "arm" and follows the left one.
  expect_topology_error(
      m, "base_link", "finger_a", "finger_b", {},
      {"1 mimic joint on the chains", "'finger_mimic'", "follows 'finger'", "other arm"});
}

// A gripper finger below the tool link, as the tip: its mimic joint follows the other finger,
// which is on no chain. Refused with what to do; locked, it is folded as a fixed joint.
TEST(Topology, MimicFingerAsTipNeedsALock) {
  const Model m = eacik::load_urdf_string(mini_robot());
  expect_topology_error(m, "base_link", "finger_b", "r_tool", {},
                        {"'finger_mimic'", "not a free joint of the chains",
                         "lock 'finger_mimic', or put 'finger' on its chain"});
  DualArmOptions lock;
  lock.locked_joints["finger_mimic"] = 0.2;
  const auto topo = make_dual_arm_topology(m, "base_link", "finger_b", "r_tool", lock);
  EXPECT_EQ(topo.na(0), 3);
  EXPECT_TRUE(topo.mimics.empty());
  EXPECT_EQ(topo.locked.count(m.find_joint("finger_mimic")), 1u);
}

std::string mimic_of(const std::string& source, const std::string& multiplier = "1",
                     const std::string& offset = "0") {
  return "<mimic joint=\"" + source + "\" multiplier=\"" + multiplier + "\" offset=\"" + offset +
         "\"/>";
}

// Every mimic joint that cannot follow its source is listed in one message.
TEST(Topology, OneMessageListsEveryOffendingMimicJoint) {
  std::string x = "<?xml version=\"1.0\"?><robot name=\"mimics\"><link name=\"base_link\"/>";
  x += joint("waist_yaw", "revolute", "base_link", "waist");
  x += joint("waist_m", "revolute", "waist", "chest", mimic_of("l_j1"));  // torso follows arm
  x += joint("neck", "revolute", "chest", "head");
  x += joint("l_j1", "revolute", "chest", "l_1");
  x += joint("l_zero", "revolute", "l_1", "l_2", mimic_of("l_j1", "0", "0.3"));
  x += joint("l_j2", "revolute", "l_2", "l_3");  // locked at 0.5 below
  x += joint("l_of_locked", "revolute", "l_3", "l_4", mimic_of("l_j2", "-1", "0.25"));
  x += joint("l_locked_m", "revolute", "l_4", "l_5", mimic_of("l_j1"));  // locked at 0 below
  x += joint("l_other", "revolute", "l_5", "l_tool", mimic_of("r_j1"));
  x += joint("r_j1", "revolute", "chest", "r_1");
  x += joint("r_off", "revolute", "r_1", "r_tool", mimic_of("neck"));
  const Model m = eacik::load_urdf_string(x + "</robot>");
  DualArmOptions o;
  o.locked_joints["l_j2"] = 0.5;
  o.locked_joints["l_locked_m"] = 0.0;
  expect_topology_error(
      m, "base_link", "l_tool", "r_tool", o,
      {"6 mimic joints on the chains cannot follow their source",
       "'waist_m' on the torso chain from 'base_link' to 'chest'",
       "follows 'l_j1', a joint of the left arm chain",
       "'l_zero' on the left arm chain to 'l_tool'", "multiplier 0", "lock it at 0.3",
       "'l_of_locked' on the left arm chain to 'l_tool' follows 'l_j2', which is locked at 0.5",
       "lock it too, at -1 * 0.5 + 0.25 = -0.25", "'l_locked_m'",
       "is locked, but follows 'l_j1', which is free", "'l_other'", "the other arm",
       "'r_off' on the right arm chain to 'r_tool'",
       "'neck', which is not a free joint of the chains"});
}

// A locked mimic joint needs its source locked too, at positions that agree.
TEST(Topology, LockedMimicNeedsALockedSourceThatAgrees) {
  std::string x = "<?xml version=\"1.0\"?><robot name=\"r\"><link name=\"base_link\"/>";
  x += joint("l_j1", "revolute", "base_link", "l_1");
  x += joint("l_j2", "revolute", "l_1", "l_2");
  x += joint("l_m", "revolute", "l_2", "l_tool", mimic_of("l_j2", "-1", "0.25"));
  x += joint("r_j1", "revolute", "base_link", "r_tool");
  const Model m = eacik::load_urdf_string(x + "</robot>");
  DualArmOptions o;
  o.locked_joints["l_j2"] = 0.5;
  o.locked_joints["l_m"] = -0.25;
  const auto topo = make_dual_arm_topology(m, "base_link", "l_tool", "r_tool", o);
  EXPECT_EQ(topo.arm_names(m, 0), (std::vector<std::string>{"l_j1"}));
  EXPECT_TRUE(topo.mimics.empty());
  o.locked_joints["l_m"] = 0.3;
  expect_topology_error(m, "base_link", "l_tool", "r_tool", o,
                        {"1 mimic joint", "'l_m'", "is locked at 0.3",
                         "its source 'l_j2' is locked at 0.5, which puts it at -0.25"});
  o.locked_joints.erase("l_j2");
  expect_topology_error(m, "base_link", "l_tool", "r_tool", o,
                        {"'l_m'", "is locked, but follows 'l_j2', which is free"});
}

TEST(Topology, MimicRangesThatLeaveTheSourceNoRangeAreRefused) {
  std::string x = "<?xml version=\"1.0\"?><robot name=\"r\"><link name=\"base_link\"/>";
  x += joint("l_j1", "revolute", "base_link", "l_1");
  // l_j1 in [-2, 2]; l_m = l_j1 + 5 in [-2, 2] needs l_j1 in [-7, -3].
  x += joint("l_m", "revolute", "l_1", "l_tool", mimic_of("l_j1", "1", "5"));
  x += joint("r_j1", "revolute", "base_link", "r_tool");
  // A mimic without lower and upper limits reads [0, 0]: it would hold its source still.
  x += "<link name=\"r_f\"/><joint name=\"r_m\" type=\"prismatic\"><parent "
       "link=\"r_tool\"/><child link=\"r_f\"/><axis xyz=\"0 0 1\"/><limit effort=\"1\" "
       "velocity=\"1\"/>" +
       mimic_of("r_j1") + "</joint>";
  const Model m = eacik::load_urdf_string(x + "</robot>");
  expect_topology_error(m, "base_link", "l_tool", "r_tool", {},
                        {"1 mimic joint",
                         "'l_m' limits [-2, 2] leave its source 'l_j1' the "
                         "empty range [-2, -3] within its own [-2, 2]"});
  expect_topology_error(m, "base_link", "l_tool", "r_f", {},
                        {"2 mimic joints", "'l_m'", "'r_m'", "empty range [0, 0]"});
}

TEST(Topology, TorsoMimicFollowsANamedTorsoJoint) {
  std::string x = "<?xml version=\"1.0\"?><robot name=\"r\"><link name=\"base_link\"/>";
  x += joint("waist_yaw", "revolute", "base_link", "waist");
  x += joint("waist_m", "revolute", "waist", "chest", mimic_of("waist_yaw", "-0.5"));
  for (const std::string side : {"l", "r"}) {
    x += joint(side + "_j1", "revolute", "chest", side + "_tool");
  }
  const Model m = eacik::load_urdf_string(x + "</robot>");
  DualArmOptions o;
  o.torso_joints = {"waist_yaw"};
  const auto topo = make_dual_arm_topology(m, "base_link", "l_tool", "r_tool", o);
  EXPECT_EQ(topo.torso_names(m), (std::vector<std::string>{"waist_yaw"}));
  ASSERT_EQ(topo.mimics.size(), 1u);
  EXPECT_EQ(topo.mimics[0].source, m.find_joint("waist_yaw"));
  EXPECT_EQ(topo.mimics[0].multiplier, -0.5);
  o.torso_joints = {"waist_yaw", "waist_m"};
  expect_topology_error(m, "base_link", "l_tool", "r_tool", o,
                        {"torso joint 'waist_m' mimics 'waist_yaw'", "leave it out"});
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
  expect_topology_error(m, "base_link", "l_tool", "r_tool", lock, {"left arm", "no free joint"});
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
