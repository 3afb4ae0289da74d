#include "kinematics/urdf_chain.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <system_error>
#include <vector>

#include "common/error.h"
#include "kinematics/xml_check.h"

namespace cogbaxter::kinematics {

namespace {

// urdfdom reports problems through console_bridge's process-wide log, not through its return
// value. This handler collects the errors of one parse (and silences its warnings) so that they
// can go into the exception; the mutex makes the swap of the global handler safe.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

std::mutex& urdfdom_log_mutex() {
  static std::mutex mutex;
  return mutex;
}

std::string element_position(const std::string& source, const TiXmlElement& element) {
  return source + ':' + std::to_string(std::max(element.Row(), 1)) + ':' +
         std::to_string(std::max(element.Column(), 1));
}

// The joints must form a forest: urdfdom accepts a link that is the child of two joints, a
// joint whose parent is its child, and a cycle that does not contain the root, and then the
// walk up from a tip never ends (and urdfdom's links, which own their children, leak). So
// the joints are checked on the XML, before urdfdom builds anything from them.
void check_joint_tree(const TiXmlDocument& document, const std::string& source) {
  const TiXmlElement* robot = document.FirstChildElement("robot");
  if (!robot) return;  // urdfdom says so
  struct Edge {
    std::string joint, parent;
    const TiXmlElement* element;
  };
  std::map<std::string, Edge> parent_of;  // child link -> the joint that carries it
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    const char* name = joint->Attribute("name");
    const TiXmlElement* parent_element = joint->FirstChildElement("parent");
    const TiXmlElement* child_element = joint->FirstChildElement("child");
    const char* parent = parent_element ? parent_element->Attribute("link") : nullptr;
    const char* child = child_element ? child_element->Attribute("link") : nullptr;
    if (!name || !parent || !child) continue;  // urdfdom names what is missing
    if (std::string(parent) == child) {
      throw Error(element_position(source, *joint) + ": joint '" + name + "' has link '" + child +
                  "' as both its parent and its child");
    }
    const auto [it, inserted] = parent_of.emplace(child, Edge{name, parent, joint});
    if (!inserted) {
      throw Error(element_position(source, *joint) + ": link '" + child +
                  "' is the child of two joints, '" + it->second.joint + "' (at " +
                  element_position(source, *it->second.element) + ") and '" + name + "'");
    }
  }
  // Every link has at most one parent now, so walking up from each link either reaches a
  // root, or a link already known to reach one, or comes back to itself.
  enum class Mark { on_walk, reaches_root };
  std::map<std::string, Mark> marks;
  std::vector<const std::string*> walk;
  for (const auto& entry : parent_of) {
    walk.clear();
    const std::string* link = &entry.first;
    while (true) {
      const auto mark = marks.find(*link);
      if (mark != marks.end()) {
        if (mark->second == Mark::reaches_root) break;
        // Down the cycle from `link`: parent -> child, as the joints attach them.
        std::string cycle = *link;
        int shown = 0;
        for (auto step = walk.rbegin(); step != walk.rend() && **step != *link; ++step) {
          if (++shown > 8) {
            cycle += " -> ...";
            break;
          }
          cycle += " -> " + **step;
        }
        const Edge& closing = parent_of.at(*link);
        throw Error(element_position(source, *closing.element) + ": joint '" + closing.joint +
                    "' closes a cycle: link '" + *link + "' is its own ancestor (" + cycle +
                    " -> " + *link + ")");
      }
      marks.emplace(*link, Mark::on_walk);
      walk.push_back(link);
      const auto up = parent_of.find(*link);
      if (up == parent_of.end()) break;
      link = &up->second.parent;
    }
    for (const std::string* visited : walk) marks[*visited] = Mark::reaches_root;
  }
}

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& source) {
  // TinyXML and urdfdom recurse once per nested element and misread some malformed text, so a
  // non-recursive scan goes first; TinyXML then for the joint graph and for the line and
  // column of whatever else is wrong (urdfdom drops them).
  check_xml(xml, source);
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error()) {
    std::ostringstream message;
    message << source << ':' << std::max(document.ErrorRow(), 1) << ':'
            << std::max(document.ErrorCol(), 1) << ": malformed XML: " << document.ErrorDesc();
    throw Error(message.str());
  }
  check_joint_tree(document, source);
  std::lock_guard<std::mutex> lock(urdfdom_log_mutex());
  CapturedLog captured;
  console_bridge::useOutputHandler(&captured);
  urdf::ModelInterfaceSharedPtr model;
  std::string failure;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    if (failure.empty()) failure = captured.errors.empty() ? "rejected" : captured.errors;
    throw Error(source + ": not a valid URDF: " + failure);
  }
  return model;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

ChainLink to_chain_link(const urdf::Joint& joint, const std::string& source) {
  const auto fail = [&](const std::string& what) {
    throw Error(source + ": joint '" + joint.name + "': " + what);
  };
  ChainLink link;
  link.link = joint.child_link_name;
  link.joint = joint.name;
  link.X_ParentJoint = to_isometry(joint.parent_to_joint_origin_transform);
  switch (joint.type) {
    case urdf::Joint::FIXED: link.type = JointType::fixed; break;
    case urdf::Joint::REVOLUTE: link.type = JointType::revolute; break;
    case urdf::Joint::CONTINUOUS: link.type = JointType::continuous; break;
    case urdf::Joint::PRISMATIC: link.type = JointType::prismatic; break;
    case urdf::Joint::FLOATING: fail("floating joints cannot be part of a chain"); break;
    case urdf::Joint::PLANAR: fail("planar joints cannot be part of a chain"); break;
    default: fail("unknown joint type"); break;
  }
  if (link.type == JointType::fixed) return link;

  const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
  // stableNorm: the plain norm of (1e200, 1e200, 0) overflows, and the axis would become zero.
  const double norm = axis.allFinite() ? axis.stableNorm() : 0.0;
  if (!(norm > 1e-12) || !std::isfinite(norm)) fail("axis is zero or not finite");
  link.axis = axis / norm;
  if (joint.limits) {
    link.velocity = joint.limits->velocity;
    link.effort = joint.limits->effort;
  }
  if (joint.mimic) link.mimic = joint.mimic->joint_name;
  if (link.type == JointType::continuous) {
    link.lower = -std::numeric_limits<double>::infinity();
    link.upper = std::numeric_limits<double>::infinity();
    return link;
  }
  if (!joint.limits) fail("a revolute or prismatic joint needs <limit lower=... upper=...>");
  link.lower = joint.limits->lower;
  link.upper = joint.limits->upper;
  // The width too: random restarts draw from it, and [-1e308, 1e308] overflows.
  if (!std::isfinite(link.upper - link.lower) || !(link.lower <= link.upper)) {
    std::ostringstream what;
    what << "limits [" << link.lower << ", " << link.upper << "] are not a finite interval";
    fail(what.str());
  }
  return link;
}

}  // namespace

ChainDescription chain_from_urdf_file(const std::string& path, const std::string& base,
                                      const std::string& tip) {
  if (path.find('\0') != std::string::npos) throw Error("URDF path contains a NUL character");
  // Only regular files: a FIFO or a device such as /dev/zero would block or never end.
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(path, error);
  if (error || !std::filesystem::exists(status)) throw Error(path + ": cannot open URDF file");
  if (!std::filesystem::is_regular_file(status)) throw Error(path + ": not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  if (!error && size > XmlLimits{}.max_bytes) {
    throw Error(path + ": " + std::to_string(size) + " bytes, more than the " +
                std::to_string(XmlLimits{}.max_bytes) + " a URDF may have");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": cannot open URDF file");
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw Error(path + ": cannot read URDF file");
  return chain_from_urdf_string(text.str(), base, tip, path);
}

ChainDescription chain_from_urdf_string(const std::string& xml, const std::string& base,
                                        const std::string& tip, const std::string& source) {
  const urdf::ModelInterfaceSharedPtr model = parse_urdf(xml, source);
  const auto require_link = [&](const std::string& name, const char* role) {
    urdf::LinkConstSharedPtr link = model->getLink(name);
    if (!link) {
      throw Error(source + ": no link named '" + name + "' (the " + role +
                  " of the chain) in robot '" + model->getName() + "'");
    }
    return link;
  };
  require_link(base, "base");
  urdf::LinkConstSharedPtr link = require_link(tip, "tip");
  if (base == tip) throw Error(source + ": the chain's base and tip are both '" + base + "'");

  ChainDescription chain;
  chain.source = source;
  chain.robot = model->getName();
  chain.base = base;
  chain.tip = tip;
  // Walk up from the tip; the base must be met before the root.
  while (link->name != base) {
    if (!link->parent_joint) {
      throw Error(source + ": link '" + tip + "' is not below link '" + base +
                  "' (the path up from it reaches the root '" + link->name + "')");
    }
    chain.links.push_back(to_chain_link(*link->parent_joint, source));
    link = link->getParent();
  }
  std::reverse(chain.links.begin(), chain.links.end());
  return chain;
}

KDL::Chain to_kdl_chain(const ChainDescription& chain) {
  KDL::Chain kdl;
  for (const ChainLink& link : chain.links) {
    const Eigen::Matrix3d& R = link.X_ParentJoint.linear();
    const Eigen::Vector3d& p = link.X_ParentJoint.translation();
    const KDL::Frame X_ParentJoint(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1),
                                                 R(1, 2), R(2, 0), R(2, 1), R(2, 2)),
                                   KDL::Vector(p.x(), p.y(), p.z()));
    // KDL expresses a joint in the parent frame: origin at the joint frame's origin and the
    // axis rotated into the parent frame; the segment's tip frame is then the joint frame.
    const Eigen::Vector3d axis_parent = R * link.axis;
    const KDL::Vector axis(axis_parent.x(), axis_parent.y(), axis_parent.z());
    KDL::Joint joint(link.joint, KDL::Joint::Fixed);
    switch (link.type) {
      case JointType::revolute:
      case JointType::continuous:
        joint = KDL::Joint(link.joint, X_ParentJoint.p, axis, KDL::Joint::RotAxis);
        break;
      case JointType::prismatic:
        joint = KDL::Joint(link.joint, X_ParentJoint.p, axis, KDL::Joint::TransAxis);
        break;
      case JointType::fixed: break;
    }
    kdl.addSegment(KDL::Segment(link.link, joint, X_ParentJoint));
  }
  return kdl;
}

}  // namespace cogbaxter::kinematics
