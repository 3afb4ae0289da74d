#pragma once
// Stage 5 of the detector: the face's pose from the ring's square pose (square_pose.h), and
// what follows from it: the block's centre half a block behind the face, the view angle, the
// yaw, and which branch of the planar ambiguity to believe.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vision/square_pose.h"

namespace cogbaxter::vision::face_pose {

/// How far apart the two branches of a planar pose put the centre of a block of edge `block`.
double block_separation(const PlanarPose& pose, double block);

/// The angle between a face's normal and the line of sight to its centre, radians.
double view_angle(const Eigen::Isometry3d& X_CameraFace);

/// The block's yaw about the optical axis modulo a quarter turn, in [-pi/4, pi/4): the angle
/// from the camera's x axis to the face edge most parallel to the image plane.
double yaw(const Eigen::Isometry3d& X_CameraFace);

/// Which branch of a pose to report.
enum class Branch { kBest, kAlternative, kAmbiguous };

/// The planar ambiguity: a small face seen obliquely can fit a tilt either way about the line
/// of sight almost equally well. When the two branches disagree on where the block is, a known
/// up direction (unit, camera frame; null if unknown) settles it, since a block resting on
/// something has faces either level or upright; without one, or when neither branch is
/// resting-like enough, the pose is ambiguous.
Branch choose_branch(const PlanarPose& pose, double block, const Eigen::Vector3d* up_Camera);

/// Whether the tilt is in enough doubt that the ring's inner square should be measured too.
bool needs_inner_square(const PlanarPose& pose, double block);

}  // namespace cogbaxter::vision::face_pose
