// Posing Baxter's left arm bodies and gripper from joint angles through the kinematics chain.

#include <gtest/gtest.h>

#include "common/error.h"
#include "kinematics/chain.h"
#include "scene_fixture.h"
#include "spatial/arm_bodies.h"

namespace cogbaxter::spatial {
namespace {

using testing::at;
using testing::kBlock;
using testing::position;
using testing::substeps;

std::shared_ptr<const kinematics::Chain> left_arm() {
  return kinematics::Chain::from_urdf_file(COGBAXTER_SOURCE_DIR "/urdf/baxter.urdf", "base",
                                           "left_gripper");
}

// The URDF's collision cylinders of three links (radius 0.06).
std::vector<LinkBody> link_bodies() {
  Eigen::Isometry3d X_ForearmBody = Eigen::Isometry3d::Identity();
  X_ForearmBody.translation() = Eigen::Vector3d(0, 0, 0.12041);
  return {{"left_upper_forearm", "left_upper_forearm", X_ForearmBody},
          {"left_lower_forearm", "left_lower_forearm", Eigen::Isometry3d::Identity()},
          {"left_wrist", "left_wrist", Eigen::Isometry3d::Identity()}};
}

void add_link_bodies(Scene& scene) {
  const double lengths[3] = {0.272, 0.1, 0.165};
  for (int i = 0; i < 3; ++i) {
    RobotBodySpec spec;
    spec.shape = Shape::kCylinder;
    spec.size = Eigen::Vector3d(0.12, 0.12, lengths[i]);
    scene.add_robot_body(link_bodies()[static_cast<std::size_t>(i)].body, at(0, 0, 5), spec);
  }
}

Eigen::VectorXd configuration(double s0) {
  Eigen::VectorXd q(7);
  q << s0, -0.3, 0.0, 1.4, 0.0, 0.5, 0.0;
  return q;
}

TEST(ArmBodies, BodiesAndGripperFollowTheChain) {
  const auto chain = left_arm();
  Scene scene;
  add_link_bodies(scene);
  scene.add_gripper("left", at(0, 0, 5));
  ArmBodies arm(chain, link_bodies(), "left");
  const Eigen::VectorXd q = configuration(0.2);
  arm.pose(scene, q, /*teleport=*/true);
  std::vector<double> X_BaseLink(16 * chain->link_names().size());
  chain->link_poses(q, X_BaseLink.data());
  const int wrist = chain->link_index("left_wrist");
  const Eigen::Matrix4d X_expected =
      Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(&X_BaseLink[16 * wrist]);
  EXPECT_LT((scene.pose("left_wrist") - X_expected).cwiseAbs().maxCoeff(), 1e-6);
  // The forearm body sits 0.12 m along its link's z.
  const Eigen::Matrix4d X_forearm = scene.pose("left_upper_forearm");
  const Eigen::Matrix4d X_link = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(
      &X_BaseLink[16 * chain->link_index("left_upper_forearm")]);
  EXPECT_LT((X_forearm.topRightCorner<3, 1>() - X_link.topRightCorner<3, 1>() -
             0.12041 * X_link.block<3, 1>(0, 2))
                .norm(),
            1e-6);
  EXPECT_LT((scene.gripper("left").X_WorldGripper - chain->forward_kinematics(q).matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-6);
  // Without teleport the bodies get there over the next step.
  const Eigen::VectorXd q2 = configuration(0.4);
  arm.pose(scene, q2);
  EXPECT_LT((scene.pose("left_wrist") - X_expected).cwiseAbs().maxCoeff(), 1e-6);
  scene.step(12);
  EXPECT_LT((scene.pose("left_wrist").topRightCorner<3, 1>() -
             Eigen::Vector3d(
                 arm.body_poses(q2).row(2).reshaped<Eigen::RowMajor>(4, 4).topRightCorner<3, 1>()))
                .norm(),
            1e-6);
}

TEST(ArmBodies, SwingingForearmKnocksABlockOffTheTable) {
  const auto chain = left_arm();
  Scene scene;
  add_link_bodies(scene);
  ArmBodies arm(chain, link_bodies());
  // Put a block where the wrist will be, on a table just below it.
  const Eigen::VectorXd q_end = configuration(0.0);
  const Eigen::Vector3d p_wrist =
      arm.body_poses(q_end).row(2).reshaped<Eigen::RowMajor>(4, 4).topRightCorner<3, 1>();
  TableSpec table;
  table.size = Eigen::Vector3d(1.0, 1.0, 0.05);
  scene.add_table("table", at(p_wrist.x(), p_wrist.y(), p_wrist.z() - kBlock / 2 - 0.025), table);
  scene.add_block("A", at(p_wrist.x(), p_wrist.y(), p_wrist.z()));
  // Swing in from 0.6 rad away at 0.6 rad/s, one pose per 1/20 s as the world does.
  arm.pose(scene, configuration(0.6), /*teleport=*/true);
  scene.step(substeps(scene, 0.5));
  const Eigen::Vector3d p_before = position(scene, "A");
  for (int cycle = 1; cycle <= 20; ++cycle) {
    arm.pose(scene, configuration(0.6 * (1 - cycle / 20.0)));
    scene.step(12);
  }
  EXPECT_GT((position(scene, "A") - p_before).norm(), 0.05);
}

TEST(ArmBodies, ErrorsLeaveTheSceneAsItWas) {
  const auto chain = left_arm();
  EXPECT_THROW(ArmBodies(chain, {{"x", "right_wrist", Eigen::Isometry3d::Identity()}}), Error);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  EXPECT_THROW(ArmBodies(chain, {{"x", "left_wrist", I}, {"x", "left_hand", I}}),
               std::invalid_argument);
  EXPECT_THROW(ArmBodies(nullptr, {}), std::invalid_argument);
  Scene scene;
  add_link_bodies(scene);
  ArmBodies arm(chain, link_bodies(), "left");
  EXPECT_THROW(arm.pose(scene, Eigen::VectorXd::Zero(6)), std::invalid_argument);
  Eigen::VectorXd nan_q = configuration(0);
  nan_q(3) = NAN;
  EXPECT_THROW(arm.pose(scene, nan_q), std::invalid_argument);
  // No gripper "left" in this scene: nothing moves.
  EXPECT_THROW(arm.pose(scene, configuration(0), true), Error);
  EXPECT_NEAR(scene.pose("left_wrist")(2, 3), 5, 1e-9);
  ArmBodies missing(chain, {{"left_hand", "left_hand", I}});
  EXPECT_THROW(missing.pose(scene, configuration(0), true), Error);
}

}  // namespace
}  // namespace cogbaxter::spatial
