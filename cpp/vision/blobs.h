#pragma once
// Connected foreground blobs of a binary image and their outer boundaries: what the detector
// needs of cv::findContours, but without tracing the many specks that cannot be labels (the
// blobs are measured first, from runs, and only plausible ones are traced) and without
// allocating once its buffers have grown.

#include <opencv2/core.hpp>

#include <array>
#include <vector>

namespace cogbaxter::vision {

class BlobFinder {
 public:
  /// A blob of 8-connected non-zero pixels.
  struct Blob {
    int x0, y0, x1, y1;  ///< bounding box, inclusive
    int area;            ///< pixels
    cv::Point start;     ///< topmost, then leftmost, pixel (on the outer boundary)
  };

  /// Finds the blobs of non-zero pixels of `image` (CV_8UC1) inside `roi`; pixels outside
  /// the ROI count as background. Replaces the previous blobs().
  void find(const cv::Mat& image, const cv::Rect& roi);
  const std::vector<Blob>& blobs() const { return blobs_; }

  /// The outer boundary of `blob` (found in `image` within `roi`, as by find()): the centres
  /// of its boundary pixels in order, clockwise in the image (y down), by Moore-neighbour
  /// tracing from blob.start. Holes are not traced.
  void trace(const cv::Mat& image, const cv::Rect& roi, const Blob& blob,
             std::vector<cv::Point>* boundary) const;

 private:
  struct Run {
    int y, x0, x1;  // [x0, x1)
    int parent;     // union-find
  };
  int root(int i);
  static void trace_inside(const cv::Mat& image, const Blob& blob,
                           std::vector<cv::Point>* boundary);
  static void trace_clipped(const cv::Mat& image, const cv::Rect& roi, const Blob& blob,
                            std::vector<cv::Point>* boundary);

  std::vector<Run> runs_;
  std::vector<int> row_start_;  // index of each ROI row's first run, plus an end marker
  std::vector<int> blob_of_root_;
  std::vector<Blob> blobs_;
};

/// Whether a closed boundary (as traced by BlobFinder, clockwise or not) is a convex
/// quadrilateral: every boundary point within `tolerance` times the perimeter of the lines
/// joining four of its points, each of those well off the others' lines, and the four in
/// convex position; then `corners` are those points in boundary order. This is what the
/// Douglas-Peucker simplification of the boundary to four vertices would find, without its
/// recursion or allocation. False for fewer than 8 points or an area below `min_area`.
bool quadrilateral_of(const std::vector<cv::Point>& boundary, double tolerance, double min_area,
                      std::array<cv::Point, 4>* corners);

}  // namespace cogbaxter::vision
