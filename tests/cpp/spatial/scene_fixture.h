#pragma once
// Scenes the spatial tests build: a table whose top is the plane z = 0, blocks and towers on it,
// and a top-down gripper pose.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "spatial/scene.h"

namespace cogbaxter::spatial::testing {

constexpr double kBlock = 0.05;

inline Eigen::Matrix4d at(double x, double y, double z, double yaw = 0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X.matrix();
}

/// A gripper tip pose pointing down (z of the tip frame along -z of the world), closing along
/// the world's -y/+y.
inline Eigen::Matrix4d top_down(double x, double y, double z) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.topLeftCorner<3, 3>() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  X.topRightCorner<3, 1>() = Eigen::Vector3d(x, y, z);
  return X;
}

/// A 1.2 m x 1.2 m table whose top is z = 0.
inline void add_table(Scene& scene, const std::string& id = "table") {
  TableSpec spec;
  spec.size = Eigen::Vector3d(1.2, 1.2, 0.05);
  scene.add_table(id, at(0, 0, -0.025), spec);
}

/// Blocks named by `letters`, stacked bottom first on the table at (x, y).
inline void add_tower(Scene& scene, const std::string& letters, double x, double y,
                      double mass = 0.1) {
  BlockSpec spec;
  spec.mass = mass;
  for (std::size_t i = 0; i < letters.size(); ++i) {
    scene.add_block(std::string(1, letters[i]), at(x, y, kBlock / 2 + kBlock * i), spec);
  }
}

/// Poses as the rows of a batch, each a row-major 4x4 (what set_robot_body_poses takes).
inline Eigen::Matrix<double, Eigen::Dynamic, 16, Eigen::RowMajor> rows(
    const std::vector<Eigen::Matrix4d>& poses) {
  Eigen::Matrix<double, Eigen::Dynamic, 16, Eigen::RowMajor> out(poses.size(), 16);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(out.row(i).data()) = poses[i];
  }
  return out;
}

inline Eigen::Vector3d position(const Scene& scene, const std::string& id) {
  return scene.pose(id).topRightCorner<3, 1>();
}

inline int substeps(const Scene& scene, double seconds) {
  return static_cast<int>(seconds / scene.substep() + 0.5);
}

}  // namespace cogbaxter::spatial::testing
