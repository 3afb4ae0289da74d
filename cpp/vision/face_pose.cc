#include "vision/face_pose.h"

#include <algorithm>
#include <cmath>

namespace cogbaxter::vision::face_pose {

namespace {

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

bool branches_apart(const PlanarPose& pose, double block) {
  return block_separation(pose, block) > kAmbiguousSeparation * block;
}

}  // namespace

double block_separation(const PlanarPose& pose, double block) {
  const Eigen::Isometry3d& X = pose.X_CameraModel;
  const Eigen::Isometry3d& Y = pose.X_CameraModel_alternative;
  return ((X.translation() - X.linear().col(2) * (block / 2)) -
          (Y.translation() - Y.linear().col(2) * (block / 2)))
      .norm();
}

double view_angle(const Eigen::Isometry3d& X_CameraFace) {
  const Eigen::Vector3d p = X_CameraFace.translation();
  return std::acos(std::clamp(-X_CameraFace.linear().col(2).dot(p) / p.norm(), -1.0, 1.0));
}

double yaw(const Eigen::Isometry3d& X_CameraFace) {
  const Eigen::Vector3d e1 = X_CameraFace.linear().col(0), e2 = X_CameraFace.linear().col(1);
  const Eigen::Vector3d& edge = std::abs(e1.z()) <= std::abs(e2.z()) ? e1 : e2;
  const double angle = std::atan2(edge.y(), edge.x());
  return angle - (M_PI / 2) * std::floor((angle + M_PI / 4) / (M_PI / 2));
}

bool needs_inner_square(const PlanarPose& pose, double block) {
  return pose.ok && pose.rms > kRefineRatio * pose.rms_alternative && branches_apart(pose, block);
}

Branch choose_branch(const PlanarPose& pose, double block, const Eigen::Vector3d* up_Camera) {
  if (!(pose.rms > kAmbiguousRatio * pose.rms_alternative && branches_apart(pose, block))) {
    return Branch::kBest;
  }
  if (up_Camera == nullptr) return Branch::kAmbiguous;
  // How far each branch's face normal is from level or upright.
  auto misalignment = [&](const Eigen::Isometry3d& T) {
    const double c = std::min(1.0, std::abs(T.linear().col(2).dot(*up_Camera)));
    const double from_level = std::acos(c);
    return std::min(from_level, M_PI / 2 - from_level);
  };
  const double a = misalignment(pose.X_CameraModel);
  const double b = misalignment(pose.X_CameraModel_alternative);
  if (std::min(a, b) > kRestingTolerance || std::abs(a - b) < kRestingTolerance) {
    return Branch::kAmbiguous;
  }
  return b < a ? Branch::kAlternative : Branch::kBest;
}

}  // namespace cogbaxter::vision::face_pose
