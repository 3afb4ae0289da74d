// Pose from a known square: exact recovery from noise-free corners, the planar ambiguity's two
// branches, degenerate input, and the corner order the detector relies on.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vision/square_pose.h"

namespace cogbaxter::vision {
namespace {

Eigen::Isometry3d random_face_pose(std::mt19937& rng, double max_tilt) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), depth(0.15, 1.2), tilt(0.0, max_tilt);
  const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), 0.0).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // A face turned towards the camera (its z axis along -z of the camera), tilted and spun.
  X.linear() =
      (Eigen::AngleAxisd(tilt(rng), axis) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(M_PI * u(rng), Eigen::Vector3d::UnitZ()))
          .toRotationMatrix();
  const double z = depth(rng);
  X.translation() = Eigen::Vector3d(0.3 * z * u(rng), 0.2 * z * u(rng), z);
  return X;
}

std::array<Eigen::Vector2d, 4> project(const Eigen::Isometry3d& X,
                                       const std::array<Eigen::Vector2d, 4>& m) {
  std::array<Eigen::Vector2d, 4> q;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d p = X * Eigen::Vector3d(m[k].x(), m[k].y(), 0.0);
    q[k] = p.head<2>() / p.z();
  }
  return q;
}

TEST(SquarePose, HomographyMapsTheFourCorners) {
  const std::array<Eigen::Vector2d, 4> model = square_corners(0.035);
  const std::array<Eigen::Vector2d, 4> image{Eigen::Vector2d(10, 12), Eigen::Vector2d(50, 8),
                                             Eigen::Vector2d(55, 47), Eigen::Vector2d(9, 40)};
  Eigen::Matrix3d H;
  ASSERT_TRUE(homography_from_4(model, image, &H));
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d q = H * model[k].homogeneous();
    EXPECT_NEAR((q.head<2>() / q.z() - image[k]).norm(), 0.0, 1e-9);
  }
}

TEST(SquarePose, DegenerateCornersAreRefused) {
  const std::array<Eigen::Vector2d, 4> model = square_corners(0.035);
  const std::array<Eigen::Vector2d, 4> line{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1),
                                            Eigen::Vector2d(2, 2), Eigen::Vector2d(3, 3)};
  Eigen::Matrix3d H;
  EXPECT_FALSE(homography_from_4(model, line, &H));
  EXPECT_FALSE(square_pose(line, 0.035).ok);
}

TEST(SquarePose, RecoversAKnownPoseExactly) {
  std::mt19937 rng(3);
  const double side = 0.035;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Isometry3d X = random_face_pose(rng, 60.0 * M_PI / 180.0);
    const PlanarPose pose = square_pose(project(X, square_corners(side)), side);
    ASSERT_TRUE(pose.ok);
    EXPECT_LT(pose.rms, 1e-10);
    EXPECT_NEAR((pose.X_CameraModel.translation() - X.translation()).norm(), 0.0, 1e-8) << i;
    EXPECT_NEAR((pose.X_CameraModel.linear() - X.linear()).norm(), 0.0, 1e-7) << i;
  }
}

TEST(SquarePose, TheOtherBranchTiltsTheOtherWay) {
  // A tilted face: the rejected branch fits worse, and its normal is the mirror image of the
  // true one about the line of sight (same angle to it, other side).
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.0, 0.0, 0.4);
  const PlanarPose pose = square_pose(project(X, square_corners(0.035)), 0.035);
  ASSERT_TRUE(pose.ok);
  EXPECT_GT(pose.rms_alternative, 100 * pose.rms + 1e-9);
  const Eigen::Vector3d sight = -X.translation().normalized();
  const Eigen::Vector3d n = pose.X_CameraModel.linear().col(2);
  const Eigen::Vector3d m = pose.X_CameraModel_alternative.linear().col(2);
  EXPECT_NEAR(n.dot(sight), m.dot(sight), 0.02);  // refined, so only nearly a mirror image
  EXPECT_GT((n - m).norm(), 0.5);
}

TEST(SquarePose, CornerOrderIsClockwiseInTheImageForAFaceSeenFromTheFront) {
  // The model corners are TL, TR, BR, BL with y up; seen from the front (face z towards the
  // camera) they run clockwise in the image, whose y points down.
  std::mt19937 rng(11);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d X = random_face_pose(rng, 70.0 * M_PI / 180.0);
    ASSERT_LT((X.linear().col(2)).dot(X.translation()), 0.0);  // facing the camera
    const std::array<Eigen::Vector2d, 4> q = project(X, square_corners(0.04));
    double twice_area = 0.0;
    for (int k = 0; k < 4; ++k) {
      twice_area += q[k].x() * q[(k + 1) % 4].y() - q[(k + 1) % 4].x() * q[k].y();
    }
    EXPECT_GT(twice_area, 0.0);  // positive shoelace sum = clockwise with y down
  }
}

TEST(SquarePose, EightPointsOfTwoSquaresAgree) {
  std::mt19937 rng(5);
  const Eigen::Isometry3d X = random_face_pose(rng, 0.8);
  std::array<Eigen::Vector2d, 8> model, image;
  const auto outer = square_corners(0.035), inner = square_corners(0.023);
  for (int k = 0; k < 4; ++k) {
    model[k] = outer[k];
    model[k + 4] = inner[k];
  }
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p = X * Eigen::Vector3d(model[k].x(), model[k].y(), 0.0);
    image[k] = p.head<2>() / p.z();
  }
  const PlanarPose pose = planar_pose(model.data(), image.data(), 8);
  ASSERT_TRUE(pose.ok);
  EXPECT_NEAR((pose.X_CameraModel.translation() - X.translation()).norm(), 0.0, 1e-9);
}

}  // namespace
}  // namespace cogbaxter::vision
