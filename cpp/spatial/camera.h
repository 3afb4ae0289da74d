#pragma once
// The pinhole model the scene needs to answer "is this point in the camera's view": the
// OpenCV optical convention (z forward, x right, y down, pixel (0, 0) at the top-left corner
// of the top-left pixel) with intrinsics fx, fy, cx, cy and the image size. Lens distortion is
// ignored here: it moves points by a few pixels near the border, below what a visibility
// question cares about.

#include <Eigen/Core>
#include <optional>

namespace cogbaxter::spatial {

/// Pinhole intrinsics in pixels.
struct CameraIntrinsics {
  double fx = 0;
  double fy = 0;
  double cx = 0;
  double cy = 0;
  int width = 0;
  int height = 0;

  /// @throws std::invalid_argument if fx or fy is not a positive finite number, cx or cy is
  ///   not finite, or width or height is not positive.
  void validate() const;

  /// The pixel coordinates (u, v) of `p_Camera`, a point in the camera's optical frame, or
  /// nothing if the point is not in front of the camera (z <= 1 mm). Does not check the image
  /// bounds: see in_image().
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_Camera) const;

  /// Whether pixel (u, v) lies on the image: 0 <= u < width and 0 <= v < height.
  bool in_image(const Eigen::Vector2d& uv) const;
};

}  // namespace cogbaxter::spatial
