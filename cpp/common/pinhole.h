#pragma once
// Pinhole intrinsics, the one description of a camera's image geometry that the vision module
// (its CameraModel adds lens distortion) and the spatial module (visibility queries, which
// ignore distortion) share. The OpenCV optical convention: z forward, x right, y down; pixel
// centres at integer coordinates, so pixel (0, 0) spans [-0.5, 0.5) in u and v.

#include <Eigen/Core>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace cogbaxter {

/// Largest image side and pixel count a camera may have: every buffer the renderer and the
/// detector keep per pixel must fit in memory (about 20 bytes a pixel at most).
constexpr int kMaxImageSide = 8192;
constexpr long long kMaxImagePixels = 1LL << 25;  // 33.5 megapixels, e.g. 8192 x 4096

/// Pinhole intrinsics in pixels and the image size.
struct PinholeIntrinsics {
  double fx = 0;
  double fy = 0;
  double cx = 0;
  double cy = 0;
  int width = 0;
  int height = 0;

  /// @throws std::invalid_argument, prefixed by `what`, if fx or fy is not a positive finite
  ///   number, cx or cy is not finite, or the size is not positive or exceeds kMaxImageSide
  ///   a side or kMaxImagePixels in all.
  void validate(const std::string& what = "camera intrinsics") const {
    auto fail = [&](const std::string& message) {
      throw std::invalid_argument(what + ": " + message);
    };
    if (!(std::isfinite(fx) && fx > 0) || !(std::isfinite(fy) && fy > 0)) {
      fail("focal lengths fx and fy must be positive and finite, got fx=" + std::to_string(fx) +
           ", fy=" + std::to_string(fy));
    }
    if (!std::isfinite(cx) || !std::isfinite(cy)) {
      fail("principal point cx, cy must be finite");
    }
    if (width <= 0 || height <= 0) {
      fail("image size must be positive, got " + std::to_string(width) + "x" +
           std::to_string(height));
    }
    if (width > kMaxImageSide || height > kMaxImageSide ||
        static_cast<long long>(width) * height > kMaxImagePixels) {
      fail("image size " + std::to_string(width) + "x" + std::to_string(height) +
           " is too large (at most " + std::to_string(kMaxImageSide) + " a side and " +
           std::to_string(kMaxImagePixels) + " pixels)");
    }
  }

  /// The pixel (u, v) of `p_Camera`, a point in the camera's optical frame, or nothing if the
  /// point is not in front of the camera (z <= 1 mm: nearer, a projection is numerically
  /// meaningless and no real lens focuses there). Does not check the image bounds.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_Camera) const {
    if (!(p_Camera.z() > 1e-3)) return std::nullopt;
    return Eigen::Vector2d(fx * p_Camera.x() / p_Camera.z() + cx,
                           fy * p_Camera.y() / p_Camera.z() + cy);
  }

  /// Whether pixel (u, v) lies on the image: 0 <= u < width and 0 <= v < height.
  bool in_image(const Eigen::Vector2d& uv) const {
    return uv.x() >= 0 && uv.x() < width && uv.y() >= 0 && uv.y() < height;
  }
};

}  // namespace cogbaxter
