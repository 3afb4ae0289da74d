#pragma once
// Stage 1 of the detector: candidate quadrilaterals, on the frame decimated by an integer
// factor (area average). Min and max over 4x4 tiles and their 3x3 neighbourhoods; tiles
// without ink-on-paper contrast (a large max-min difference *and* a dark minimum relative to
// the maximum) are ignored, which is what makes frames without labels cheap; the rest is
// thresholded between the two, and the outer boundaries of dark regions (at any nesting depth)
// that simplify to convex quadrilaterals are kept.

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include "vision/blobs.h"

namespace cogbaxter::vision {

/// A plausible label ring: four corners in full-resolution pixels, clockwise in the image.
struct Candidate {
  std::array<Eigen::Vector2d, 4> corners;
};

namespace candidates {

constexpr int kTile = 4;  // candidate-stage tiles, decimated pixels
/// Smallest decimated frame side the tiles' 3x3 neighbourhoods need.
constexpr int kMinFrameSide = 3 * kTile;

/// The stage's buffers, reused across frames (vectors keep their capacity).
struct Buffers {
  cv::Mat decimated;
  cv::Mat binary;
  std::vector<std::uint8_t> tile_min, tile_max, tile_thr, column_min, column_max;
  std::vector<std::uint8_t> spread_min, spread_max, tile_ink;
  BlobFinder blob_finder;
  std::vector<cv::Point> boundary;
};

/// The threshold table (built once per process, on first use).
const std::uint8_t* threshold_table();

/// The candidates of `grey` (the full-resolution frame) into `out`; returns the number of
/// tiles with ink-on-paper contrast (0 means nothing was looked for).
int find(const cv::Mat& grey, int decimation, double min_contrast, Buffers* buffers,
         std::vector<Candidate>* out);

}  // namespace candidates
}  // namespace cogbaxter::vision
