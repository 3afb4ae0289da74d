#include "vision/camera.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cogbaxter::vision {

namespace {

// Baxter's left hand camera at 640x400 (camera_info of a real robot): the intrinsics in
// full-sensor pixel coordinates, i.e. the 640x400 principal point plus its ROI offset (320, 200).
constexpr int kSensorWidth = 1280;
constexpr int kSensorHeight = 800;
constexpr double kBaxterFx = 403.1498765559809;
constexpr double kBaxterFy = 403.9409358133219;
constexpr double kBaxterSensorCx = 331.3100088479307 + 320.0;
constexpr double kBaxterSensorCy = 205.82095914289783 + 200.0;
constexpr Distortion kBaxterDistortion{0.02909140543965944, -0.08374659479659467,
                                       -0.0010871751762388689, 0.002550696113092468,
                                       0.03253240050176302};

// Projection is defined a little beyond the image so that geometry touching the border (a face
// straddling the edge, a contour being refined) is still mapped consistently.
constexpr double kRadiusMargin = 1.10;

struct Jacobian2 {
  double a, b, c, d;  // [[a, b], [c, d]]
};

// Normalised -> distorted normalised coordinates, and optionally the 2x2 Jacobian.
Eigen::Vector2d distort_normalized(const Distortion& k, double x, double y, Jacobian2* jac) {
  const double x2 = x * x, y2 = y * y, xy = x * y, r2 = x2 + y2;
  const double f = 1.0 + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
  const double xd = x * f + 2.0 * k.p1 * xy + k.p2 * (r2 + 2.0 * x2);
  const double yd = y * f + k.p1 * (r2 + 2.0 * y2) + 2.0 * k.p2 * xy;
  if (jac != nullptr) {
    // df/d(r2), then chain through r2 = x^2 + y^2.
    const double df = k.k1 + r2 * (2.0 * k.k2 + 3.0 * r2 * k.k3);
    jac->a = f + 2.0 * x2 * df + 2.0 * k.p1 * y + 6.0 * k.p2 * x;
    jac->b = 2.0 * xy * df + 2.0 * k.p1 * x + 2.0 * k.p2 * y;
    jac->c = 2.0 * xy * df + 2.0 * k.p1 * x + 2.0 * k.p2 * y;
    jac->d = f + 2.0 * y2 * df + 6.0 * k.p1 * y + 2.0 * k.p2 * x;
  }
  return {xd, yd};
}

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("CameraModel: " + message);
}

}  // namespace

CameraModel::CameraModel(int width, int height, double fx, double fy, double cx, double cy,
                         const Distortion& distortion)
    : CameraModel(PinholeIntrinsics{fx, fy, cx, cy, width, height}, distortion) {}

CameraModel::CameraModel(const PinholeIntrinsics& intrinsics, const Distortion& distortion)
    : intrinsics_(intrinsics), distortion_(distortion) {
  intrinsics.validate("CameraModel");
  const int width = intrinsics.width, height = intrinsics.height;
  const double fx = intrinsics.fx, fy = intrinsics.fy, cx = intrinsics.cx, cy = intrinsics.cy;
  for (double c : distortion.as_array()) {
    require(std::isfinite(c), "distortion coefficients must be finite");
  }

  // The farthest image corner in distorted normalised coordinates, with the margin.
  double rd_needed = 0.0;
  for (double u : {-0.5, width - 0.5}) {
    for (double v : {-0.5, height - 0.5}) {
      rd_needed = std::max(rd_needed, std::hypot((u - cx) / fx, (v - cy) / fy));
    }
  }
  rd_needed *= kRadiusMargin;
  if (distortion.is_zero()) {
    max_radius_ = rd_needed;
    return;
  }
  // Walk outwards until the radial map covers the corners; it must be increasing all the way,
  // or a pixel would have more than one direction.
  const double step = 1e-3;
  double r = 0.0;
  double previous = 0.0;
  while (true) {
    r += step;
    const double rd = r * radial_factor(r * r);
    require(rd > previous,
            "distortion is not invertible over the image (the radial map folds back at "
            "normalised radius " +
                std::to_string(r) + ")");
    previous = rd;
    if (rd >= rd_needed) break;
    require(r < 100.0, "distortion never covers the image corners");
  }
  max_radius_ = r;
  // Tangential terms could still break invertibility: check the round trip along the border.
  const int n = 64;
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    for (const Eigen::Vector2d& pixel :
         {Eigen::Vector2d(s * (width - 1), 0.0), Eigen::Vector2d(s * (width - 1), height - 1.0),
          Eigen::Vector2d(0.0, s * (height - 1)), Eigen::Vector2d(width - 1.0, s * (height - 1))}) {
      const Eigen::Vector2d back = distort(undistort(pixel));
      require((back - pixel).norm() < 1e-6, "distortion is not invertible near the image border");
    }
  }
}

CameraModel CameraModel::baxter_hand(int width, int height) {
  constexpr std::array<std::array<int, 2>, 6> kModes{
      {{1280, 800}, {960, 600}, {640, 400}, {480, 300}, {384, 240}, {320, 200}}};
  const bool known = std::any_of(kModes.begin(), kModes.end(), [&](const auto& mode) {
    return mode[0] == width && mode[1] == height;
  });
  if (!known) {
    throw std::invalid_argument(
        "CameraModel.baxter_hand: " + std::to_string(width) + "x" + std::to_string(height) +
        " is not a Baxter hand-camera mode (1280x800, 960x600, 640x400, 480x300, 384x240, "
        "320x200)");
  }
  const CameraModel sensor(kSensorWidth, kSensorHeight, kBaxterFx, kBaxterFy, kBaxterSensorCx,
                           kBaxterSensorCy, kBaxterDistortion);
  return sensor.window((kSensorWidth - width) / 2, (kSensorHeight - height) / 2, width, height);
}

CameraModel CameraModel::window(int x0, int y0, int width, int height) const {
  require(width > 0 && height > 0, "window must not be empty");
  // In 64 bits: x0 + width must not overflow on the way to being rejected.
  require(x0 >= 0 && y0 >= 0 && static_cast<long long>(x0) + width <= this->width() &&
              static_cast<long long>(y0) + height <= this->height(),
          "window leaves the " + std::to_string(this->width()) + "x" +
              std::to_string(this->height()) + " image");
  return CameraModel(width, height, fx(), fy(), cx() - x0, cy() - y0, distortion_);
}

CameraModel CameraModel::scaled(double factor) const {
  require(std::isfinite(factor) && factor > 0.0, "scale factor must be positive");
  const double wf = std::round(width() * factor), hf = std::round(height() * factor);
  require(wf > 0.0 && hf > 0.0, "scaled image would be empty");
  // Compared as doubles: a huge factor must be refused, not overflow the conversion to int.
  require(wf <= kMaxImageSide && hf <= kMaxImageSide,
          "scaled image would exceed " + std::to_string(kMaxImageSide) + " pixels a side");
  const int w = static_cast<int>(wf), h = static_cast<int>(hf);
  return CameraModel(w, h, fx() * factor, fy() * factor, (cx() + 0.5) * factor - 0.5,
                     (cy() + 0.5) * factor - 0.5, distortion_);
}

Eigen::Matrix3d CameraModel::intrinsic_matrix() const {
  Eigen::Matrix3d K;
  K << fx(), 0.0, cx(), 0.0, fy(), cy(), 0.0, 0.0, 1.0;
  return K;
}

double CameraModel::radial_factor(double r2) const {
  const Distortion& k = distortion_;
  return 1.0 + r2 * (k.k1 + r2 * (k.k2 + r2 * k.k3));
}

Eigen::Vector2d CameraModel::distort(const Eigen::Vector2d& normalized) const {
  const Eigen::Vector2d d =
      distort_normalized(distortion_, normalized.x(), normalized.y(), nullptr);
  return {fx() * d.x() + cx(), fy() * d.y() + cy()};
}

Eigen::Vector2d CameraModel::undistort(const Eigen::Vector2d& pixel) const {
  const double xd = (pixel.x() - cx()) / fx();
  const double yd = (pixel.y() - cy()) / fy();
  if (distortion_.is_zero()) return {xd, yd};
  // Start from the radial inverse at first order, then Newton on the full map.
  double x = xd / radial_factor(xd * xd + yd * yd);
  double y = yd / radial_factor(xd * xd + yd * yd);
  for (int iteration = 0; iteration < 20; ++iteration) {
    Jacobian2 j{};
    const Eigen::Vector2d d = distort_normalized(distortion_, x, y, &j);
    const double ex = d.x() - xd, ey = d.y() - yd;
    const double det = j.a * j.d - j.b * j.c;
    if (det == 0.0) break;
    const double dx = (j.d * ex - j.b * ey) / det;
    const double dy = (-j.c * ex + j.a * ey) / det;
    x -= dx;
    y -= dy;
    if (dx * dx + dy * dy < 1e-26) break;
  }
  return {x, y};
}

bool CameraModel::project(const Eigen::Vector3d& p_CameraPoint, Eigen::Vector2d* pixel) const {
  if (!(p_CameraPoint.z() > 0.0)) return false;
  const Eigen::Vector2d n = p_CameraPoint.head<2>() / p_CameraPoint.z();
  if (n.squaredNorm() > max_radius_ * max_radius_) return false;
  *pixel = distort(n);
  return true;
}

Eigen::Vector3d CameraModel::back_project(const Eigen::Vector2d& pixel, double depth) const {
  const Eigen::Vector2d n = undistort(pixel);
  return {n.x() * depth, n.y() * depth, depth};
}

Eigen::Vector3d CameraModel::ray(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d n = undistort(pixel);
  return Eigen::Vector3d(n.x(), n.y(), 1.0).normalized();
}

Eigen::Vector2d CameraModel::field_of_view() const {
  const double mid_y = (height() - 1) / 2.0, mid_x = (width() - 1) / 2.0;
  const Eigen::Vector2d left = undistort({-0.5, mid_y}), right = undistort({width() - 0.5, mid_y});
  const Eigen::Vector2d top = undistort({mid_x, -0.5}), bottom = undistort({mid_x, height() - 0.5});
  return {std::atan(right.x()) - std::atan(left.x()), std::atan(bottom.y()) - std::atan(top.y())};
}

std::string CameraModel::describe() const {
  std::ostringstream s;
  s << "CameraModel(" << width() << "x" << height() << ", fx=" << fx() << ", fy=" << fy()
    << ", cx=" << cx() << ", cy=" << cy();
  if (!distortion_.is_zero()) {
    s << ", distortion=[" << distortion_.k1 << ", " << distortion_.k2 << ", " << distortion_.p1
      << ", " << distortion_.p2 << ", " << distortion_.k3 << "]";
  }
  s << ")";
  return s.str();
}

}  // namespace cogbaxter::vision
