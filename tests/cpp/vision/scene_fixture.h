#pragma once
// A box scene owned by a test, and a camera looking down at it.

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <vector>

#include "vision/box_scene.h"

namespace cogbaxter::vision::testing {

struct OwnedScene {
  std::vector<double> pose, size;
  std::vector<std::uint8_t> color;
  std::vector<std::int32_t> glyphs, kind;

  int add(const Eigen::Isometry3d& X_WorldBox, const Eigen::Vector3d& extent,
          std::array<std::uint8_t, 3> rgb, BoxKind k, std::int32_t glyph = 0) {
    const Eigen::Matrix<double, 4, 4, Eigen::RowMajor> m = X_WorldBox.matrix();
    pose.insert(pose.end(), m.data(), m.data() + 16);
    size.insert(size.end(), {extent.x(), extent.y(), extent.z()});
    color.insert(color.end(), rgb.begin(), rgb.end());
    for (int f = 0; f < 6; ++f) glyphs.push_back(glyph);
    kind.push_back(static_cast<std::int32_t>(k));
    return static_cast<int>(kind.size()) - 1;
  }
  int add_block(char letter, const Eigen::Vector3d& centre, double yaw, double edge = 0.05) {
    return add(at(centre, yaw), Eigen::Vector3d::Constant(edge), {200, 70, 55}, BoxKind::kBlock,
               letter);
  }
  BoxSceneView view() const {
    return {pose.data(), size.data(), color.data(), glyphs.data(), kind.data(), kind.size()};
  }
  static Eigen::Isometry3d at(const Eigen::Vector3d& p, double yaw = 0.0) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = p;
    return X;
  }
};

/// A camera at `eye` looking at `target`, the image's up towards world +x (the optical frame:
/// z forward, x right, y down).
inline Eigen::Matrix4d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                               const Eigen::Vector3d& up = Eigen::Vector3d::UnitX()) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.block<3, 1>(0, 0) = x;
  X.block<3, 1>(0, 1) = y;
  X.block<3, 1>(0, 2) = z;
  X.block<3, 1>(0, 3) = eye;
  return X;
}

}  // namespace cogbaxter::vision::testing
