// The detector's geometry on rendered frames (corner order, pose of a known block, yaw
// convention) and its building blocks: blob tracing, the glyph atlas, the noise pool.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <thread>
#include <vector>

#include "scene_fixture.h"
#include "vision/blobs.h"
#include "vision/detector.h"
#include "vision/glyph_atlas.h"
#include "vision/label.h"
#include "vision/renderer.h"
#include "vision/sensor_noise.h"

namespace cogbaxter::vision {
namespace {

using testing::look_at;
using testing::OwnedScene;

struct Frame {
  CameraModel camera = CameraModel::baxter_hand(640, 400);
  Eigen::Matrix4d X_WC = look_at({0.0, 0.0, 0.35}, {0.0, 0.0, 0.0});
  std::vector<std::uint8_t> image = std::vector<std::uint8_t>(640 * 400);

  void render(const OwnedScene& scene, double noise = 2.0) {
    Renderer renderer(camera);
    RenderOptions options;
    options.noise_sigma = noise;
    options.seed = 9;
    renderer.render(X_WC, scene.view(), options, image.data());
  }
  Eigen::Vector3d in_camera(const Eigen::Vector3d& p_World) const {
    return (X_WC.inverse() * p_World.homogeneous()).head<3>();
  }
};

TEST(Detector, PoseOfAKnownBlock) {
  OwnedScene scene;
  scene.add(OwnedScene::at({0.0, 0.0, -0.03}), {0.6, 0.6, 0.01}, {180, 140, 100}, BoxKind::kTable);
  const Eigen::Vector3d centre(0.04, -0.03, 0.0);
  scene.add_block('B', centre, 0.3);
  Frame frame;
  frame.render(scene);
  Detector detector(frame.camera);
  const std::vector<Detection> found = detector.detect(frame.image.data(), 1);
  ASSERT_EQ(found.size(), 1u);
  const Detection& d = found[0];
  EXPECT_EQ(d.code_point, 'B');
  EXPECT_GT(d.score, 0.9);
  EXPECT_LT((d.p_CameraBlock - frame.in_camera(centre)).norm(), 0.002);
  // The camera looks straight down with image up along world +x; the block is turned 0.3 rad
  // about world z (up), i.e. about the camera's -z: its edges appear at -0.3 rad mod 90 deg.
  EXPECT_NEAR(d.yaw, -0.3, 0.01);
  EXPECT_LT(d.view_angle, 0.2);
}

TEST(DetectorModel, DefaultViewLimitIsSixtyDegrees) {
  EXPECT_DOUBLE_EQ(DetectorConfig{}.max_view_angle, M_PI / 3);
}

TEST(DetectorModel, ThreadsSharingOneModelEachGetTheOneThreadAnswer) {
  OwnedScene scene;
  scene.add(OwnedScene::at({0.0, 0.0, -0.03}), {0.6, 0.6, 0.01}, {180, 140, 100}, BoxKind::kTable);
  scene.add_block('A', {0.04, -0.03, 0.0}, 0.3);
  scene.add_block('C', {-0.05, 0.04, 0.0}, -0.6);
  scene.add_block('T', {0.0, 0.07, 0.0}, 1.1);
  Frame frame;
  frame.render(scene);
  const auto model = std::make_shared<const DetectorModel>(frame.camera);
  DetectorWorkspace alone;
  const std::vector<Detection> expected = detect(*model, &alone, frame.image.data(), 1);
  ASSERT_EQ(expected.size(), 3u);
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      Detector detector(model);  // a workspace of its own over the shared model
      for (int i = 0; i < 40; ++i) {
        const std::vector<Detection> found = detector.detect(frame.image.data(), 1);
        bool same = found.size() == expected.size();
        for (std::size_t k = 0; same && k < found.size(); ++k) {
          same = found[k].code_point == expected[k].code_point &&
                 found[k].p_CameraBlock == expected[k].p_CameraBlock &&
                 found[k].corners == expected[k].corners;
        }
        mismatches[t] += !same;
      }
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(mismatches, std::vector<int>(4, 0));
  EXPECT_THROW(Detector(std::shared_ptr<const DetectorModel>()), std::invalid_argument);
}

TEST(Detector, CornersStartAtTheGlyphsTopLeftAndRunClockwise) {
  // An L on the top face: the glyph stands along world +y. Its top-left ring corner is at
  // (-x, +y) of the face; whatever the block's yaw, corners[0] must be that corner.
  for (double yaw : {0.0, 0.7, 1.6, 2.5, -2.2}) {
    OwnedScene scene;
    scene.add(OwnedScene::at({0.0, 0.0, -0.03}), {0.6, 0.6, 0.01}, {180, 140, 100},
              BoxKind::kTable);
    scene.add_block('L', {0.0, 0.0, 0.0}, yaw);
    Frame frame;
    frame.render(scene);
    Detector detector(frame.camera);
    const std::vector<Detection> found = detector.detect(frame.image.data(), 1);
    ASSERT_EQ(found.size(), 1u) << yaw;
    const double h = label::kRingOuter * 0.05 / 2;
    const Eigen::Vector2d local[4] = {{-h, h}, {h, h}, {h, -h}, {-h, -h}};
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d p_World =
          OwnedScene::at({0.0, 0.0, 0.025}, yaw) * Eigen::Vector3d(local[k].x(), local[k].y(), 0.0);
      Eigen::Vector2d expected;
      ASSERT_TRUE(frame.camera.project(frame.in_camera(p_World), &expected));
      EXPECT_LT((found[0].corners[k] - expected).norm(), 0.5) << "yaw " << yaw << " corner " << k;
    }
  }
}

TEST(Detector, EmptyFrameReturnsNothing) {
  OwnedScene scene;
  scene.add(OwnedScene::at({0.0, 0.0, -0.03}), {0.8, 0.8, 0.01}, {180, 140, 100}, BoxKind::kTable);
  Frame frame;
  frame.render(scene, 6.0);
  Detector detector(frame.camera);
  EXPECT_TRUE(detector.detect(frame.image.data(), 1).empty());
  EXPECT_EQ(detector.statistics().candidates, 0);
}

TEST(Detector, AlphabetChecks) {
  const CameraModel camera = CameraModel::baxter_hand();
  DetectorConfig config;
  config.alphabet = {'6', '9'};  // a half turn apart
  EXPECT_THROW(Detector(camera, config), std::invalid_argument);
  config.alphabet = {'A', 'A'};
  EXPECT_THROW(Detector(camera, config), std::invalid_argument);
  config.alphabet = {0x00E9};
  EXPECT_THROW(Detector(camera, config), std::invalid_argument);
  config.alphabet = {};
  EXPECT_THROW(Detector(camera, config), std::invalid_argument);
  config.alphabet = {'A'};
  config.block_size = -0.05;
  EXPECT_THROW(Detector(camera, config), std::invalid_argument);
}

TEST(BlobFinder, TracesTheSameOuterBoundaryAsOpenCV) {
  cv::Mat image(60, 80, CV_8UC1, cv::Scalar(0));
  cv::rectangle(image, cv::Rect(10, 8, 30, 25), cv::Scalar(255), 4);   // a ring
  cv::circle(image, cv::Point(60, 40), 9, cv::Scalar(255), -1);        // a disc
  image.at<std::uint8_t>(50, 5) = 255;                                 // a speck
  cv::rectangle(image, cv::Rect(73, 44, 7, 12), cv::Scalar(255), -1);  // at the border
  BlobFinder finder;
  const cv::Rect all(0, 0, 80, 60);
  finder.find(image, all);
  ASSERT_EQ(finder.blobs().size(), 4u);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(image.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  for (const BlobFinder::Blob& blob : finder.blobs()) {
    std::vector<cv::Point> boundary;
    finder.trace(image, all, blob, &boundary);
    const auto match = std::find_if(contours.begin(), contours.end(), [&](const auto& c) {
      return std::find(c.begin(), c.end(), blob.start) != c.end();
    });
    ASSERT_NE(match, contours.end());
    std::vector<cv::Point> a = boundary, b = *match;
    auto less = [](const cv::Point& p, const cv::Point& q) {
      return p.y != q.y ? p.y < q.y : p.x < q.x;
    };
    std::sort(a.begin(), a.end(), less);
    std::sort(b.begin(), b.end(), less);
    a.erase(std::unique(a.begin(), a.end()), a.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
    EXPECT_EQ(a, b);
    EXPECT_EQ(blob.area, cv::countNonZero(image(cv::Rect(blob.x0, blob.y0, blob.x1 - blob.x0 + 1,
                                                         blob.y1 - blob.y0 + 1))));
  }
}

// The outer boundary of the only blob of `image`, as the detector traces it.
std::vector<cv::Point> boundary_of(const cv::Mat& image) {
  BlobFinder finder;
  const cv::Rect all(0, 0, image.cols, image.rows);
  finder.find(image, all);
  EXPECT_EQ(finder.blobs().size(), 1u);
  std::vector<cv::Point> boundary;
  if (!finder.blobs().empty()) finder.trace(image, all, finder.blobs()[0], &boundary);
  return boundary;
}

TEST(Quadrilateral, FindsTheCornersDouglasPeuckerFinds) {
  // Filled and hollow (a ring), square, turned, foreshortened.
  const std::vector<std::vector<cv::Point>> shapes = {
      {{20, 20}, {60, 20}, {60, 60}, {20, 60}},
      {{40, 10}, {70, 40}, {40, 70}, {10, 40}},
      {{15, 25}, {70, 12}, {64, 50}, {22, 66}},
      {{30, 20}, {50, 22}, {72, 60}, {12, 58}},
  };
  for (const auto& shape : shapes) {
    for (const int thickness : {static_cast<int>(cv::FILLED), 5}) {
      cv::Mat image(80, 80, CV_8UC1, cv::Scalar(0));
      if (thickness == cv::FILLED) {
        cv::fillConvexPoly(image, shape, cv::Scalar(255));
      } else {
        cv::polylines(image, std::vector<std::vector<cv::Point>>{shape}, true, cv::Scalar(255),
                      thickness);
      }
      const std::vector<cv::Point> boundary = boundary_of(image);
      std::array<cv::Point, 4> corners;
      ASSERT_TRUE(quadrilateral_of(boundary, 0.05, 25.0, &corners)) << shape[0];
      std::vector<cv::Point> polygon;
      cv::approxPolyDP(boundary, polygon, 0.05 * cv::arcLength(boundary, true), true);
      ASSERT_EQ(polygon.size(), 4u);
      // The same vertices, in boundary order (each next one is the next vertex either way
      // round).
      int first = -1;
      for (int j = 0; j < 4; ++j) {
        if (cv::norm(polygon[j] - corners[0]) <= 1.5) first = j;
      }
      ASSERT_GE(first, 0) << shape[0] << " " << corners[0];
      const int direction = cv::norm(polygon[(first + 1) % 4] - corners[1]) <= 1.5 ? 1 : 3;
      for (int k = 0; k < 4; ++k) {
        EXPECT_LE(cv::norm(polygon[(first + direction * k) % 4] - corners[k]), 1.5)
            << shape[0] << " corner " << k;
      }
    }
  }
}

TEST(Quadrilateral, RefusesWhatIsNotAConvexQuadrilateralAsDouglasPeuckerWould) {
  auto filled = [](const std::vector<cv::Point>& polygon) {
    cv::Mat image(80, 80, CV_8UC1, cv::Scalar(0));
    cv::fillPoly(image, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(255));
    return image;
  };
  // A triangle, a pentagon, an L (concave), an arrow head (concave, four corners).
  const std::vector<std::vector<cv::Point>> shapes = {
      {{10, 70}, {40, 10}, {70, 70}},
      {{40, 5}, {75, 30}, {62, 72}, {18, 72}, {5, 30}},
      {{10, 10}, {30, 10}, {30, 50}, {70, 50}, {70, 70}, {10, 70}},
      {{10, 10}, {70, 40}, {10, 70}, {35, 40}},
  };
  for (const auto& shape : shapes) {
    const std::vector<cv::Point> boundary = boundary_of(filled(shape));
    std::array<cv::Point, 4> corners;
    EXPECT_FALSE(quadrilateral_of(boundary, 0.05, 25.0, &corners)) << shape.size();
    std::vector<cv::Point> polygon;
    cv::approxPolyDP(boundary, polygon, 0.05 * cv::arcLength(boundary, true), true);
    EXPECT_FALSE(polygon.size() == 4 && cv::isContourConvex(polygon)) << shape.size();
  }
  // A square smaller than the least area.
  std::array<cv::Point, 4> corners;
  EXPECT_FALSE(quadrilateral_of(boundary_of(filled({{10, 10}, {13, 10}, {13, 13}, {10, 13}})), 0.05,
                                25.0, &corners));
}

TEST(GlyphAtlas, PrintsAsciiAndRefusesTheRest) {
  const GlyphAtlas& atlas = GlyphAtlas::printable_ascii();
  EXPECT_TRUE(atlas.contains('A'));
  EXPECT_TRUE(atlas.contains('~'));
  EXPECT_FALSE(atlas.contains(' '));
  EXPECT_THROW(GlyphAtlas({'A', 0x263A}), std::invalid_argument);
  // The glyph fills its box: some ink reaches the outer rows or columns, and there is ink.
  const std::vector<float> cells = atlas.cells('O', 16, 1.0);
  const float ink = std::accumulate(cells.begin(), cells.end(), 0.0f);
  EXPECT_GT(ink, 20.0f);
  EXPECT_GT(*std::max_element(cells.begin(), cells.begin() + 16), 0.2f);
}

TEST(NoisePool, IsStandardNormal) {
  const NoisePool& pool = NoisePool::instance();
  double sum = 0.0, sum_sq = 0.0, fourth = 0.0;
  for (std::size_t i = 0; i < NoisePool::kSize; ++i) {
    const double z = pool.data()[i] / 16.0;
    sum += z;
    sum_sq += z * z;
    fourth += z * z * z * z;
  }
  const double n = static_cast<double>(NoisePool::kSize);
  EXPECT_NEAR(sum / n, 0.0, 1e-3);
  EXPECT_NEAR(sum_sq / n, 1.0, 0.01);
  EXPECT_NEAR(fourth / n, 3.0, 0.05);  // Gaussian kurtosis
}

}  // namespace
}  // namespace cogbaxter::vision
