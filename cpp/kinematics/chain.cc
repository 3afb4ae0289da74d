#include "kinematics/chain.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "common/error.h"

namespace cogbaxter::kinematics {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

void store(const Eigen::Matrix3d& R, const Eigen::Vector3d& p, double* X) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X[4 * r + c] = R(r, c);
    X[4 * r + 3] = p(r);
  }
  X[12] = X[13] = X[14] = 0.0;
  X[15] = 1.0;
}

}  // namespace

std::shared_ptr<const Chain> Chain::from_urdf_file(const std::string& path, const std::string& base,
                                                   const std::string& tip) {
  return std::make_shared<const Chain>(chain_from_urdf_file(path, base, tip));
}

std::shared_ptr<const Chain> Chain::from_urdf_string(const std::string& xml,
                                                     const std::string& base,
                                                     const std::string& tip,
                                                     const std::string& source) {
  return std::make_shared<const Chain>(chain_from_urdf_string(xml, base, tip, source));
}

Chain::LinkStep Chain::make_link_step(const ChainLink& link, int joint) {
  LinkStep step;
  step.R_pre = link.X_ParentJoint.linear();
  step.p_pre = link.X_ParentJoint.translation();
  step.joint = link.type == JointType::fixed ? -1 : joint;
  step.revolute = link.type == JointType::revolute || link.type == JointType::continuous;
  const Eigen::Vector3d& a = link.axis;
  step.axis_pre = step.R_pre * a;
  // Rodrigues: Rot(a, q) = a a^T + cos(q) (I - a a^T) + sin(q) [a]x.
  step.K0 = step.R_pre * (a * a.transpose());
  step.Kc = step.R_pre * (Eigen::Matrix3d::Identity() - a * a.transpose());
  step.Ks = step.R_pre * skew(a);
  return step;
}

Chain::Chain(ChainDescription description)
    : description_(std::move(description)), kdl_(to_kdl_chain(description_)) {
  if (description_.links.empty()) throw std::invalid_argument("Chain: the chain has no links");
  std::vector<double> lower, upper, velocity, effort;
  // Fixed transform accumulated since the last movable joint, starting from that joint's
  // turned frame (or the base).
  Eigen::Isometry3d X_pending = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d B_last = Eigen::Matrix3d::Identity();  // the last joint's turn
  bool first_joint = true;
  for (const ChainLink& link : description_.links) {
    link_names_.push_back(link.link);
    const int joint = static_cast<int>(joint_names_.size());
    link_steps_.push_back(make_link_step(link, joint));
    X_pending = X_pending * link.X_ParentJoint;
    if (link.type == JointType::fixed) continue;

    // B turns z onto the joint axis, so that Rot(axis, q) = B Rz(q) B^T (likewise for a
    // translation); B^T is folded into the next joint's fixed transform.
    const Eigen::Matrix3d B =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), link.axis).toRotationMatrix();
    JointStep step;
    step.R_pre = B_last.transpose() * X_pending.linear() * B;
    step.p_pre = B_last.transpose() * X_pending.translation();
    step.revolute = link.type != JointType::prismatic;
    joint_steps_.push_back(step);
    if (first_joint) {
      p_BaseFirstJoint_ = X_pending.translation();
      first_joint = false;
    } else {
      reach_ += X_pending.translation().norm();
    }
    X_pending.setIdentity();
    B_last = B;
    joint_names_.push_back(link.joint);
    is_angle_.push_back(link.type != JointType::prismatic);
    lower.push_back(link.lower);
    upper.push_back(link.upper);
    velocity.push_back(link.velocity);
    effort.push_back(link.effort);
    if (link.type == JointType::prismatic) {
      reach_ += std::max(std::abs(link.lower), std::abs(link.upper));
    }
  }
  R_LastJointTip_ = B_last.transpose() * X_pending.linear();
  p_LastJointTip_ = B_last.transpose() * X_pending.translation();
  if (first_joint) {
    p_BaseFirstJoint_ = X_pending.translation();
  } else {
    reach_ += X_pending.translation().norm();
  }
  // The reach bounds every tip position, so a finite one keeps the kinematics finite.
  if (!std::isfinite(reach_) || !p_BaseFirstJoint_.allFinite()) {
    throw Error(description_.source + ": the chain " + description_.base + " -> " +
                description_.tip + " is too long to compute with (its reach overflows)");
  }
  // A little slack so that rounding never turns a reachable target into "unreachable".
  reach_ = reach_ * (1.0 + 1e-9) + 1e-12;
  const auto to_vector = [](const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  };
  lower_ = to_vector(lower);
  upper_ = to_vector(upper);
  velocity_ = to_vector(velocity);
  effort_ = to_vector(effort);
}

int Chain::link_index(const std::string& link) const {
  for (std::size_t i = 0; i < link_names_.size(); ++i) {
    if (link_names_[i] == link) return static_cast<int>(i);
  }
  throw Error("chain " + base() + " -> " + tip() + " has no link named '" + link + "'");
}

Eigen::VectorXd Chain::mid_configuration() const {
  Eigen::VectorXd q(num_joints());
  for (int j = 0; j < num_joints(); ++j) {
    q(j) =
        std::isfinite(lower_(j)) && std::isfinite(upper_(j)) ? 0.5 * (lower_(j) + upper_(j)) : 0.0;
  }
  return q;
}

void Chain::run(const double* q, Eigen::Matrix3d& R, Eigen::Vector3d& p, Jacobian* J) const {
  R.setIdentity();
  p.setZero();
  for (std::size_t j = 0; j < joint_steps_.size(); ++j) {
    const JointStep& step = joint_steps_[j];
    p.noalias() += R * step.p_pre;
    R = R * step.R_pre;
    const double qj = q[j];
    if (step.revolute) {
      // R Rz(q): the x and y columns turn by q about z.
      const double c = std::cos(qj), s = std::sin(qj);
      const Eigen::Vector3d x = R.col(0);
      R.col(0) = c * x + s * R.col(1);
      R.col(1) = c * R.col(1) - s * x;
    } else {
      p.noalias() += qj * R.col(2);
    }
    if (J != nullptr) {
      // Angular rows: the joint axis (R's z column). Linear rows: the revolute joint's origin
      // for now, replaced by axis x (tip - origin) once the tip is known.
      auto column = J->col(static_cast<Eigen::Index>(j));
      if (step.revolute) {
        column.head<3>() = p;
        column.tail<3>() = R.col(2);
      } else {
        column.head<3>() = R.col(2);
        column.tail<3>().setZero();
      }
    }
  }
  p.noalias() += R * p_LastJointTip_;
  R = R * R_LastJointTip_;
  if (J == nullptr) return;
  for (std::size_t j = 0; j < joint_steps_.size(); ++j) {
    if (!joint_steps_[j].revolute) continue;
    auto column = J->col(static_cast<Eigen::Index>(j));
    const Eigen::Vector3d origin = column.head<3>();
    column.head<3>() = column.tail<3>().cross(p - origin);
  }
}

Eigen::Isometry3d Chain::forward_kinematics(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  run(q.data(), R, p, nullptr);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

void Chain::forward_kinematics_batch(const double* q, std::size_t count, double* X_BaseTip) const {
  const std::size_t n = joint_names_.size();
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  for (std::size_t i = 0; i < count; ++i) {
    run(q + i * n, R, p, nullptr);
    store(R, p, X_BaseTip + 16 * i);
  }
}

void Chain::link_poses(const Eigen::Ref<const Eigen::VectorXd>& q, double* X_BaseLink) const {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < link_steps_.size(); ++i) {
    const LinkStep& step = link_steps_[i];
    p.noalias() += R * step.p_pre;
    if (step.joint < 0) {
      R = R * step.R_pre;
    } else if (step.revolute) {
      const double c = std::cos(q[step.joint]), s = std::sin(q[step.joint]);
      const Eigen::Matrix3d M = step.K0 + c * step.Kc + s * step.Ks;
      R = R * M;
    } else {
      p.noalias() += q[step.joint] * (R * step.axis_pre);
      R = R * step.R_pre;
    }
    store(R, p, X_BaseLink + 16 * i);
  }
}

Eigen::Isometry3d Chain::pose_and_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q,
                                           Jacobian& J) const {
  J.resize(6, num_joints());  // a no-op when the caller sized it
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  run(q.data(), R, p, &J);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

}  // namespace cogbaxter::kinematics
