#include "vision/detector.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <stdexcept>
#include <string>

#include "vision/blobs.h"
#include "vision/glyph_atlas.h"
#include "vision/image_kernels.h"
#include "vision/label.h"
#include "vision/square_pose.h"

namespace cogbaxter::vision {

namespace {

constexpr int kGrid = 16;           // glyph sampling grid, cells per side
constexpr int kCells = kGrid * kGrid;
constexpr int kTile = 4;            // candidate-stage tiles, decimated pixels
constexpr double kDarkRatio = 0.4;  // a tile region holds ink if its min <= this * its max
static_assert(kDarkRatio == 0.4, "kernels::ink_on_paper tests 5 lo <= 2 hi");
// Thresholds sit between a region's darkest and brightest values in the log domain (offset
// by kLogOffset grey levels so that noise near black does not dominate), a little towards the
// bright end: reflectance ratios, not differences, separate ink from paper under uneven light.
constexpr double kLogOffset = 8.0;
constexpr double kLogFraction = 0.55;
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
constexpr int kBandSamplesPerSide = 16;
// Edge fitting: points per side, search step along the normal, straightness limits.
constexpr int kEdgePoints = 12;       // per side of the ring's outer edge
constexpr int kInnerEdgePoints = 10;  // per side of its inner edge
constexpr double kMaxEdgeRms = 0.75;       // pixels
constexpr double kMinEdgeFraction = 0.6;   // of the points sampled on a side
constexpr double kMinEdgeStep = 0.35;      // of the ring's contrast, over two pixels
// Coarse corners can be a few pixels off, which tilts a rough pose by up to this much.
constexpr double kObliqueSlack = 0.26;  // 15 degrees
// A pose is ambiguous when the other planar branch reprojects nearly as well (its error at
// most 1 / kAmbiguousRatio times larger) and puts the block elsewhere (by more than
// kAmbiguousSeparation block sizes).
constexpr double kAmbiguousRatio = 0.85;
constexpr double kAmbiguousSeparation = 0.2;
// Below this ratio the outer square alone settles the tilt; above it the inner square is
// measured as well before deciding.
constexpr double kRefineRatio = 0.5;
// With an up direction, a branch whose face is within this of level or upright (radians)
// wins over one that is this much further off.
constexpr double kRestingTolerance = 0.17;  // 10 degrees
// Spacing of the undistortion table, pixels.
constexpr int kUndistortSpacing = 4;
// Smallest ring side the candidate stage considers, decimated pixels.
constexpr int kMinSide = 5;

// Area average over factor x factor blocks (the image's size is a multiple of factor, or the
// last partial row and column are dropped). The detector's own, rather than cv::resize, so
// that detection stays on the calling thread (OpenCV may use a thread pool) and allocates
// nothing.
void decimate(const cv::Mat& in, int factor, cv::Mat* out) {
  const int w = in.cols / factor, h = in.rows / factor;
  out->create(h, w, CV_8UC1);
  const int n = factor * factor;
  for (int y = 0; y < h; ++y) {
    std::uint8_t* o = out->ptr<std::uint8_t>(y);
    if (factor == 2) {
      kernels::decimate2_row(in.ptr<std::uint8_t>(2 * y), in.ptr<std::uint8_t>(2 * y + 1), w, o);
      continue;
    }
    for (int x = 0; x < w; ++x) {
      int sum = 0;
      for (int dy = 0; dy < factor; ++dy) {
        const std::uint8_t* row = in.ptr<std::uint8_t>(factor * y + dy) + factor * x;
        for (int dx = 0; dx < factor; ++dx) sum += row[dx];
      }
      o[x] = static_cast<std::uint8_t>((sum + n / 2) / n);
    }
  }
}

// The candidate threshold for a region whose darkest and brightest values are lo and hi,
// as a table indexed lo * 256 + hi (built once per process).
const std::uint8_t* threshold_table() {
  static const std::vector<std::uint8_t> table = [] {
    std::vector<std::uint8_t> t(256 * 256);
    for (int lo = 0; lo < 256; ++lo) {
      for (int hi = 0; hi < 256; ++hi) {
        const double thr = std::pow(lo + kLogOffset, 1.0 - kLogFraction) *
                               std::pow(hi + kLogOffset, kLogFraction) - kLogOffset;
        t[lo * 256 + hi] = static_cast<std::uint8_t>(std::clamp(std::lround(thr), 1L, 255L));
      }
    }
    return t;
  }();
  return table.data();
}

// Bilinear interpolation at a point known to have its 2x2 neighbourhood inside the image.
inline float bilinear_inside(const std::uint8_t* data, std::size_t step, float x, float y) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = x - x0, ay = y - y0;
  const std::uint8_t* p = data + y0 * step + x0;
  const float top = p[0] + (p[1] - p[0]) * ax;
  const float bottom = p[step] + (p[step + 1] - p[step]) * ax;
  return top + (bottom - top) * ay;
}

float bilinear(const cv::Mat& image, float xf, float yf) {
  const float x = std::clamp(xf, 0.0f, image.cols - 1.001f);
  const float y = std::clamp(yf, 0.0f, image.rows - 1.001f);
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = x - x0, ay = y - y0;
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

float dot(const float* a, const float* b) { return kernels::dot(a, b, kCells); }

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

// How far apart the two branches of a planar pose put the centre of a block of edge `block`.
double block_separation(const PlanarPose& pose, double block) {
  const Eigen::Isometry3d& X = pose.X_CameraModel;
  const Eigen::Isometry3d& Y = pose.X_CameraModel_alternative;
  return ((X.translation() - X.linear().col(2) * (block / 2)) -
          (Y.translation() - Y.linear().col(2) * (block / 2)))
      .norm();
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
  (void)threshold_table();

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
  if (!camera.distortion().is_zero()) {
    undistort_columns_ = camera.width() / kUndistortSpacing + 2;
    undistort_rows_ = camera.height() / kUndistortSpacing + 2;
    undistorted_.resize(2 * static_cast<std::size_t>(undistort_columns_) * undistort_rows_);
    double* out = undistorted_.data();
    for (int y = 0; y < undistort_rows_; ++y) {
      for (int x = 0; x < undistort_columns_; ++x, out += 2) {
        const Eigen::Vector2d q =
            camera.undistort(Eigen::Vector2d(x * kUndistortSpacing, y * kUndistortSpacing));
        out[0] = q.x();
        out[1] = q.y();
      }
    }
  }
}

Eigen::Vector2d Detector::undistort(const Eigen::Vector2d& pixel) const {
  if (undistorted_.empty()) return camera_.undistort(pixel);
  // Bilinear in a table of normalised coordinates every kUndistortSpacing pixels: the map is
  // smooth, so this is within about 1e-3 pixel of the exact inverse, and the table is small
  // enough to stay in cache.
  const double gx = pixel.x() / kUndistortSpacing, gy = pixel.y() / kUndistortSpacing;
  if (!(gx >= 0.0 && gx < undistort_columns_ - 1 && gy >= 0.0 && gy < undistort_rows_ - 1)) {
    return camera_.undistort(pixel);  // outside the table
  }
  const int x0 = static_cast<int>(gx), y0 = static_cast<int>(gy);
  const double ax = gx - x0, ay = gy - y0;
  const double* t = undistorted_.data() + 2 * (static_cast<std::size_t>(y0) * undistort_columns_ + x0);
  const double* b = t + 2 * static_cast<std::size_t>(undistort_columns_);
  const double top_x = t[0] + (t[2] - t[0]) * ax, top_y = t[1] + (t[3] - t[1]) * ax;
  const double bottom_x = b[0] + (b[2] - b[0]) * ax, bottom_y = b[1] + (b[3] - b[1]) * ax;
  return {top_x + (bottom_x - top_x) * ay, top_y + (bottom_y - top_y) * ay};
}

bool Detector::find_candidates() {
  candidates_.clear();
  const cv::Mat& small = decimation_ == 1 ? grey_ : decimated_;
  const int w = small.cols, h = small.rows;
  const int tw = (w + kTile - 1) / kTile, th = (h + kTile - 1) / kTile;
  const int full = w / kTile;  // tiles spanning kTile whole columns
  const std::size_t tiles = static_cast<std::size_t>(tw) * th;
  tile_min_.resize(tiles);
  tile_max_.resize(tiles);
  spread_min_.resize(tiles);
  spread_max_.resize(tiles);
  column_min_.resize(std::max(w, tw));
  column_max_.resize(std::max(w, tw));
  for (int ty = 0; ty < th; ++ty) {
    // Min and max down each column of the tile row, then across each tile's columns, then
    // across each tile's horizontal neighbours (the 3x3 neighbourhood, separably).
    const int y0 = ty * kTile, y1 = std::min(h, y0 + kTile);
    std::uint8_t* cmin = column_min_.data();
    std::uint8_t* cmax = column_max_.data();
    std::copy_n(small.ptr<std::uint8_t>(y0), w, cmin);
    std::copy_n(small.ptr<std::uint8_t>(y0), w, cmax);
    for (int y = y0 + 1; y < y1; ++y) kernels::min_max_accumulate(small.ptr<std::uint8_t>(y), w, cmin, cmax);
    std::uint8_t* mn = tile_min_.data() + static_cast<std::size_t>(ty) * tw;
    std::uint8_t* mx = tile_max_.data() + static_cast<std::size_t>(ty) * tw;
    kernels::min_max_groups4(cmin, cmax, full, mn, mx);
    if (full < tw) {  // a last, narrower tile
      mn[full] = *std::min_element(cmin + full * kTile, cmin + w);
      mx[full] = *std::max_element(cmax + full * kTile, cmax + w);
    }
    kernels::min_max_spread3(mn, mx, tw, spread_min_.data() + static_cast<std::size_t>(ty) * tw,
                             spread_max_.data() + static_cast<std::size_t>(ty) * tw);
  }
  // A threshold of 0 marks a region without ink on paper: no pixel is below it.
  const std::uint8_t* thresholds = threshold_table();
  tile_thr_.resize(tiles);
  int contrast_tiles = 0;
  const int min_contrast = static_cast<int>(std::ceil(config_.min_contrast));
  std::uint8_t* lo = column_min_.data();  // reused: the 3x3 minimum and maximum of a tile row
  std::uint8_t* hi = column_max_.data();
  tile_ink_.resize(static_cast<std::size_t>(tw));
  std::uint8_t* ink = tile_ink_.data();  // 1 where a tile of the row holds ink on paper
  for (int ty = 0; ty < th; ++ty) {
    const std::size_t up = static_cast<std::size_t>(std::max(0, ty - 1)) * tw;
    const std::size_t here = static_cast<std::size_t>(ty) * tw;
    const std::size_t down = static_cast<std::size_t>(std::min(th - 1, ty + 1)) * tw;
    kernels::min3_max3(spread_min_.data() + up, spread_min_.data() + here, spread_min_.data() + down,
                       spread_max_.data() + up, spread_max_.data() + here, spread_max_.data() + down,
                       tw, lo, hi);
    std::uint8_t* thr = tile_thr_.data() + here;
    kernels::ink_on_paper(lo, hi, tw, min_contrast, ink);
    // Most tiles have no contrast, and those that do come in clusters: eight flags are tested
    // at once, and the threshold table (64 KiB, more than L1) is read only where needed.
    int tx = 0;
    for (; tx + 8 <= tw; tx += 8) {
      std::uint64_t eight;
      std::memcpy(&eight, ink + tx, 8);
      if (eight == 0) {
        std::memset(thr + tx, 0, 8);
        continue;
      }
      contrast_tiles += __builtin_popcountll(eight);  // flags are 0 or 1
      for (int k = tx; k < tx + 8; ++k) thr[k] = ink[k] ? thresholds[lo[k] * 256 + hi[k]] : 0;
    }
    for (; tx < tw; ++tx) {
      thr[tx] = ink[tx] ? thresholds[lo[tx] * 256 + hi[tx]] : 0;
      contrast_tiles += ink[tx];
    }
  }
  statistics_.contrast_tiles = contrast_tiles;
  if (contrast_tiles == 0) return false;

  binary_.create(h, w, CV_8UC1);
  std::uint8_t* thr = column_min_.data();  // reused: the threshold of each column
  for (int y = 0; y < h; ++y) {
    if (y % kTile == 0) {
      const std::uint8_t* tile = tile_thr_.data() + static_cast<std::size_t>(y / kTile) * tw;
      for (int tx = 0; tx < full; ++tx) {
        const std::uint32_t four = tile[tx] * 0x01010101u;
        std::memcpy(thr + kTile * tx, &four, kTile);
      }
      std::fill(thr + full * kTile, thr + w, tile[tw - 1]);
    }
    kernels::below(small.ptr<std::uint8_t>(y), thr, w, binary_.ptr<std::uint8_t>(y));
  }
  // Every blob at any depth (a ring sits inside the dark blob of its block's side faces and
  // the table); only the outer boundaries of plausible ones are traced. Dark pixels exist only
  // in tiles with contrast, so most of the frame is skipped a word at a time.
  const cv::Rect all(0, 0, w, h);
  blob_finder_.find(binary_, all);
  for (const BlobFinder::Blob& blob : blob_finder_.blobs()) {
    const int bw = blob.x1 - blob.x0 + 1, bh = blob.y1 - blob.y0 + 1;
    if (bw < kMinSide || bh < kMinSide || bw > w / 2 || bh > h / 2) continue;
    if (blob.x0 <= 1 || blob.y0 <= 1 || blob.x1 >= w - 2 || blob.y1 >= h - 2) {
      continue;  // touches the border: the face is not wholly in view
    }
    blob_finder_.trace(binary_, all, blob, &boundary_);
    add_candidate(boundary_, w, h);
  }
  statistics_.candidates = static_cast<int>(candidates_.size());
  return !candidates_.empty();
}

void Detector::add_candidate(const std::vector<cv::Point>& contour, int w, int h) {
  std::array<cv::Point, 4> polygon;
  if (!quadrilateral_of(contour, 0.05, kMinSide * kMinSide, &polygon)) return;
  const double sx = static_cast<double>(grey_.cols) / w, sy = static_cast<double>(grey_.rows) / h;
  Candidate candidate;
  double shortest = 1e9, longest = 0.0;
  for (int k = 0; k < 4; ++k) {
    // Contour points are centres of the outermost dark pixels.
    candidate.corners[k] = {(polygon[k].x + 0.5) * sx - 0.5, (polygon[k].y + 0.5) * sy - 0.5};
    const cv::Point side = polygon[(k + 1) % 4] - polygon[k];
    const double length = std::hypot(side.x, side.y);
    shortest = std::min(shortest, length);
    longest = std::max(longest, length);
  }
  if (shortest < 0.25 * longest) return;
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

inline float Detector::sample(float x, float y) const {
  return inside_ ? bilinear_inside(grey_.ptr<std::uint8_t>(), grey_.step[0], x, y)
                 : bilinear(grey_, x, y);
}

void Detector::sample_bands(const Eigen::Matrix3d& label_to_pixel, int per_side) {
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
        const float value = sample(X / Z, Y / Z);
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
  ink_level_ = median(ring, 4 * per_side);
  paper_level_ = median(paper, 8 * per_side);
  ring_max_ = ring_max;
  paper_min_ = paper_min;
}

bool Detector::fit_sides(const std::array<Eigen::Vector2d, 4>& corners, const EdgeSearch& search,
                         std::array<Eigen::Vector2d, 4>* normalized, double* rms) {
  // Lines are fitted in normalised coordinates (where the sides are straight despite the lens)
  // or, for the rough first pass, in pixels; residuals are reported in pixels either way.
  const double to_pixels = search.normalized ? camera_.fx() : 1.0;
  const int polarity = search.polarity > 0 ? 1 : -1;
  // A step of the ring over two pixels is most of the contrast; this keeps noise out.
  const int threshold =
      std::max(1, static_cast<int>(std::lround(kMinEdgeStep * (paper_level_ - ink_level_))));
  const std::uint8_t* data = grey_.ptr<std::uint8_t>();
  const std::ptrdiff_t row_step = static_cast<std::ptrdiff_t>(grey_.step[0]);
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
    const int extent_u = columns ? grey_.cols : grey_.rows;
    const int extent_v = columns ? grey_.rows : grey_.cols;
    const double u0 = au + 0.1 * du, u1 = au + 0.9 * du;
    const int ub = static_cast<int>(std::ceil(std::min(u0, u1)));
    const int ue = static_cast<int>(std::floor(std::max(u0, u1)));
    const int available = ue - ub + 1;
    if (available < 4) return false;
    const int count = std::min(search.points, available);
    edge_points_.clear();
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
      const double offset = curvature < 0 ? std::clamp(0.5 * (g0 - g2) / curvature, -0.5, 0.5) : 0.0;
      const double v = v0 + best + offset;
      const Eigen::Vector2d edge = columns ? Eigen::Vector2d(u, v) : Eigen::Vector2d(v, u);
      edge_points_.push_back(search.normalized ? undistort(edge) : edge);
    }
    const auto needed = static_cast<std::size_t>(std::ceil(kMinEdgeFraction * count));
    if (edge_points_.size() < needed) return false;
    // Fit, drop points far from the line (a speck of noise, a glint), fit again.
    Line line = fit_line(edge_points_.data(), static_cast<int>(edge_points_.size()));
    residuals_.clear();
    for (const Eigen::Vector2d& p : edge_points_) {
      residuals_.push_back(static_cast<float>(std::abs(line.n.dot(p) - line.c) * to_pixels));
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
      const double r = (line.n.dot(edge_points_[i]) - line.c) * to_pixels;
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

bool Detector::inside_found_ring(const Candidate& candidate) const {
  // The hole of a found ring: its refined corners shrunk about their centre to the ring's
  // inner edge (perspective shifts that by a fraction of a pixel at a label's size). A glyph
  // candidate's corners lie within the glyph box, well inside it; no other label can.
  constexpr double kHole = label::kRingInner / label::kRingOuter;
  return std::any_of(found_.begin(), found_.end(), [&](const Detection& d) {
    const Eigen::Vector2d centre = 0.25 * (d.corners[0] + d.corners[1] + d.corners[2] + d.corners[3]);
    std::array<Eigen::Vector2d, 4> hole;
    for (int k = 0; k < 4; ++k) hole[k] = centre + kHole * (d.corners[k] - centre);
    for (const Eigen::Vector2d& p : candidate.corners) {
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector2d edge = hole[(k + 1) % 4] - hole[k], to = p - hole[k];
        // Clockwise in the image (y down): the inside is where this cross product is positive.
        if (edge.x() * to.y() - edge.y() * to.x() <= 0.0) return false;
      }
    }
    return true;
  });
}

bool Detector::refine(const Candidate& candidate, Detection* detection) {
  const std::array<Eigen::Vector2d, 4> model = square_corners(label::kRingOuter);
  // Whether every sample of the label (its paper reaches 0.9 / 0.7 of the ring's size, with a
  // margin for coarse corners) lies inside the image, so that sampling needs no clamping.
  {
    const Eigen::Vector2d centre = 0.25 * (candidate.corners[0] + candidate.corners[1] +
                                           candidate.corners[2] + candidate.corners[3]);
    double reach = 0.0;
    for (const Eigen::Vector2d& c : candidate.corners) reach = std::max(reach, (c - centre).norm());
    reach = reach * (label::kPaper / label::kRingOuter) + 12.0;
    inside_ = centre.x() - reach >= 0.0 && centre.y() - reach >= 0.0 &&
              centre.x() + reach < grey_.cols - 1 && centre.y() + reach < grey_.rows - 1;
  }
  Eigen::Matrix3d H;
  if (!homography_from_4(model, candidate.corners, &H)) return reject(candidate, Rejection::kEdges);
  sample_bands(H, 6);
  if (paper_level_ - ink_level_ < config_.min_contrast) {
    return reject(candidate, Rejection::kContrast);
  }
  // A face seen far more obliquely than max_view_angle (most side faces) is dropped before
  // the costly stages, on a rough pose of the coarse corners (either planar branch).
  {
    std::array<Eigen::Vector2d, 4> rough;
    for (int k = 0; k < 4; ++k) rough[k] = undistort(candidate.corners[k]);
    const PlanarPose coarse = square_pose(rough, label::kRingOuter * config_.block_size, 0);
    if (coarse.ok) {
      const Eigen::Vector3d p = coarse.X_CameraModel.translation();
      const double view = std::acos(std::clamp(-coarse.X_CameraModel.linear().col(2).dot(p) / p.norm(), -1.0, 1.0));
      if (view > config_.max_view_angle + kObliqueSlack) return reject(candidate, Rejection::kOblique);
    }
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
  if (!fit_sides(candidate.corners, {wide, 6, +1.0, false}, &pixels, &rms)) {
    return reject(candidate, Rejection::kEdges);
  }
  if (!fit_sides(pixels, {1.5, kEdgePoints, +1.0, true}, &normalized, &rms)) {
    return reject(candidate, Rejection::kEdges);
  }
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
  sample_bands(H, kBandSamplesPerSide);
  const double ink = ink_level_, white = paper_level_;
  if (white - ink < config_.min_contrast) return reject(candidate, Rejection::kContrast);
  const double mid = 0.5 * (ink + white);
  if (!(ring_max_ < mid && paper_min_ > mid)) {
    return reject(candidate, Rejection::kOccluded);
  }

  // Ink coverage over the glyph grid; cells larger than a pixel or two are supersampled.
  const double ring_side = 0.25 * ((pixels[1] - pixels[0]).norm() + (pixels[2] - pixels[1]).norm() +
                                   (pixels[3] - pixels[2]).norm() + (pixels[0] - pixels[3]).norm());
  const double cell = label::kDecodeSpan / kGrid;
  const double cell_px = ring_side / label::kRingOuter * cell;
  const int sub = cell_px > 2.5 ? 2 : 1;
  const float scale = static_cast<float>(1.0 / (white - ink));
  const float step = static_cast<float>(cell / sub);
  const float u0 = static_cast<float>(-label::kDecodeSpan / 2 + 0.5 * cell / sub);
  const float v0 = static_cast<float>(label::kDecodeSpan / 2 - 0.5 * cell / sub);
  const Eigen::Matrix3f Hf = H.cast<float>();
  const int n = kGrid * sub;
  std::fill(cells_.begin(), cells_.end(), 0.0f);
  for (int i = 0; i < n; ++i) {
    // Along a row of samples the homography's numerators and denominator are linear.
    const float v = v0 - step * i;
    float X = Hf(0, 0) * u0 + Hf(0, 1) * v + Hf(0, 2);
    float Y = Hf(1, 0) * u0 + Hf(1, 1) * v + Hf(1, 2);
    float Z = Hf(2, 0) * u0 + Hf(2, 1) * v + Hf(2, 2);
    const float dX = Hf(0, 0) * step, dY = Hf(1, 0) * step, dZ = Hf(2, 0) * step;
    float* row = cells_.data() + (i / sub) * kGrid;
    if (inside_) {
      const std::uint8_t* data = grey_.ptr<std::uint8_t>();
      const std::size_t stride = grey_.step[0];
      for (int j = 0; j < n; ++j, X += dX, Y += dY, Z += dZ) {
        row[j / sub] += bilinear_inside(data, stride, X / Z, Y / Z);
      }
    } else {
      for (int j = 0; j < n; ++j, X += dX, Y += dY, Z += dZ) row[j / sub] += bilinear(grey_, X / Z, Y / Z);
    }
  }
  const float per_cell = 1.0f / static_cast<float>(sub * sub);
  for (float& c : cells_) c = (static_cast<float>(white) - c * per_cell) * scale;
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

  // Start the corners at the glyph's top-left. The pose is the ring's outer square's; where
  // the tilt is in doubt, its inner square is measured too (a second, concentric square on
  // the same plane doubles the evidence).
  std::array<Eigen::Vector2d, 8> observed, model_points;
  const std::array<Eigen::Vector2d, 4> outer_m = square_corners(label::kRingOuter * config_.block_size);
  const std::array<Eigen::Vector2d, 4> inner_m = square_corners(label::kRingInner * config_.block_size);
  for (int k = 0; k < 4; ++k) {
    detection->corners[k] = pixels[(k + best_turn) % 4];
    observed[k] = normalized[(k + best_turn) % 4];
    model_points[k] = outer_m[k];
    model_points[k + 4] = inner_m[k];
  }
  PlanarPose pose = planar_pose(model_points.data(), observed.data(), 4, 3);
  if (pose.ok && pose.rms > kRefineRatio * pose.rms_alternative &&
      block_separation(pose, config_.block_size) > kAmbiguousSeparation * config_.block_size) {
    std::array<Eigen::Vector2d, 4> inner_pixels, inner_normalized;
    const std::array<Eigen::Vector2d, 4> inner_model = square_corners(label::kRingInner);
    for (int k = 0; k < 4; ++k) inner_pixels[k] = apply(H, inner_model[k].x(), inner_model[k].y());
    double inner_rms = 0.0;
    if (!fit_sides(inner_pixels, {1.5, kInnerEdgePoints, -1.0, true}, &inner_normalized, &inner_rms)) {
      return reject(candidate, Rejection::kEdges);
    }
    if (inner_rms > kMaxEdgeRms) return reject(candidate, Rejection::kStraightness);
    for (int k = 0; k < 4; ++k) observed[k + 4] = inner_normalized[(k + best_turn) % 4];
    pose = planar_pose(model_points.data(), observed.data(), 8, 3);
  }
  if (!pose.ok) return reject(candidate, Rejection::kEdges);
  // The planar ambiguity: a small face seen obliquely can fit a tilt either way about the
  // line of sight almost equally well. When the two branches disagree on where the block is,
  // a known up direction settles it (a block resting on something has faces either level or
  // upright); without one, say nothing rather than guess.
  Eigen::Isometry3d X = pose.X_CameraModel;
  Eigen::Isometry3d Y = pose.X_CameraModel_alternative;
  double rms_chosen = pose.rms, rms_other = pose.rms_alternative;
  const double half = config_.block_size / 2;
  if (pose.rms > kAmbiguousRatio * pose.rms_alternative &&
      block_separation(pose, config_.block_size) > kAmbiguousSeparation * config_.block_size) {
    if (up_Camera_ == nullptr) return reject(candidate, Rejection::kAmbiguous);
    // How far each branch's face normal is from level or upright.
    auto misalignment = [&](const Eigen::Isometry3d& T) {
      const double c = std::min(1.0, std::abs(T.linear().col(2).dot(*up_Camera_)));
      const double from_level = std::acos(c);
      return std::min(from_level, M_PI / 2 - from_level);
    };
    const double a = misalignment(X), b = misalignment(Y);
    if (std::min(a, b) > kRestingTolerance || std::abs(a - b) < kRestingTolerance) {
      return reject(candidate, Rejection::kAmbiguous);
    }
    if (b < a) {
      std::swap(X, Y);
      std::swap(rms_chosen, rms_other);
    }
  }
  const Eigen::Vector3d p_face = X.translation();
  const Eigen::Vector3d normal = X.linear().col(2);
  const double cos_view = std::clamp(-normal.dot(p_face) / p_face.norm(), -1.0, 1.0);
  detection->view_angle = std::acos(cos_view);
  if (detection->view_angle > config_.max_view_angle) return reject(candidate, Rejection::kOblique);
  detection->X_CameraFace = X.matrix();
  detection->p_CameraBlock = p_face - normal * half;
  detection->reprojection_rms = rms_chosen * camera_.fx();
  detection->alternative_rms = rms_other * camera_.fx();
  detection->p_CameraBlock_alternative = Y.translation() - Y.linear().col(2) * half;
  const Eigen::Vector3d e1 = X.linear().col(0), e2 = X.linear().col(1);
  const Eigen::Vector3d& edge = std::abs(e1.z()) <= std::abs(e2.z()) ? e1 : e2;
  const double angle = std::atan2(edge.y(), edge.x());
  detection->yaw = angle - (M_PI / 2) * std::floor((angle + M_PI / 4) / (M_PI / 2));
  return true;
}

std::vector<Detection> Detector::detect(const std::uint8_t* image, int channels,
                                        const Eigen::Vector3d* up_Camera) {
  if (channels != 1 && channels != 3) {
    throw std::invalid_argument(
        "Detector.detect: image must have 1 (grey) or 3 (RGB) channels, got " +
        std::to_string(channels));
  }
  Eigen::Vector3d up = Eigen::Vector3d::Zero();
  if (up_Camera != nullptr) {
    if (!up_Camera->allFinite() || up_Camera->norm() < 1e-9) {
      throw std::invalid_argument("Detector.detect: up_Camera must be a finite, non-zero vector");
    }
    up = up_Camera->normalized();
  }
  up_Camera_ = up_Camera != nullptr ? &up : nullptr;
  statistics_.contrast_tiles = 0;
  statistics_.candidates = 0;
  statistics_.rejected.fill(0);
  statistics_.rejections.clear();
  const int w = camera_.width(), h = camera_.height();
  if (channels == 1) {
    // A header over the caller's pixels: read only, never written.
    grey_ = cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(image));
  } else {
    grey_buffer_.create(h, w, CV_8UC1);
    kernels::rgb_to_grey(image, static_cast<std::size_t>(w) * h, grey_buffer_.ptr<std::uint8_t>());
    grey_ = grey_buffer_;
  }
  if (decimation_ > 1) decimate(grey_, decimation_, &decimated_);
  found_.clear();
  if (find_candidates()) {
    for (const Candidate& candidate : candidates_) {
      // A glyph that simplifies to a quadrilateral (O, B, D at a distance) would otherwise be
      // refined almost to the end before its missing ring rejects it. Candidates come in scan
      // order of their top pixel, so a label's ring is refined before its glyph.
      if (inside_found_ring(candidate)) {
        reject(candidate, Rejection::kGlyph);
        continue;
      }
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
  up_Camera_ = nullptr;
  return kept;
}

}  // namespace cogbaxter::vision
