// ReadUrdfChain / ParseUrdfChain (robot/urdf_chain.hpp): what is read, fixed links merged,
// and every kind of bad input as one InputError line naming the file, the element and its line.
#include "fzlmi/robot/urdf_chain.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "fzlmi/core/error.hpp"
#include "fzlmi/robot/chain_dynamics.hpp"

namespace fzlmi::robot {
namespace {

using ::testing::HasSubstr;

const char* kLink = R"(
  <link name="%s">
    <inertial>
      <origin xyz="0.1 0.02 0.3" rpy="0.1 0.2 0.3"/>
      <mass value="%s"/>
      <inertia ixx="%s" ixy="0.001" ixz="0" iyy="0.05" iyz="0" izz="0.02"/>
    </inertial>
  </link>)";

std::string Link(const std::string& name, const std::string& mass = "2.0", const std::string& ixx = "0.04") {
  char buf[1024];
  std::snprintf(buf, sizeof buf, kLink, name.c_str(), mass.c_str(), ixx.c_str());
  return buf;
}

std::string Joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& extra = "") {
  return "\n  <joint name=\"" + name + "\" type=\"" + type + "\">\n    <parent link=\"" + parent +
         "\"/>\n    <child link=\"" + child + "\"/>\n    <origin xyz=\"0 0 0.5\" rpy=\"0 0.3 0\"/>\n    <axis xyz=\"0 1 0\"/>" +
         extra + "\n  </joint>";
}

std::string Robot(const std::string& body) { return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\"/>" + body + "\n</robot>\n"; }

/// The message of the InputError that parsing `xml` throws ("" if none).
std::string Error(const std::string& xml, const std::string& base = "base", const std::string& tip = "b") {
  try {
    ParseUrdfChain(xml, "bad.urdf", base, tip);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// The line (1-based) of the first occurrence of `needle` in `text`.
int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

void ExpectOneLine(const std::string& message) {
  EXPECT_FALSE(message.empty());
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

const std::string kGood = Robot(Joint("j1", "continuous", "base", "a", "\n    <dynamics damping=\"0.7\" friction=\"1.25\"/>") +
                                Link("a") + Joint("j2", "prismatic", "a", "b", "\n    <limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>") +
                                Link("b"));

TEST(UrdfChain, ReadsJointsBodiesDampingAndFriction) {
  const ChainModel m = ParseUrdfChain(kGood, "good.urdf", "base", "b");
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.name, "r");
  EXPECT_EQ(m.joints[0].type, ChainJointType::kRevolute);
  EXPECT_EQ(m.joints[1].type, ChainJointType::kPrismatic);
  EXPECT_EQ(m.joints[0].damping, 0.7);
  EXPECT_EQ(m.joints[0].friction, 1.25);
  EXPECT_EQ(m.joints[1].damping, 0.0);
  EXPECT_EQ(m.joints[0].mass, 2.0);
  EXPECT_NEAR((m.joints[0].com - Eigen::Vector3d(0.1, 0.02, 0.3)).norm(), 0, 1e-15);
  EXPECT_NEAR((m.joints[0].origin.translation() - Eigen::Vector3d(0, 0, 0.5)).norm(), 0, 1e-15);
  // The inertia turned by the inertial rpy: same eigenvalues as the tensor written.
  Eigen::Matrix3d I;
  I << 0.04, 0.001, 0, 0.001, 0.05, 0, 0, 0, 0.02;
  EXPECT_NEAR(m.joints[0].inertia.trace(), I.trace(), 1e-15);
  EXPECT_NEAR(m.joints[0].inertia.determinant(), I.determinant(), 1e-15);
  EXPECT_TRUE(m.IsValid(nullptr));
}

// A body split in two links joined by a fixed joint has the dynamics of the body written as
// one link with the combined mass, centre of mass and inertia (worked out by hand below).
TEST(UrdfChain, FixedLinksAreMergedIntoTheirMovingParent) {
  const std::string point = R"(
  <link name="%s">
    <inertial>
      <origin xyz="%s" rpy="0 0 0"/>
      <mass value="%s"/>
      <inertia ixx="%s" ixy="0" ixz="0" iyy="%s" iyz="0" izz="%s"/>
    </inertial>
  </link>)";
  auto link = [&](const char* name, const char* xyz, const char* mass, const char* ixx, const char* iyy, const char* izz) {
    char buf[1024];
    std::snprintf(buf, sizeof buf, point.c_str(), name, xyz, mass, ixx, iyy, izz);
    return std::string(buf);
  };
  // Split: 1 kg at (0, 0, 0.2) and, through a fixed joint at (0, 0, 0.5), 3 kg at (0, 0, 0.1)
  // of the child (so at z = 0.6), each with diag(0.01, 0.01, 0.002).
  const std::string split =
      Robot(Joint("j1", "continuous", "base", "a") + link("a", "0 0 0.2", "1", "0.01", "0.01", "0.002") +
            "\n  <joint name=\"weld\" type=\"fixed\"><parent link=\"a\"/><child link=\"a2\"/><origin xyz=\"0 0 0.5\"/></joint>" +
            link("a2", "0 0 0.1", "3", "0.01", "0.01", "0.002") + Joint("j2", "continuous", "a2", "b") +
            link("b", "0 0 0.3", "2", "0.02", "0.03", "0.01"));
  // Merged: 4 kg at z = (0.2 + 3 * 0.6) / 4 = 0.5; about it, Ixx = Iyy = 0.02 + 1 * 0.3^2 + 3 * 0.1^2
  // = 0.14, Izz = 0.004. Joint j2 sits at 0.5 + 0.5 = 1.0 above joint j1 (origin rotations composed).
  const std::string merged =
      Robot(Joint("j1", "continuous", "base", "a") + link("a", "0 0 0.5", "4", "0.14", "0.14", "0.004") +
            "\n  <joint name=\"j2\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/>"
            "<origin xyz=\"0 0 1.0\" rpy=\"0 0.3 0\"/><axis xyz=\"0 1 0\"/></joint>" +
            link("b", "0 0 0.3", "2", "0.02", "0.03", "0.01"));
  const ChainModel a = ParseUrdfChain(split, "split.urdf", "base", "b");
  const ChainModel b = ParseUrdfChain(merged, "merged.urdf", "base", "b");
  ASSERT_EQ(a.dof(), 2);
  EXPECT_NEAR(a.joints[0].mass, 4.0, 1e-15);
  EXPECT_NEAR((a.joints[0].com - Eigen::Vector3d(0, 0, 0.5)).norm(), 0, 1e-15);
  EXPECT_LT((a.joints[0].inertia - b.joints[0].inertia).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((a.joints[1].origin.matrix() - b.joints[1].origin.matrix()).cwiseAbs().maxCoeff(), 1e-15);
  for (double t : {-1.0, 0.3, 2.0}) {
    const Eigen::Vector2d q(t, 0.5 * t - 0.2);
    EXPECT_LT((ChainInertia(a, q) - ChainInertia(b, q)).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((ChainGravity(a, q) - ChainGravity(b, q)).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(UrdfChain, APointMassIsARigidBody) {
  const std::string xml = Robot(Joint("j1", "continuous", "base", "b") + Link("b", "1.0", "0").replace(
                                                                            Link("b", "1.0", "0").find("ixy=\"0.001\""), 11, "ixy=\"0\"    "));
  // ixx = 0 with iyy = 0.05: positive semidefinite, accepted.
  EXPECT_EQ(Error(xml), "");
}

TEST(UrdfChainErrors, XmlThatDoesNotParse) {
  const std::string xml = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\">\n</robot>\n";
  const std::string e = Error(xml);
  ExpectOneLine(e);
  EXPECT_THAT(e, HasSubstr("bad.urdf:"));
  EXPECT_THAT(e, HasSubstr("not well-formed XML"));
}

TEST(UrdfChainErrors, UnknownJointType) {
  const std::string xml = Robot(Joint("j1", "hinge", "base", "b") + Link("b"));
  const std::string e = Error(xml);
  ExpectOneLine(e);
  EXPECT_THAT(e, HasSubstr("bad.urdf:" + std::to_string(LineOf(xml, "<joint name=\"j1\"")) + ": <joint name='j1'>"));
  EXPECT_THAT(e, HasSubstr("unknown joint type 'hinge'"));
}

TEST(UrdfChainErrors, LinkWithTwoParents) {
  const std::string xml = Robot(Joint("j1", "continuous", "base", "a") + Link("a") + Joint("j2", "continuous", "a", "b") +
                                Link("b") + Joint("j3", "continuous", "base", "b"));
  const std::string e = Error(xml);
  ExpectOneLine(e);
  EXPECT_THAT(e, HasSubstr("bad.urdf:" + std::to_string(LineOf(xml, "<joint name=\"j3\"")) + ": <joint name='j3'>"));
  EXPECT_THAT(e, HasSubstr("two parents"));
}

TEST(UrdfChainErrors, ClosedKinematicLoop) {
  // a -> b -> c -> a: every link has one parent, none is a root.
  const std::string xml = Robot(Link("a") + Link("b") + Link("c") + Joint("ja", "continuous", "c", "a") +
                                Joint("jb", "continuous", "a", "b") + Joint("jc", "continuous", "b", "c"));
  const std::string e = Error(xml, "a", "c");
  ExpectOneLine(e);
  EXPECT_THAT(e, HasSubstr("kinematic loop"));
  EXPECT_THAT(e, ::testing::MatchesRegex("bad\\.urdf:[0-9]+: <joint name='j[abc]'>: .*"));
}

TEST(UrdfChainErrors, FloatingAndPlanarJointsInTheChain) {
  for (const std::string type : {"floating", "planar"}) {
    const std::string xml = Robot(Joint("j1", "continuous", "base", "a") + Link("a") + Joint("free", type, "a", "b", "\n    <limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>") + Link("b"));
    const std::string e = Error(xml);
    ExpectOneLine(e);
    EXPECT_THAT(e, HasSubstr("bad.urdf:" + std::to_string(LineOf(xml, "<joint name=\"free\"")) + ": <joint name='free'>"));
    EXPECT_THAT(e, HasSubstr("a " + type + " joint in the chain"));
  }
}

TEST(UrdfChainErrors, InertiaNotPositiveSemidefinite) {
  const std::string xml = Robot(Joint("j1", "continuous", "base", "a") + Link("a") + Joint("j2", "continuous", "a", "b") +
                                Link("b", "2.0", "-0.04"));
  const std::string e = Error(xml);
  ExpectOneLine(e);
  EXPECT_THAT(e, HasSubstr("bad.urdf:" + std::to_string(LineOf(xml.substr(0), "<link name=\"b\"") + 1) +
                               ": <inertial> of <link name='b'>"));
  EXPECT_THAT(e, HasSubstr("not positive semidefinite"));
}

TEST(UrdfChainErrors, ZeroMassAndZeroInertia) {
  // A moving link without <inertial> and nothing fixed to it.
  const std::string xml = Robot(Joint("j1", "continuous", "base", "a") + Link("a") + Joint("j2", "continuous", "a", "b") +
                                "\n  <link name=\"b\"/>");
  const std::string e = Error(xml);
  ExpectOneLine(e);
  EXPECT_THAT(e, HasSubstr("bad.urdf:" + std::to_string(LineOf(xml, "<link name=\"b\"")) + ": <link name='b'>"));
  EXPECT_THAT(e, HasSubstr("zero mass and zero inertia"));
}

TEST(UrdfChainErrors, NegativeMass) {
  const std::string xml = Robot(Joint("j1", "continuous", "base", "b") + Link("b", "-1.0"));
  const std::string e = Error(xml);
  ExpectOneLine(e);
  // urdfdom itself may reject a negative mass; either way the message names the file and a line.
  EXPECT_THAT(e, ::testing::MatchesRegex("bad\\.urdf:[0-9]+: <.*"));
}

TEST(UrdfChainErrors, NoChainBetweenTheLinks) {
  // b hangs off base, c off base: c is not below b.
  const std::string xml = Robot(Joint("j1", "continuous", "base", "b") + Link("b") + Joint("j2", "continuous", "base", "c") + Link("c"));
  const std::string e = Error(xml, "b", "c");
  ExpectOneLine(e);
  EXPECT_THAT(e, HasSubstr("bad.urdf:" + std::to_string(LineOf(xml, "<link name=\"c\"")) + ": <link name='c'>"));
  EXPECT_THAT(e, HasSubstr("no chain from base link 'b'"));
}

TEST(UrdfChainErrors, MimicJointInTheChain) {
  const std::string xml = Robot(Joint("j1", "continuous", "base", "a") + Link("a") +
                                Joint("j2", "continuous", "a", "b", "\n    <mimic joint=\"j1\" multiplier=\"1\"/>") + Link("b"));
  const std::string e = Error(xml);
  ExpectOneLine(e);
  EXPECT_THAT(e, HasSubstr("bad.urdf:" + std::to_string(LineOf(xml, "<joint name=\"j2\"")) + ": <joint name='j2'>: a mimic joint"));
}

TEST(UrdfChain, ALongChainIsRead) {
  // 300 links in a row: the loop check walks each link once.
  std::string body;
  std::string parent = "base";
  for (int i = 0; i < 300; ++i) {
    const std::string index = std::to_string(i), link = std::string("l").append(index);
    body += Joint(std::string("j").append(index), "continuous", parent, link) + Link(link);
    parent = link;
  }
  const ChainModel m = ParseUrdfChain(Robot(body), "long.urdf", "base", "l299");
  EXPECT_EQ(m.dof(), 300);
  EXPECT_EQ(ParseUrdfChain(Robot(body), "long.urdf", "l100", "l199").dof(), 99);
}

TEST(UrdfChainErrors, TwoRootLinks) {
  const std::string xml = Robot(Joint("j1", "continuous", "base", "b") + Link("b") + "\n  <link name=\"loose\"/>");
  const std::string e = Error(xml);
  ExpectOneLine(e);
  EXPECT_THAT(e, HasSubstr("bad.urdf:" + std::to_string(LineOf(xml, "<link name=\"loose\"")) + ": <link name='loose'>"));
  EXPECT_THAT(e, HasSubstr("one root link"));
}

TEST(UrdfChainErrors, UnknownBaseOrTipLink) {
  EXPECT_THAT(Error(kGood, "nowhere", "b"), HasSubstr("no link 'nowhere' (base_link)"));
  EXPECT_THAT(Error(kGood, "base", "nowhere"), HasSubstr("no link 'nowhere' (tip_link)"));
  ExpectOneLine(Error(kGood, "base", "nowhere"));
}

TEST(UrdfChainErrors, OnlyFixedJointsBetweenTheLinks) {
  const std::string xml = Robot("\n  <joint name=\"weld\" type=\"fixed\"><parent link=\"base\"/><child link=\"b\"/></joint>" + Link("b"));
  EXPECT_THAT(Error(xml), HasSubstr("no moving joint"));
}

TEST(UrdfChainErrors, ADocumentUrdfdomRejects) {
  // A revolute joint needs <limit> (URDF spec); urdfdom refuses it without saying where.
  const std::string xml = Robot(Joint("j1", "revolute", "base", "b") + Link("b"));
  const std::string e = Error(xml);
  ExpectOneLine(e);
  EXPECT_THAT(e, HasSubstr("bad.urdf:2: <robot>"));
}

TEST(UrdfChainErrors, AFileThatCannotBeRead) {
  try {
    ReadUrdfChain("/nonexistent/arm.urdf", "base", "b");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("/nonexistent/arm.urdf: cannot read"));
  }
}

}  // namespace
}  // namespace fzlmi::robot
