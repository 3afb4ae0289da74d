#pragma once
// The pose of a planar square of known size from its image, in normalised (undistorted) image
// coordinates. This replaces calib3d's solvePnP for the one case the detector needs:
//
//  1. the homography from the square's plane to the image (4-point DLT);
//  2. the analytic infinitesimal-plane pose at the square's centre (the construction of
//     Collins and Bartoli's IPPE): the homography's Jacobian there fixes the first two columns
//     of the rotation up to the two-fold planar ambiguity, giving two candidate poses;
//  3. a few Gauss-Newton steps on the reprojection error of every model point, from each
//     candidate; the better one wins.
//
// Model points live in the square's frame F: the plane z = 0, the square centred at the
// origin, x and y along its edges, z = x cross y. With the corner order of the detector
// (top-left, top-right, bottom-right, bottom-left of the upright glyph, y up), F's z axis
// points out of the face, towards a camera that sees the face's front.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

namespace cogbaxter::vision {

/// A 3x3 homography H with q ~ H [m; 1] for the 4 correspondences m_i -> q_i.
/// @return false if the points are degenerate (three collinear, coincident).
bool homography_from_4(const std::array<Eigen::Vector2d, 4>& model,
                       const std::array<Eigen::Vector2d, 4>& image, Eigen::Matrix3d* H);

/// The model corners of a square of edge `side` in the detector's order: top-left (-h, h),
/// top-right (h, h), bottom-right (h, -h), bottom-left (-h, -h), with h = side / 2.
std::array<Eigen::Vector2d, 4> square_corners(double side);

/// Result of a planar pose estimate.
struct PlanarPose {
  Eigen::Isometry3d X_CameraModel = Eigen::Isometry3d::Identity();
  /// Root-mean-square reprojection error over the points, normalised image units.
  double rms = 0.0;
  /// The same for the other (rejected) branch of the planar ambiguity; a ratio close to 1
  /// means the tilt of the plane is poorly determined.
  double rms_alternative = 0.0;
  /// The rejected branch's pose.
  Eigen::Isometry3d X_CameraModel_alternative = Eigen::Isometry3d::Identity();
  bool ok = false;
};

/// The pose of the planar model points `model` (in F's plane z = 0) seen at normalised image
/// points `image`, both of length n >= 4; the first four must be the corners of a non-degenerate
/// quadrilateral (they seed the homography). `iterations` Gauss-Newton steps refine each branch.
/// @return ok = false if the homography is degenerate or the points are not in front of the
///         camera for either branch.
PlanarPose planar_pose(const Eigen::Vector2d* model, const Eigen::Vector2d* image, int n,
                       int iterations = 6);

/// The pose of a square of edge `side` from its four corners (detector order) in normalised
/// image coordinates.
PlanarPose square_pose(const std::array<Eigen::Vector2d, 4>& corners, double side,
                       int iterations = 6);

}  // namespace cogbaxter::vision
