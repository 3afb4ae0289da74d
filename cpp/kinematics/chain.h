#pragma once
// The kinematic model of one serial chain (base link -> tip link of a URDF): joint names and
// limits, forward kinematics of the tip and of every link on the path, and the Jacobian.
//
// A Chain is immutable once built, so any number of threads may share one; the IK solver's
// mutable state lives apart, in an IkSolver (ik.h). The kinematics are evaluated by a compact
// form of the chain compiled at construction (fixed joints folded into the next movable one,
// every joint axis turned to z), several times faster than KDL's recursive solvers; to_kdl() gives
// the same chain for KDL's solvers, which the tests use as the reference.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <kdl/chain.hpp>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "kinematics/urdf_chain.h"

namespace cogbaxter::kinematics {

/// 6 x n geometric Jacobian: rows 0-2 linear, rows 3-5 angular velocity of the tip frame,
/// both in the base frame, reference point at the tip origin (KDL's convention).
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

class Chain {
 public:
  /// Builds the chain `base` -> `tip` of a URDF file.
  /// @throws cogbaxter::Error as chain_from_urdf_file (unreadable file, malformed URDF,
  ///   unknown link, tip not below base, unsupported joint, bad limits), or if the reach
  ///   overflows.
  static std::shared_ptr<const Chain> from_urdf_file(const std::string& path,
                                                     const std::string& base,
                                                     const std::string& tip);
  /// Builds the chain `base` -> `tip` of URDF text; `source` names it in error messages.
  /// @throws cogbaxter::Error as chain_from_urdf_string.
  static std::shared_ptr<const Chain> from_urdf_string(const std::string& xml,
                                                       const std::string& base,
                                                       const std::string& tip,
                                                       const std::string& source = "<string>");

  /// @throws std::invalid_argument if the description has no links.
  /// @throws cogbaxter::Error if the links are so long that the reach overflows.
  explicit Chain(ChainDescription description);

  const ChainDescription& description() const { return description_; }
  const std::string& base() const { return description_.base; }
  const std::string& tip() const { return description_.tip; }
  /// Number of movable joints, the length of every configuration vector q.
  int num_joints() const { return static_cast<int>(joint_names_.size()); }
  /// Names of the movable joints, in chain order (the order of q).
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  /// Every link on the path from the base (excluded) to the tip (last), the rows of link_poses.
  const std::vector<std::string>& link_names() const { return link_names_; }
  /// Index of `link` in link_names().
  /// @throws cogbaxter::Error if the link is not on this chain.
  int link_index(const std::string& link) const;
  const Eigen::VectorXd& lower() const { return lower_; }  ///< position limits (-inf if none)
  const Eigen::VectorXd& upper() const { return upper_; }  ///< position limits (+inf if none)
  const Eigen::VectorXd& velocity_limits() const { return velocity_; }
  const Eigen::VectorXd& effort_limits() const { return effort_; }
  /// True for revolute and continuous joints, whose positions are angles (2 pi periodic).
  const std::vector<bool>& is_angle() const { return is_angle_; }
  /// Mid-range configuration (0 for unlimited joints): TRAC-IK's "nominal" seed.
  Eigen::VectorXd mid_configuration() const;
  /// Upper bound on the distance from the first movable joint's origin (fixed in the base) to
  /// the tip over all configurations: a target farther away is certainly unreachable.
  double reach() const { return reach_; }
  /// Position of the first movable joint's origin in the base frame.
  const Eigen::Vector3d& p_BaseFirstJoint() const { return p_BaseFirstJoint_; }
  /// The same chain as a KDL::Chain (built once, for KDL's solvers).
  const KDL::Chain& to_kdl() const { return kdl_; }

  // Kinematics. q has num_joints() entries; any finite value is accepted (limits are not
  // enforced here). None of these allocates.

  /// X_BaseTip, the pose of the tip frame in the base frame.
  Eigen::Isometry3d forward_kinematics(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Forward kinematics of `count` configurations: `q` is row-major (count, num_joints),
  /// `X_BaseTip` row-major (count, 4, 4) homogeneous matrices.
  void forward_kinematics_batch(const double* q, std::size_t count, double* X_BaseTip) const;
  /// Pose of every link of link_names() in the base frame: `X_BaseLink` row-major
  /// (link_names().size(), 4, 4).
  void link_poses(const Eigen::Ref<const Eigen::VectorXd>& q, double* X_BaseLink) const;
  /// X_BaseTip and the Jacobian at q in one pass (the IK solver's inner step).
  /// @param J the Jacobian; sized 6 x num_joints() (allocation-free when it already is).
  Eigen::Isometry3d pose_and_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q,
                                      Jacobian& J) const;

 private:
  // A movable joint of the compiled chain. The frames between joints are turned so that
  // every joint axis is z: the fixed transform from the previous joint's turned frame to this
  // one's (the fixed links in between folded in), then a rotation about z or a translation
  // along it. That makes one joint cost a 3x3 product and a turn of two columns.
  struct JointStep {
    Eigen::Matrix3d R_pre;
    Eigen::Vector3d p_pre;
    bool revolute = false;
  };
  // One link of link_poses(), in the URDF's own frames: the joint origin in the parent link
  // frame, then the joint's motion about or along `axis`; for a revolute joint
  // R_pre * Rot(axis, q) = K0 + cos(q) Kc + sin(q) Ks.
  struct LinkStep {
    Eigen::Matrix3d R_pre;
    Eigen::Vector3d p_pre;
    Eigen::Vector3d axis_pre;  // R_pre * axis
    Eigen::Matrix3d K0, Kc, Ks;
    int joint = -1;  // index in q, or -1 for a fixed joint
    bool revolute = false;
  };
  static LinkStep make_link_step(const ChainLink& link, int joint);
  // Runs the joint steps: the tip pose (R, p); with `J`, also the Jacobian.
  void run(const double* q, Eigen::Matrix3d& R, Eigen::Vector3d& p, Jacobian* J) const;

  ChainDescription description_;
  KDL::Chain kdl_;
  std::vector<std::string> joint_names_, link_names_;
  std::vector<bool> is_angle_;
  Eigen::VectorXd lower_, upper_, velocity_, effort_;
  std::vector<JointStep> joint_steps_;                            // one per movable joint
  Eigen::Matrix3d R_LastJointTip_ = Eigen::Matrix3d::Identity();  // from the last turned frame
  Eigen::Vector3d p_LastJointTip_ = Eigen::Vector3d::Zero();
  std::vector<LinkStep> link_steps_;  // one per link
  double reach_ = 0.0;
  Eigen::Vector3d p_BaseFirstJoint_ = Eigen::Vector3d::Zero();
};

}  // namespace cogbaxter::kinematics
