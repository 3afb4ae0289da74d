#include "vision/candidates.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vision/image_kernels.h"

namespace cogbaxter::vision::candidates {

namespace {

constexpr double kDarkRatio = 0.4;  // a tile region holds ink if its min <= this * its max
static_assert(kDarkRatio == 0.4, "kernels::ink_on_paper tests 5 lo <= 2 hi");
// Thresholds sit between a region's darkest and brightest values in the log domain (offset
// by kLogOffset grey levels so that noise near black does not dominate), a little towards the
// bright end: reflectance ratios, not differences, separate ink from paper under uneven light.
constexpr double kLogOffset = 8.0;
constexpr double kLogFraction = 0.55;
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

// Keeps a dark blob's outer boundary (decimated pixels) if it is a plausible ring.
void add_candidate(const std::vector<cv::Point>& contour, const cv::Mat& grey, int w, int h,
                   int decimation, std::vector<Candidate>* out) {
  std::array<cv::Point, 4> polygon;
  if (!quadrilateral_of(contour, 0.05, kMinSide * kMinSide, &polygon)) return;
  const double sx = static_cast<double>(grey.cols) / w, sy = static_cast<double>(grey.rows) / h;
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
    corner += (corner - centre).normalized() * (0.7 * decimation);
  }
  out->push_back(candidate);
}

}  // namespace

// The table is indexed lo * 256 + hi for a region whose darkest and brightest values are lo
// and hi.
const std::uint8_t* threshold_table() {
  static const std::vector<std::uint8_t> table = [] {
    std::vector<std::uint8_t> t(256 * 256);
    for (int lo = 0; lo < 256; ++lo) {
      for (int hi = 0; hi < 256; ++hi) {
        const double thr = std::pow(lo + kLogOffset, 1.0 - kLogFraction) *
                               std::pow(hi + kLogOffset, kLogFraction) -
                           kLogOffset;
        t[lo * 256 + hi] = static_cast<std::uint8_t>(std::clamp(std::lround(thr), 1L, 255L));
      }
    }
    return t;
  }();
  return table.data();
}

int find(const cv::Mat& grey, int decimation, double min_contrast_levels, Buffers* b,
         std::vector<Candidate>* out) {
  out->clear();
  if (decimation > 1) decimate(grey, decimation, &b->decimated);
  const cv::Mat& small = decimation == 1 ? grey : b->decimated;
  const int w = small.cols, h = small.rows;
  const int tw = (w + kTile - 1) / kTile, th = (h + kTile - 1) / kTile;
  const int full = w / kTile;  // tiles spanning kTile whole columns
  const std::size_t tiles = static_cast<std::size_t>(tw) * th;
  b->tile_min.resize(tiles);
  b->tile_max.resize(tiles);
  b->spread_min.resize(tiles);
  b->spread_max.resize(tiles);
  b->column_min.resize(std::max(w, tw));
  b->column_max.resize(std::max(w, tw));
  for (int ty = 0; ty < th; ++ty) {
    // Min and max down each column of the tile row, then across each tile's columns, then
    // across each tile's horizontal neighbours (the 3x3 neighbourhood, separably).
    const int y0 = ty * kTile, y1 = std::min(h, y0 + kTile);
    std::uint8_t* cmin = b->column_min.data();
    std::uint8_t* cmax = b->column_max.data();
    std::copy_n(small.ptr<std::uint8_t>(y0), w, cmin);
    std::copy_n(small.ptr<std::uint8_t>(y0), w, cmax);
    for (int y = y0 + 1; y < y1; ++y)
      kernels::min_max_accumulate(small.ptr<std::uint8_t>(y), w, cmin, cmax);
    std::uint8_t* mn = b->tile_min.data() + static_cast<std::size_t>(ty) * tw;
    std::uint8_t* mx = b->tile_max.data() + static_cast<std::size_t>(ty) * tw;
    kernels::min_max_groups4(cmin, cmax, full, mn, mx);
    if (full < tw) {  // a last, narrower tile
      mn[full] = *std::min_element(cmin + full * kTile, cmin + w);
      mx[full] = *std::max_element(cmax + full * kTile, cmax + w);
    }
    kernels::min_max_spread3(mn, mx, tw, b->spread_min.data() + static_cast<std::size_t>(ty) * tw,
                             b->spread_max.data() + static_cast<std::size_t>(ty) * tw);
  }
  // A threshold of 0 marks a region without ink on paper: no pixel is below it.
  const std::uint8_t* thresholds = threshold_table();
  b->tile_thr.resize(tiles);
  int contrast_tiles = 0;
  const int min_contrast = static_cast<int>(std::ceil(min_contrast_levels));
  std::uint8_t* lo = b->column_min.data();  // reused: the 3x3 minimum and maximum of a tile row
  std::uint8_t* hi = b->column_max.data();
  b->tile_ink.resize(static_cast<std::size_t>(tw));
  std::uint8_t* ink = b->tile_ink.data();  // 1 where a tile of the row holds ink on paper
  for (int ty = 0; ty < th; ++ty) {
    const std::size_t up = static_cast<std::size_t>(std::max(0, ty - 1)) * tw;
    const std::size_t here = static_cast<std::size_t>(ty) * tw;
    const std::size_t down = static_cast<std::size_t>(std::min(th - 1, ty + 1)) * tw;
    kernels::min3_max3(b->spread_min.data() + up, b->spread_min.data() + here,
                       b->spread_min.data() + down, b->spread_max.data() + up,
                       b->spread_max.data() + here, b->spread_max.data() + down, tw, lo, hi);
    std::uint8_t* thr = b->tile_thr.data() + here;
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
  if (contrast_tiles == 0) return 0;

  b->binary.create(h, w, CV_8UC1);
  std::uint8_t* thr = b->column_min.data();  // reused: the threshold of each column
  for (int y = 0; y < h; ++y) {
    if (y % kTile == 0) {
      const std::uint8_t* tile = b->tile_thr.data() + static_cast<std::size_t>(y / kTile) * tw;
      for (int tx = 0; tx < full; ++tx) {
        const std::uint32_t four = tile[tx] * 0x01010101u;
        std::memcpy(thr + kTile * tx, &four, kTile);
      }
      std::fill(thr + full * kTile, thr + w, tile[tw - 1]);
    }
    kernels::below(small.ptr<std::uint8_t>(y), thr, w, b->binary.ptr<std::uint8_t>(y));
  }
  // Every blob at any depth (a ring sits inside the dark blob of its block's side faces and
  // the table); only the outer boundaries of plausible ones are traced. Dark pixels exist only
  // in tiles with contrast, so most of the frame is skipped a word at a time.
  const cv::Rect all(0, 0, w, h);
  b->blob_finder.find(b->binary, all);
  for (const BlobFinder::Blob& blob : b->blob_finder.blobs()) {
    const int bw = blob.x1 - blob.x0 + 1, bh = blob.y1 - blob.y0 + 1;
    if (bw < kMinSide || bh < kMinSide || bw > w / 2 || bh > h / 2) continue;
    if (blob.x0 <= 1 || blob.y0 <= 1 || blob.x1 >= w - 2 || blob.y1 >= h - 2) {
      continue;  // touches the border: the face is not wholly in view
    }
    b->blob_finder.trace(b->binary, all, blob, &b->boundary);
    add_candidate(b->boundary, grey, w, h, decimation, out);
  }
  return contrast_tiles;
}

}  // namespace cogbaxter::vision::candidates
