// The scene's bodies, stepping and stacking: towers standing, blocks landing and settling,
// sleeping that never freezes a falling block, run-time changes and the errors they raise.

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "common/error.h"
#include "scene_fixture.h"
#include "spatial/pose.h"

namespace cogbaxter::spatial {
namespace {

using testing::add_table;
using testing::add_tower;
using testing::at;
using testing::kBlock;
using testing::position;
using testing::rows;
using testing::substeps;

std::string tower_letters(int n) { return std::string("ABCDEFGHIJKLMNOPQRSTUVWXYZ").substr(0, n); }

// The largest distance any block of `letters` moved from where the tower put it.
double tower_drift(const Scene& scene, const std::string& letters, double x, double y) {
  double drift = 0;
  for (std::size_t i = 0; i < letters.size(); ++i) {
    const Eigen::Vector3d start(x, y, kBlock / 2 + kBlock * i);
    drift = std::max(drift, (position(scene, std::string(1, letters[i])) - start).norm());
  }
  return drift;
}

TEST(Scene, SixBlockTowerStandsSixtySecondsWithinOneCentimetre) {
  for (const double mass : {0.1, 0.5}) {
    Scene scene;
    add_table(scene);
    add_tower(scene, tower_letters(6), 0.1, -0.1, mass);
    double drift = 0;
    for (int second = 0; second < 60; ++second) {
      scene.step(substeps(scene, 1.0));
      drift = std::max(drift, tower_drift(scene, tower_letters(6), 0.1, -0.1));
    }
    EXPECT_LT(drift, 0.01) << "mass " << mass;
    // Settled, the whole tower sleeps.
    for (const auto& id : scene.block_ids()) EXPECT_FALSE(scene.is_awake(id)) << id;
    EXPECT_NEAR(scene.time(), 60.0, 1e-9);
  }
}

TEST(Scene, SixBlockTowerStandsAwakeWithoutSleeping) {
  SceneConfig config;
  config.sleeping = false;
  Scene scene(config);
  add_table(scene);
  add_tower(scene, tower_letters(6), 0, 0);
  double drift = 0;
  for (int second = 0; second < 60; ++second) {
    scene.step(substeps(scene, 1.0));
    drift = std::max(drift, tower_drift(scene, tower_letters(6), 0, 0));
  }
  EXPECT_LT(drift, 0.01);
  EXPECT_TRUE(scene.is_awake("F"));
}

TEST(Scene, TowerReportsWhatRestsOnWhat) {
  Scene scene;
  add_table(scene);
  add_tower(scene, "ABC", 0, 0);
  scene.add_block("D", at(0.3, 0.2, kBlock / 2));
  scene.step(substeps(scene, 1.0));
  const auto supports = scene.supports();
  ASSERT_EQ(supports.size(), 4u);
  std::map<std::string, std::string> on;
  for (const auto& s : supports) {
    on[s.upper] = s.lower;
    EXPECT_GT(s.normal.z(), 0.95) << s.upper;
  }
  EXPECT_EQ(on["A"], "table");
  EXPECT_EQ(on["B"], "A");
  EXPECT_EQ(on["C"], "B");
  EXPECT_EQ(on["D"], "table");
  // The table carries the weight of the three blocks above it (0.1 kg each).
  for (const auto& s : supports) {
    if (s.upper == "A") {
      EXPECT_NEAR(s.force, 3 * 0.1 * 9.81, 0.3);
    }
  }
  // Still true once the tower sleeps.
  scene.step(substeps(scene, 4.0));
  ASSERT_FALSE(scene.is_awake("C"));
  EXPECT_EQ(scene.supports().size(), 4u);
  const auto touching_b = scene.touching("B");
  EXPECT_EQ(touching_b, (std::vector<std::string>{"A", "C"}));
}

TEST(Scene, DroppedBlockLandsAndSettlesUpright) {
  Scene scene;
  add_table(scene);
  Eigen::Matrix4d X = at(0.2, 0.1, 0.3, 0.4);
  scene.add_block("A", X);
  scene.step(substeps(scene, 4.0));
  const Eigen::Matrix4d X_after = scene.pose("A");
  EXPECT_NEAR(X_after(2, 3), kBlock / 2, 1e-3);
  EXPECT_NEAR(X_after(0, 3), 0.2, 0.01);
  EXPECT_NEAR(X_after(1, 3), 0.1, 0.01);
  EXPECT_GT(X_after(2, 2), 0.999);  // still upright
  EXPECT_FALSE(scene.is_awake("A"));
}

TEST(Scene, TiltedDropTumblesToRestOnAFace) {
  Scene scene;
  add_table(scene);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0, 0, 0.2);
  scene.add_block("A", X.matrix());
  scene.step(substeps(scene, 5.0));
  const Eigen::Matrix4d X_after = scene.pose("A");
  EXPECT_NEAR(X_after(2, 3), kBlock / 2, 1.5e-3);
  // Some face points up: one column of the rotation is vertical.
  const double most_vertical = X_after.topLeftCorner<3, 3>().row(2).cwiseAbs().maxCoeff();
  EXPECT_GT(most_vertical, 0.999);
}

TEST(Scene, OverhangingBlockFallsEvenWithSleeping) {
  // Sleeping must not freeze a block whose centre of mass is beyond its support.
  Scene scene;
  add_table(scene);
  scene.add_block("A", at(0, 0, kBlock / 2));
  scene.add_block("B", at(0.033, 0, kBlock * 1.5));
  scene.step(substeps(scene, 3.0));
  EXPECT_LT(position(scene, "B").z(), kBlock);
  // A block overhanging by less than half rests where it was put.
  Scene stable;
  add_table(stable);
  stable.add_block("A", at(0, 0, kBlock / 2));
  stable.add_block("B", at(0.015, 0, kBlock * 1.5));
  stable.step(substeps(stable, 3.0));
  EXPECT_NEAR(position(stable, "B").x(), 0.015, 2e-3);
  EXPECT_NEAR(position(stable, "B").z(), kBlock * 1.5, 1e-3);
}

TEST(Scene, OverlappingBlocksArePushedApartGently) {
  // The mind's eye adds blocks where noisy sightings put them, overlaps included.
  Scene scene;
  add_table(scene);
  scene.add_block("A", at(0, 0, kBlock / 2));
  scene.add_block("B", at(0.04, 0, kBlock / 2));  // 1 cm into A
  scene.add_block("C", at(0, 0, 0.06));           // 1.5 cm into A, from above
  scene.step(substeps(scene, 2.0));
  EXPECT_NEAR(position(scene, "A").z(), kBlock / 2, 1e-3);
  EXPECT_NEAR(position(scene, "B").z(), kBlock / 2, 1e-3);
  EXPECT_NEAR(position(scene, "C").z(), kBlock * 1.5, 1e-3);
  EXPECT_LT((position(scene, "B") - Eigen::Vector3d(0.04, 0, kBlock / 2)).norm(), 0.04);
  EXPECT_LT((position(scene, "C").head<2>()).norm(), 0.02);
}

TEST(Scene, BlockFallingOffTheTableStopsAtTheFallLimit) {
  Scene scene;
  add_table(scene);
  scene.add_block("A", at(0.7, 0, 0.2));  // beyond the table's edge at x = 0.6
  scene.step(substeps(scene, 2.0));
  EXPECT_FALSE(scene.is_awake("A"));
  const double z = position(scene, "A").z();
  EXPECT_LT(z, scene.config().fall_limit);
  EXPECT_GT(z, scene.config().fall_limit - 0.1);  // stopped within a substep of the limit
  scene.step(substeps(scene, 2.0));
  EXPECT_DOUBLE_EQ(position(scene, "A").z(), z);
  // Put back on the table it is a block like any other.
  scene.move_block("A", at(0, 0, 0.1));
  EXPECT_TRUE(scene.is_awake("A"));
  scene.step(substeps(scene, 1.0));
  EXPECT_NEAR(position(scene, "A").z(), kBlock / 2, 1e-3);
}

TEST(Scene, RemovingTheBottomOfASleepingTowerWakesItAndItFalls) {
  Scene scene;
  add_table(scene);
  add_tower(scene, "ABC", 0, 0);
  scene.step(substeps(scene, 4.0));
  ASSERT_FALSE(scene.is_awake("C"));
  scene.remove("A");
  EXPECT_FALSE(scene.has("A"));
  EXPECT_TRUE(scene.is_awake("B"));
  scene.step(substeps(scene, 2.0));
  EXPECT_NEAR(position(scene, "B").z(), kBlock / 2, 1e-3);
  EXPECT_NEAR(position(scene, "C").z(), kBlock * 1.5, 1e-3);
  EXPECT_THROW(scene.pose("A"), Error);
}

TEST(Scene, MovedBlockIsWhereItWasPutAndWakesItsOldSupport) {
  Scene scene;
  add_table(scene);
  add_tower(scene, "AB", 0, 0);
  scene.add_block("C", at(0.3, 0, kBlock / 2));
  scene.step(substeps(scene, 4.0));
  // A human puts C on top of the tower, then takes B away from under it.
  scene.move_block("C", at(0, 0, kBlock * 2.5));
  EXPECT_NEAR(position(scene, "C").z(), kBlock * 2.5, 1e-6);
  EXPECT_TRUE(scene.is_awake("C"));
  scene.step(substeps(scene, 3.0));
  EXPECT_NEAR(position(scene, "C").z(), kBlock * 2.5, 1e-3);
  scene.move_block("B", at(-0.3, 0, kBlock / 2));
  scene.step(substeps(scene, 2.0));
  EXPECT_NEAR(position(scene, "C").z(), kBlock * 1.5, 1e-3);
}

TEST(Scene, KinematicBodySweepsABlockAtItsOwnSpeed) {
  Scene scene;
  add_table(scene);
  scene.add_block("A", at(0, 0, kBlock / 2));
  RobotBodySpec link;
  link.size = Eigen::Vector3d(0.04, 0.2, 0.04);
  scene.add_robot_body("link", at(-0.1, 0, 0.03), link);
  scene.step(substeps(scene, 0.5));
  // 0.2 m in 1 s: the link pushes the block along the table.
  scene.set_robot_body_poses({"link"}, rows({at(0.1, 0, 0.03)}));
  EXPECT_NEAR(scene.pose("link")(0, 3), -0.1, 1e-6);  // moves during the next step only
  scene.step(substeps(scene, 1.0));
  EXPECT_NEAR(scene.pose("link")(0, 3), 0.1, 1e-6);
  EXPECT_GT(position(scene, "A").x(), 0.1 + 0.02 + kBlock / 2 - 0.005);
}

TEST(Scene, HandThatIsNotSolidPassesThroughBlocksButHidesThem) {
  Scene scene;
  add_table(scene);
  scene.add_block("A", at(0, 0, kBlock / 2));
  RobotBodySpec hand;
  hand.kind = BodyKind::kHand;
  hand.solid = false;
  hand.size = Eigen::Vector3d(0.08, 0.1, 0.02);
  scene.add_robot_body("hand", at(-0.2, 0, 0.03), hand);
  scene.set_robot_body_poses({"hand"}, rows({at(0.2, 0, 0.03)}));
  scene.step(substeps(scene, 1.0));
  EXPECT_NEAR(position(scene, "A").x(), 0, 1e-4);
  // Over the block it occludes it from above.
  scene.set_robot_body_poses({"hand"}, rows({at(0, 0, 0.2)}), /*teleport=*/true);
  const RayHit hit = scene.ray_cast(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1));
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.id, "hand");
}

TEST(Scene, CylinderLinkCollides) {
  Scene scene;
  add_table(scene);
  scene.add_block("A", at(0, 0, 0.3));
  RobotBodySpec link;
  link.shape = Shape::kCylinder;
  link.size = Eigen::Vector3d(0.12, 0.12, 0.3);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0, 0, 0.15);
  scene.add_robot_body("upper_arm", X.matrix(), link);
  scene.step(substeps(scene, 2.0));
  // The block lands on the horizontal cylinder's top (z = 0.21) or rolls off it: not on it
  // would mean the cylinder does not collide.
  const auto touching = scene.touching("A");
  const double z = position(scene, "A").z();
  EXPECT_TRUE(
      (std::find(touching.begin(), touching.end(), "upper_arm") != touching.end() && z > 0.2) ||
      z < 0.03)
      << "z = " << z;
}

TEST(Scene, StepsAreDeterministic) {
  const auto run = [] {
    Scene scene;
    add_table(scene);
    add_tower(scene, "ABCD", 0, 0);
    scene.add_block("E", at(0.01, 0.005, 0.4, 0.3));
    scene.step(substeps(scene, 3.0));
    return scene.snapshot().pose;
  };
  EXPECT_EQ(run(), run());
}

TEST(Scene, ErrorsNameTheBodyAndWhatIsWrong) {
  Scene scene;
  add_table(scene);
  scene.add_block("A", at(0, 0, kBlock / 2));
  try {
    scene.pose("Q");
    FAIL() << "Q does not exist";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("'Q'"), std::string::npos) << message;
    EXPECT_NE(message.find("table, A"), std::string::npos) << message;
  }
  EXPECT_THROW(scene.add_block("A", at(0, 0, 0.2)), Error);
  EXPECT_THROW(scene.add_table("A", at(0, 0, 0.2)), Error);
  EXPECT_THROW(scene.move_block("table", at(0, 0, 0.2)), Error);
  EXPECT_THROW(scene.is_awake("table"), Error);
  EXPECT_THROW(scene.remove("nothing"), Error);
  EXPECT_THROW(scene.touching("nothing"), Error);
  EXPECT_THROW(scene.ray_cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), {"nothing"}),
               Error);
  EXPECT_THROW(scene.add_block("", at(0, 0, 0.2)), std::invalid_argument);
  EXPECT_THROW(scene.step(-1), std::invalid_argument);
  BlockSpec heavy;
  heavy.mass = -1;
  EXPECT_THROW(scene.add_block("B", at(0, 0, 0.2), heavy), std::invalid_argument);
  BlockSpec bad_glyph;
  bad_glyph.glyphs = Glyphs{65, 65, 65, 65, 65, 0xD800};
  EXPECT_THROW(scene.add_block("B", at(0, 0, 0.2), bad_glyph), std::invalid_argument);
  Eigen::Matrix4d sheared = at(0, 0, 0.2);
  sheared(0, 1) = 0.3;
  EXPECT_THROW(scene.add_block("B", sheared), std::invalid_argument);
  Eigen::Matrix4d mirrored = at(0, 0, 0.2);
  mirrored(2, 2) = -1;
  EXPECT_THROW(scene.add_block("B", mirrored), std::invalid_argument);
  Eigen::Matrix4d projective = at(0, 0, 0.2);
  projective(3, 0) = 0.1;
  EXPECT_THROW(scene.add_block("B", projective), std::invalid_argument);
  EXPECT_FALSE(scene.has("B"));  // nothing half-added
  RobotBodySpec cylinder;
  cylinder.shape = Shape::kCylinder;
  cylinder.size = Eigen::Vector3d(0.1, 0.2, 0.3);
  EXPECT_THROW(scene.add_robot_body("link", at(0, 0, 1), cylinder), std::invalid_argument);
  SceneConfig config;
  config.substep_rate = 0;
  EXPECT_THROW(Scene{config}, std::invalid_argument);
}

TEST(Scene, SetRobotBodyPosesChecksEverythingFirst) {
  Scene scene;
  scene.add_robot_body("a", at(0, 0, 1));
  scene.add_robot_body("b", at(0, 0, 2));
  auto poses = rows({at(1, 0, 1), at(1, 0, 1)});
  poses(1, 0) = 2;  // not a rotation
  EXPECT_THROW(scene.set_robot_body_poses({"a", "b"}, poses, true), std::invalid_argument);
  EXPECT_NEAR(scene.pose("a")(0, 3), 0, 1e-9);  // unchanged
  EXPECT_THROW(scene.set_robot_body_poses({"a"}, poses, true),
               std::invalid_argument);  // 1 id, 2 poses
  EXPECT_THROW(scene.set_robot_body_poses({"a", "zz"}, poses, true), Error);
  poses.row(1) = poses.row(0);
  scene.set_robot_body_poses({"a", "b"}, poses, true);
  EXPECT_NEAR(scene.pose("b")(0, 3), 1, 1e-6);
}

TEST(Pose, InterpolationRunsAtConstantRate) {
  const Eigen::Isometry3d X0(at(0, 0, 0));
  const Eigen::Isometry3d X1(at(1, 2, 3, 1.0));
  const Eigen::Isometry3d X_half = interpolate(X0, X1, 0.5);
  EXPECT_TRUE(X_half.translation().isApprox(Eigen::Vector3d(0.5, 1, 1.5)));
  EXPECT_NEAR(Eigen::AngleAxisd(X_half.linear()).angle(), 0.5, 1e-12);
  EXPECT_TRUE(interpolate(X0, X1, 1.0).isApprox(X1));
}

TEST(Pose, BulletRoundTripIsRigid) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.5, -0.2, 0.1);
  const Eigen::Isometry3d back = from_bullet(to_bullet(X));
  EXPECT_LT((back.matrix() - X.matrix()).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NO_THROW(checked_pose(back.matrix(), "back"));
}

}  // namespace
}  // namespace cogbaxter::spatial
