#include "spatial/gripper.h"

namespace cogbaxter::spatial {

Eigen::Isometry3d GripperSpec::X_GripperFinger(int side, double travel) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, side * (gap(travel) + finger_size.y()) / 2,
                                    -finger_size.z() / 2);
  return X;
}

Eigen::Isometry3d GripperSpec::X_GripperPalm() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, -finger_size.z() - palm_size.z() / 2);
  return X;
}

}  // namespace cogbaxter::spatial
