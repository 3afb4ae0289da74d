#include "spatial/camera.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cogbaxter::spatial {

namespace {
// Points closer than this in front of the lens are treated as behind it: their projection is
// numerically meaningless and no real lens focuses there.
constexpr double kNearPlane = 1e-3;
}  // namespace

void CameraIntrinsics::validate() const {
  if (!(std::isfinite(fx) && fx > 0) || !(std::isfinite(fy) && fy > 0)) {
    throw std::invalid_argument("camera intrinsics: fx and fy must be positive, got fx=" +
                                std::to_string(fx) + ", fy=" + std::to_string(fy));
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) {
    throw std::invalid_argument("camera intrinsics: cx and cy must be finite");
  }
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("camera intrinsics: width and height must be positive, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
}

std::optional<Eigen::Vector2d> CameraIntrinsics::project(const Eigen::Vector3d& p_Camera) const {
  if (!(p_Camera.z() > kNearPlane)) return std::nullopt;
  return Eigen::Vector2d(fx * p_Camera.x() / p_Camera.z() + cx,
                         fy * p_Camera.y() / p_Camera.z() + cy);
}

bool CameraIntrinsics::in_image(const Eigen::Vector2d& uv) const {
  return uv.x() >= 0 && uv.x() < width && uv.y() >= 0 && uv.y() < height;
}

}  // namespace cogbaxter::spatial
