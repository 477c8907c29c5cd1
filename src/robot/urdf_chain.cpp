#include "fzlmi/robot/urdf_chain.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "fzlmi/core/error.hpp"

namespace fzlmi::robot {
namespace {

/// Where each <link> and <joint> element is, and the tree they form, from tinyxml2 (urdfdom
/// keeps no line numbers).
struct XmlIndex {
  std::string file;
  int robot_line = 0;
  std::map<std::string, int> link_line, joint_line, inertial_line;
  std::map<std::string, std::string> parent_joint;  // child link -> the joint naming it as child
};

[[noreturn]] void Fail(const std::string& file, int line, const std::string& element, const std::string& what) {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ":" << line;
  s << ": " << element << ": " << what;
  throw InputError(s.str());
}

std::string Element(const char* tag, const std::string& name) { return std::string("<") + tag + " name='" + name + "'>"; }

/// Parses the XML, indexes links and joints, and rejects what urdfdom would reject without
/// saying where (or would accept although it is no serial tree): unknown joint types, two
/// parents, closed loops.
XmlIndex IndexXml(const std::string& xml, const std::string& file) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    std::ostringstream s;
    s << file << ":" << doc.ErrorLineNum() << ": not well-formed XML: " << doc.ErrorName();
    throw InputError(s.str());
  }
  XmlIndex ix;
  ix.file = file;
  const tinyxml2::XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot")
    Fail(file, robot ? robot->GetLineNum() : 0, robot ? std::string("<") + robot->Name() + ">" : "document",
         "the root element is not <robot>");
  ix.robot_line = robot->GetLineNum();
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    if (!name) Fail(file, e->GetLineNum(), "<link>", "no name attribute");
    if (ix.link_line.count(name)) Fail(file, e->GetLineNum(), Element("link", name), "a second link of this name");
    ix.link_line[name] = e->GetLineNum();
    if (const tinyxml2::XMLElement* in = e->FirstChildElement("inertial")) ix.inertial_line[name] = in->GetLineNum();
  }
  static const std::set<std::string> kTypes = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"};
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const char* name = e->Attribute("name");
    if (!name) Fail(file, e->GetLineNum(), "<joint>", "no name attribute");
    const std::string el = Element("joint", name);
    if (ix.joint_line.count(name)) Fail(file, e->GetLineNum(), el, "a second joint of this name");
    ix.joint_line[name] = e->GetLineNum();
    const char* type = e->Attribute("type");
    if (!type) Fail(file, e->GetLineNum(), el, "no type attribute");
    if (!kTypes.count(type))
      Fail(file, e->GetLineNum(), el,
           std::string("unknown joint type '") + type + "' (revolute, continuous, prismatic, fixed, floating, planar)");
    const tinyxml2::XMLElement* parent = e->FirstChildElement("parent");
    const tinyxml2::XMLElement* child = e->FirstChildElement("child");
    if (!parent || !parent->Attribute("link")) Fail(file, e->GetLineNum(), el, "no <parent link=...>");
    if (!child || !child->Attribute("link")) Fail(file, e->GetLineNum(), el, "no <child link=...>");
    const std::string c = child->Attribute("link");
    if (ix.parent_joint.count(c))
      Fail(file, e->GetLineNum(), el,
           "link '" + c + "' has two parents (also the child of joint '" + ix.parent_joint[c] +
               "'): a closed kinematic loop, which URDF cannot describe");
    ix.parent_joint[c] = name;
  }
  // Closed loops without two parents: a cycle of links each the child of the next.
  std::map<std::string, std::string> parent_link;
  for (const tinyxml2::XMLElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint"))
    parent_link[e->FirstChildElement("child")->Attribute("link")] = e->FirstChildElement("parent")->Attribute("link");
  // Each link is walked up once (0: not seen, 1: on the current walk, 2: reaches a root), so a
  // long chain costs linear time.
  std::map<std::string, int> state;
  for (const auto& [start, unused] : parent_link) {
    std::vector<std::string> walk;
    std::string l = start;
    while (state[l] == 0) {
      state[l] = 1;
      walk.push_back(l);
      const auto it = parent_link.find(l);
      if (it == parent_link.end()) break;
      l = it->second;
    }
    if (state[l] == 1 && parent_link.count(l)) {
      const std::string j = ix.parent_joint[l];
      Fail(file, ix.joint_line[j], Element("joint", j), "closes a kinematic loop through link '" + l + "'");
    }
    for (const std::string& w : walk) state[w] = 2;
  }
  // One tree: one link without a parent joint (urdfdom refuses more, without saying which).
  std::string root;
  for (const auto& [link, line] : ix.link_line) {
    if (ix.parent_joint.count(link)) continue;
    if (root.empty()) {
      root = link;
      continue;
    }
    const std::string second = ix.link_line.at(root) > line ? root : link, first = second == root ? link : root;
    Fail(file, ix.link_line.at(second), Element("link", second),
         "no joint has this link as its child, nor link '" + first + "': a URDF robot is one tree with one root link");
  }
  return ix;
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

/// Mass, centre of mass and inertia about it, in some body frame.
struct MassProperties {
  double mass = 0.0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();  // sum m c
  Eigen::Matrix3d origin_inertia = Eigen::Matrix3d::Zero();  // about the frame's origin
};

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v(2), v(1), v(2), 0, -v(0), -v(1), v(0), 0;
  return S;
}

/// Adds link `link` at pose T (in the body frame) to `props`, then its fixed children.
void MergeFixed(const XmlIndex& ix, const urdf::Link& link, const Eigen::Isometry3d& T, MassProperties* props) {
  if (const auto& in = link.inertial) {
    const std::string el = Element("inertial", link.name);
    const int line = ix.inertial_line.count(link.name) ? ix.inertial_line.at(link.name) : ix.link_line.at(link.name);
    if (!std::isfinite(in->mass) || in->mass < 0)
      Fail(ix.file, line, "<inertial> of " + Element("link", link.name), "the mass must be finite and >= 0");
    Eigen::Matrix3d Ic;
    Ic << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
    if (!Ic.allFinite()) Fail(ix.file, line, el, "the inertia is not finite");
    const Eigen::Isometry3d Tc = T * ToIsometry(in->origin);
    const Eigen::Vector3d c = Tc.translation();
    const Eigen::Matrix3d R = Tc.linear();
    props->mass += in->mass;
    props->first_moment += in->mass * c;
    props->origin_inertia += R * Ic * R.transpose() - in->mass * Skew(c) * Skew(c);
  }
  for (const auto& j : link.child_joints) {
    if (j->type != urdf::Joint::FIXED) continue;
    for (const auto& child : link.child_links)
      if (child->name == j->child_link_name) MergeFixed(ix, *child, T * ToIsometry(j->parent_to_joint_origin_transform), props);
  }
}

/// Checks a moving body's merged inertia (ChainModel::IsValid's rule), naming the link.
void CheckBody(const XmlIndex& ix, const std::string& link, const ChainJoint& j) {
  const int line = ix.inertial_line.count(link) ? ix.inertial_line.at(link) : ix.link_line.at(link);
  const std::string el = ix.inertial_line.count(link) ? "<inertial> of " + Element("link", link) : Element("link", link);
  const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(j.inertia, Eigen::EigenvaluesOnly).eigenvalues();
  const double tol = 1e-9 * (1.0 + e.cwiseAbs().maxCoeff());
  std::ostringstream s;
  s.precision(6);
  if (e(0) < -tol) {
    s << "the inertia (merged with the fixed children) is not positive semidefinite (smallest principal moment " << e(0)
      << " kg m^2), moved by joint '" << j.name << "'";
    Fail(ix.file, line, el, s.str());
  }
  if (j.mass <= 0.0 && e(2) <= tol)
    Fail(ix.file, line, el,
         "the body moved by joint '" + j.name + "' has zero mass and zero inertia (with its fixed children merged)");
}

}  // namespace

ChainModel ParseUrdfChain(const std::string& xml, const std::string& name, const std::string& base_link,
                          const std::string& tip_link) {
  const XmlIndex ix = IndexXml(xml, name);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) Fail(name, ix.robot_line, "<robot>", "not a valid URDF robot description (urdfdom rejects it)");
  const urdf::LinkConstSharedPtr base = model->getLink(base_link);
  const urdf::LinkConstSharedPtr tip = model->getLink(tip_link);
  if (!base) Fail(name, ix.robot_line, "<robot name='" + model->getName() + "'>", "no link '" + base_link + "' (base_link)");
  if (!tip) Fail(name, ix.robot_line, "<robot name='" + model->getName() + "'>", "no link '" + tip_link + "' (tip_link)");
  // The path tip -> base through parent joints.
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = tip; l->name != base_link;) {
    const urdf::JointConstSharedPtr j = l->parent_joint;
    if (!j)
      Fail(name, ix.link_line.at(tip_link), Element("link", tip_link),
           "no chain from base link '" + base_link + "' to this link (link '" + l->name +
               "' is a root and base_link is not among its ancestors)");
    path.push_back(j);
    l = model->getLink(j->parent_link_name);
  }
  std::reverse(path.begin(), path.end());

  ChainModel chain;
  chain.name = model->getName();
  chain.base_link = base_link;
  chain.tip_link = tip_link;
  // Pose of the current link in the current body frame (the base, then each moving joint's).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (const auto& j : path) {
    const std::string el = Element("joint", j->name);
    const int line = ix.joint_line.at(j->name);
    const Eigen::Isometry3d origin = T * ToIsometry(j->parent_to_joint_origin_transform);
    switch (j->type) {
      case urdf::Joint::FIXED:
        T = origin;
        continue;
      case urdf::Joint::FLOATING:
      case urdf::Joint::PLANAR:
        Fail(name, line, el,
             std::string("a ") + (j->type == urdf::Joint::FLOATING ? "floating" : "planar") +
                 " joint in the chain from '" + base_link + "' to '" + tip_link +
                 "' (a serial arm has revolute, continuous or prismatic joints, and fixed ones)");
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC:
        break;
      default:
        Fail(name, line, el, "unknown joint type");
    }
    if (j->mimic)
      Fail(name, line, el, "a mimic joint in the chain (its q is tied to joint '" + j->mimic->joint_name +
                               "'; the chain's joints are independent coordinates)");
    ChainJoint cj;
    cj.name = j->name;
    cj.link = j->child_link_name;
    cj.type = j->type == urdf::Joint::PRISMATIC ? ChainJointType::kPrismatic : ChainJointType::kRevolute;
    cj.origin = origin;
    const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-12) Fail(name, line, el, "the joint axis is zero or not finite");
    cj.axis = axis.normalized();
    if (j->dynamics) {
      cj.damping = j->dynamics->damping;
      cj.friction = j->dynamics->friction;
      if (!std::isfinite(cj.damping) || cj.damping < 0 || !std::isfinite(cj.friction) || cj.friction < 0)
        Fail(name, line, el, "<dynamics> damping and friction must be finite and >= 0");
    }
    chain.joints.push_back(cj);
    T = Eigen::Isometry3d::Identity();
  }
  if (chain.joints.empty())
    Fail(name, ix.link_line.at(tip_link), Element("link", tip_link),
         "no moving joint between base link '" + base_link + "' and this link");
  // Bodies: each moving joint's child link with every link fixed to it.
  for (ChainJoint& cj : chain.joints) {
    MassProperties p;
    MergeFixed(ix, *model->getLink(cj.link), Eigen::Isometry3d::Identity(), &p);
    cj.mass = p.mass;
    cj.com = p.mass > 0 ? Eigen::Vector3d(p.first_moment / p.mass) : Eigen::Vector3d::Zero();
    // Back from the origin to the centre of mass: Ic = Io + m [c]x [c]x.
    cj.inertia = p.origin_inertia + p.mass * Skew(cj.com) * Skew(cj.com);
    cj.inertia = 0.5 * (cj.inertia + cj.inertia.transpose()).eval();
    CheckBody(ix, cj.link, cj);
  }
  std::string why;
  if (!chain.IsValid(&why)) Fail(name, ix.robot_line, "<robot name='" + chain.name + "'>", why);
  return chain;
}

ChainModel ReadUrdfChain(const std::string& path, const std::string& base_link, const std::string& tip_link) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the URDF file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseUrdfChain(text.str(), path, base_link, tip_link);
}

}  // namespace fzlmi::robot
