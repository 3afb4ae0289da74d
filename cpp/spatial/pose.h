#pragma once
// Rigid poses at the edge of the Bullet scene: validation of 4x4 inputs, conversion between
// the project's double-precision Eigen poses and Bullet's single-precision transforms, and the
// interpolation that moves kinematic bodies smoothly across the substeps of one step() call.

#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>

namespace cogbaxter::spatial {

/// Returns `X` as an isometry after checking it is a proper rigid transform: last row exactly
/// (0, 0, 0, 1) (to 1e-9), rotation orthonormal (to 1e-6) with determinant +1, all finite, and
/// the position within 1 km of the origin.
/// @throws std::invalid_argument naming `name` and what is wrong.
Eigen::Isometry3d checked_pose(const Eigen::Matrix4d& X, const char* name);

/// Eigen (double) to Bullet (single precision: the pose loses precision below ~1e-7 m).
btTransform to_bullet(const Eigen::Isometry3d& X);

/// Bullet to Eigen, re-orthonormalising the rotation so that the returned matrix is rigid to
/// double precision (Bullet's float rotation is orthonormal only to ~1e-7).
Eigen::Isometry3d from_bullet(const btTransform& X);

inline btVector3 to_bullet(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()),
                   static_cast<btScalar>(v.z()));
}

inline Eigen::Vector3d from_bullet(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

/// The pose a fraction `s` in [0, 1] of the way from `X_start` to `X_end`: position linear,
/// orientation along the shortest great-circle arc (constant velocity over the interval).
Eigen::Isometry3d interpolate(const Eigen::Isometry3d& X_start, const Eigen::Isometry3d& X_end,
                              double s);

}  // namespace cogbaxter::spatial
