#pragma once
// Stage 3 of the detector: verification. The ring must be dark and the paper outside and
// inside it light all the way round, or the face is treated as partially occluded; and a
// candidate lying inside the ring of a face already found is that face's glyph.

#include <Eigen/Core>

#include <array>
#include <vector>

#include "vision/detection.h"
#include "vision/frame_sampler.h"

namespace cogbaxter::vision::label_check {

/// Grey levels sampled on the label's bands: the ring, and the paper on both sides of it.
struct BandLevels {
  double ink = 0.0;        ///< median of the ring's samples
  double paper = 0.0;      ///< median of the paper's samples
  float ring_max = 0.0f;   ///< the lightest ring sample
  float paper_min = 0.0f;  ///< the darkest paper sample
};

/// Samples the ring and the paper on both sides of it through a label-to-pixel homography,
/// `per_side` points on each side of each band.
BandLevels sample_bands(const FrameSampler& frame, const Eigen::Matrix3d& label_to_pixel,
                        int per_side);

/// Whether every sample a label with these corners could need (its paper, with a margin for
/// coarse corners) lies inside a cols x rows frame, so that sampling needs no clamping.
bool within_frame(const std::array<Eigen::Vector2d, 4>& corners, int cols, int rows);

/// Whether the quadrilateral `corners` lies wholly inside the ring of one of `found`.
bool inside_found_ring(const std::array<Eigen::Vector2d, 4>& corners,
                       const std::vector<Detection>& found);

}  // namespace cogbaxter::vision::label_check
