#include "spatial/pose.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cogbaxter::spatial {

Eigen::Isometry3d checked_pose(const Eigen::Matrix4d& X, const char* name) {
  if (!X.allFinite()) {
    throw std::invalid_argument(std::string(name) + ": pose has a non-finite element");
  }
  // Beyond a kilometre single-precision Bullet cannot place a 5 cm block to a millimetre.
  if (X.topRightCorner<3, 1>().cwiseAbs().maxCoeff() > 1000) {
    throw std::invalid_argument(std::string(name) + ": position is more than 1 km from the origin");
  }
  const Eigen::RowVector4d bottom = X.row(3);
  if ((bottom - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    throw std::invalid_argument(std::string(name) + ": last row of a pose must be (0, 0, 0, 1)");
  }
  const Eigen::Matrix3d R = X.topLeftCorner<3, 3>();
  const double orthonormality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthonormality > 1e-6) {
    throw std::invalid_argument(std::string(name) +
                                ": rotation block is not orthonormal (max |R^T R - I| = " +
                                std::to_string(orthonormality) + ")");
  }
  if (R.determinant() < 0) {
    throw std::invalid_argument(std::string(name) +
                                ": rotation block is a reflection (determinant -1)");
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = R;
  pose.translation() = X.topRightCorner<3, 1>();
  return pose;
}

btTransform to_bullet(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return btTransform(btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                                  static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w())),
                     to_bullet(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d from_bullet(const btTransform& X) {
  const btQuaternion q = X.getRotation();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  pose.translation() = from_bullet(X.getOrigin());
  return pose;
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& X_start, const Eigen::Isometry3d& X_end,
                              double s) {
  const Eigen::Quaterniond q_start(X_start.linear());
  const Eigen::Quaterniond q_end(X_end.linear());
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q_start.slerp(s, q_end).toRotationMatrix();
  pose.translation() = (1.0 - s) * X_start.translation() + s * X_end.translation();
  return pose;
}

}  // namespace cogbaxter::spatial
