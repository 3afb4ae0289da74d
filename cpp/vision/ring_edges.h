#pragma once
// Stage 2 of the detector: the ring's edges at full resolution. Points along each side of a
// quadrilateral are located to a fraction of a pixel (maximum gradient across the edge,
// parabolic peak), optionally undistorted through the camera model, and fitted with straight
// lines; the corners are the lines' intersections. Sides that are not straight (occlusion)
// fail the fit.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>
#include <vector>

#include "vision/detector_model.h"

namespace cogbaxter::vision::ring_edges {

/// How one pass of fit_sides looks for an edge.
struct EdgeSearch {
  double reach;     ///< pixels either side of the given side, along its normal
  int points;       ///< at most this many edge points per side
  double polarity;  ///< +1: the step rises outwards (outer edge), -1: falls (inner edge)
  bool normalized;  ///< fit in normalised coordinates (else pixels, and return pixels)
};

/// The fit's buffers, reused across calls (vectors keep their capacity).
struct EdgeBuffers {
  std::vector<Eigen::Vector2d> points;
  std::vector<float> residuals, sorted;
};

/// Locates an edge of the ring along each side of the quadrilateral `corners` (pixels of
/// `grey`, clockwise) as `search` says; `contrast` is the label's paper-minus-ink level, which
/// sets the smallest step taken for an edge. Sets the corners (intersections of the fitted
/// lines) in normalised coordinates (or pixels) and the RMS distance of the edge points from
/// their lines, pixels.
/// @return false if some side has too few edge points or two lines do not intersect.
bool fit_sides(const DetectorModel& model, const cv::Mat& grey, double contrast,
               const std::array<Eigen::Vector2d, 4>& corners, const EdgeSearch& search,
               EdgeBuffers* buffers, std::array<Eigen::Vector2d, 4>* normalized, double* rms);

}  // namespace cogbaxter::vision::ring_edges
