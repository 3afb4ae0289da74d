#pragma once
// What the block detector reports: one Detection per block face found, and why the other
// candidates of a frame were not reported.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace cogbaxter::vision {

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

  /// Forgets the last frame (keeps the capacity).
  void clear() {
    contrast_tiles = 0;
    candidates = 0;
    rejected.fill(0);
    rejections.clear();
  }
  /// Counts one rejected candidate whose corners centre on `centre`.
  void reject(Rejection why, const Eigen::Vector2d& centre) {
    ++rejected[static_cast<int>(why)];
    rejections.emplace_back(why, centre);
  }
};

/// The centre of a quadrilateral's four corners.
inline Eigen::Vector2d centre_of(const std::array<Eigen::Vector2d, 4>& corners) {
  return 0.25 * (corners[0] + corners[1] + corners[2] + corners[3]);
}

}  // namespace cogbaxter::vision
