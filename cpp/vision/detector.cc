#include "vision/detector.h"

#include <opencv2/imgproc.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "vision/glyph_atlas.h"
#include "vision/label.h"
#include "vision/square_pose.h"

namespace cogbaxter::vision {

namespace {

constexpr int kGrid = 16;           // glyph sampling grid, cells per side
constexpr int kCells = kGrid * kGrid;
constexpr int kTile = 4;            // candidate-stage tiles, decimated pixels
constexpr double kDarkRatio = 0.4;  // a tile region holds ink if its min <= this * its max
// Thresholds sit between a region's darkest and brightest values in the log domain (offset
// by kLogOffset grey levels so that noise near black does not dominate), a little towards the
// bright end: reflectance ratios, not differences, separate ink from paper under uneven light.
constexpr double kLogOffset = 8.0;
constexpr double kLogFraction = 0.6;
// Two glyphs more similar than this under some quarter turn cannot be told apart reliably.
constexpr double kIndistinguishable = 0.95;
// A non-alphabet glyph must beat the best alphabet glyph by this much to make a symbol
// unknown: blur and distance make near-twins (C and G, O and Q) score alike, and a small
// margin keeps the alphabet's letters from being lost to them.
constexpr double kRivalMargin = 0.02;
// Band centres of the label (distance from the centre in label units, max(|u|, |v|)).
constexpr double kRingBand = (label::kRingOuter + label::kRingInner) / 4;
constexpr double kMarginBand = (label::kPaper + label::kRingOuter) / 4;
constexpr double kInnerBand = (label::kRingInner + label::kGlyphBox) / 4 + 0.01;
constexpr int kBandSamplesPerSide = 24;
// Edge fitting: points per side, search step along the normal, straightness limits.
constexpr double kStep = 0.5;
constexpr double kMaxEdgeRms = 0.75;       // pixels
constexpr double kMinEdgeFraction = 0.6;   // of the points sampled on a side

float bilinear(const cv::Mat& image, double x, double y) {
  x = std::clamp(x, 0.0, image.cols - 1.001);
  y = std::clamp(y, 0.0, image.rows - 1.001);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
  const std::uint8_t* p = image.ptr<std::uint8_t>(y0) + x0;
  const std::size_t step = image.step[0];
  const float top = p[0] + (p[1] - p[0]) * ax;
  const float bottom = p[step] + (p[step + 1] - p[step]) * ax;
  return top + (bottom - top) * ay;
}

Eigen::Vector2d apply(const Eigen::Matrix3d& H, double u, double v) {
  const Eigen::Vector3d q = H * Eigen::Vector3d(u, v, 1.0);
  return q.head<2>() / q.z();
}

// A point at "radius" d (max(|u|, |v|) = d) on the square ring of label units, parameter s in
// [0, 4) going once round: side k = floor(s) from corner k to corner k + 1 (detector order).
Eigen::Vector2d ring_point(double d, double s) {
  static const double cu[5] = {-1, 1, 1, -1, -1}, cv[5] = {1, 1, -1, -1, 1};
  const int k = static_cast<int>(s);
  const double f = s - k;
  return {d * (cu[k] + (cu[k + 1] - cu[k]) * f), d * (cv[k] + (cv[k + 1] - cv[k]) * f)};
}

// Quarter turn of a grid: the grid as sampled when the corner order starts one corner later
// (new top-left = old top-right).
void quarter_turn(const float* in, float* out) {
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) out[i * kGrid + j] = in[j * kGrid + (kGrid - 1 - i)];
  }
}

// Zero mean, unit norm; false if the grid is flat.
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
  if (norm < 1e-6) return false;
  for (int i = 0; i < kCells; ++i) cells[i] = static_cast<float>(cells[i] / norm);
  return true;
}

float dot(const float* a, const float* b) {
  float s = 0.0f;
  for (int i = 0; i < kCells; ++i) s += a[i] * b[i];
  return s;
}

// Largest similarity of two normalised grids over the quarter turns of the first.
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

// A line n . x = c in normalised image coordinates, fitted by total least squares.
struct Line {
  Eigen::Vector2d n;
  double c;
};

Line fit_line(const Eigen::Vector2d* points, int count) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (int i = 0; i < count; ++i) centroid += points[i];
  centroid /= count;
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d d = points[i] - centroid;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter);
  const Eigen::Vector2d n = eig.eigenvectors().col(0);  // smallest eigenvalue: the normal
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

Detector::Detector(const CameraModel& camera, const DetectorConfig& config)
    : camera_(camera), config_(config) {
  auto fail = [](const std::string& message) {
    throw std::invalid_argument("Detector: " + message);
  };
  if (config.alphabet.empty()) fail("alphabet must not be empty");
  if (!std::isfinite(config.block_size) || !(config.block_size > 0.0)) {
    fail("block_size must be positive, got " + std::to_string(config.block_size));
  }
  if (!std::isfinite(config.max_distance) || !(config.max_distance > 0.0)) {
    fail("max_distance must be positive, got " + std::to_string(config.max_distance));
  }
  if (config.decimation != 0 && config.decimation != 1 && config.decimation != 2 &&
      config.decimation != 4) {
    fail("decimation must be 0 (automatic), 1, 2 or 4, got " + std::to_string(config.decimation));
  }
  if (!std::isfinite(config.min_score) || config.min_score < -1.0 || config.min_score > 1.0) {
    fail("min_score must be in [-1, 1], got " + std::to_string(config.min_score));
  }
  if (!std::isfinite(config.max_view_angle) || !(config.max_view_angle > 0.0) ||
      config.max_view_angle > M_PI / 2) {
    fail("max_view_angle must be in (0, pi/2] radians, got " +
         std::to_string(config.max_view_angle));
  }
  if (!std::isfinite(config.min_contrast) || config.min_contrast < 1.0 ||
      config.min_contrast > 255.0) {
    fail("min_contrast must be in [1, 255] grey levels, got " +
         std::to_string(config.min_contrast));
  }

  const double ring_px = camera.fx() * label::kRingOuter * config.block_size / config.max_distance;
  decimation_ = config.decimation != 0 ? config.decimation : (ring_px >= 16.0 ? 2 : 1);
  if (camera.width() / decimation_ < 3 * kTile || camera.height() / decimation_ < 3 * kTile) {
    fail("image too small for decimation " + std::to_string(decimation_));
  }
  for (int v = 0; v < 256; ++v) {
    log_table_[v] = static_cast<float>(std::log(v + kLogOffset));
  }

  const GlyphAtlas& atlas = GlyphAtlas::printable_ascii();
  auto make_template = [&](std::int32_t cp) {
    Template t{cp, atlas.cells(cp, kGrid, label::kDecodeSpan / label::kGlyphBox), {}};
    if (!normalize(t.cells.data())) fail("glyph " + GlyphAtlas::name(cp) + " has no ink");
    return t;
  };
  for (std::int32_t cp : config.alphabet) {
    if (!atlas.contains(cp)) {
      fail("alphabet glyph " + GlyphAtlas::name(cp) +
           " cannot be printed on a label (printable ASCII '!' to '~')");
    }
    for (const Template& t : templates_) {
      if (t.code_point == cp) fail("alphabet lists " + GlyphAtlas::name(cp) + " twice");
    }
    Template t = make_template(cp);
    for (const Template& other : templates_) {
      const double similarity = turned_similarity(t.cells.data(), other.cells.data());
      if (similarity > kIndistinguishable) {
        fail("alphabet glyphs " + GlyphAtlas::name(other.code_point) + " and " +
             GlyphAtlas::name(cp) + " look alike under a quarter turn (similarity " +
             std::to_string(similarity) + "); a rotation-invariant detector cannot tell "
             "them apart");
      }
    }
    templates_.push_back(std::move(t));
  }
  // Every other capital letter and digit is a rival: a symbol that matches a rival better
  // than any alphabet glyph is unknown. Lower case is left out because a label scales its
  // glyph to the box, which makes o, c, s, x... the twins of O, C, S, X; so are glyphs
  // indistinguishable from an alphabet glyph (they are reported as that glyph).
  for (std::int32_t cp = 33; cp <= 126; ++cp) {
    const bool capital_or_digit = (cp >= 'A' && cp <= 'Z') || (cp >= '0' && cp <= '9');
    if (!capital_or_digit) continue;
    if (std::any_of(templates_.begin(), templates_.end(),
                    [&](const Template& t) { return t.code_point == cp; })) {
      continue;
    }
    Template rival = make_template(cp);
    const bool distinct = std::all_of(templates_.begin(), templates_.end(), [&](const Template& t) {
      return turned_similarity(rival.cells.data(), t.cells.data()) <= kIndistinguishable;
    });
    if (distinct) rivals_.push_back(std::move(rival));
  }
  for (Template& t : templates_) {
    for (const Template& rival : rivals_) {
      t.rival_similarity.push_back(
          static_cast<float>(turned_similarity(rival.cells.data(), t.cells.data())));
    }
  }
  cells_.resize(kCells);
}

bool Detector::find_candidates() {
  candidates_.clear();
  const cv::Mat& small = decimation_ == 1 ? grey_ : decimated_;
  const int w = small.cols, h = small.rows;
  const int tw = (w + kTile - 1) / kTile, th = (h + kTile - 1) / kTile;
  const std::size_t tiles = static_cast<std::size_t>(tw) * th;
  tile_min_.assign(tiles, 255);
  tile_max_.assign(tiles, 0);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = small.ptr<std::uint8_t>(y);
    std::uint8_t* mn = tile_min_.data() + static_cast<std::size_t>(y / kTile) * tw;
    std::uint8_t* mx = tile_max_.data() + static_cast<std::size_t>(y / kTile) * tw;
    for (int x = 0; x < w; ++x) {
      const int t = x / kTile;
      mn[t] = std::min(mn[t], row[x]);
      mx[t] = std::max(mx[t], row[x]);
    }
  }
  // A threshold of 0 marks a region without ink on paper: no pixel is below it.
  tile_thr_.assign(tiles, 0);
  bool any = false;
  for (int ty = 0; ty < th; ++ty) {
    for (int tx = 0; tx < tw; ++tx) {
      int lo = 255, hi = 0;
      for (int dy = std::max(0, ty - 1); dy <= std::min(th - 1, ty + 1); ++dy) {
        for (int dx = std::max(0, tx - 1); dx <= std::min(tw - 1, tx + 1); ++dx) {
          lo = std::min<int>(lo, tile_min_[static_cast<std::size_t>(dy) * tw + dx]);
          hi = std::max<int>(hi, tile_max_[static_cast<std::size_t>(dy) * tw + dx]);
        }
      }
      if (hi - lo >= config_.min_contrast && lo <= kDarkRatio * hi) {
        const double log_thr = log_table_[lo] + kLogFraction * (log_table_[hi] - log_table_[lo]);
        const double thr = std::exp(log_thr) - kLogOffset;
        tile_thr_[static_cast<std::size_t>(ty) * tw + tx] =
            static_cast<std::uint8_t>(std::clamp(std::lround(thr), 1L, 255L));
        any = true;
      }
    }
  }
  statistics_.contrast_tiles = static_cast<int>(
      std::count_if(tile_thr_.begin(), tile_thr_.end(), [](std::uint8_t t) { return t != 0; }));
  if (!any) return false;

  binary_.create(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = small.ptr<std::uint8_t>(y);
    const std::uint8_t* thr = tile_thr_.data() + static_cast<std::size_t>(y / kTile) * tw;
    std::uint8_t* out = binary_.ptr<std::uint8_t>(y);
    for (int x = 0; x < w; ++x) out[x] = row[x] < thr[x / kTile] ? 255 : 0;
  }
  // Outer boundaries only (holes are the ring's inside and glyph counters), but at every
  // depth: a ring sits inside the dark blob of its block's side faces and the table around it.
  cv::findContours(binary_, contours_, hierarchy_, cv::RETR_CCOMP, cv::CHAIN_APPROX_SIMPLE);

  const double sx = static_cast<double>(grey_.cols) / w, sy = static_cast<double>(grey_.rows) / h;
  constexpr double kMinSide = 5.0;  // decimated pixels
  for (std::size_t c = 0; c < contours_.size(); ++c) {
    const std::vector<cv::Point>& contour = contours_[c];
    if (hierarchy_[c][3] >= 0 || contour.size() < 4) continue;  // a hole, or too small
    const cv::Rect box = cv::boundingRect(contour);
    if (box.width < kMinSide || box.height < kMinSide || box.width > w / 2 || box.height > h / 2) {
      continue;
    }
    if (box.x <= 1 || box.y <= 1 || box.x + box.width >= w - 1 || box.y + box.height >= h - 1) {
      continue;  // touches the border: the face is not wholly in view
    }
    const double area = cv::contourArea(contour);
    if (area < kMinSide * kMinSide) continue;
    cv::approxPolyDP(contour, polygon_, 0.05 * cv::arcLength(contour, true), true);
    if (polygon_.size() != 4 || !cv::isContourConvex(polygon_)) continue;
    Candidate candidate;
    double shortest = 1e9, longest = 0.0;
    for (int k = 0; k < 4; ++k) {
      // Contour points are centres of the outermost dark pixels.
      candidate.corners[k] = {(polygon_[k].x + 0.5) * sx - 0.5, (polygon_[k].y + 0.5) * sy - 0.5};
      const cv::Point side = polygon_[(k + 1) % 4] - polygon_[k];
      const double length = std::hypot(side.x, side.y);
      shortest = std::min(shortest, length);
      longest = std::max(longest, length);
    }
    if (shortest < 0.25 * longest) continue;
    // Clockwise in the image (y down) means a positive shoelace sum.
    double twice_area = 0.0;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d& a = candidate.corners[k];
      const Eigen::Vector2d& b = candidate.corners[(k + 1) % 4];
      twice_area += a.x() * b.y() - b.x() * a.y();
    }
    if (twice_area < 0) std::swap(candidate.corners[1], candidate.corners[3]);
    // The edge lies about half a decimated pixel outside the outermost dark pixels' centres:
    // move each corner out along its diagonal accordingly.
    const Eigen::Vector2d centre = 0.25 * (candidate.corners[0] + candidate.corners[1] +
                                           candidate.corners[2] + candidate.corners[3]);
    for (Eigen::Vector2d& corner : candidate.corners) {
      corner += (corner - centre).normalized() * (0.7 * decimation_);
    }
    candidates_.push_back(candidate);
  }
  statistics_.candidates = static_cast<int>(candidates_.size());
  return !candidates_.empty();
}

void Detector::sample_bands(const Eigen::Matrix3d& label_to_pixel) {
  ring_.clear();
  paper_.clear();
  constexpr int n = 4 * kBandSamplesPerSide;
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) * 4.0 / n;
    const Eigen::Vector2d r = apply(label_to_pixel, ring_point(kRingBand, s).x(), ring_point(kRingBand, s).y());
    const Eigen::Vector2d m = apply(label_to_pixel, ring_point(kMarginBand, s).x(), ring_point(kMarginBand, s).y());
    const Eigen::Vector2d c = apply(label_to_pixel, ring_point(kInnerBand, s).x(), ring_point(kInnerBand, s).y());
    ring_.push_back(bilinear(grey_, r.x(), r.y()));
    paper_.push_back(bilinear(grey_, m.x(), m.y()));
    paper_.push_back(bilinear(grey_, c.x(), c.y()));
  }
  sorted_ = ring_;
  ink_level_ = median_of(&sorted_);
  sorted_ = paper_;
  paper_level_ = median_of(&sorted_);
}

bool Detector::fit_sides(const std::array<Eigen::Vector2d, 4>& corners, double search, int taps,
                         double polarity, std::array<Eigen::Vector2d, 4>* normalized, double* rms) {
  const int steps = std::min(static_cast<int>(2 * search / kStep) + 1, kMaxSteps);
  const double reach = kStep * (steps - 1) / 2;
  const double contrast = paper_level_ - ink_level_;
  float profile[kMaxSteps], gradient[kMaxSteps];
  Line lines[4];
  double sum_sq = 0.0;
  int total = 0;
  for (int side = 0; side < 4; ++side) {
    const Eigen::Vector2d a = corners[side], b = corners[(side + 1) % 4];
    const double length = (b - a).norm();
    if (!(length > 2.0)) return false;
    const Eigen::Vector2d t = (b - a) / length;
    const Eigen::Vector2d out(t.y(), -t.x());  // outward for a clockwise quadrilateral
    const int count = std::clamp(static_cast<int>(length / 2), 8, 24);
    edge_points_.clear();
    for (int j = 0; j < count; ++j) {
      const Eigen::Vector2d base = a + (b - a) * (0.1 + 0.8 * (j + 0.5) / count);
      for (int i = 0; i < steps; ++i) {
        const Eigen::Vector2d p = base + out * (-reach + kStep * i);
        float sum = 0.0f;
        for (int k = -(taps / 2); k <= taps / 2; ++k) {
          sum += bilinear(grey_, p.x() + k * t.x(), p.y() + k * t.y());
        }
        profile[i] = sum / static_cast<float>(taps);
      }
      // The strongest step of the wanted polarity along the outward normal: rising for the
      // ring's outer edge (dark ring, light paper outside), falling for its inner edge.
      int best = -1;
      float best_gradient = static_cast<float>(0.2 * contrast);
      for (int i = 1; i + 1 < steps; ++i) {
        gradient[i] = static_cast<float>(polarity) * (profile[i + 1] - profile[i - 1]);
        if (gradient[i] > best_gradient) {
          best_gradient = gradient[i];
          best = i;
        }
      }
      if (best <= 1 || best >= steps - 2) continue;  // no edge, or at the end of the search
      const double g0 = gradient[best - 1], g1 = gradient[best], g2 = gradient[best + 1];
      const double curvature = g0 - 2 * g1 + g2;
      const double offset = curvature < 0 ? std::clamp(0.5 * (g0 - g2) / curvature, -0.5, 0.5) : 0.0;
      edge_points_.push_back(camera_.undistort(base + out * (-reach + kStep * (best + offset))));
    }
    const auto needed = static_cast<std::size_t>(std::ceil(kMinEdgeFraction * count));
    if (edge_points_.size() < needed) return false;
    // Fit, drop points far from the line (a speck of noise, a glint), fit again.
    Line line = fit_line(edge_points_.data(), static_cast<int>(edge_points_.size()));
    residuals_.clear();
    for (const Eigen::Vector2d& p : edge_points_) {
      residuals_.push_back(static_cast<float>(std::abs(line.n.dot(p) - line.c) * camera_.fx()));
    }
    sorted_ = residuals_;
    const double spread = std::max(0.25, 1.4826 * static_cast<double>(median_of(&sorted_)));
    std::size_t kept = 0;
    for (std::size_t i = 0; i < edge_points_.size(); ++i) {
      if (residuals_[i] <= 3.0 * spread) edge_points_[kept++] = edge_points_[i];
    }
    if (kept < needed) return false;
    line = fit_line(edge_points_.data(), static_cast<int>(kept));
    for (std::size_t i = 0; i < kept; ++i) {
      const double r = (line.n.dot(edge_points_[i]) - line.c) * camera_.fx();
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

bool Detector::reject(const Candidate& candidate, Rejection why) {
  ++statistics_.rejected[static_cast<int>(why)];
  const Eigen::Vector2d centre = 0.25 * (candidate.corners[0] + candidate.corners[1] +
                                         candidate.corners[2] + candidate.corners[3]);
  statistics_.rejections.emplace_back(why, centre);
  return false;
}

bool Detector::refine(const Candidate& candidate, Detection* detection) {
  const std::array<Eigen::Vector2d, 4> model = square_corners(label::kRingOuter);
  Eigen::Matrix3d H;
  if (!homography_from_4(model, candidate.corners, &H)) return reject(candidate, Rejection::kEdges);
  sample_bands(H);
  if (paper_level_ - ink_level_ < config_.min_contrast) {
    return reject(candidate, Rejection::kContrast);
  }

  // Edges in two passes: a wide search around the coarse sides (whose corners may be a few
  // pixels off), then a narrow, averaged one around the sides that pass found.
  const double side_px = 0.25 * ((candidate.corners[1] - candidate.corners[0]).norm() +
                                 (candidate.corners[2] - candidate.corners[1]).norm() +
                                 (candidate.corners[3] - candidate.corners[2]).norm() +
                                 (candidate.corners[0] - candidate.corners[3]).norm());
  // Within the ring's width inwards and the paper margin's outwards (about 0.14 of the side).
  const double wide = std::clamp(0.14 * side_px, 2.0 + decimation_, 10.0);
  std::array<Eigen::Vector2d, 4> normalized, pixels;
  double rms = 0.0;
  if (!fit_sides(candidate.corners, wide, 1, +1.0, &normalized, &rms)) {
    return reject(candidate, Rejection::kEdges);
  }
  for (int k = 0; k < 4; ++k) pixels[k] = camera_.distort(normalized[k]);
  if (!fit_sides(pixels, 2.0, 3, +1.0, &normalized, &rms)) return reject(candidate, Rejection::kEdges);
  detection->edge_rms = rms;
  if (rms > kMaxEdgeRms) return reject(candidate, Rejection::kStraightness);
  for (int k = 0; k < 4; ++k) {
    pixels[k] = camera_.distort(normalized[k]);
    if ((pixels[k] - candidate.corners[k]).norm() > 2.0 * wide) {
      return reject(candidate, Rejection::kEdges);
    }
  }

  // Verification with the refined geometry: dark ring, light paper on both sides of it, all
  // the way round, corners included. Anything over the label (a hand, a gripper finger,
  // another block) breaks this.
  if (!homography_from_4(model, pixels, &H)) return reject(candidate, Rejection::kEdges);
  sample_bands(H);
  const double ink = ink_level_, white = paper_level_;
  if (white - ink < config_.min_contrast) return reject(candidate, Rejection::kContrast);
  const double mid = 0.5 * (ink + white);
  const auto dark_ring = std::count_if(ring_.begin(), ring_.end(), [&](float v) { return v < mid; });
  const auto light_paper = std::count_if(paper_.begin(), paper_.end(), [&](float v) { return v > mid; });
  if (dark_ring < static_cast<long>(ring_.size()) || light_paper < static_cast<long>(paper_.size())) {
    return reject(candidate, Rejection::kOccluded);
  }

  // The ring's inner edge too: a second, concentric square on the same plane, which doubles
  // the evidence for the pose (and must agree with the outer one).
  std::array<Eigen::Vector2d, 4> inner_pixels, inner_normalized;
  const std::array<Eigen::Vector2d, 4> inner_model = square_corners(label::kRingInner);
  for (int k = 0; k < 4; ++k) inner_pixels[k] = apply(H, inner_model[k].x(), inner_model[k].y());
  double inner_rms = 0.0;
  if (!fit_sides(inner_pixels, 1.5, 3, -1.0, &inner_normalized, &inner_rms)) {
    return reject(candidate, Rejection::kEdges);
  }
  if (inner_rms > kMaxEdgeRms) return reject(candidate, Rejection::kStraightness);

  // Ink coverage over the glyph grid; cells larger than a pixel or two are supersampled.
  const double ring_side = 0.25 * ((pixels[1] - pixels[0]).norm() + (pixels[2] - pixels[1]).norm() +
                                   (pixels[3] - pixels[2]).norm() + (pixels[0] - pixels[3]).norm());
  const double cell = label::kDecodeSpan / kGrid;
  const double cell_px = ring_side / label::kRingOuter * cell;
  const int sub = std::clamp(static_cast<int>(std::ceil(cell_px / 1.5)), 1, 4);
  const double scale = 1.0 / (white - ink);
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      double sum = 0.0;
      for (int a = 0; a < sub; ++a) {
        for (int b = 0; b < sub; ++b) {
          const double u = -label::kDecodeSpan / 2 + (j + (b + 0.5) / sub) * cell;
          const double v = label::kDecodeSpan / 2 - (i + (a + 0.5) / sub) * cell;
          const Eigen::Vector2d p = apply(H, u, v);
          sum += bilinear(grey_, p.x(), p.y());
        }
      }
      cells_[i * kGrid + j] = static_cast<float>((white - sum / (sub * sub)) * scale);
    }
  }
  int best_turn = 0;
  double best_score = 0.0;
  const Template* best = &templates_.front();
  bool rival_wins = false;
  if (normalize(cells_.data())) {
    float turned[4][kCells];
    std::copy(cells_.begin(), cells_.end(), turned[0]);
    for (int r = 1; r < 4; ++r) quarter_turn(turned[r - 1], turned[r]);
    best_score = -2.0;
    for (const Template& t : templates_) {
      for (int r = 0; r < 4; ++r) {
        const double score = dot(turned[r], t.cells.data());
        if (score > best_score) {
          best_score = score;
          best_turn = r;
          best = &t;
        }
      }
    }
    // Only rivals close enough to the best glyph can beat it: if the grid is within angle a
    // of the glyph and of a rival, the two are within 2a, i.e. similarity >= 2 s^2 - 1.
    const double bound = 2.0 * best_score * best_score - 1.0;
    for (std::size_t i = 0; best_score >= config_.min_score && i < rivals_.size() && !rival_wins; ++i) {
      if (best->rival_similarity[i] < bound) continue;
      for (int r = 0; r < 4 && !rival_wins; ++r) {
        rival_wins = dot(turned[r], rivals_[i].cells.data()) > best_score + kRivalMargin;
      }
    }
  }
  // else: a blank label, nothing printed; it matches nothing (score 0).
  detection->best_code_point = best->code_point;
  detection->score = best_score;
  detection->code_point = best_score >= config_.min_score && !rival_wins ? best->code_point : 0;

  // Start the corners at the glyph's top-left; the pose is that of both squares of the ring.
  std::array<Eigen::Vector2d, 8> observed, model_points;
  const std::array<Eigen::Vector2d, 4> outer_m = square_corners(label::kRingOuter * config_.block_size);
  const std::array<Eigen::Vector2d, 4> inner_m = square_corners(label::kRingInner * config_.block_size);
  for (int k = 0; k < 4; ++k) {
    detection->corners[k] = pixels[(k + best_turn) % 4];
    observed[k] = normalized[(k + best_turn) % 4];
    observed[k + 4] = inner_normalized[(k + best_turn) % 4];
    model_points[k] = outer_m[k];
    model_points[k + 4] = inner_m[k];
  }
  const PlanarPose pose = planar_pose(model_points.data(), observed.data(), 8);
  if (!pose.ok) return reject(candidate, Rejection::kEdges);
  const Eigen::Isometry3d& X = pose.X_CameraModel;
  const Eigen::Vector3d p_face = X.translation();
  const Eigen::Vector3d normal = X.linear().col(2);
  const double cos_view = std::clamp(-normal.dot(p_face) / p_face.norm(), -1.0, 1.0);
  detection->view_angle = std::acos(cos_view);
  if (detection->view_angle > config_.max_view_angle) return reject(candidate, Rejection::kOblique);
  detection->X_CameraFace = X.matrix();
  detection->p_CameraBlock = p_face - normal * (config_.block_size / 2);
  const Eigen::Vector3d e1 = X.linear().col(0), e2 = X.linear().col(1);
  const Eigen::Vector3d& edge = std::abs(e1.z()) <= std::abs(e2.z()) ? e1 : e2;
  const double angle = std::atan2(edge.y(), edge.x());
  detection->yaw = angle - (M_PI / 2) * std::floor((angle + M_PI / 4) / (M_PI / 2));
  return true;
}

std::vector<Detection> Detector::detect(const std::uint8_t* image, int channels) {
  if (channels != 1 && channels != 3) {
    throw std::invalid_argument(
        "Detector.detect: image must have 1 (grey) or 3 (RGB) channels, got " +
        std::to_string(channels));
  }
  statistics_.contrast_tiles = 0;
  statistics_.candidates = 0;
  statistics_.rejected.fill(0);
  statistics_.rejections.clear();
  const int w = camera_.width(), h = camera_.height();
  if (channels == 1) {
    // A header over the caller's pixels: read only, never written.
    grey_ = cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(image));
  } else {
    const cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(image));
    cv::cvtColor(rgb, grey_buffer_, cv::COLOR_RGB2GRAY);
    grey_ = grey_buffer_;
  }
  if (decimation_ > 1) {
    cv::resize(grey_, decimated_, cv::Size(w / decimation_, h / decimation_), 0, 0, cv::INTER_AREA);
  }
  found_.clear();
  if (find_candidates()) {
    for (const Candidate& candidate : candidates_) {
      Detection detection;
      if (refine(candidate, &detection)) found_.push_back(detection);
    }
  }
  // A block seen on two faces gives two estimates of one centre: keep the most frontal face.
  std::sort(found_.begin(), found_.end(),
            [](const Detection& a, const Detection& b) { return a.view_angle < b.view_angle; });
  std::vector<Detection> kept;
  for (const Detection& d : found_) {
    // The same block: the centres agree, or this face's centre lies on the kept block's
    // surface (its centre half a block away; other blocks' visible faces are at least
    // 1.1 blocks away). The second test also catches an oblique face whose tilt, and so its
    // block centre, is poorly determined.
    const Eigen::Vector3d p_face = d.X_CameraFace.topRightCorner<3, 1>();
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const Detection& k) {
      return (k.p_CameraBlock - d.p_CameraBlock).norm() < 0.5 * config_.block_size ||
             (k.p_CameraBlock - p_face).norm() < 0.8 * config_.block_size;
    });
    if (duplicate) {
      ++statistics_.rejected[static_cast<int>(Rejection::kMerged)];
      statistics_.rejections.emplace_back(Rejection::kMerged,
                                          0.25 * (d.corners[0] + d.corners[1] + d.corners[2] + d.corners[3]));
    } else {
      kept.push_back(d);
    }
  }
  grey_ = cv::Mat();  // drop the view of the caller's buffer
  return kept;
}

}  // namespace cogbaxter::vision
