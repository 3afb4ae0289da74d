#pragma once
// Posing an arm's robot bodies from its joint angles. The scene itself knows no kinematics:
// an ArmBodies computes every link's pose with a kinematics::Chain and hands the scene the
// bodies' target poses (and the gripper's tip pose), as the simulated world does each cycle.

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "kinematics/chain.h"
#include "spatial/scene.h"

namespace cogbaxter::spatial {

/// A robot body riding on one link of a chain: its pose is X_WorldBase X_BaseLink(q) X_LinkBody.
struct LinkBody {
  std::string body;  ///< the robot body's id in the scene
  std::string link;  ///< the link of the chain it rides on
  Eigen::Isometry3d X_LinkBody = Eigen::Isometry3d::Identity();
};

/// The robot bodies of one arm and, optionally, its gripper, posed together from joint angles.
/// The chain is shared and immutable; the ArmBodies keeps the link poses it computes as its
/// own workspace, so each thread needs its own ArmBodies.
class ArmBodies {
 public:
  /// `gripper` names the scene's gripper whose tip frame is the chain's tip ("" for none);
  /// `X_WorldBase` places the chain's base frame in the scene.
  /// @throws cogbaxter::Error if a link is not on the chain.
  /// @throws std::invalid_argument if `chain` is null, a body id is empty or repeated, or a
  ///   pose is not rigid.
  ArmBodies(std::shared_ptr<const kinematics::Chain> chain, std::vector<LinkBody> bodies,
            std::string gripper = "",
            const Eigen::Matrix4d& X_WorldBase = Eigen::Matrix4d::Identity());

  const kinematics::Chain& chain() const { return *chain_; }
  const std::vector<LinkBody>& bodies() const { return bodies_; }
  const std::string& gripper() const { return gripper_; }

  /// Every body's pose in the scene at configuration `q`, one row-major 4x4 per row.
  /// @throws std::invalid_argument if `q` has the wrong size or is not finite.
  const Eigen::Matrix<double, Eigen::Dynamic, 16, Eigen::RowMajor>& body_poses(
      const Eigen::Ref<const Eigen::VectorXd>& q);

  /// Sets the poses the bodies and the gripper reach at the end of the scene's next step()
  /// call (or at once, with `teleport`) from the joint angles `q`.
  /// @throws std::invalid_argument if `q` has the wrong size or is not finite.
  /// @throws cogbaxter::Error if the scene lacks one of the bodies or the gripper (then
  ///   nothing is changed).
  void pose(Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& q, bool teleport = false);

 private:
  std::shared_ptr<const kinematics::Chain> chain_;
  std::vector<LinkBody> bodies_;
  std::vector<std::string> ids_;
  std::vector<int> links_;  // per body, its link's row in Chain::link_poses
  std::string gripper_;
  Eigen::Isometry3d X_WorldBase_;
  std::vector<double> X_BaseLink_;  // workspace: (links, 4, 4) row-major
  Eigen::Matrix<double, Eigen::Dynamic, 16, Eigen::RowMajor> X_WorldBody_;  // workspace
};

}  // namespace cogbaxter::spatial
