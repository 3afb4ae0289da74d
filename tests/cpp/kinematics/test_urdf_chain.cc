// URDF -> chain extraction: Baxter's arm chains against the published parameters, and the
// errors for bad files, bad XML and bad requests.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.h"
#include "kinematics/chain.h"
#include "kinematics/urdf_chain.h"
#include "test_util.h"

namespace cogbaxter::kinematics {
namespace {

using testing::baxter_urdf;

// Throws cogbaxter::Error whose message contains `needle`.
template <typename F>
void expect_error_containing(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << needle;
  }
}

TEST(UrdfChain, BaxterArmsHaveThePublishedJointsAndLimits) {
  struct Published {
    const char* joint;
    double lower, upper, velocity, effort;
  };
  const Published published[] = {
      {"s0", -1.70168, 1.70168, 1.5, 50}, {"s1", -2.147, 1.047, 1.5, 100},
      {"e0", -3.05418, 3.05418, 1.5, 50}, {"e1", -0.05, 2.618, 1.5, 50},
      {"w0", -3.059, 3.059, 4.0, 15},     {"w1", -1.5708, 2.094, 4.0, 15},
      {"w2", -3.059, 3.059, 4.0, 15},
  };
  for (const std::string side : {"left", "right"}) {
    const ChainDescription chain = chain_from_urdf_file(baxter_urdf(), "base", side + "_gripper");
    EXPECT_EQ(chain.robot, "baxter");
    EXPECT_EQ(chain.links.back().link, side + "_gripper");
    int movable = 0;
    for (const ChainLink& link : chain.links) {
      if (link.type == JointType::fixed) continue;
      ASSERT_LT(movable, 7);
      const Published& p = published[movable++];
      EXPECT_EQ(link.joint, side + "_" + p.joint);
      EXPECT_EQ(link.type, JointType::revolute);
      EXPECT_NEAR(link.lower, p.lower, 1e-5) << link.joint;
      EXPECT_NEAR(link.upper, p.upper, 1e-5) << link.joint;
      EXPECT_DOUBLE_EQ(link.velocity, p.velocity) << link.joint;
      EXPECT_DOUBLE_EQ(link.effort, p.effort) << link.joint;
      EXPECT_TRUE(link.axis.isApprox(Eigen::Vector3d::UnitZ())) << link.joint;
    }
    EXPECT_EQ(movable, 7);
  }
}

TEST(UrdfChain, PathRunsFromBaseToTipThroughTheHand) {
  const ChainDescription chain = chain_from_urdf_file(baxter_urdf(), "base", "left_hand_camera");
  std::vector<std::string> links;
  for (const ChainLink& link : chain.links) links.push_back(link.link);
  const std::vector<std::string> expected = {"torso",
                                             "left_arm_mount",
                                             "left_upper_shoulder",
                                             "left_lower_shoulder",
                                             "left_upper_elbow",
                                             "left_lower_elbow",
                                             "left_upper_forearm",
                                             "left_lower_forearm",
                                             "left_wrist",
                                             "left_hand",
                                             "left_hand_camera"};
  EXPECT_EQ(links, expected);
}

TEST(UrdfChain, FingerJointsArePrismaticAndTheRightFingerMimicsTheLeft) {
  const ChainDescription chain =
      chain_from_urdf_file(baxter_urdf(), "left_gripper_base", "left_gripper_r_finger");
  ASSERT_EQ(chain.links.size(), 1u);
  const ChainLink& finger = chain.links[0];
  EXPECT_EQ(finger.type, JointType::prismatic);
  EXPECT_NEAR(finger.lower, -0.020833, 1e-9);
  EXPECT_NEAR(finger.upper, 0.0, 1e-12);
  EXPECT_EQ(finger.mimic, "left_gripper_l_finger_joint");
}

TEST(UrdfChain, KdlChainHasOneSegmentPerLinkAndTheSameJoints) {
  const ChainDescription chain = chain_from_urdf_file(baxter_urdf(), "base", "right_gripper");
  const KDL::Chain kdl = to_kdl_chain(chain);
  EXPECT_EQ(kdl.getNrOfSegments(), chain.links.size());
  EXPECT_EQ(kdl.getNrOfJoints(), 7u);
  for (unsigned i = 0; i < kdl.getNrOfSegments(); ++i) {
    EXPECT_EQ(kdl.getSegment(i).getName(), chain.links[i].link);
    EXPECT_EQ(kdl.getSegment(i).getJoint().getName(), chain.links[i].joint);
  }
}

TEST(UrdfChain, ContinuousJointsHaveNoLimits) {
  const std::string xml = R"(<robot name="r">
    <link name="a"/><link name="b"/>
    <joint name="spin" type="continuous"><parent link="a"/><child link="b"/>
      <axis xyz="0 0 2"/></joint></robot>)";
  const ChainDescription chain = chain_from_urdf_string(xml, "a", "b");
  ASSERT_EQ(chain.links.size(), 1u);
  EXPECT_EQ(chain.links[0].type, JointType::continuous);
  EXPECT_TRUE(std::isinf(chain.links[0].lower) && chain.links[0].lower < 0);
  EXPECT_TRUE(std::isinf(chain.links[0].upper) && chain.links[0].upper > 0);
  EXPECT_TRUE(chain.links[0].axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
}

TEST(UrdfChain, MissingFileIsAnError) {
  expect_error_containing([] { chain_from_urdf_file("/nonexistent/robot.urdf", "a", "b"); },
                          "/nonexistent/robot.urdf: cannot open");
}

TEST(UrdfChain, MalformedXmlReportsLineAndColumn) {
  const std::string xml = "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n";
  expect_error_containing([&] { chain_from_urdf_string(xml, "a", "a", "broken.urdf"); },
                          "broken.urdf:");
  try {
    chain_from_urdf_string(xml, "a", "a", "broken.urdf");
  } catch (const Error& e) {
    const std::string message = e.what();
    // "broken.urdf:<line>:<column>: malformed XML: ..."
    EXPECT_NE(message.find("malformed XML"), std::string::npos) << message;
    EXPECT_EQ(message.rfind("broken.urdf:", 0), 0u) << message;
    EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(message[12]))) << message;
  }
}

TEST(UrdfChain, UrdfRejectedByUrdfdomCarriesItsReason) {
  const std::string xml = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="missing"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint></robot>)";
  expect_error_containing([&] { chain_from_urdf_string(xml, "a", "b", "bad.urdf"); },
                          "bad.urdf: not a valid URDF: ");
}

TEST(UrdfChain, UnknownLinksAreNamed) {
  expect_error_containing([] { chain_from_urdf_file(baxter_urdf(), "base", "left_elbow"); },
                          "no link named 'left_elbow' (the tip of the chain)");
  expect_error_containing([] { chain_from_urdf_file(baxter_urdf(), "pelvis", "left_hand"); },
                          "no link named 'pelvis' (the base of the chain)");
}

TEST(UrdfChain, TipMustBeBelowBase) {
  expect_error_containing(
      [] { chain_from_urdf_file(baxter_urdf(), "left_arm_mount", "right_gripper"); },
      "link 'right_gripper' is not below link 'left_arm_mount'");
  expect_error_containing([] { chain_from_urdf_file(baxter_urdf(), "left_hand", "base"); },
                          "is not below");
  expect_error_containing([] { chain_from_urdf_file(baxter_urdf(), "base", "base"); },
                          "base and tip are both 'base'");
}

TEST(UrdfChain, UnsupportedJointsAndBadLimitsAreRefused) {
  const std::string floating = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>)";
  expect_error_containing([&] { chain_from_urdf_string(floating, "a", "b"); },
                          "joint 'free': floating joints cannot be part of a chain");
  const std::string inverted = R"(<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j" type="prismatic"><parent link="a"/><child link="b"/><axis xyz="1 0 0"/>
    <limit lower="0.5" upper="-0.5" effort="1" velocity="1"/></joint></robot>)";
  expect_error_containing([&] { chain_from_urdf_string(inverted, "a", "b"); },
                          "joint 'j': limits [0.5, -0.5] are not a finite interval");
}

// Joints whose links do not form a tree made the walk up from the tip run for ever.
TEST(UrdfChain, JointsThatDoNotFormATreeAreRefusedNamingTheJointAndLink) {
  const std::string links = R"(<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
    <link name="d"/>
)";
  const auto joint = [](const char* name, const char* parent, const char* child) {
    return std::string("<joint name=\"") + name + "\" type=\"fixed\"><parent link=\"" + parent +
           "\"/><child link=\"" + child + "\"/></joint>\n";
  };
  expect_error_containing(
      [&] {
        chain_from_urdf_string(links + joint("ab", "a", "b") + joint("loop", "b", "b") + "</robot>",
                               "a", "b", "self.urdf");
      },
      "self.urdf:4:1: joint 'loop' has link 'b' as both its parent and its child");
  expect_error_containing(
      [&] {
        chain_from_urdf_string(links + joint("ab", "a", "b") + joint("cb", "c", "b") + "</robot>",
                               "a", "b", "two.urdf");
      },
      "two.urdf:4:1: link 'b' is the child of two joints, 'ab' (at two.urdf:3:1) and 'cb'");
  // A cycle away from the root: a -> b is a tree; c -> d -> c hangs off nothing.
  expect_error_containing(
      [&] {
        chain_from_urdf_string(links + joint("ab", "a", "b") + joint("cd", "c", "d") +
                                   joint("dc", "d", "c") + "</robot>",
                               "a", "c", "cycle.urdf");
      },
      "joint 'dc' closes a cycle: link 'c' is its own ancestor (c -> d -> c)");
  // Through the root's subtree: b -> c -> d -> b under a.
  expect_error_containing(
      [&] {
        chain_from_urdf_string(links + joint("bc", "b", "c") + joint("cd", "c", "d") +
                                   joint("db", "d", "b") + "</robot>",
                               "a", "b", "cycle.urdf");
      },
      "closes a cycle");
}

TEST(UrdfChain, HugeNumbersAreRefusedOrHandledWithoutOverflow) {
  const auto one_joint = [](const std::string& origin, const std::string& axis,
                            const std::string& limits) {
    return R"(<robot name="r"><link name="a"/><link name="b"/>
      <joint name="j" type="prismatic"><parent link="a"/><child link="b"/>
      <origin xyz=")" +
           origin + R"(" rpy="0 0 0"/><axis xyz=")" + axis + R"("/>
      <limit )" +
           limits + R"( effort="1" velocity="1"/></joint></robot>)";
  };
  // An axis whose plain norm overflows is still a direction.
  const ChainDescription big_axis = chain_from_urdf_string(
      one_joint("0 0 0", "1e200 1e200 0", R"(lower="0" upper="1")"), "a", "b");
  EXPECT_TRUE(big_axis.links[0].axis.isApprox(Eigen::Vector3d(1, 1, 0).normalized()));
  // Limits whose width overflows: random restarts would draw infinities from them.
  expect_error_containing(
      [&] {
        chain_from_urdf_string(one_joint("0 0 0", "1 0 0", R"(lower="-1e308" upper="1e308")"), "a",
                               "b");
      },
      "joint 'j': limits [-1e+308, 1e+308] are not a finite interval");
  // Offsets whose sum overflows would give infinite forward kinematics.
  const std::string far =
      one_joint("0 0 0", "1 0 0", R"(lower="0" upper="1")")
          .replace(0, 16, R"(<robot name="r"><link name="c"/><joint name="f" type="fixed">
      <origin xyz="1e308 1e308 1e308"/><parent link="b"/><child link="c"/></joint>)");
  expect_error_containing(
      [&] { Chain::from_urdf_string(far, "a", "c", "far.urdf"); },
      "far.urdf: the chain a -> c is too long to compute with (its reach overflows)");
}

}  // namespace
}  // namespace cogbaxter::kinematics
