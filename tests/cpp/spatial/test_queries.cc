// The scene's read-only queries: ray casts, camera visibility, the box-scene snapshot.

#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "scene_fixture.h"

namespace cogbaxter::spatial {
namespace {

using testing::add_table;
using testing::add_tower;
using testing::at;
using testing::kBlock;
using testing::substeps;

// The left hand camera at 640x400 (REFERENCE: fx 403.1, fy 403.9, centre (331.3, 205.8)).
CameraIntrinsics hand_camera() { return CameraIntrinsics{403.1, 403.9, 331.3, 205.8, 640, 400}; }

// A camera `height` above (x, y) looking straight down: optical z = world -z, x = world x,
// so the image's y (down) is world -y.
Eigen::Matrix4d looking_down(double x, double y, double height) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.topLeftCorner<3, 3>() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  X.topRightCorner<3, 1>() = Eigen::Vector3d(x, y, height);
  return X;
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> points(
    std::initializer_list<Eigen::Vector3d> list) {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(list.size(), 3);
  Eigen::Index i = 0;
  for (const auto& p : list) out.row(i++) = p.transpose();
  return out;
}

class QueryTest : public ::testing::Test {
 protected:
  QueryTest() {
    add_table(scene);
    add_tower(scene, "AB", 0, 0);  // A at z 0.025, B at 0.075; B's top face at z = 0.1
    scene.add_block("C", at(0.2, 0.0, kBlock / 2));
    scene.step(substeps(scene, 0.5));
  }
  Scene scene;
};

TEST_F(QueryTest, RayFromAboveHitsTheTopBlock) {
  const RayHit hit = scene.ray_cast(Eigen::Vector3d(0.005, 0, 1), Eigen::Vector3d(0.005, 0, -1));
  ASSERT_TRUE(hit.hit);
  EXPECT_EQ(hit.id, "B");
  EXPECT_NEAR(hit.p_World.z(), 2 * kBlock, 1e-3);
  EXPECT_NEAR(hit.distance, 1 - 2 * kBlock, 1e-3);
  EXPECT_GT(hit.normal.z(), 0.99);
  const RayHit below =
      scene.ray_cast(Eigen::Vector3d(0.005, 0, 1), Eigen::Vector3d(0.005, 0, -1), {"B"});
  EXPECT_EQ(below.id, "A");
  const RayHit table =
      scene.ray_cast(Eigen::Vector3d(0.005, 0, 1), Eigen::Vector3d(0.005, 0, -1), {"A", "B"});
  EXPECT_EQ(table.id, "table");
  EXPECT_NEAR(table.p_World.z(), 0, 1e-3);
}

TEST_F(QueryTest, RayDoesNotHitTheBodyItStartsIn) {
  // From anywhere inside B upwards: nothing; downwards: A, under B.
  for (const double x : {0.0, 0.005, -0.02}) {
    for (const double z : {0.06, 0.075, 0.08, 0.095}) {
      EXPECT_FALSE(scene.ray_cast(Eigen::Vector3d(x, 0, z), Eigen::Vector3d(x, 0, 1)).hit)
          << x << " " << z;
      EXPECT_EQ(scene.ray_cast(Eigen::Vector3d(x, 0, z), Eigen::Vector3d(x, 0, -1)).id, "A");
    }
  }
  // The same inside a gripper's finger, and inside a cylinder.
  scene.add_gripper("left", at(0.3, 0.3, 0.3));
  const Eigen::Matrix4d X_finger = scene.pose("left_gripper_l_finger");
  const Eigen::Vector3d inside_finger = X_finger.topRightCorner<3, 1>();
  EXPECT_FALSE(scene.ray_cast(inside_finger, inside_finger + Eigen::Vector3d(0, 0, 1)).hit);
  RobotBodySpec cylinder;
  cylinder.shape = Shape::kCylinder;
  cylinder.size = Eigen::Vector3d(0.1, 0.1, 0.2);
  scene.add_robot_body("link", at(-0.3, 0, 0.5), cylinder);
  EXPECT_FALSE(scene.ray_cast(Eigen::Vector3d(-0.3, 0.04, 0.5), Eigen::Vector3d(-0.3, 1, 0.5)).hit);
  EXPECT_EQ(scene.ray_cast(Eigen::Vector3d(-0.3, 1, 0.5), Eigen::Vector3d(-0.3, 0.04, 0.5)).id,
            "link");
}

TEST_F(QueryTest, RaysEnterBoxesAndCylindersExactlyEvenAtGrazingAngles) {
  // A thin finger-like box and a link-like cylinder, met at angles from 1 to 72 degrees off
  // their faces: the hit is on the face (Bullet's convex cast alone stops millimetres short
  // or misses the thin box altogether when the ray grazes it). Poses are single precision, so
  // "on the face" is to 10 micrometres along a grazing ray.
  RobotBodySpec finger;
  finger.size = Eigen::Vector3d(0.02, 0.01, 0.11);
  scene.add_robot_body("finger", at(0.6, 0, 0.3), finger);
  RobotBodySpec link;
  link.shape = Shape::kCylinder;
  link.size = Eigen::Vector3d(0.12, 0.12, 0.3);
  scene.add_robot_body("link", at(-0.6, 0, 0.3), link);
  scene.step(1);
  for (const double slope : {0.02, 0.05, 0.2, 1.0, 3.0}) {
    // Towards the finger's +x face, reaching it 2 cm above its centre.
    const Eigen::Vector3d face(0.61, 0, 0.32);
    const Eigen::Vector3d direction = Eigen::Vector3d(-slope, 0, -1).normalized();
    const RayHit hit = scene.ray_cast(face - 0.3 * direction, face + 0.003 * direction);
    ASSERT_TRUE(hit.hit) << "slope " << slope;
    EXPECT_EQ(hit.id, "finger");
    EXPECT_NEAR((hit.p_World - face).norm(), 0, 1e-5) << "slope " << slope;
    EXPECT_NEAR(hit.distance, 0.3, 1e-5);
    EXPECT_NEAR(hit.normal.x(), 1, 1e-9);
    // The cylinder's side, 5 cm above its centre.
    const Eigen::Vector3d side(-0.54, 0, 0.35);
    const RayHit round = scene.ray_cast(side - 0.3 * direction, side + 0.003 * direction);
    ASSERT_TRUE(round.hit) << "slope " << slope;
    EXPECT_EQ(round.id, "link");
    EXPECT_NEAR((round.p_World - side).norm(), 0, 1e-5) << "slope " << slope;
    EXPECT_NEAR(round.normal.x(), 1, 1e-9);
  }
  // Down the cylinder's axis: its top cap.
  const RayHit cap = scene.ray_cast(Eigen::Vector3d(-0.6, 0.01, 1), Eigen::Vector3d(-0.6, 0.01, 0));
  EXPECT_EQ(cap.id, "link");
  EXPECT_NEAR(cap.p_World.z(), 0.45, 1e-6);
  EXPECT_NEAR(cap.normal.z(), 1, 1e-9);
}

TEST_F(QueryTest, EveryPointOfATopFaceIsVisibleFromAbove) {
  // Surface points at any distance and angle: never hidden by their own body.
  int checked = 0;  // points in the image; the others say nothing about occlusion
  for (const double height : {0.2, 0.5, 1.0}) {
    for (const double x : {-0.1, 0.0, 0.15, 0.3}) {
      const Visibility v = scene.visibility(
          looking_down(x, 0.05, height), hand_camera(),
          points({Eigen::Vector3d(0.012, -0.017, 2 * kBlock), Eigen::Vector3d(0.2, 0.02, kBlock)}));
      for (int i = 0; i < 2; ++i) {
        if (v.status[i] == ViewStatus::kOutside) continue;
        ++checked;
        EXPECT_EQ(v.status[i], ViewStatus::kVisible) << height << " " << x << " " << i;
      }
    }
  }
  EXPECT_GE(checked, 18) << "of the 24 points, 18 lie in the image; fewer would test little";
}

TEST_F(QueryTest, RayThatMeetsNothingSaysSo) {
  const RayHit miss = scene.ray_cast(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 0.5));
  EXPECT_FALSE(miss.hit);
  EXPECT_TRUE(miss.id.empty());
  EXPECT_THROW(scene.ray_cast(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::Zero()),
               std::invalid_argument);
}

TEST_F(QueryTest, CameraSeesTopFacesAndNotWhatTheyHide) {
  const Eigen::Matrix4d X_WorldCamera = looking_down(0.1, 0, 0.5);
  const auto p_World = points({
      Eigen::Vector3d(0, 0, 2 * kBlock),  // B's top face centre: visible
      Eigen::Vector3d(0, 0, kBlock),      // B's centre... is A's top: hidden by B
      Eigen::Vector3d(0.2, 0, kBlock),    // C's top face: visible
      Eigen::Vector3d(2.0, 0, 0),         // far off to the side: off the image
      Eigen::Vector3d(0.1, 0, 0.9),       // behind the camera
  });
  const Visibility v = scene.visibility(X_WorldCamera, hand_camera(), p_World);
  ASSERT_EQ(v.status.size(), 5u);
  EXPECT_EQ(v.status[0], ViewStatus::kVisible);
  EXPECT_EQ(v.status[1], ViewStatus::kOccluded);
  EXPECT_EQ(v.occluder[1], "B");
  EXPECT_EQ(v.status[2], ViewStatus::kVisible);
  EXPECT_EQ(v.status[3], ViewStatus::kOutside);
  EXPECT_EQ(v.status[4], ViewStatus::kOutside);
  EXPECT_TRUE(std::isnan(v.uv[8]));
  // Pixel of B's top centre: 0.1 m to the camera's left (-x) at a depth of 0.4 m.
  EXPECT_NEAR(v.uv[0], 331.3 - 403.1 * 0.1 / 0.4, 1e-6 + 0.05);
  EXPECT_NEAR(v.uv[1], 205.8, 0.05);
  // Ignoring B, its inside is visible down to A's top.
  const Visibility through = scene.visibility(X_WorldCamera, hand_camera(), p_World, {"B"});
  EXPECT_EQ(through.status[1], ViewStatus::kVisible);
}

TEST_F(QueryTest, HandBetweenCameraAndBlockOccludesIt) {
  RobotBodySpec hand;
  hand.kind = BodyKind::kHand;
  hand.solid = false;
  hand.size = Eigen::Vector3d(0.1, 0.1, 0.02);
  scene.add_robot_body("hand", at(0.2, 0, 0.3), hand);
  const Visibility v = scene.visibility(looking_down(0.2, 0, 0.5), hand_camera(),
                                        points({Eigen::Vector3d(0.2, 0, kBlock)}));
  EXPECT_EQ(v.status[0], ViewStatus::kOccluded);
  EXPECT_EQ(v.occluder[0], "hand");
  scene.remove("hand");
  const Visibility clear = scene.visibility(looking_down(0.2, 0, 0.5), hand_camera(),
                                            points({Eigen::Vector3d(0.2, 0, kBlock)}));
  EXPECT_EQ(clear.status[0], ViewStatus::kVisible);
}

TEST_F(QueryTest, ImageBoundsFollowTheIntrinsics) {
  // Half a field of view to the right at 0.5 m depth: just inside, then just outside.
  const double depth = 0.5 - kBlock;  // to C's top face at z = 0.05
  const double edge_x = (640 - 331.3) / 403.1 * depth;
  const Eigen::Matrix4d X_WorldCamera = looking_down(0.2 - edge_x + 0.002, 0, 0.5);
  const Visibility v =
      scene.visibility(X_WorldCamera, hand_camera(), points({Eigen::Vector3d(0.2, 0, kBlock)}));
  EXPECT_EQ(v.status[0], ViewStatus::kVisible);
  const Visibility off = scene.visibility(looking_down(0.2 - edge_x - 0.002, 0, 0.5), hand_camera(),
                                          points({Eigen::Vector3d(0.2, 0, kBlock)}));
  EXPECT_EQ(off.status[0], ViewStatus::kOutside);
  EXPECT_GT(off.uv[0], 640);
}

TEST_F(QueryTest, VisibilityRejectsBadArguments) {
  CameraIntrinsics bad = hand_camera();
  bad.fx = 0;
  EXPECT_THROW(scene.visibility(looking_down(0, 0, 1), bad, points({Eigen::Vector3d::Zero()})),
               std::invalid_argument);
  bad = hand_camera();
  bad.width = 0;
  EXPECT_THROW(scene.visibility(looking_down(0, 0, 1), bad, points({Eigen::Vector3d::Zero()})),
               std::invalid_argument);
  EXPECT_THROW(scene.visibility(looking_down(0, 0, 1), hand_camera(),
                                points({Eigen::Vector3d(INFINITY, 0, 0)})),
               std::invalid_argument);
  EXPECT_THROW(scene.visibility(looking_down(0, 0, 1), hand_camera(),
                                points({Eigen::Vector3d::Zero()}), {"nothing"}),
               Error);
}

TEST_F(QueryTest, SnapshotHasEveryBodyAsABox) {
  RobotBodySpec link;
  link.size = Eigen::Vector3d(0.1, 0.1, 0.3);
  scene.add_robot_body("left_upper_arm", at(0, 0.5, 0.5), link);
  BlockSpec marked;
  marked.glyphs = Glyphs{'X', 'X', 'Y', 'Y', 'Z', 0};
  marked.color = Rgb{10, 20, 30};
  scene.add_block("unknown", at(-0.2, 0, kBlock / 2), marked);
  scene.add_gripper("left", at(0.3, 0.3, 0.3));
  const BoxScene snapshot = scene.snapshot();
  const std::vector<std::string> expected_ids = {"table",
                                                 "A",
                                                 "B",
                                                 "C",
                                                 "left_upper_arm",
                                                 "unknown",
                                                 "left_gripper_palm",
                                                 "left_gripper_l_finger",
                                                 "left_gripper_r_finger"};
  ASSERT_EQ(snapshot.ids, expected_ids);
  const std::size_t n = expected_ids.size();
  ASSERT_EQ(snapshot.pose.size(), 16 * n);
  ASSERT_EQ(snapshot.size.size(), 3 * n);
  ASSERT_EQ(snapshot.color.size(), 3 * n);
  ASSERT_EQ(snapshot.glyphs.size(), 6 * n);
  ASSERT_EQ(snapshot.kind.size(), n);
  EXPECT_EQ(snapshot.kind, (std::vector<std::int32_t>{1, 0, 0, 0, 2, 0, 2, 2, 2}));
  // B: a 5 cm cube 7.5 cm up with 'B' on every face.
  EXPECT_NEAR(snapshot.pose[2 * 16 + 11], 1.5 * kBlock, 1e-3);
  EXPECT_EQ(snapshot.pose[2 * 16 + 15], 1.0);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(snapshot.size[2 * 3 + i], kBlock);
  for (int f = 0; f < 6; ++f) EXPECT_EQ(snapshot.glyphs[2 * 6 + f], 'B');
  EXPECT_EQ(snapshot.glyphs[0], 0);  // the table is blank
  // The block with explicit glyphs and colour.
  EXPECT_EQ(snapshot.glyphs[5 * 6 + 4], 'Z');
  EXPECT_EQ(snapshot.glyphs[5 * 6 + 5], 0);
  EXPECT_EQ(snapshot.color[5 * 3 + 2], 30);
  // The l finger hangs on +y of the tip frame, its centre 3 cm above the tips (z = 0 - 0.03).
  const double* finger = &snapshot.pose[7 * 16];
  EXPECT_NEAR(finger[3], 0.3, 1e-4);
  EXPECT_NEAR(finger[7], 0.3 + (0.0717 + 0.01) / 2, 1e-4);
  EXPECT_NEAR(finger[11], 0.3 - 0.03, 1e-4);
}

TEST(Camera, ProjectsInTheOpenCVConvention) {
  const CameraIntrinsics k = hand_camera();
  const auto centre = k.project(Eigen::Vector3d(0, 0, 1));
  ASSERT_TRUE(centre.has_value());
  EXPECT_DOUBLE_EQ(centre->x(), 331.3);
  EXPECT_DOUBLE_EQ(centre->y(), 205.8);
  const auto right_down = k.project(Eigen::Vector3d(0.1, 0.05, 0.5));
  EXPECT_NEAR(right_down->x(), 331.3 + 403.1 * 0.2, 1e-9);
  EXPECT_NEAR(right_down->y(), 205.8 + 403.9 * 0.1, 1e-9);
  EXPECT_FALSE(k.project(Eigen::Vector3d(0, 0, -1)).has_value());
  EXPECT_TRUE(k.in_image(Eigen::Vector2d(0, 0)));
  EXPECT_FALSE(k.in_image(Eigen::Vector2d(640, 10)));
  EXPECT_FALSE(k.in_image(Eigen::Vector2d(10, -0.1)));
}

}  // namespace
}  // namespace cogbaxter::spatial
