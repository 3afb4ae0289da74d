#include "vision/box_scene.h"

#include <Eigen/Core>
#include <Eigen/LU>

#include <cmath>
#include <stdexcept>

namespace cogbaxter::vision {

void validate_rigid(const double* X, const std::string& what) {
  for (int i = 0; i < 16; ++i) {
    if (!std::isfinite(X[i])) {
      throw std::invalid_argument(what + ": element [" + std::to_string(i / 4) + ", " +
                                  std::to_string(i % 4) + "] is not finite");
    }
  }
  for (int i : {3, 7, 11}) {
    if (std::abs(X[i]) > kMaxSceneExtent) {
      throw std::invalid_argument(what + ": translation element [" + std::to_string(i / 4) +
                                  ", 3] = " + std::to_string(X[i]) + " is beyond " +
                                  std::to_string(kMaxSceneExtent) + " m");
    }
  }
  if (X[12] != 0.0 || X[13] != 0.0 || X[14] != 0.0 || X[15] != 1.0) {
    throw std::invalid_argument(what + ": last row must be [0, 0, 0, 1]");
  }
  Eigen::Matrix3d R;
  R << X[0], X[1], X[2], X[4], X[5], X[6], X[8], X[9], X[10];
  const double orthogonality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality > 1e-6 || R.determinant() < 0.0) {
    throw std::invalid_argument(
        what + ": rotation part is not a rotation (R^T R differs from I by " +
        std::to_string(orthogonality) + ", det " + std::to_string(R.determinant()) + ")");
  }
}

void validate_scene(const BoxSceneView& scene) {
  for (std::size_t i = 0; i < scene.count; ++i) {
    const std::string row = std::to_string(i);
    validate_rigid(scene.pose + 16 * i, "pose[" + row + "]");
    for (int k = 0; k < 3; ++k) {
      const double s = scene.size[3 * i + k];
      if (!std::isfinite(s) || !(s > 0.0) || s > kMaxSceneExtent) {
        throw std::invalid_argument(
            "size[" + row + ", " + std::to_string(k) + "] must be positive and at most " +
            std::to_string(kMaxSceneExtent) + " m, got " + std::to_string(s));
      }
    }
    const std::int32_t kind = scene.kind[i];
    if (!is_box_kind(kind)) {
      throw std::invalid_argument("kind[" + row + "] = " + std::to_string(kind) +
                                  " is not a box kind (0 block, 1 table, 2 robot, 3 hand)");
    }
  }
}

void BoxSceneCopy::assign(const BoxSceneView& scene) {
  const std::size_t n = scene.count;
  pose_.assign(scene.pose, scene.pose + 16 * n);
  size_.assign(scene.size, scene.size + 3 * n);
  color_.assign(scene.color, scene.color + 3 * n);
  glyphs_.assign(scene.glyphs, scene.glyphs + kFacesPerBox * n);
  kind_.assign(scene.kind, scene.kind + n);
  count_ = n;
}

}  // namespace cogbaxter::vision
