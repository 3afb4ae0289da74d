#pragma once
// The block detector: finds the printed labels of label.h in a camera frame, identifies each
// glyph against an alphabet (rotation-invariant), and measures each block's pose from the
// label's ring, whose size follows from the known block size.
//
// Stages (the workspace buffers are kept between frames):
//  1. Candidates, on the frame decimated by an integer factor (area average): min and max over
//     4x4 tiles and their 3x3 neighbourhoods; tiles without ink-on-paper contrast (a large
//     max-min difference *and* a dark minimum relative to the maximum) are ignored, which is
//     what makes frames without labels cheap; the rest is thresholded halfway, and the outer
//     boundaries of dark regions (at any nesting depth) that simplify to convex
//     quadrilaterals are kept.
//  2. Edges, at full resolution: points along each side of the ring's outer edge are located
//     to a fraction of a pixel (maximum gradient across the edge, parabolic peak), undistorted
//     through the camera model, and fitted with straight lines; the corners are the lines'
//     intersections. Sides that are not straight (occlusion) reject the candidate.
//  3. Verification: the ring must be dark and the paper outside and inside it light all the
//     way round, or the face is treated as partially occluded and rejected. A candidate
//     inside the ring of a face already found (its glyph) is dropped before stage 2.
//  4. Identity: a 16x16 grid of ink coverage over the glyph area is compared (normalised
//     cross-correlation) with each alphabet glyph in its four quarter turns. The symbol is
//     unknown if the best score is below min_score or if another printable glyph (one that
//     the label font can print and that is not in the alphabet) matches better: labels are
//     printed in one font, so "not in the alphabet" is an open set over that font. The best
//     quarter turn orders the corners.
//  5. Pose: the ring's square pose (square_pose.h) from its undistorted corners. The block's
//     centre is the face centre pushed half a block along the face's inward normal. Faces seen
//     at more than max_view_angle are dropped, and so are faces whose tilt the image cannot
//     settle (both branches of the planar ambiguity fit, and they place the block apart).
//     Faces of one block (a top and a side face) are merged into the most frontal one.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "vision/blobs.h"
#include "vision/camera.h"

namespace cogbaxter::vision {

/// Settings of a detector.
struct DetectorConfig {
  /// The glyphs to identify (code points); anything else is reported as unknown.
  std::vector<std::int32_t> alphabet{'A', 'B', 'C', 'L', 'T', 'O'};
  /// Edge of the (cubic) blocks, metres; the ring measured is label::kRingOuter of it.
  double block_size = 0.05;
  /// Farthest distance at which blocks must be found; sizes the decimation.
  double max_distance = 0.8;
  /// Decimation of the candidate stage (1, 2 or 4), or 0 to choose from the camera and
  /// max_distance (2 when the ring is at least 16 pixels across at max_distance, else 1).
  int decimation = 0;
  /// Similarity (normalised cross-correlation, -1..1) below which a glyph is unknown. A glyph
  /// is also unknown when another capital letter or digit, not in the alphabet, matches it
  /// better (by a small margin).
  double min_score = 0.75;
  /// Faces seen more obliquely than this (radians, between the face normal and the line of
  /// sight) are not reported: their letter and pose are unreliable.
  double max_view_angle = 1.05;  // 60 degrees
  /// Smallest ink-to-paper difference, grey levels, for a candidate to be considered.
  double min_contrast = 16.0;
};

/// One detected block face.
struct Detection {
  /// The identified glyph, or 0 for a symbol not in the alphabet (unknown).
  std::int32_t code_point = 0;
  /// The alphabet glyph closest to the symbol (also for unknown symbols).
  std::int32_t best_code_point = 0;
  /// Similarity to best_code_point, -1..1.
  double score = 0.0;
  /// The ring's outer corners in image pixels (as seen, i.e. distorted): top-left, top-right,
  /// bottom-right, bottom-left of the upright glyph, clockwise in the image.
  std::array<Eigen::Vector2d, 4> corners;
  /// The face's frame in the camera frame: origin at the face centre, x along the glyph's
  /// reading direction, y along its up direction, z out of the face (towards the camera).
  Eigen::Matrix4d X_CameraFace = Eigen::Matrix4d::Identity();
  /// The block's centre in the camera frame.
  Eigen::Vector3d p_CameraBlock = Eigen::Vector3d::Zero();
  /// The block's yaw about the camera's optical axis, modulo the cube's quarter-turn symmetry:
  /// the angle from the camera's x axis to the face edge most parallel to the image plane,
  /// wrapped to [-pi/4, pi/4).
  double yaw = 0.0;
  /// Angle between the face normal and the line of sight to the face centre, radians.
  double view_angle = 0.0;
  /// Root-mean-square distance of the edge points from their fitted lines, pixels.
  double edge_rms = 0.0;
  /// Reprojection error of the ring's corners under the pose, pixels (RMS).
  double reprojection_rms = 0.0;
  /// The same under the other branch of the planar ambiguity (a face tilted the other way
  /// about the line of sight); close to reprojection_rms means the tilt is uncertain.
  double alternative_rms = 0.0;
  /// The block centre the other branch would give.
  Eigen::Vector3d p_CameraBlock_alternative = Eigen::Vector3d::Zero();
};

/// Why a candidate quadrilateral was not reported.
enum class Rejection : int {
  kContrast = 0,      ///< no dark ring on light paper where the quadrilateral is
  kEdges = 1,         ///< the ring's sides could not be located
  kStraightness = 2,  ///< sides not straight (a corner cut off, a bent edge)
  kOccluded = 3,      ///< ring or paper interrupted: something covers part of the label
  kOblique = 4,       ///< seen at more than max_view_angle
  kMerged = 5,        ///< a second face of a block already reported
  kAmbiguous = 6,     ///< the face's tilt (and so the block centre) is not determined
  kGlyph = 7,         ///< inside the ring of a label already found: that label's glyph
};
constexpr int kRejectionCount = 8;

/// What happened to the candidates of the last frame, for diagnosis and benchmarks.
struct DetectorStatistics {
  int contrast_tiles = 0;  ///< candidate-stage tiles with ink-on-paper contrast
  int candidates = 0;      ///< convex quadrilaterals found
  std::array<int, kRejectionCount> rejected{};  ///< per Rejection
  /// Each rejected candidate: the reason and the centre of its corners, pixels.
  std::vector<std::pair<Rejection, Eigen::Vector2d>> rejections;
};

/// Finds blocks in frames of one camera. Not thread-safe: one detector per thread.
class Detector {
 public:
  /// @throws std::invalid_argument if the alphabet is empty, holds a code point the label
  ///         font cannot draw or holds two glyphs that look alike under some quarter turn
  ///         (a rotation-invariant detector could not tell them apart), or a setting is out
  ///         of range.
  explicit Detector(const CameraModel& camera, const DetectorConfig& config = {});

  const CameraModel& camera() const { return camera_; }
  const DetectorConfig& config() const { return config_; }
  int decimation() const { return decimation_; }
  /// Candidate counts of the last detect() call.
  const DetectorStatistics& statistics() const { return statistics_; }

  /// Detects the blocks in `image`: camera().height() x camera().width() pixels of 1 (grey)
  /// or 3 (RGB, converted with the BT.601 weights) interleaved bytes, row-major. The image is
  /// only read, and not referenced after the call.
  ///
  /// `up_Camera`, if given, is the world's up direction in the camera frame (from the arm's
  /// kinematics). Blocks resting on a table or on each other have faces that are level or
  /// upright, which settles the planar ambiguity of small, oblique faces; without it such
  /// faces are rejected as ambiguous.
  /// @throws std::invalid_argument if channels is not 1 or 3, or up_Camera is zero or not
  ///         finite.
  std::vector<Detection> detect(const std::uint8_t* image, int channels,
                                const Eigen::Vector3d* up_Camera = nullptr);

 private:
  static constexpr int kMaxSteps = 48;  // edge search samples across a side

  struct Candidate {
    std::array<Eigen::Vector2d, 4> corners;  // full-resolution pixels, clockwise
  };
  struct Template {
    std::int32_t code_point;
    std::vector<float> cells;              // zero mean, unit norm
    std::vector<float> rival_similarity;   // alphabet glyphs: similarity to each rival
  };

  // How one pass of fit_sides looks for an edge.
  struct EdgeSearch {
    double reach;     // pixels either side of the given side, along its normal
    int points;       // at most this many edge points per side
    double polarity;  // +1: the step rises outwards (outer edge), -1: falls (inner edge)
    bool normalized;  // fit in normalised coordinates (else pixels, and return pixels)
  };

  bool find_candidates();
  // Keeps a dark blob's outer boundary (decimated pixels) if it is a plausible ring.
  void add_candidate(const std::vector<cv::Point>& contour, int w, int h);
  // Normalised coordinates of a pixel, from the table when the camera has distortion.
  Eigen::Vector2d undistort(const Eigen::Vector2d& pixel) const;
  // Samples the ring and the paper on both sides of it through a label-to-pixel homography,
  // per_side points on each side of each band; sets ink_level_ and paper_level_ (medians),
  // ring_max_ and paper_min_.
  void sample_bands(const Eigen::Matrix3d& label_to_pixel, int per_side);
  // Locates an edge of the ring along each side of the quadrilateral `corners` (pixels) as
  // `search` says; returns the corners (intersections of the fitted lines) in normalised
  // coordinates (or pixels) and the RMS distance of the edge points from their lines, pixels.
  bool fit_sides(const std::array<Eigen::Vector2d, 4>& corners, const EdgeSearch& search,
                 std::array<Eigen::Vector2d, 4>* normalized, double* rms);
  bool refine(const Candidate& candidate, Detection* detection);
  bool reject(const Candidate& candidate, Rejection why);
  // Whether the candidate lies wholly inside the ring of a face found in this frame.
  bool inside_found_ring(const Candidate& candidate) const;
  // Bilinear sample of the frame at (x, y), clamped at the border unless inside_.
  float sample(float x, float y) const;

  CameraModel camera_;
  DetectorConfig config_;
  int decimation_;
  std::vector<Template> templates_;  // the alphabet
  std::vector<Template> rivals_;     // every other printable glyph that can be told apart
  // Workspace, reused across frames (vectors keep their capacity).
  cv::Mat grey_;         // the frame as grey: a view of the input, or grey_buffer_
  cv::Mat grey_buffer_;  // colour frames converted
  cv::Mat decimated_;
  cv::Mat binary_;
  std::vector<std::uint8_t> tile_min_, tile_max_, tile_thr_, column_min_, column_max_;
  std::vector<std::uint8_t> spread_min_, spread_max_, tile_ink_;
  std::vector<double> undistorted_;  // normalised x, y on a grid of pixels (distortion only)
  int undistort_columns_ = 0, undistort_rows_ = 0;
  BlobFinder blob_finder_;
  std::vector<cv::Point> boundary_;
  std::vector<Candidate> candidates_;
  std::vector<Detection> found_;
  std::vector<float> cells_, residuals_, sorted_;
  std::vector<Eigen::Vector2d> edge_points_;
  double ink_level_ = 0.0, paper_level_ = 0.0;
  float ring_max_ = 0.0f, paper_min_ = 0.0f;  // the lightest ring and darkest paper sample
  const Eigen::Vector3d* up_Camera_ = nullptr;  // during detect(): the caller's up, if any
  bool inside_ = false;  // during refine(): the candidate's label lies well inside the frame
  DetectorStatistics statistics_;
};

}  // namespace cogbaxter::vision
