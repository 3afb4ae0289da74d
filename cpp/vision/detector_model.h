#pragma once
// The immutable half of the block detector (Pinocchio's Model): the camera, the settings, the
// glyph templates of the alphabet and its rivals, and the undistortion table. Built once,
// never changed, so any number of threads may share one (each with its own
// DetectorWorkspace, detector.h).

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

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
  /// sight) are not reported: their letter and pose are unreliable. Exactly 60 degrees, the
  /// figure the documentation and every shipped (Python) run have used; the accuracy
  /// benchmarks were measured with it.
  double max_view_angle = M_PI / 3;
  /// Smallest ink-to-paper difference, grey levels, for a candidate to be considered.
  double min_contrast = 16.0;
};

/// A glyph as the detector compares it: ink coverage on the decoding grid (glyph_decode.h),
/// zero mean and unit norm.
struct GlyphTemplate {
  std::int32_t code_point = 0;
  std::vector<float> cells;
  /// Alphabet glyphs only: the similarity to each rival, in the order of rivals().
  std::vector<float> rival_similarity;
};

/// Camera, settings and templates of a detector. Immutable; safe to share between threads.
class DetectorModel {
 public:
  /// @throws std::invalid_argument if the alphabet is empty, holds a code point the label
  ///         font cannot draw or holds two glyphs that look alike under some quarter turn
  ///         (a rotation-invariant detector could not tell them apart), or a setting is out
  ///         of range.
  explicit DetectorModel(const CameraModel& camera, const DetectorConfig& config = {});

  const CameraModel& camera() const { return camera_; }
  const DetectorConfig& config() const { return config_; }
  /// The decimation of the candidate stage in use (config().decimation, or the automatic one).
  int decimation() const { return decimation_; }
  /// The alphabet's glyphs.
  const std::vector<GlyphTemplate>& templates() const { return templates_; }
  /// Every other printable glyph that can be told apart from the alphabet's.
  const std::vector<GlyphTemplate>& rivals() const { return rivals_; }

  /// Normalised coordinates of a pixel: from a table when the camera has distortion (within
  /// about 1e-3 pixel of the exact inverse), else exact.
  Eigen::Vector2d undistort(const Eigen::Vector2d& pixel) const;

 private:
  CameraModel camera_;
  DetectorConfig config_;
  int decimation_ = 1;
  std::vector<GlyphTemplate> templates_;
  std::vector<GlyphTemplate> rivals_;
  std::vector<double> undistorted_;  // normalised x, y on a grid of pixels (distortion only)
  int undistort_columns_ = 0, undistort_rows_ = 0;
};

}  // namespace cogbaxter::vision
