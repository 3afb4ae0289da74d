#include "vision/glyph_decode.h"

#include <algorithm>
#include <cmath>

#include "vision/glyph_atlas.h"
#include "vision/image_kernels.h"
#include "vision/label.h"

namespace cogbaxter::vision::glyph_decode {

namespace {

// A non-alphabet glyph must beat the best alphabet glyph by this much to make a symbol
// unknown: blur and distance make near-twins (C and G, O and Q) score alike, and a small
// margin keeps the alphabet's letters from being lost to them.
constexpr double kRivalMargin = 0.02;

// Quarter turn of a grid: the grid as sampled when the corner order starts one corner later
// (new top-left = old top-right).
void quarter_turn(const float* in, float* out) {
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) out[i * kGrid + j] = in[j * kGrid + (kGrid - 1 - i)];
  }
}

float dot(const float* a, const float* b) { return kernels::dot(a, b, kCells); }

}  // namespace

bool normalize(float* cells) {
  double mean = 0.0;
  for (int i = 0; i < kCells; ++i) mean += cells[i];
  mean /= kCells;
  double norm = 0.0;
  for (int i = 0; i < kCells; ++i) {
    cells[i] = static_cast<float>(cells[i] - mean);
    norm += static_cast<double>(cells[i]) * cells[i];
  }
  norm = std::sqrt(norm);
  // Also false for a grid holding NaN (norm NaN): nothing can be matched against it.
  if (!(norm >= 1e-6)) return false;
  for (int i = 0; i < kCells; ++i) cells[i] = static_cast<float>(cells[i] / norm);
  return true;
}

double turned_similarity(const float* a, const float* b) {
  float turned[kCells], next[kCells];
  std::copy(a, a + kCells, turned);
  double best = -1.0;
  for (int r = 0; r < 4; ++r) {
    best = std::max(best, static_cast<double>(dot(turned, b)));
    quarter_turn(turned, next);
    std::copy(next, next + kCells, turned);
  }
  return best;
}

GlyphTemplate make_template(std::int32_t code_point) {
  const GlyphAtlas& atlas = GlyphAtlas::printable_ascii();
  GlyphTemplate t{
      code_point, atlas.cells(code_point, kGrid, label::kDecodeSpan / label::kGlyphBox), {}};
  if (!normalize(t.cells.data())) t.cells.clear();
  return t;
}

void sample_cells(const FrameSampler& frame, const Eigen::Matrix3d& label_to_pixel,
                  double ring_side_px, double ink, double paper, float* cells) {
  const double cell = label::kDecodeSpan / kGrid;
  const double cell_px = ring_side_px / label::kRingOuter * cell;
  const int sub = cell_px > 2.5 ? 2 : 1;
  const float scale = static_cast<float>(1.0 / (paper - ink));
  const float step = static_cast<float>(cell / sub);
  const float u0 = static_cast<float>(-label::kDecodeSpan / 2 + 0.5 * cell / sub);
  const float v0 = static_cast<float>(label::kDecodeSpan / 2 - 0.5 * cell / sub);
  const Eigen::Matrix3f Hf = label_to_pixel.cast<float>();
  const int n = kGrid * sub;
  std::fill(cells, cells + kCells, 0.0f);
  const cv::Mat& grey = *frame.grey;
  for (int i = 0; i < n; ++i) {
    // Along a row of samples the homography's numerators and denominator are linear.
    const float v = v0 - step * i;
    float X = Hf(0, 0) * u0 + Hf(0, 1) * v + Hf(0, 2);
    float Y = Hf(1, 0) * u0 + Hf(1, 1) * v + Hf(1, 2);
    float Z = Hf(2, 0) * u0 + Hf(2, 1) * v + Hf(2, 2);
    const float dX = Hf(0, 0) * step, dY = Hf(1, 0) * step, dZ = Hf(2, 0) * step;
    float* row = cells + (i / sub) * kGrid;
    if (frame.inside) {
      const std::uint8_t* data = grey.ptr<std::uint8_t>();
      const std::size_t stride = grey.step[0];
      for (int j = 0; j < n; ++j, X += dX, Y += dY, Z += dZ) {
        row[j / sub] += bilinear_inside(data, stride, X / Z, Y / Z);
      }
    } else {
      for (int j = 0; j < n; ++j, X += dX, Y += dY, Z += dZ) {
        row[j / sub] += bilinear_clamped(grey, X / Z, Y / Z);
      }
    }
  }
  const float per_cell = 1.0f / static_cast<float>(sub * sub);
  for (int k = 0; k < kCells; ++k)
    cells[k] = (static_cast<float>(paper) - cells[k] * per_cell) * scale;
}

GlyphMatch match(const DetectorModel& model, float* cells) {
  const std::vector<GlyphTemplate>& templates = model.templates();
  const std::vector<GlyphTemplate>& rivals = model.rivals();
  const double min_score = model.config().min_score;
  GlyphMatch result;
  result.best = &templates.front();
  if (!normalize(cells)) {  // a blank label, nothing printed: it matches nothing (score 0)
    result.known = result.score >= min_score;
    return result;
  }
  bool rival_wins = false;
  float turned[4][kCells];
  std::copy(cells, cells + kCells, turned[0]);
  for (int r = 1; r < 4; ++r) quarter_turn(turned[r - 1], turned[r]);
  double best_score = -2.0;
  for (const GlyphTemplate& t : templates) {
    for (int r = 0; r < 4; ++r) {
      const double score = dot(turned[r], t.cells.data());
      if (score > best_score) {
        best_score = score;
        result.turn = r;
        result.best = &t;
      }
    }
  }
  // Only rivals close enough to the best glyph can beat it: if the grid is within angle a
  // of the glyph and of a rival, the two are within 2a, i.e. similarity >= 2 s^2 - 1.
  const double bound = 2.0 * best_score * best_score - 1.0;
  for (std::size_t i = 0; best_score >= min_score && i < rivals.size() && !rival_wins; ++i) {
    if (result.best->rival_similarity[i] < bound) continue;
    for (int r = 0; r < 4 && !rival_wins; ++r) {
      rival_wins = dot(turned[r], rivals[i].cells.data()) > best_score + kRivalMargin;
    }
  }
  result.score = best_score;
  result.known = best_score >= min_score && !rival_wins;
  return result;
}

}  // namespace cogbaxter::vision::glyph_decode
