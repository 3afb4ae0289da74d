#pragma once
// URDF -> serial chain, on urdfdom alone (kdl_parser would pull in ROS). A chain is the path of
// links from a base link down to a tip link of the URDF tree, each with the joint that carries
// it; it converts to a KDL::Chain for KDL's solvers.

#include <Eigen/Geometry>
#include <kdl/chain.hpp>

#include <string>
#include <vector>

namespace cogbaxter::kinematics {

/// How a link moves relative to its parent. URDF's floating and planar joints are refused.
enum class JointType { fixed, revolute, continuous, prismatic };

/// One link on the path from the base to the tip, with the joint that attaches it to the
/// previous link of the path.
struct ChainLink {
  std::string link;   ///< the child link's name
  std::string joint;  ///< the joint's name
  JointType type = JointType::fixed;
  /// Pose of the joint frame (= the child link frame at q = 0) in the parent link frame.
  Eigen::Isometry3d X_ParentJoint = Eigen::Isometry3d::Identity();
  /// Unit joint axis in the joint frame (meaningless for fixed joints).
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  /// Position limits (rad or m); -inf/+inf for continuous joints.
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;  ///< velocity limit (rad/s or m/s); 0 when the URDF gives none
  double effort = 0.0;    ///< effort limit (N m or N); 0 when the URDF gives none
  std::string mimic;      ///< joint this one mimics in the URDF ('' if none); not enforced here
};

/// The links from `base` (excluded) to `tip` (included), in order.
struct ChainDescription {
  std::string source;  ///< where the URDF came from (a path, or "<string>")
  std::string robot;   ///< the URDF's robot name
  std::string base;
  std::string tip;
  std::vector<ChainLink> links;
};

/// Reads a URDF file and extracts the chain from `base` to `tip`.
/// @throws cogbaxter::Error if the file cannot be read, and as chain_from_urdf_string.
ChainDescription chain_from_urdf_file(const std::string& path, const std::string& base,
                                      const std::string& tip);

/// Parses URDF text and extracts the chain from `base` to `tip`; `source` names the text in
/// error messages.
/// @throws cogbaxter::Error naming `source`: malformed XML (with line and column), a URDF
///   urdfdom rejects (with its message), an unknown base or tip link, a tip that is not below
///   the base, a floating or planar joint on the path, or a movable joint whose limits are
///   missing, not finite or inverted, or whose axis is zero.
ChainDescription chain_from_urdf_string(const std::string& xml, const std::string& base,
                                        const std::string& tip,
                                        const std::string& source = "<string>");

/// Converts a chain to KDL: one KDL::Segment per link, named after the link, whose KDL::Joint
/// carries the URDF joint's name, origin and axis (fixed joints become KDL::Joint::Fixed).
KDL::Chain to_kdl_chain(const ChainDescription& chain);

}  // namespace cogbaxter::kinematics
