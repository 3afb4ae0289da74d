#include "vision/ring_edges.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cogbaxter::vision::ring_edges {

namespace {

constexpr int kMaxSteps = 48;             // edge search samples across a side
constexpr double kMinEdgeFraction = 0.6;  // of the points sampled on a side
constexpr double kMinEdgeStep = 0.35;     // of the ring's contrast, over two pixels
constexpr double kFarCorner = 1e6;        // pixels from the frame's origin

// A line n . x = c in normalised image coordinates, fitted by total least squares.
struct Line {
  Eigen::Vector2d n;
  double c;
};

Line fit_line(const Eigen::Vector2d* points, int count) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i = 0; i < count; ++i) centroid += points[i];
  centroid /= count;
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d d = points[i] - centroid;
    sxx += d.x() * d.x();
    sxy += d.x() * d.y();
    syy += d.y() * d.y();
  }
  // The normal is the scatter's minor axis: at angle theta + pi/2, where the major axis is at
  // theta = atan2(2 sxy, sxx - syy) / 2; its cosine and sine follow from those of 2 theta.
  const double a = sxx - syy, b = 2.0 * sxy;
  const double r = std::sqrt(a * a + b * b);
  const double cos2 = r > 0.0 ? a / r : 1.0;
  const double c = std::sqrt(std::max(0.0, 0.5 * (1.0 + cos2)));
  const double s = std::copysign(std::sqrt(std::max(0.0, 0.5 * (1.0 - cos2))), b);
  const Eigen::Vector2d n(-s, c);
  return {n, n.dot(centroid)};
}

bool intersect(const Line& a, const Line& b, Eigen::Vector2d* p) {
  const double det = a.n.x() * b.n.y() - a.n.y() * b.n.x();
  if (std::abs(det) < 1e-12) return false;
  *p = {(a.c * b.n.y() - a.n.y() * b.c) / det, (a.n.x() * b.c - a.c * b.n.x()) / det};
  return true;
}

float median_of(std::vector<float>* values) {
  auto mid = values->begin() + static_cast<std::ptrdiff_t>(values->size() / 2);
  std::nth_element(values->begin(), mid, values->end());
  return *mid;
}

}  // namespace

bool fit_sides(const DetectorModel& model, const cv::Mat& grey, double contrast,
               const std::array<Eigen::Vector2d, 4>& corners, const EdgeSearch& search,
               EdgeBuffers* buffers, std::array<Eigen::Vector2d, 4>* normalized, double* rms) {
  // Lines are fitted in normalised coordinates (where the sides are straight despite the lens)
  // or, for the rough first pass, in pixels; residuals are reported in pixels either way.
  // Corners this far off the frame leave almost no side on it, so the fit would fail anyway;
  // refusing them first keeps every conversion to int below in range.
  for (const Eigen::Vector2d& c : corners) {
    if (!(std::abs(c.x()) <= kFarCorner && std::abs(c.y()) <= kFarCorner)) return false;
  }
  const double to_pixels = search.normalized ? model.camera().fx() : 1.0;
  const int polarity = search.polarity > 0 ? 1 : -1;
  // A step of the ring over two pixels is most of the contrast; this keeps noise out.
  const int threshold = std::max(1, static_cast<int>(std::lround(kMinEdgeStep * contrast)));
  const std::uint8_t* data = grey.ptr<std::uint8_t>();
  const std::ptrdiff_t row_step = static_cast<std::ptrdiff_t>(grey.step[0]);
  Line lines[4];
  double sum_sq = 0.0;
  int total = 0;
  for (int side = 0; side < 4; ++side) {
    const Eigen::Vector2d a = corners[side], b = corners[(side + 1) % 4];
    const Eigen::Vector2d d = b - a;
    const double length = d.norm();
    if (!(length > 2.0)) return false;
    // Profiles run along the image axis nearest the side's normal (columns for a side nearer
    // horizontal, rows otherwise), so that every sample is a whole pixel: u is the coordinate
    // along the side's axis, v the one across it.
    const bool columns = std::abs(d.x()) >= std::abs(d.y());
    const double au = columns ? a.x() : a.y(), av = columns ? a.y() : a.x();
    const double du = columns ? d.x() : d.y(), dv = columns ? d.y() : d.x();
    const double slope = dv / du;  // |slope| <= 1
    // The v component of the outward normal (d.y, -d.x) / length of a clockwise quadrilateral.
    const double out_v = (columns ? -d.x() : d.y()) / length;
    const int sign = (out_v > 0 ? 1 : -1) * polarity;
    // Steps are looked for within `half` - 1 pixels of the side, along the axis.
    const int half = std::clamp(static_cast<int>(std::lround(search.reach / std::abs(out_v))), 2,
                                kMaxSteps / 2 - 2);
    const std::ptrdiff_t stride = columns ? row_step : 1;
    const int extent_u = columns ? grey.cols : grey.rows;
    const int extent_v = columns ? grey.rows : grey.cols;
    const double u0 = au + 0.1 * du, u1 = au + 0.9 * du;
    const int ub = static_cast<int>(std::ceil(std::min(u0, u1)));
    const int ue = static_cast<int>(std::floor(std::max(u0, u1)));
    const int available = ue - ub + 1;
    if (available < 4) return false;
    const int count = std::min(search.points, available);
    buffers->points.clear();
    for (int j = 0; j < count; ++j) {
      const int u = ub + (2 * j + 1) * available / (2 * count);
      const double v_line = av + (u - au) * slope;
      const int centre = static_cast<int>(std::floor(v_line + 0.5));
      // The profile, cut at the frame's border.
      const int v0 = std::max(0, centre - half - 1);
      const int n = std::min(extent_v, centre + half + 2) - v0;
      if (u < 0 || u >= extent_u || n < 5) continue;  // off the frame
      const std::uint8_t* p = columns ? data + v0 * row_step + u : data + u * row_step + v0;
      // The wanted step rises away from the ring: outwards for the ring's outer edge (dark
      // ring, light paper outside), inwards for its inner edge. Of the strong steps, the one
      // nearest the expected place: the face's edge, what lies beyond it or the glyph can
      // step as much or more, but a few pixels further off. The gradient (over two pixels)
      // is taken on the fly, straight from the frame.
      auto gradient_at = [&](int i) { return sign * (p[(i + 1) * stride] - p[(i - 1) * stride]); };
      int before = gradient_at(1), here = gradient_at(2);
      int best = -1, best_distance = n, g0 = 0, g1 = 0, g2 = 0;
      for (int i = 2; i + 2 < n; ++i) {  // peaks with both neighbours, for the sub-pixel fit
        const int after = gradient_at(i + 1);
        if (here >= threshold && here >= before && here >= after) {
          const int distance = std::abs(v0 + i - centre);
          if (distance < best_distance || (distance == best_distance && here > g1)) {
            best = i, best_distance = distance, g0 = before, g1 = here, g2 = after;
          }
        }
        before = here;
        here = after;
      }
      if (best < 0) continue;  // no edge
      const double curvature = g0 - 2 * g1 + g2;
      const double offset =
          curvature < 0 ? std::clamp(0.5 * (g0 - g2) / curvature, -0.5, 0.5) : 0.0;
      const double v = v0 + best + offset;
      const Eigen::Vector2d edge = columns ? Eigen::Vector2d(u, v) : Eigen::Vector2d(v, u);
      buffers->points.push_back(search.normalized ? model.undistort(edge) : edge);
    }
    const auto needed = static_cast<std::size_t>(std::ceil(kMinEdgeFraction * count));
    if (buffers->points.size() < needed) return false;
    // Fit, drop points far from the line (a speck of noise, a glint), fit again.
    Line line = fit_line(buffers->points.data(), static_cast<int>(buffers->points.size()));
    buffers->residuals.clear();
    for (const Eigen::Vector2d& p : buffers->points) {
      buffers->residuals.push_back(
          static_cast<float>(std::abs(line.n.dot(p) - line.c) * to_pixels));
    }
    buffers->sorted = buffers->residuals;
    const double spread = std::max(0.25, 1.4826 * static_cast<double>(median_of(&buffers->sorted)));
    std::size_t kept = 0;
    for (std::size_t i = 0; i < buffers->points.size(); ++i) {
      if (buffers->residuals[i] <= 3.0 * spread) buffers->points[kept++] = buffers->points[i];
    }
    if (kept < needed) return false;
    line = fit_line(buffers->points.data(), static_cast<int>(kept));
    for (std::size_t i = 0; i < kept; ++i) {
      const double r = (line.n.dot(buffers->points[i]) - line.c) * to_pixels;
      sum_sq += r * r;
    }
    total += static_cast<int>(kept);
    lines[side] = line;
  }
  *rms = std::sqrt(sum_sq / total);
  for (int k = 0; k < 4; ++k) {
    if (!intersect(lines[(k + 3) % 4], lines[k], &(*normalized)[k])) return false;
  }
  return true;
}

}  // namespace cogbaxter::vision::ring_edges
