#include "vision/blobs.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace cogbaxter::vision {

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
    int x = roi.x;
    const int end = roi.x + roi.width;
    while (x < end) {
      // Skip background eight bytes at a time (most of a region is background).
      while (x + 8 <= end) {
        std::uint64_t word;
        std::memcpy(&word, row + x, 8);
        if (word != 0) break;
        x += 8;
      }
      while (x < end && row[x] == 0) ++x;
      if (x == end) break;
      const int x0 = x;
      while (x < end && row[x] != 0) ++x;
      const int index = static_cast<int>(runs_.size());
      runs_.push_back({y, x0, x, index});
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
  // Neighbours clockwise in the image (y down), starting east.
  static const int dx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
  static const int dy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
  // Direction index of a unit offset (dx + 1) + 3 (dy + 1).
  static const int direction_of[9] = {5, 6, 7, 4, -1, 0, 3, 2, 1};
  auto foreground = [&](int x, int y) {
    return x >= roi.x && y >= roi.y && x < roi.x + roi.width && y < roi.y + roi.height &&
           image.ptr<std::uint8_t>(y)[x] != 0;
  };
  boundary->clear();
  const cv::Point start = blob.start;
  boundary->push_back(start);
  // Entering the start pixel from the west: its west and upper neighbours are background.
  cv::Point current = start;
  int back = 4;
  cv::Point first_move(-1, -1);
  const std::size_t limit = 4 * static_cast<std::size_t>(blob.area) + 8;
  while (boundary->size() < limit) {
    int d = -1;
    for (int k = 1; k <= 8; ++k) {
      const int c = (back + k) % 8;
      if (foreground(current.x + dx[c], current.y + dy[c])) {
        d = c;
        break;
      }
    }
    if (d < 0) return;  // a single pixel
    const cv::Point next(current.x + dx[d], current.y + dy[d]);
    // Stop on re-entering the start the way the trace first left it (Jacob's criterion).
    if (current == start && first_move.x >= 0 && next == first_move) break;
    if (first_move.x < 0) first_move = next;
    // The new backtrack is the background pixel examined just before `next`.
    const int p = (d + 7) % 8;
    const int bx = dx[p] - dx[d], by = dy[p] - dy[d];
    back = direction_of[(bx + 1) + 3 * (by + 1)];
    current = next;
    if (current == start) continue;
    boundary->push_back(current);
  }
}

}  // namespace cogbaxter::vision
