#pragma once
// The camera model shared by the renderer and the detector: a pinhole camera with plumb-bob
// (Brown-Conrady, OpenCV order k1 k2 p1 p2 k3) lens distortion, in the OpenCV optical frame
// (z along the optical axis, x to the right of the image, y down). Pixel coordinates put the
// centre of the top-left pixel at (0, 0), as OpenCV does.
//
// Coordinates have three names here: a point p_CameraPoint in the camera frame (metres); its
// normalised image coordinates (x/z, y/z), the ideal pinhole image at focal length 1; and its
// pixel, the normalised coordinates distorted by the lens and scaled by the intrinsics.

#include <Eigen/Core>

#include <array>
#include <string>

#include "common/pinhole.h"

namespace cogbaxter::vision {

/// Plumb-bob distortion coefficients in OpenCV's order. All zero means an ideal pinhole.
struct Distortion {
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;

  bool is_zero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0; }
  std::array<double, 5> as_array() const { return {k1, k2, p1, p2, k3}; }
};

/// An immutable camera: image size, intrinsics and distortion.
///
/// Distortion polynomials are only meaningful over the field they were calibrated on; beyond it
/// they can fold back and map far-away directions into the image. The model therefore computes,
/// at construction, the largest normalised radius `max_radius()` that the image's corners need
/// (plus a margin) and requires the radial distortion to be monotonic up to it. Projection
/// refuses directions beyond that radius.
class CameraModel {
 public:
  /// @throws std::invalid_argument if the size or focal lengths are not positive, any value is
  ///         not finite, or the distortion is not invertible over the image.
  CameraModel(int width, int height, double fx, double fy, double cx, double cy,
              const Distortion& distortion = {});
  /// The same from the project's pinhole intrinsics (common/pinhole.h).
  /// @throws std::invalid_argument as above, or if the image exceeds kMaxImageSide a side or
  ///         kMaxImagePixels in all.
  explicit CameraModel(const PinholeIntrinsics& intrinsics, const Distortion& distortion = {});

  /// Baxter's hand camera in one of its six modes (1280x800, 960x600, 640x400, 480x300,
  /// 384x240, 320x200). Each mode is a centred window of the 1280x800 sensor at full pixel
  /// resolution, as the robot's published camera_info says (640x400 is reported with ROI offset
  /// (320, 200) and binning 1): the focal lengths and distortion are those of the 640x400
  /// calibration, and the principal point moves with the window.
  /// @throws std::invalid_argument if (width, height) is not one of the modes.
  static CameraModel baxter_hand(int width = 640, int height = 400);

  /// The sub-image with top-left pixel (x0, y0) and the given size: same optics, shifted
  /// principal point.
  /// @throws std::invalid_argument if the window is empty or leaves the image.
  CameraModel window(int x0, int y0, int width, int height) const;

  /// The same optics resampled to `factor` times the resolution (factor 0.5 is 2x2 binning).
  /// Pixel centres are kept consistent: cx' = (cx + 0.5) * factor - 0.5.
  /// @throws std::invalid_argument if factor is not positive or the image would be empty.
  CameraModel scaled(double factor) const;

  const PinholeIntrinsics& intrinsics() const { return intrinsics_; }
  int width() const { return intrinsics_.width; }
  int height() const { return intrinsics_.height; }
  double fx() const { return intrinsics_.fx; }
  double fy() const { return intrinsics_.fy; }
  double cx() const { return intrinsics_.cx; }
  double cy() const { return intrinsics_.cy; }
  const Distortion& distortion() const { return distortion_; }
  /// The 3x3 intrinsic matrix K.
  Eigen::Matrix3d intrinsic_matrix() const;
  /// Largest normalised radius for which projection is defined (covers the whole image).
  double max_radius() const { return max_radius_; }

  /// Normalised (undistorted) image coordinates to a pixel, through the lens distortion.
  Eigen::Vector2d distort(const Eigen::Vector2d& normalized) const;
  /// A pixel to normalised (undistorted) image coordinates: the inverse of distort(), by Newton
  /// iterations (converges to about 1e-12 for every pixel of the image and a margin around it).
  Eigen::Vector2d undistort(const Eigen::Vector2d& pixel) const;

  /// The pixel of a point in the camera frame.
  /// @return false (pixel untouched) if the point is not in front of the camera or its
  ///         direction is beyond max_radius().
  bool project(const Eigen::Vector3d& p_CameraPoint, Eigen::Vector2d* pixel) const;
  /// The point at depth `depth` (its z in the camera frame) seen at `pixel`.
  Eigen::Vector3d back_project(const Eigen::Vector2d& pixel, double depth) const;
  /// The unit-length direction of the ray through `pixel`, in the camera frame.
  Eigen::Vector3d ray(const Eigen::Vector2d& pixel) const;

  /// Horizontal and vertical field of view (radians), through the image edges' midpoints.
  Eigen::Vector2d field_of_view() const;

  /// A one-line description, for repr() and error messages.
  std::string describe() const;

 private:
  double radial_factor(double r2) const;

  PinholeIntrinsics intrinsics_;
  Distortion distortion_;
  double max_radius_ = 0.0;
};

}  // namespace cogbaxter::vision
