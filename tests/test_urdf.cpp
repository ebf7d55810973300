// URDF loading: the shipped model, fixed-joint folding, and every rejected model by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <locale>
#include <sstream>

#include <urdf_parser/urdf_parser.h>

#include "eacik/urdf_interface.hpp"
#include "test_util.hpp"

namespace {

using eacik::Model;
using eacik::ModelError;

// Expects load_urdf_string(xml) to throw ModelError whose message contains every needle.
void expect_rejected(const std::string& xml, const std::vector<std::string>& needles) {
  try {
    (void)eacik::load_urdf_string(xml);
    ADD_FAILURE() << "expected ModelError for:\n" << xml;
  } catch (const ModelError& e) {
    for (const auto& n : needles) {
      EXPECT_NE(std::string(e.what()).find(n), std::string::npos)
          << "message '" << e.what() << "' does not name '" << n << "'";
    }
  }
}

std::string robot(const std::string& body) {
  return "<?xml version=\"1.0\"?><robot name=\"r\">" + body + "</robot>";
}

const std::string kTwoLinks = "<link name=\"a\"/><link name=\"b\"/>";

std::string revolute(
    const std::string& name, const std::string& parent, const std::string& child,
    const std::string& axis = "0 0 1",
    const std::string& limit = "lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"2\"") {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><axis xyz=\"" + axis + "\"/><limit " + limit +
         "/></joint>";
}

TEST(Urdf, LoadsThePaperModel) {
  const Model model = eacik::load_urdf_file(eacik_test::model_path(eacik_test::kPaperModel));
  EXPECT_EQ(model.num_joints(), 22);
  EXPECT_EQ(model.root_link(), "base_link");
  for (int i = 0; i < model.num_joints(); ++i) {
    const auto& j = model.joints()[i];
    EXPECT_LT(j.parent, i) << j.name;
    EXPECT_NEAR(j.axis.norm(), 1.0, 1e-15) << j.name;
    EXPECT_LE(j.lower, j.upper) << j.name;
    EXPECT_GT(j.velocity_limit, 0.0) << j.name;
    EXPECT_TRUE(std::isfinite(j.velocity_limit)) << j.name;
  }
}

TEST(Urdf, StringAndFileLoadersAgree) {
  const std::string path = eacik_test::model_path(eacik_test::kPaperModel);
  std::ifstream in(path);
  std::stringstream content;
  content << in.rdbuf();
  const Model a = eacik::load_urdf_file(path);
  const Model b = eacik::load_urdf_string(content.str());
  ASSERT_EQ(a.num_joints(), b.num_joints());
  ASSERT_EQ(a.links().size(), b.links().size());
  for (int i = 0; i < a.num_joints(); ++i) {
    EXPECT_EQ(a.joints()[i].name, b.joints()[i].name);
    EXPECT_EQ(a.joints()[i].parent, b.joints()[i].parent);
    EXPECT_EQ(a.joints()[i].placement.rotation, b.joints()[i].placement.rotation);
    EXPECT_EQ(a.joints()[i].placement.translation, b.joints()[i].placement.translation);
    EXPECT_EQ(a.joints()[i].axis, b.joints()[i].axis);
    EXPECT_EQ(a.joints()[i].lower, b.joints()[i].lower);
    EXPECT_EQ(a.joints()[i].velocity_limit, b.joints()[i].velocity_limit);
  }
}

TEST(Urdf, FixedJointsAreFoldedIntoPlacements) {
  const std::string xml = robot(
      "<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/><link name=\"d\"/>"
      "<joint name=\"f1\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>"
      "<origin xyz=\"0.1 0 0\" rpy=\"0 0 1.5707963267948966\"/></joint>"
      "<joint name=\"f2\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/>"
      "<origin xyz=\"0 0.2 0\"/></joint>"
      "<joint name=\"j\" type=\"prismatic\"><parent link=\"c\"/><child link=\"d\"/>"
      "<origin xyz=\"0 0 0.3\"/><axis xyz=\"0 0 2\"/>"
      "<limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>");
  const Model m = eacik::load_urdf_string(xml);
  ASSERT_EQ(m.num_joints(), 1);
  EXPECT_TRUE(m.is_fixed_joint("f1"));
  EXPECT_TRUE(m.is_fixed_joint("f2"));
  const auto& j = m.joints()[0];
  EXPECT_EQ(j.type, eacik::JointType::Prismatic);
  EXPECT_EQ(j.parent, -1);
  EXPECT_MAT_NEAR(j.axis, Eigen::Vector3d::UnitZ(), 1e-15);  // normalized
  // a -> b: x 0.1, yaw 90 deg; b -> c: y 0.2 in b, i.e. -x 0.2 in a; then z 0.3.
  EXPECT_MAT_NEAR(j.placement.translation, Eigen::Vector3d(-0.1, 0.0, 0.3), 1e-15);
  Eigen::VectorXd q(1);
  q << 0.5;
  EXPECT_MAT_NEAR(m.link_pose("d", q).translation, Eigen::Vector3d(-0.1, 0.0, 0.8), 1e-15);
}

TEST(Urdf, ContinuousJointWithoutLimitIsUnbounded) {
  const Model m = eacik::load_urdf_string(
      robot(kTwoLinks +
            "<joint name=\"c\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
            "<axis xyz=\"1 0 0\"/></joint>"));
  ASSERT_EQ(m.num_joints(), 1);
  EXPECT_EQ(m.joints()[0].lower, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.joints()[0].upper, std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.joints()[0].velocity_limit, std::numeric_limits<double>::infinity());
}

TEST(Urdf, RejectsDocumentsThatAreNotUrdf) {
  expect_rejected("", {"not a valid URDF"});
  expect_rejected("this is not xml", {"not a valid URDF"});
  expect_rejected("<html><body>hello</body></html>", {"not a valid URDF"});
  expect_rejected("<robot name=\"r\"><link name=\"a\"/>", {"not a valid URDF"});
}

// Documents that are not XML, or broken XML, are refused with the line and column (1-based) of
// the problem, and a document cut short says so.
TEST(Urdf, ParserMessagesGiveLineAndColumn) {
  expect_rejected("", {"not a valid URDF document: the document is empty"});
  expect_rejected(" \n\t", {"the document is whitespace only"});
  expect_rejected("this is not xml", {"line 1, column 1: text before the root element",
                                      "\"this is not xml\"", "is this an XML file?"});
  expect_rejected("\x89PNG\r\n\x1a\n", {"line 1, column 1", "\"\\x89PNG\""});
  expect_rejected(std::string("\xff\xfe<\x00r", 5), {"NUL byte"});
  expect_rejected("\xff\xfe<", {"UTF-16", "save it as UTF-8"});
  expect_rejected(
      "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\">\n",
      {"the document ends early (truncated?) at line 4, column 1",
       "inside <link> opened at line 3, column 3", "the outermost <robot> at line 2, column 1"});
  expect_rejected("<robot name=\"r\">\n  <link name=\"a\"/>\n  <joint name=\"j\" type=\"revo",
                  {"ends early (truncated?) at line 3, column 29",
                   "inside the value of the attribute 'type' of <joint> opened at line 3, "
                   "column 24"});
  expect_rejected("<robot name=\"r\"><!-- a note", {"ends early",
                                                    "inside a comment opened at "
                                                    "line 1, column 17"});
  expect_rejected("<robot name=\"r\">\n<link name=\"a\"></joint></robot>",
                  {"line 2, column 16: the end tag </joint> does not match <link> opened at line "
                   "2, column 1"});
  expect_rejected("<robot name=\"r\"><link name=\"a\" name=\"b\"/></robot>",
                  {"line 1, column 32: <link> has the attribute 'name' twice"});
  expect_rejected("<robot name=\"r\"><link name/></robot>",
                  {"line 1, column 27", "'name' of <link>", "where '=' and a value are expected"});
  // Columns count characters, not bytes: "é" is one.
  expect_rejected(
      "<robot name=\"r\">\n<link name=\"\xc3\xa9\"/><joint na",
      {"at line 2, column 26, inside the start tag <joint opened at line 2, column 17"});
  // Well-formed XML that is not URDF keeps urdfdom's word for it.
  expect_rejected("<html><body>hello</body></html>", {"not a valid URDF", "robot"});
}

// The shipped model cut at every 7th byte and at each of the last 64: every cut that leaves
// </robot> incomplete is refused as ending early, with a line and column, and none crashes.
TEST(Urdf, TruncatedDocumentsSayTheyEndEarly) {
  std::ifstream in(eacik_test::model_path(eacik_test::kPaperModel), std::ios::binary);
  std::stringstream content;
  content << in.rdbuf();
  const std::string xml = content.str();
  const std::size_t end = xml.rfind("</robot>") + std::string("</robot>").size();
  ASSERT_GT(end, 1000u);
  int cuts = 0;
  for (std::size_t n = 1; n < end; n += (n + 64 < end ? 7 : 1)) {
    ++cuts;
    try {
      (void)eacik::load_urdf_string(xml.substr(0, n));
      ADD_FAILURE() << "the model cut at " << n << " bytes loaded";
    } catch (const ModelError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("ends early (truncated?) at line "), std::string::npos)
          << "cut at " << n << ": " << what;
      EXPECT_NE(what.find(", column "), std::string::npos) << "cut at " << n << ": " << what;
    }
  }
  EXPECT_GT(cuts, 2800);
  EXPECT_NO_THROW((void)eacik::load_urdf_string(xml.substr(0, end)));
}

TEST(Urdf, RejectsAMissingFile) {
  try {
    (void)eacik::load_urdf_file("/nonexistent/robot.urdf");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
  }
}

TEST(Urdf, RejectsZeroAxis) {
  expect_rejected(robot(kTwoLinks + revolute("bad_axis", "a", "b", "0 0 0")), {"bad_axis", "zero"});
}

TEST(Urdf, RejectsInvertedLimits) {
  expect_rejected(
      robot(kTwoLinks + revolute("inverted", "a", "b", "0 0 1",
                                 "lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"2\"")),
      {"inverted", "lower limit 1", "upper limit -1"});
}

TEST(Urdf, RejectsNonPositiveVelocityLimit) {
  expect_rejected(
      robot(kTwoLinks + revolute("slow", "a", "b", "0 0 1",
                                 "lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"0\"")),
      {"slow", "velocity limit 0"});
  expect_rejected(
      robot(kTwoLinks + revolute("backwards", "a", "b", "0 0 1",
                                 "lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"-2\"")),
      {"backwards", "velocity limit -2"});
}

TEST(Urdf, RejectsJointWhoseParentIsItsChild) {
  // urdfdom accepts this file (its own check_urdf then recurses forever).
  expect_rejected(robot(kTwoLinks + revolute("ab", "a", "b") + revolute("loop", "b", "b")),
                  {"loop", "'b'", "both parent and child"});
}

TEST(Urdf, RejectsLinkWithTwoParents) {
  expect_rejected(
      robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>" + revolute("ab", "a", "b") +
            revolute("ac", "a", "c") + revolute("cb", "c", "b")),
      {"'b'", "'ab'", "'cb'"});
}

TEST(Urdf, RejectsMissingLinksAndMimicsOfUnknownJoints) {
  expect_rejected(robot(kTwoLinks + revolute("ab", "a", "b") + revolute("bx", "b", "nowhere")),
                  {"nowhere"});
  expect_rejected(
      robot(kTwoLinks +
            "<joint name=\"m\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
            "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
            "<mimic joint=\"ghost\"/></joint>"),
      {"'m'", "ghost"});
  // A mimic of a fixed joint is named as such, not as an unknown joint.
  expect_rejected(robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>"
                        "<joint name=\"f\" type=\"fixed\"><parent link=\"a\"/><child "
                        "link=\"b\"/></joint>"
                        "<joint name=\"m\" type=\"revolute\"><parent link=\"b\"/><child "
                        "link=\"c\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" "
                        "effort=\"1\" velocity=\"1\"/><mimic joint=\"f\"/></joint>"),
                  {"'m'", "fixed joint 'f'"});
}

std::string mimic(const std::string& name, const std::string& parent, const std::string& child,
                  const std::string& source) {
  return "<joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
         "velocity=\"1\"/><mimic joint=\"" +
         source + "\"/></joint>";
}

TEST(Urdf, RejectsMimicsOfThemselvesAndMimicCycles) {
  const std::string links = "<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>";
  expect_rejected(robot(kTwoLinks + mimic("m", "a", "b", "m")), {"'m'", "mimics itself"});
  expect_rejected(robot(links + mimic("m1", "a", "b", "m2") + mimic("m2", "b", "c", "m1")),
                  {"'m1' -> 'm2' -> 'm1'", "cycle"});
  // A chain of mimics that ends at a joint moving by itself loads.
  const Model m = eacik::load_urdf_string(
      robot(links + revolute("src", "a", "b") + mimic("m", "b", "c", "src")));
  EXPECT_EQ(m.joints()[m.find_joint("m")].mimic->joint, "src");
}

std::string joint_at(const std::string& name, const std::string& type, const std::string& parent,
                     const std::string& child, const std::string& origin,
                     const std::string& limit = "lower=\"-1\" upper=\"1\"") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><origin " + origin + "/><axis xyz=\"0 0 1\"/><limit " +
         limit + " effort=\"1\" velocity=\"1\"/></joint>";
}

// Origins beyond the bound on placements (a model in millimetres, or a corrupt number) are
// refused by the joint or link, before any kinematics: tip positions would overflow otherwise.
TEST(Urdf, RejectsOriginsBeyondThePlacementBound) {
  const std::string links = "<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>";
  const std::string units = "check units (mm instead of m?)";
  // Two origins of 1.7e308 m in a row, each finite: the first one is named.
  expect_rejected(robot(links + joint_at("j1", "revolute", "a", "b", "xyz=\"1.7e308 0 0\"") +
                        joint_at("j2", "revolute", "b", "c", "xyz=\"1.7e308 0 0\"")),
                  {"joint 'j1' origin", "1e4 m bound on placements", units});
  expect_rejected(robot(kTwoLinks + joint_at("far", "revolute", "a", "b", "xyz=\"0 1e300 0\"")),
                  {"joint 'far' origin xyz=\"0 1e+300 0\"", "1e4 m bound"});
  // A fixed joint's origin is named too, not the movable joint it is folded into.
  expect_rejected(robot(links +
                        "<joint name=\"mount\" type=\"fixed\"><parent link=\"a\"/><child "
                        "link=\"b\"/><origin xyz=\"0 0 -2e4\"/></joint>" +
                        joint_at("j", "revolute", "b", "c", "xyz=\"0 0 0\"")),
                  {"joint 'mount' origin", "1e4 m bound"});
  // Each origin within the bound, their sum along the path beyond it: the link is named.
  expect_rejected(robot(links + joint_at("j1", "revolute", "a", "b", "xyz=\"6000 0 0\"") +
                        joint_at("j2", "revolute", "b", "c", "xyz=\"0 6000 0\"")),
                  {"link 'c' can be 12000 m from the root link 'a'", "'j2'", "1e4 m bound"});
  // Prismatic travel counts towards the reach.
  expect_rejected(robot(links + joint_at("j1", "revolute", "a", "b", "xyz=\"9000 0 0\"") +
                        joint_at("slide", "prismatic", "b", "c", "xyz=\"0 0 0\"",
                                 "lower=\"-2000\" upper=\"1\"")),
                  {"link 'c' can be 11000 m", "prismatic travel", "1e4 m bound"});
  // Non-finite (or overflowing) xyz or rpy: urdfdom refuses them, naming the joint.
  for (const std::string origin :
       {"xyz=\"nan 0 0\"", "xyz=\"0 inf 0\"", "rpy=\"0 nan 0\"", "xyz=\"1e309 0 0\""}) {
    expect_rejected(robot(kTwoLinks + joint_at("bad", "revolute", "a", "b", origin)),
                    {"origin element for joint [bad]"});
  }
  // Large but within the bound: loads, and the kinematics stay finite.
  const Model m = eacik::load_urdf_string(
      robot(links + joint_at("j1", "revolute", "a", "b", "xyz=\"5000 0 0\"") +
            joint_at("j2", "revolute", "b", "c", "xyz=\"0 4999 0\"")));
  EXPECT_TRUE(m.link_pose("c", Eigen::Vector2d(0.3, -0.2)).translation.allFinite());
}

TEST(Urdf, RejectsNegativeEffortLimit) {
  expect_rejected(robot(kTwoLinks + revolute("weak", "a", "b", "0 0 1",
                                             "lower=\"-1\" upper=\"1\" effort=\"-5\" "
                                             "velocity=\"2\"")),
                  {"'weak'", "effort limit -5"});
}

TEST(Urdf, RejectsAnAxisShorterThanItsFloor) {
  // Too short to carry a direction: refused, and the message says what length is needed.
  expect_rejected(robot(kTwoLinks + revolute("short", "a", "b", "1e-10 0 0")),
                  {"'short'", "length 1e-9"});
}

// A urdf::ModelInterface built or edited in code can hold a joint of no known type; it is named
// as such (it read "has no <limit> element").
TEST(Urdf, UnknownJointTypeOfAParsedModelIsNamed) {
  const auto parsed = urdf::parseURDF(robot(kTwoLinks + revolute("odd", "a", "b")));
  ASSERT_TRUE(parsed);
  parsed->joints_.at("odd")->type = urdf::Joint::UNKNOWN;
  parsed->joints_.at("odd")->limits.reset();
  try {
    (void)eacik::model_from_urdf(*parsed);
    ADD_FAILURE() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'odd' has an unknown type"), std::string::npos)
        << e.what();
  }
}

// The public Model constructor checks what the kinematics rely on, for models assembled in code.
TEST(Model, HandAssembledModelsAreChecked) {
  const Model m =
      eacik::load_urdf_string(robot("<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>" +
                                    revolute("ab", "a", "b") + revolute("bc", "b", "c")));
  const auto rebuilt = [&](auto change) {
    std::vector<eacik::Joint> joints = m.joints();
    std::vector<eacik::Link> links = m.links();
    std::string root = m.root_link();
    change(joints, links, root);
    return Model(m.name(), root, joints, links);
  };
  EXPECT_NO_THROW(rebuilt([](auto&, auto&, auto&) {}));
  const auto expect_refused = [&](auto change, const std::string& needle) {
    try {
      (void)rebuilt(change);
      ADD_FAILURE() << "expected ModelError naming " << needle;
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_refused([](auto&, auto& l, auto&) { l[1].joint = 7; }, "invalid joint index 7");
  expect_refused([](auto& j, auto&, auto&) { j[1].axis = Eigen::Vector3d(0, 0, 2); },
                 "'bc' has an axis that is not a unit vector");
  expect_refused([](auto& j, auto&, auto&) { j[0].parent = -3; }, "invalid parent index -3");
  expect_refused([](auto& j, auto&, auto&) { j[1].velocity_limit = 0; }, "'bc' has a non-positive");
  expect_refused([](auto& j, auto&, auto&) { j[0].lower = 2; }, "'ab' has an invalid range");
  // Figures with their digits (they were fixed-point: "-0.000000", "[1.000000, 1.000000]").
  expect_refused([](auto& j, auto&, auto&) { j[1].velocity_limit = -1e-9; },
                 "non-positive velocity limit -1e-09");
  expect_refused([](auto& j, auto&, auto&) { j[0].lower = 1.0000001; },
                 "invalid range [1.0000001, 1]");
  // One rounding above the upper limit, not "[1, 1]" (ten digits were printed).
  expect_refused([](auto& j, auto&, auto&) { j[0].lower = std::nextafter(1.0, 2.0); },
                 "invalid range [1.0000000000000002, 1]");
  expect_refused([](auto&, auto& l, auto&) { l[2].parent_link = "ghost"; }, "'ghost'");
  expect_refused([](auto&, auto&, auto& root) { root = "nowhere"; }, "'nowhere'");
  // The bound on placements holds for hand-assembled models too.
  expect_refused([](auto& j, auto&, auto&) { j[1].placement.translation.x() = 1.7e308; },
                 "'bc' placement translation (1.7e+308 0 0) is beyond the 1e4 m bound");
  expect_refused(
      [](auto& j, auto&, auto&) {
        j[0].placement.translation.x() = 6e3;
        j[1].placement.translation.y() = 6e3;
      },
      "'bc' can be 12000 m from the root link along its placements, beyond the 1e4 m bound");
  expect_refused([](auto&, auto& l, auto&) { l[2].placement.translation.z() = 2e4; },
                 "link 'c' placement translation (0 0 20000) is beyond the 1e4 m bound");
  expect_refused(
      [](auto& j, auto&, auto&) {
        j[1].mimic = eacik::Mimic{"ab", std::numeric_limits<double>::quiet_NaN(), 0.0};
      },
      "'bc' has a non-finite mimic multiplier nan");
  expect_refused(
      [](auto& j, auto&, auto&) {
        j[1].mimic = eacik::Mimic{"zz", 1.0, 0.0};
      },
      "'bc' mimics 'zz', which is not a movable joint");
}

namespace {
// A locale whose decimal point is a comma and which groups thousands, as some users' are.
struct CommaNumpunct : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};
}  // namespace

// Numbers in messages: the digits the type always keeps (15 for double, 6 for float) where they
// suffice, every digit where they do not, and a point whatever the global locale.
TEST(Messages, NumbersReadBackWhateverTheLocale) {
  using eacik::detail::round_trip;
  const std::locale before =
      std::locale::global(std::locale(std::locale::classic(), new CommaNumpunct));
  std::ostringstream plain;
  plain << 1234.5;
  EXPECT_EQ(plain.str(), "1.234,5");  // the global locale is in force
  EXPECT_EQ(round_trip(1234.5), "1234.5");
  EXPECT_EQ(round_trip(0.1), "0.1");
  EXPECT_EQ(round_trip(150.0), "150");
  EXPECT_EQ(round_trip(1e12), "1000000000000");
  EXPECT_EQ(round_trip(1e16), "1e+16");
  EXPECT_EQ(round_trip(1e8), "100000000");
  EXPECT_EQ(round_trip(-1e-9), "-1e-09");
  EXPECT_EQ(round_trip(std::nextafter(1.0, 2.0)), "1.0000000000000002");
  EXPECT_EQ(round_trip(M_PI), "3.141592653589793");
  EXPECT_EQ(round_trip(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(round_trip(-std::numeric_limits<double>::infinity()), "-inf");
  for (const double v : {M_PI / 2, 1e-300, 4.9e-324, 1.7976931348623157e308, 0.3, 2.0 / 3}) {
    EXPECT_EQ(std::strtod(round_trip(v).c_str(), nullptr), v) << round_trip(v);
  }
  // A float keeps its own digits: 0.1f is 0.1, not the double 0.100000001490116.
  EXPECT_EQ(round_trip(0.1f), "0.1");
  EXPECT_EQ(round_trip(std::nextafter(1.0f, 2.0f)), "1.0000001");
  for (const float v : {float(M_PI), 1e-40f, 3.4028235e38f, 0.3f, 2.0f / 3}) {
    EXPECT_EQ(std::strtof(round_trip(v).c_str(), nullptr), v) << round_trip(v);
  }
  std::locale::global(before);
}

TEST(Urdf, RejectsRevoluteWithoutLimits) {
  expect_rejected(robot(kTwoLinks + "<joint name=\"free\" type=\"revolute\"><parent link=\"a\"/>"
                                    "<child link=\"b\"/><axis xyz=\"0 0 1\"/></joint>"),
                  {"free"});
}

TEST(Urdf, RejectsNonFiniteLimits) {
  expect_rejected(
      robot(kTwoLinks + revolute("nan_limit", "a", "b", "0 0 1",
                                 "lower=\"nan\" upper=\"1\" effort=\"1\" velocity=\"2\"")),
      {"nan_limit"});
}

TEST(Urdf, RandomTreesLoadWithParentsBeforeChildren) {
  for (unsigned seed = 100; seed < 130; ++seed) {
    const auto tree = eacik_test::random_tree(seed);
    const Model m = eacik::load_urdf_string(tree.xml);
    for (int i = 0; i < m.num_joints(); ++i) EXPECT_LT(m.joints()[i].parent, i);
    // Depth-first: every joint's subtree is contiguous, i.e. a joint's parent is the nearest
    // earlier joint that is an ancestor.
    for (int i = 1; i < m.num_joints(); ++i) {
      int p = m.joints()[i].parent;
      for (int a = i - 1; a > p; --a) {
        int anc = a;
        while (anc > p) anc = m.joints()[anc].parent;
        EXPECT_EQ(anc, p) << "joint " << m.joints()[i].name << " out of depth-first order";
      }
    }
  }
}

}  // namespace

namespace {

// Inputs the fuzzer once broke the loader with (fuzz/regressions/): each now loads into a sane
// model or throws ModelError.
TEST(Urdf, FuzzerRegressionsLoadSanelyOrThrowModelError) {
  namespace fs = std::filesystem;
  int files = 0, rejected = 0;
  for (const auto& entry :
       fs::directory_iterator(std::string(EACIK_SOURCE_DIR) + "/fuzz/regressions")) {
    std::ifstream in(entry.path());
    std::stringstream xml;
    xml << in.rdbuf();
    ++files;
    try {
      const Model m = eacik::load_urdf_string(xml.str());
      for (const auto& j : m.joints()) {
        EXPECT_TRUE(j.placement.translation.allFinite()) << entry.path();
        EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12) << entry.path();
        EXPECT_GT(j.velocity_limit, 0.0) << entry.path();
      }
    } catch (const ModelError&) {
      ++rejected;
    }
  }
  EXPECT_GE(files, 8);
  EXPECT_GE(rejected, 6);
}

// urdfdom's parser (TinyXML 2.6) skips a UTF-8 character by the length its lead byte announces,
// over a NUL too: 0xf3 announces four bytes, so in "a\xf3" NUL "bc\"" the attribute value ends at
// the quote after the NUL, and the document parses. At the end of a buffer that skip reads past
// it (a fuzzer finding, fuzz/regressions/tinyxml_utf8_past_the_end.urdf); parse_urdfdom() pads
// the text with kTinyXmlPadding NULs, and that many stop the same skip.
TEST(Urdf, Utf8SkipOfTheXmlParserStaysInsideTheText) {
  const std::string head = "<?xml version=\"1.0\"?><robot name=\"r\"><link name=\"a\xf3";
  const std::string tail = "bc\"/></robot>";
  {
    std::string one_nul = head;
    one_nul.push_back('\0');
    one_nul += tail;
    // The upstream behaviour this guards against (should it change, the padding is moot).
    EXPECT_NE(urdf::parseURDF(one_nul), nullptr);
  }
  std::string padded = head;
  padded.append(eacik::detail::kTinyXmlPadding, '\0');
  padded += tail;
  EXPECT_EQ(urdf::parseURDF(padded), nullptr);
  EXPECT_EQ(eacik::parse_urdfdom(head), nullptr);
  expect_rejected(head, {"not a valid URDF document"});
  // XML has no NUL: refused by its offset, whatever follows.
  std::string with_nul = head;
  with_nul.push_back('\0');
  expect_rejected(with_nul + tail, {"NUL byte at offset " + std::to_string(head.size())});
  expect_rejected(robot(kTwoLinks) + std::string(1, '\0'), {"NUL byte"});
  // A valid document through parse_urdfdom is the document.
  const auto parsed = eacik::parse_urdfdom(robot("<link name=\"a\"/>"));
  ASSERT_NE(parsed, nullptr);
  EXPECT_EQ(parsed->links_.size(), 1u);
}

TEST(Urdf, NearlyAlignedAxisKeepsItsTilt) {
  const Model m = eacik::load_urdf_string(robot(
      "<link name=\"a\"/><link name=\"b\"/><link name=\"c\"/><link name=\"d\"/>" +
      revolute("t", "a", "b", "1 3e-8 0", "lower=\"0\" upper=\"3\" effort=\"0\" velocity=\"1\"") +
      "<joint name=\"l\" type=\"continuous\"><parent link=\"b\"/><child link=\"c\"/>"
      "<origin xyz=\"0 1 0\"/></joint><joint name=\"r\" type=\"continuous\"><parent "
      "link=\"b\"/><child link=\"d\"/></joint>"));
  const auto topo = eacik::make_dual_arm_topology(m, "a", "c", "d");
  const eacik::DynamicKinematics kin(m, topo);
  auto l = kin.make_tip(0), r = kin.make_tip(1);
  Eigen::VectorXd qb(1), q(1);
  qb << 3.0;
  q << 0.0;
  ASSERT_TRUE(kin.compute(qb, q, q, l, r));
  Eigen::VectorXd all = Eigen::VectorXd::Zero(3);
  all[m.find_joint("t")] = 3.0;
  EXPECT_MAT_NEAR(l.position, m.link_pose("c", all).translation, 1e-15);
  EXPECT_NE(l.jacobian(4, 0), 0.0);  // the axis' y component survives
}

}  // namespace
