#include "spatial/arm_bodies.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "spatial/pose.h"

namespace cogbaxter::spatial {

ArmBodies::ArmBodies(std::shared_ptr<const kinematics::Chain> chain, std::vector<LinkBody> bodies,
                     std::string gripper, const Eigen::Matrix4d& X_WorldBase)
    : chain_(std::move(chain)),
      bodies_(std::move(bodies)),
      gripper_(std::move(gripper)),
      X_WorldBase_(checked_pose(X_WorldBase, "ArmBodies: X_WorldBase")) {
  if (!chain_) throw std::invalid_argument("ArmBodies: chain is null");
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const LinkBody& b = bodies_[i];
    if (b.body.empty()) {
      throw std::invalid_argument("ArmBodies: bodies[" + std::to_string(i) + "] has an empty id");
    }
    if (std::find(ids_.begin(), ids_.end(), b.body) != ids_.end()) {
      throw std::invalid_argument("ArmBodies: body '" + b.body + "' is listed twice");
    }
    const std::string name = "ArmBodies: bodies[" + std::to_string(i) + "].X_LinkBody";
    checked_pose(b.X_LinkBody.matrix(), name.c_str());
    links_.push_back(chain_->link_index(b.link));
    ids_.push_back(b.body);
  }
  X_BaseLink_.resize(16 * chain_->link_names().size());
  X_WorldBody_.resize(static_cast<Eigen::Index>(bodies_.size()), 16);
}

const Eigen::Matrix<double, Eigen::Dynamic, 16, Eigen::RowMajor>& ArmBodies::body_poses(
    const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != chain_->num_joints()) {
    throw std::invalid_argument("ArmBodies: q has " + std::to_string(q.size()) +
                                " joint angles, the chain " + std::to_string(chain_->num_joints()));
  }
  if (!q.allFinite()) throw std::invalid_argument("ArmBodies: q is not finite");
  chain_->link_poses(q, X_BaseLink_.data());
  using RowPose = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const Eigen::Map<const RowPose> X_BaseLink(&X_BaseLink_[16 * links_[i]]);
    Eigen::Map<RowPose>(X_WorldBody_.row(static_cast<Eigen::Index>(i)).data()) =
        X_WorldBase_.matrix() * X_BaseLink * bodies_[i].X_LinkBody.matrix();
  }
  return X_WorldBody_;
}

void ArmBodies::pose(Scene& scene, const Eigen::Ref<const Eigen::VectorXd>& q, bool teleport) {
  const auto& X_WorldBody = body_poses(q);
  if (!gripper_.empty()) scene.gripper(gripper_);  // throws before anything moves
  scene.set_robot_body_poses(ids_, X_WorldBody, teleport);
  if (!gripper_.empty()) {
    const Eigen::Isometry3d X_WorldGripper = X_WorldBase_ * chain_->forward_kinematics(q);
    scene.set_gripper_pose(gripper_, X_WorldGripper.matrix(), teleport);
  }
}

}  // namespace cogbaxter::spatial
