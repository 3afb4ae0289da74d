// The camera model: intrinsics of Baxter's modes, projection and back-projection both ways,
// distortion round trips, argument checks.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "vision/camera.h"

namespace cogbaxter::vision {
namespace {

TEST(Camera, BaxterModeMatchesTheCalibration) {
  const CameraModel c = CameraModel::baxter_hand(640, 400);
  EXPECT_EQ(c.width(), 640);
  EXPECT_EQ(c.height(), 400);
  EXPECT_NEAR(c.fx(), 403.1, 0.1);
  EXPECT_NEAR(c.fy(), 403.9, 0.1);
  EXPECT_NEAR(c.cx(), 331.3, 0.1);
  EXPECT_NEAR(c.cy(), 205.8, 0.1);
  // About 77 x 53 degrees.
  const Eigen::Vector2d fov = c.field_of_view() * 180.0 / M_PI;
  EXPECT_NEAR(fov.x(), 77.0, 1.0);
  EXPECT_NEAR(fov.y(), 53.0, 1.0);
}

TEST(Camera, ModesAreWindowsOfOneSensor) {
  const CameraModel full = CameraModel::baxter_hand(1280, 800);
  for (const auto& [w, h] : {std::pair{960, 600}, {640, 400}, {480, 300}, {384, 240}, {320, 200}}) {
    const CameraModel mode = CameraModel::baxter_hand(w, h);
    EXPECT_DOUBLE_EQ(mode.fx(), full.fx());
    EXPECT_DOUBLE_EQ(mode.fy(), full.fy());
    EXPECT_DOUBLE_EQ(mode.cx(), full.cx() - (1280 - w) / 2);
    EXPECT_DOUBLE_EQ(mode.cy(), full.cy() - (800 - h) / 2);
    // The same direction lands on the same sensor pixel.
    const Eigen::Vector3d p(0.03, -0.02, 0.5);
    Eigen::Vector2d a, b;
    ASSERT_TRUE(full.project(p, &a));
    ASSERT_TRUE(mode.project(p, &b));
    EXPECT_NEAR(a.x() - (1280 - w) / 2, b.x(), 1e-9);
    EXPECT_NEAR(a.y() - (800 - h) / 2, b.y(), 1e-9);
  }
  EXPECT_THROW(CameraModel::baxter_hand(800, 600), std::invalid_argument);
}

TEST(Camera, ScalingKeepsPixelCentresConsistent) {
  const CameraModel c = CameraModel::baxter_hand(640, 400);
  const CameraModel half = c.scaled(0.5);
  EXPECT_EQ(half.width(), 320);
  EXPECT_EQ(half.height(), 200);
  const Eigen::Vector3d p(-0.05, 0.04, 0.6);
  Eigen::Vector2d a, b;
  ASSERT_TRUE(c.project(p, &a));
  ASSERT_TRUE(half.project(p, &b));
  EXPECT_NEAR((a.x() + 0.5) * 0.5 - 0.5, b.x(), 1e-9);
  EXPECT_NEAR((a.y() + 0.5) * 0.5 - 0.5, b.y(), 1e-9);
}

class CameraRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(CameraRoundTrip, ProjectThenBackProject) {
  const int width = GetParam();
  const CameraModel c = CameraModel::baxter_hand(width, width * 5 / 8);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pixel_x(0.0, c.width() - 1.0),
      pixel_y(0.0, c.height() - 1.0);
  std::uniform_real_distribution<double> depth(0.05, 3.0);
  for (int i = 0; i < 2000; ++i) {
    // Pixel -> point -> pixel.
    const Eigen::Vector2d q(pixel_x(rng), pixel_y(rng));
    const double z = depth(rng);
    const Eigen::Vector3d p = c.back_project(q, z);
    EXPECT_NEAR(p.z(), z, 1e-12);
    Eigen::Vector2d back;
    ASSERT_TRUE(c.project(p, &back));
    EXPECT_NEAR((back - q).norm(), 0.0, 1e-8);
    // Point -> pixel -> ray through the point.
    const Eigen::Vector3d ray = c.ray(q);
    EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
    EXPECT_NEAR((ray - p.normalized()).norm(), 0.0, 1e-10);
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, CameraRoundTrip, ::testing::Values(320, 640, 1280));

TEST(Camera, DistortionRoundTripOverTheWholeImage) {
  const CameraModel c = CameraModel::baxter_hand(1280, 800);
  for (int y = 0; y < c.height(); y += 20) {
    for (int x = 0; x < c.width(); x += 20) {
      const Eigen::Vector2d pixel(x, y);
      EXPECT_NEAR((c.distort(c.undistort(pixel)) - pixel).norm(), 0.0, 1e-9) << x << ", " << y;
    }
  }
}

TEST(Camera, DistortionIsReallyApplied) {
  const CameraModel distorted = CameraModel::baxter_hand(1280, 800);
  const CameraModel pinhole(1280, 800, distorted.fx(), distorted.fy(), distorted.cx(),
                            distorted.cy());
  const Eigen::Vector3d corner(0.7, 0.45, 0.5);  // near the corner of the full sensor
  Eigen::Vector2d a, b;
  ASSERT_TRUE(distorted.project(corner, &a));
  ASSERT_TRUE(pinhole.project(corner, &b));
  EXPECT_GT((a - b).norm(), 1.0);  // pixels
}

TEST(Camera, ProjectionRefusesWhatCannotBeSeen) {
  const CameraModel c = CameraModel::baxter_hand(640, 400);
  Eigen::Vector2d pixel(-1.0, -1.0);
  EXPECT_FALSE(c.project(Eigen::Vector3d(0.0, 0.0, -1.0), &pixel));  // behind
  EXPECT_FALSE(c.project(Eigen::Vector3d(0.0, 0.0, 0.0), &pixel));
  EXPECT_FALSE(c.project(Eigen::Vector3d(10.0, 0.0, 1.0), &pixel));  // far outside the field
  EXPECT_EQ(pixel.x(), -1.0);                                        // untouched
}

TEST(Camera, BadArgumentsThrow) {
  EXPECT_THROW(CameraModel(0, 400, 400, 400, 320, 200), std::invalid_argument);
  EXPECT_THROW(CameraModel(640, 400, -1, 400, 320, 200), std::invalid_argument);
  EXPECT_THROW(CameraModel(640, 400, NAN, 400, 320, 200), std::invalid_argument);
  EXPECT_THROW(CameraModel(640, 400, 400, 400, INFINITY, 200), std::invalid_argument);
  // Strong barrel distortion folds back inside this wide image.
  EXPECT_THROW(CameraModel(640, 400, 200, 200, 320, 200, Distortion{-0.5, 0.0, 0.0, 0.0, 0.0}),
               std::invalid_argument);
  const CameraModel c = CameraModel::baxter_hand();
  EXPECT_THROW(c.window(600, 0, 100, 100), std::invalid_argument);
  EXPECT_THROW(c.scaled(0.0), std::invalid_argument);
}

TEST(Camera, SizesBeyondWhatFitsInMemoryAndOverflowingWindowsThrow) {
  EXPECT_THROW(CameraModel(100000, 10, 50, 50, 1, 1), std::invalid_argument);
  EXPECT_THROW(CameraModel(8192, 8192, 50, 50, 1, 1), std::invalid_argument);
  EXPECT_NO_THROW(CameraModel(8192, 4096, 50, 50, 1, 1));
  const CameraModel camera = CameraModel::baxter_hand(640, 400);
  EXPECT_THROW(camera.window(2147483647, 0, 1, 1), std::invalid_argument);
  EXPECT_THROW(camera.scaled(1e12), std::invalid_argument);
  EXPECT_EQ(camera.intrinsics().width, 640);
  EXPECT_EQ(CameraModel(camera.intrinsics(), camera.distortion()).describe(), camera.describe());
}

}  // namespace
}  // namespace cogbaxter::vision
