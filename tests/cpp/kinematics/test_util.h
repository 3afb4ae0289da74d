#pragma once
// Shared fixtures of the kinematics gtests: the Baxter URDF of the source tree, and random
// configurations within a chain's limits.

#include <Eigen/Core>

#include <random>
#include <string>

#include "kinematics/chain.h"

namespace cogbaxter::kinematics::testing {

inline std::string baxter_urdf() { return std::string(COGBAXTER_SOURCE_DIR) + "/urdf/baxter.urdf"; }

inline Eigen::VectorXd random_within_limits(const Chain& chain, std::mt19937_64& rng) {
  Eigen::VectorXd q(chain.num_joints());
  for (int j = 0; j < chain.num_joints(); ++j) {
    std::uniform_real_distribution<double> u(chain.lower()(j), chain.upper()(j));
    q(j) = u(rng);
  }
  return q;
}

}  // namespace cogbaxter::kinematics::testing
