#pragma once
// Stage 4 of the detector: the glyph's identity. Ink coverage on a kGrid x kGrid grid over the
// label's decoding square is compared (normalised cross-correlation) with each alphabet glyph
// in its four quarter turns; a printable glyph outside the alphabet that matches better makes
// the symbol unknown.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "vision/detector_model.h"
#include "vision/frame_sampler.h"

namespace cogbaxter::vision::glyph_decode {

constexpr int kGrid = 16;  // cells per side
constexpr int kCells = kGrid * kGrid;

/// Zero mean, unit norm, in place; false if the grid is flat (nothing printed).
bool normalize(float* cells);

/// Largest similarity of two normalised grids over the quarter turns of the first.
double turned_similarity(const float* a, const float* b);

/// The template of a printable glyph, or nothing (empty cells) if it has no ink.
GlyphTemplate make_template(std::int32_t code_point);

/// Ink coverage over the glyph grid of the label seen through `label_to_pixel` (label units
/// to pixels), 0 for paper and 1 for ink given the measured ink and paper levels, into
/// `cells` (kCells values). Cells larger than a pixel or two are supersampled.
void sample_cells(const FrameSampler& frame, const Eigen::Matrix3d& label_to_pixel,
                  double ring_side_px, double ink, double paper, float* cells);

/// The best match of a sampled grid.
struct GlyphMatch {
  const GlyphTemplate* best = nullptr;  ///< the closest alphabet glyph
  int turn = 0;                         ///< quarter turns of the grid that match it best
  double score = 0.0;                   ///< its similarity, -1..1 (0 for a blank label)
  bool known = false;                   ///< score >= min_score and no rival matches better
};

/// Matches the grid `cells` (sampled, not normalised; normalised in place) against the
/// model's alphabet and rivals.
GlyphMatch match(const DetectorModel& model, float* cells);

}  // namespace cogbaxter::vision::glyph_decode
