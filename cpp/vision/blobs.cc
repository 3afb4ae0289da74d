#include "vision/blobs.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace cogbaxter::vision {

namespace {

// Bit k set where byte k of w (in memory order, little-endian) is non-zero.
inline std::uint64_t nonzero_bits8(std::uint64_t w) {
  constexpr std::uint64_t kLow7 = 0x7F7F7F7F7F7F7F7Full, kHigh = 0x8080808080808080ull;
  const std::uint64_t high = (((w & kLow7) + kLow7) | w) & kHigh;  // 0x80 in non-zero bytes
  // Gather the eight high bits into the top byte (bit 8k + 7 moves to bit 56 + k).
  return (high * 0x0002040810204081ull) >> 56;
}

// The n lowest bits set, 0 <= n <= 64.
inline std::uint64_t low_bits(int n) { return n >= 64 ? ~0ull : (1ull << n) - 1; }

}  // namespace

int BlobFinder::root(int i) {
  while (runs_[i].parent != i) {
    runs_[i].parent = runs_[runs_[i].parent].parent;  // path halving
    i = runs_[i].parent;
  }
  return i;
}

void BlobFinder::find(const cv::Mat& image, const cv::Rect& roi) {
  runs_.clear();
  row_start_.clear();
  blobs_.clear();
  for (int y = roi.y; y < roi.y + roi.height; ++y) {
    row_start_.push_back(static_cast<int>(runs_.size()));
    const std::uint8_t* row = image.ptr<std::uint8_t>(y);
    const int end = roi.x + roi.width;
    // Runs from bit masks of 64 pixels at a time: a mask of 0 skips 64 background pixels, and
    // each run costs a few bit operations instead of a branch per pixel.
    int open = -1;  // start of a run that reaches the end of the previous chunk
    for (int x = roi.x; x < end; x += 64) {
      const int width = std::min(64, end - x);
      std::uint64_t mask = 0;
      if (width == 64) {
        std::uint64_t words[8], any = 0;
        std::memcpy(words, row + x, 64);
        for (const std::uint64_t w : words) any |= w;
        if (any == 0 && open < 0) continue;  // 64 background pixels
        for (int k = 0; k < 8; ++k) mask |= nonzero_bits8(words[k]) << (8 * k);
      } else {
        for (int k = 0; k < width; ++k) mask |= static_cast<std::uint64_t>(row[x + k] != 0) << k;
      }
      int bit = 0;
      while (bit < width) {
        const std::uint64_t ahead = mask >> bit;  // bits from `bit` on
        if (open < 0) {
          if (ahead == 0) break;
          bit += __builtin_ctzll(ahead);
          open = x + bit;
          continue;
        }
        // Inside a run: it ends at the next zero bit, unless that is past the chunk.
        const std::uint64_t gaps = ~ahead & low_bits(width - bit);
        if (gaps == 0) break;
        bit += __builtin_ctzll(gaps);
        const int index = static_cast<int>(runs_.size());
        runs_.push_back({y, open, x + bit, index});
        open = -1;
      }
    }
    if (open >= 0) {
      const int index = static_cast<int>(runs_.size());
      runs_.push_back({y, open, end, index});
    }
  }
  row_start_.push_back(static_cast<int>(runs_.size()));
  // Join each run to the runs of the row above it touches (8-connectivity: diagonal contact
  // counts, so [a0, a1) meets [b0, b1) when a0 <= b1 and b0 <= a1).
  for (int r = 1; r + 1 < static_cast<int>(row_start_.size()); ++r) {
    int above = row_start_[r - 1];
    const int above_end = row_start_[r];
    for (int i = row_start_[r]; i < row_start_[r + 1]; ++i) {
      while (above < above_end && runs_[above].x1 < runs_[i].x0) ++above;
      for (int j = above; j < above_end && runs_[j].x0 <= runs_[i].x1; ++j) {
        const int a = root(i), b = root(j);
        if (a != b) runs_[std::max(a, b)].parent = std::min(a, b);
      }
    }
  }
  // Measure each blob; runs come in scan order, so a blob's first run is its topmost-leftmost.
  blob_of_root_.assign(runs_.size(), -1);
  for (int i = 0; i < static_cast<int>(runs_.size()); ++i) {
    const Run& run = runs_[i];
    const int r = root(i);
    if (blob_of_root_[r] < 0) {
      blob_of_root_[r] = static_cast<int>(blobs_.size());
      blobs_.push_back({run.x0, run.y, run.x1 - 1, run.y, 0, cv::Point(run.x0, run.y)});
    }
    Blob& blob = blobs_[blob_of_root_[r]];
    blob.x0 = std::min(blob.x0, run.x0);
    blob.x1 = std::max(blob.x1, run.x1 - 1);
    blob.y1 = std::max(blob.y1, run.y);
    blob.area += run.x1 - run.x0;
  }
}

void BlobFinder::trace(const cv::Mat& image, const cv::Rect& roi, const Blob& blob,
                       std::vector<cv::Point>* boundary) const {
  // A blob at least a pixel inside the ROI needs no bounds checks: every neighbour probed is
  // in it.
  if (blob.x0 > roi.x && blob.y0 > roi.y && blob.x1 < roi.x + roi.width - 1 &&
      blob.y1 < roi.y + roi.height - 1) {
    trace_inside(image, blob, boundary);
    return;
  }
  trace_clipped(image, roi, blob, boundary);
}

namespace {

// Neighbours clockwise in the image (y down), starting east, twice over so that a search from
// any direction needs no wrap-around.
constexpr int kDx[16] = {1, 1, 0, -1, -1, -1, 0, 1, 1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[16] = {0, 1, 1, 1, 0, -1, -1, -1, 0, 1, 1, 1, 0, -1, -1, -1};
// After a move in direction d, the search around the new pixel starts just past the
// background pixel examined before it (direction (d + 7) % 8 from the old pixel), whose
// direction from the new pixel this is.
constexpr int kBack[8] = {6, 6, 0, 0, 2, 2, 4, 4};

}  // namespace

void BlobFinder::trace_inside(const cv::Mat& image, const Blob& blob,
                              std::vector<cv::Point>* boundary) {
  const std::uint8_t* data = image.ptr<std::uint8_t>();
  const std::ptrdiff_t step = static_cast<std::ptrdiff_t>(image.step[0]);
  std::ptrdiff_t offset[8];
  for (int k = 0; k < 8; ++k) offset[k] = kDx[k] + kDy[k] * step;
  boundary->clear();
  // The position is kept in two ints (not a cv::Point updated field by field and then copied
  // whole, which stalls store forwarding at every step).
  const int x0 = blob.start.x, y0 = blob.start.y;
  int x = x0, y = y0;
  boundary->emplace_back(x, y);
  const std::uint8_t* p = data + y0 * step + x0;
  int back = 4;    // entering the start pixel from the west
  int first = -1;  // the direction of the first move
  const std::size_t limit = 4 * static_cast<std::size_t>(blob.area) + 8;
  while (boundary->size() < limit) {
    // The eight neighbours as bits, twice over, so that the first foreground one after
    // `back` (clockwise) is a count of trailing zeros rather than a loop of branches.
    unsigned around = 0;
    for (int k = 0; k < 8; ++k) around |= static_cast<unsigned>(p[offset[k]] != 0) << k;
    const unsigned ahead = ((around | around << 8) >> (back + 1)) & 0xFFu;
    if (ahead == 0) return;  // a single pixel
    const int d = (back + 1 + __builtin_ctz(ahead)) & 7;
    const bool at_start = x == x0 && y == y0;
    // Stop on re-entering the start the way the trace first left it (Jacob's criterion).
    if (at_start && first >= 0 && d == first) break;
    if (first < 0) first = d;
    p += offset[d];
    x += kDx[d];
    y += kDy[d];
    back = kBack[d];
    if (x == x0 && y == y0) continue;
    boundary->emplace_back(x, y);
  }
}

void BlobFinder::trace_clipped(const cv::Mat& image, const cv::Rect& roi, const Blob& blob,
                               std::vector<cv::Point>* boundary) {
  auto foreground = [&](int x, int y) {
    return x >= roi.x && y >= roi.y && x < roi.x + roi.width && y < roi.y + roi.height &&
           image.ptr<std::uint8_t>(y)[x] != 0;
  };
  boundary->clear();
  const cv::Point start = blob.start;
  boundary->push_back(start);
  cv::Point current = start;
  int back = 4;
  int first = -1;
  const std::size_t limit = 4 * static_cast<std::size_t>(blob.area) + 8;
  while (boundary->size() < limit) {
    int d = back + 1;
    while (d <= back + 8 && !foreground(current.x + kDx[d], current.y + kDy[d])) ++d;
    if (d > back + 8) return;
    d &= 7;
    if (current == start && first >= 0 && d == first) break;
    if (first < 0) first = d;
    current.x += kDx[d];
    current.y += kDy[d];
    back = kBack[d];
    if (current == start) continue;
    boundary->push_back(current);
  }
}

bool quadrilateral_of(const std::vector<cv::Point>& boundary, double tolerance, double min_area,
                      std::array<cv::Point, 4>* corners) {
  const int n = static_cast<int>(boundary.size());
  if (n < 8) return false;
  const cv::Point* p = boundary.data();
  // Perimeter (steps are straight or diagonal), twice the area and the centroid, in one pass.
  int straight = 0, diagonal = 0;
  long twice_area = 0, sx = 0, sy = 0;
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const int dx = p[i].x - p[j].x, dy = p[i].y - p[j].y;
    (dx != 0 && dy != 0 ? diagonal : straight) += 1;
    twice_area += static_cast<long>(p[j].x) * p[i].y - static_cast<long>(p[i].x) * p[j].y;
    sx += p[i].x;
    sy += p[i].y;
  }
  if (0.5 * std::abs(static_cast<double>(twice_area)) < min_area) return false;
  const double eps = tolerance * (straight + diagonal * std::sqrt(2.0));
  // On a convex polygon the point farthest from an inner point is a vertex, and so is the
  // point farthest from a vertex.
  auto farthest_from = [&](double cx, double cy) {
    int best = 0;
    double best_d = -1.0;
    for (int i = 0; i < n; ++i) {
      const double dx = p[i].x - cx, dy = p[i].y - cy;
      const double d = dx * dx + dy * dy;
      if (d > best_d) best_d = d, best = i;
    }
    return best;
  };
  const int a = farthest_from(static_cast<double>(sx) / n, static_cast<double>(sy) / n);
  const int c = farthest_from(p[a].x, p[a].y);
  // The point of the chain from index `from` forwards to `to` farthest from their chord, and
  // that distance.
  auto farthest_off = [&](int from, int to, double* distance) {
    const long ux = p[to].x - p[from].x, uy = p[to].y - p[from].y;
    int best = from;
    long best_cross = 0;  // twice the triangle's area: exact, in integers
    const int end = to > from ? to : to + n;
    for (int k = from + 1; k < end; ++k) {
      const int i = k < n ? k : k - n;
      const long cross = std::labs(ux * (p[i].y - p[from].y) - uy * (p[i].x - p[from].x));
      if (cross > best_cross) best_cross = cross, best = i;
    }
    const double length = std::sqrt(static_cast<double>(ux * ux + uy * uy));
    *distance = length > 0.0 ? best_cross / length : 0.0;
    return best;
  };
  // Douglas-Peucker from a and c, splitting chains while a point lies more than eps off its
  // chord, and giving up at a fifth vertex.
  int index[5] = {a, c};
  int vertices = 2;
  int chains[8][2] = {{a, c}, {c, a}};
  int pending = 2;
  while (pending > 0) {
    const int from = chains[pending - 1][0], to = chains[pending - 1][1];
    --pending;
    double deviation;
    const int split = farthest_off(from, to, &deviation);
    if (deviation <= eps) continue;
    if (vertices == 4) return false;  // more than four corners
    index[vertices++] = split;
    chains[pending][0] = from, chains[pending][1] = split, ++pending;
    chains[pending][0] = split, chains[pending][1] = to, ++pending;
  }
  if (vertices != 4) return false;  // a triangle, a line or a speck
  // In boundary order from a.
  auto after_a = [&](int i) { return i >= a ? i - a : i - a + n; };
  std::sort(index, index + 4, [&](int i, int j) { return after_a(i) < after_a(j); });
  // Convex: consecutive edges turn the same way at every corner.
  int turns = 0;
  for (int k = 0; k < 4; ++k) {
    const cv::Point e0 = p[index[(k + 1) % 4]] - p[index[k]];
    const cv::Point e1 = p[index[(k + 2) % 4]] - p[index[(k + 1) % 4]];
    const long cross = static_cast<long>(e0.x) * e1.y - static_cast<long>(e0.y) * e1.x;
    turns += cross > 0 ? 1 : cross < 0 ? -1 : 0;
  }
  if (std::abs(turns) != 4) return false;
  for (int k = 0; k < 4; ++k) (*corners)[k] = p[index[k]];
  return true;
}

}  // namespace cogbaxter::vision
