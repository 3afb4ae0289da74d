#include "spatial/gripper.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cogbaxter::spatial {

namespace {

void require_positive(double value, const char* field) {
  if (!(std::isfinite(value) && value > 0)) {
    throw std::invalid_argument(std::string("gripper spec: ") + field +
                                " must be positive and finite, got " + std::to_string(value));
  }
}

}  // namespace

void GripperSpec::validate() const {
  require_positive(max_travel, "max_travel");
  require_positive(closed_gap, "closed_gap");
  const char* axes[3] = {"finger_size.x", "finger_size.y", "finger_size.z"};
  const char* palm_axes[3] = {"palm_size.x", "palm_size.y", "palm_size.z"};
  for (int i = 0; i < 3; ++i) {
    require_positive(finger_size[i], axes[i]);
    require_positive(palm_size[i], palm_axes[i]);
  }
  require_positive(finger_speed, "finger_speed");
  require_positive(grip_force_limit, "grip_force_limit");
  if (!(std::isfinite(finger_friction) && finger_friction >= 0)) {
    throw std::invalid_argument("gripper spec: finger_friction must be >= 0");
  }
  require_positive(mass, "mass");
  require_positive(mount_stiffness, "mount_stiffness");
  if (!(std::isfinite(mount_damping) && mount_damping >= 0)) {
    throw std::invalid_argument("gripper spec: mount_damping must be >= 0");
  }
  const double open_width = gap(max_travel) + 2 * finger_size.y();
  if (palm_size.y() < open_width) {
    throw std::invalid_argument("gripper spec: palm_size.y (" + std::to_string(palm_size.y()) +
                                ") is narrower than the open fingers (" +
                                std::to_string(open_width) + ")");
  }
}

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
