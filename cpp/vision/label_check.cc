#include "vision/label_check.h"

#include <algorithm>
#include <cstdint>

#include "vision/label.h"

namespace cogbaxter::vision::label_check {

namespace {

// Band centres of the label (distance from the centre in label units, max(|u|, |v|)).
constexpr double kRingBand = (label::kRingOuter + label::kRingInner) / 4;
constexpr double kMarginBand = (label::kPaper + label::kRingOuter) / 4;
constexpr double kInnerBand = (label::kRingInner + label::kGlyphBox) / 4 + 0.01;

}  // namespace

bool within_frame(const std::array<Eigen::Vector2d, 4>& corners, int cols, int rows) {
  // The label's paper reaches 0.9 / 0.7 of the ring's size; 12 pixels cover coarse corners.
  const Eigen::Vector2d centre = centre_of(corners);
  double reach = 0.0;
  for (const Eigen::Vector2d& c : corners) reach = std::max(reach, (c - centre).norm());
  reach = reach * (label::kPaper / label::kRingOuter) + 12.0;
  return centre.x() - reach >= 0.0 && centre.y() - reach >= 0.0 && centre.x() + reach < cols - 1 &&
         centre.y() + reach < rows - 1;
}

BandLevels sample_bands(const FrameSampler& frame, const Eigen::Matrix3d& label_to_pixel,
                        int per_side) {
  // Grey-level histograms of the ring's samples and the paper's: their medians are the ink
  // and paper levels, to half a grey level.
  std::uint16_t ring[256] = {}, paper[256] = {};
  float ring_max = 0.0f, paper_min = 255.0f;
  static const float cu[5] = {-1, 1, 1, -1, -1}, cv[5] = {1, 1, -1, -1, 1};
  const Eigen::Matrix3f H = label_to_pixel.cast<float>();
  const float bands[3] = {static_cast<float>(kRingBand), static_cast<float>(kMarginBand),
                          static_cast<float>(kInnerBand)};
  for (int b = 0; b < 3; ++b) {
    for (int k = 0; k < 4; ++k) {
      // Along a side of the band the homography's numerators and denominator are linear.
      const float d = bands[b];
      const float u0 = d * cu[k], v0 = d * cv[k];
      const float du = d * (cu[k + 1] - cu[k]) / per_side, dv = d * (cv[k + 1] - cv[k]) / per_side;
      float X = H(0, 0) * (u0 + 0.5f * du) + H(0, 1) * (v0 + 0.5f * dv) + H(0, 2);
      float Y = H(1, 0) * (u0 + 0.5f * du) + H(1, 1) * (v0 + 0.5f * dv) + H(1, 2);
      float Z = H(2, 0) * (u0 + 0.5f * du) + H(2, 1) * (v0 + 0.5f * dv) + H(2, 2);
      const float dX = H(0, 0) * du + H(0, 1) * dv, dY = H(1, 0) * du + H(1, 1) * dv;
      const float dZ = H(2, 0) * du + H(2, 1) * dv;
      for (int i = 0; i < per_side; ++i, X += dX, Y += dY, Z += dZ) {
        const float value = frame(X / Z, Y / Z);
        const int bin = std::min(255, static_cast<int>(value + 0.5f));
        if (b == 0) {
          ++ring[bin];
          ring_max = std::max(ring_max, value);
        } else {
          ++paper[bin];
          paper_min = std::min(paper_min, value);
        }
      }
    }
  }
  auto median = [](const std::uint16_t* histogram, int count) {
    int below = 0, bin = 0;
    while (bin < 255 && below + histogram[bin] <= count / 2) below += histogram[bin++];
    return static_cast<double>(bin);
  };
  return {median(ring, 4 * per_side), median(paper, 8 * per_side), ring_max, paper_min};
}

bool inside_found_ring(const std::array<Eigen::Vector2d, 4>& corners,
                       const std::vector<Detection>& found) {
  // The hole of a found ring: its refined corners shrunk about their centre to the ring's
  // inner edge (perspective shifts that by a fraction of a pixel at a label's size). A glyph
  // candidate's corners lie within the glyph box, well inside it; no other label can.
  constexpr double kHole = label::kRingInner / label::kRingOuter;
  return std::any_of(found.begin(), found.end(), [&](const Detection& d) {
    const Eigen::Vector2d centre = centre_of(d.corners);
    std::array<Eigen::Vector2d, 4> hole;
    for (int k = 0; k < 4; ++k) hole[k] = centre + kHole * (d.corners[k] - centre);
    for (const Eigen::Vector2d& p : corners) {
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d edge = hole[(k + 1) % 4] - hole[k], to = p - hole[k];
        // Clockwise in the image (y down): the inside is where this cross product is positive.
        if (edge.x() * to.y() - edge.y() * to.x() <= 0.0) return false;
      }
    }
    return true;
  });
}

}  // namespace cogbaxter::vision::label_check
