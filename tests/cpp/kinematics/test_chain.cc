// Forward kinematics and Jacobian of the compiled chain against KDL's solvers (the reference),
// finite differences, and known values of the Baxter model.

#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <random>
#include <vector>

#include "common/error.h"
#include "kinematics/chain.h"
#include "test_util.h"

namespace cogbaxter::kinematics {
namespace {

using testing::baxter_urdf;
using testing::random_within_limits;

Eigen::Isometry3d from_kdl(const KDL::Frame& f) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = f.M(r, c);
    X.translation()(r) = f.p(r);
  }
  return X;
}

Eigen::Isometry3d row_major_pose(const double* X) {
  Eigen::Isometry3d out;
  out.matrix() = Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(X);
  return out;
}

TEST(Chain, ZeroConfigurationMatchesTheReferenceGripperPosition) {
  // At q = 0 the plain baxter.urdf's left gripper frame (hand + 0.025 m, our gripper_base) is
  // at about (0.8151, 1.0101, 0.3210) in base; the right arm mirrors it.
  const auto left = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper_base");
  const auto right = Chain::from_urdf_file(baxter_urdf(), "base", "right_gripper_base");
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  EXPECT_TRUE(left->forward_kinematics(zero).translation().isApprox(
      Eigen::Vector3d(0.8151, 1.0101, 0.3210), 2e-4))
      << left->forward_kinematics(zero).translation().transpose();
  EXPECT_TRUE(right->forward_kinematics(zero).translation().isApprox(
      Eigen::Vector3d(0.8151, -1.0101, 0.3210), 2e-4))
      << right->forward_kinematics(zero).translation().transpose();
}

TEST(Chain, TipSitsAtTheFingertipsAndTheCameraWhereItIsMounted) {
  const auto tip = Chain::from_urdf_file(baxter_urdf(), "left_hand", "left_gripper");
  const auto camera = Chain::from_urdf_file(baxter_urdf(), "left_hand", "left_hand_camera");
  ASSERT_EQ(tip->num_joints(), 0);
  const Eigen::VectorXd none(0);
  const Eigen::Isometry3d X_HandTip = tip->forward_kinematics(none);
  EXPECT_TRUE(X_HandTip.translation().isApprox(Eigen::Vector3d(0, 0, 0.1577), 1e-12));
  EXPECT_TRUE(X_HandTip.linear().isIdentity(1e-12));
  const Eigen::Isometry3d X_HandCamera = camera->forward_kinematics(none);
  EXPECT_TRUE(
      X_HandCamera.translation().isApprox(Eigen::Vector3d(0.03825, 0.012, 0.015355), 1e-12));
}

TEST(Chain, HandCameraFollowsTheOpenCvOpticalConvention) {
  // z along the hand's z (out of the hand, the optical axis), x = -y_hand, y = +x_hand.
  const auto hand = Chain::from_urdf_file(baxter_urdf(), "base", "right_hand");
  const auto camera = Chain::from_urdf_file(baxter_urdf(), "base", "right_hand_camera");
  std::mt19937_64 rng(3);
  for (int i = 0; i < 20; ++i) {
    const Eigen::VectorXd q = random_within_limits(*hand, rng);
    const Eigen::Matrix3d R_hand = hand->forward_kinematics(q).linear();
    const Eigen::Matrix3d R_camera = camera->forward_kinematics(q).linear();
    EXPECT_TRUE(R_camera.col(2).isApprox(R_hand.col(2), 1e-9));
    EXPECT_TRUE(R_camera.col(0).isApprox(-R_hand.col(1), 1e-9));
    EXPECT_TRUE(R_camera.col(1).isApprox(R_hand.col(0), 1e-9));
  }
}

TEST(Chain, ForwardKinematicsEqualsKdl) {
  for (const char* tip : {"left_gripper", "right_hand_camera", "left_gripper_l_finger"}) {
    const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", tip);
    KDL::ChainFkSolverPos_recursive kdl_fk(chain->to_kdl());
    std::mt19937_64 rng(11);
    for (int i = 0; i < 200; ++i) {
      const Eigen::VectorXd q = random_within_limits(*chain, rng);
      KDL::JntArray kq(chain->num_joints());
      kq.data = q;
      KDL::Frame f;
      ASSERT_GE(kdl_fk.JntToCart(kq, f), 0);
      EXPECT_TRUE(chain->forward_kinematics(q).isApprox(from_kdl(f), 1e-12)) << tip;
    }
  }
}

TEST(Chain, PrismaticFingerSlidesAlongTheGripperY) {
  const auto finger = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper_l_finger");
  ASSERT_EQ(finger->num_joints(), 8);
  EXPECT_EQ(finger->joint_names().back(), "left_gripper_l_finger_joint");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(8);
  q(1) = -0.5;
  q(3) = 1.2;
  const Eigen::Isometry3d closed = finger->forward_kinematics(q);
  q(7) = 0.02;
  const Eigen::Isometry3d open = finger->forward_kinematics(q);
  EXPECT_TRUE(
      (open.translation() - closed.translation()).isApprox(0.02 * closed.linear().col(1), 1e-12));
}

TEST(Chain, JacobianEqualsKdlAndFiniteDifferences) {
  for (const char* tip : {"left_gripper", "left_gripper_r_finger"}) {
    const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", tip);
    const int n = chain->num_joints();
    KDL::ChainJntToJacSolver kdl_jac(chain->to_kdl());
    std::mt19937_64 rng(5);
    Jacobian J(6, n);
    for (int i = 0; i < 100; ++i) {
      const Eigen::VectorXd q = random_within_limits(*chain, rng);
      const Eigen::Isometry3d X = chain->pose_and_jacobian(q, J);
      EXPECT_TRUE(X.isApprox(chain->forward_kinematics(q), 1e-14));
      KDL::JntArray kq(n);
      kq.data = q;
      KDL::Jacobian kj(n);
      ASSERT_GE(kdl_jac.JntToJac(kq, kj), 0);
      EXPECT_LT((J - kj.data).cwiseAbs().maxCoeff(), 1e-12) << tip;
      // Central differences: linear rows from the tip position, angular rows from the rotation.
      const double h = 1e-6;
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp(j) += h;
        qm(j) -= h;
        const Eigen::Isometry3d Xp = chain->forward_kinematics(qp);
        const Eigen::Isometry3d Xm = chain->forward_kinematics(qm);
        const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
        const Eigen::AngleAxisd dR(Xp.linear() * Xm.linear().transpose());
        const Eigen::Vector3d w = dR.angle() * dR.axis() / (2 * h);
        EXPECT_LT((J.col(j).head<3>() - v).norm(), 1e-7) << tip << " joint " << j;
        EXPECT_LT((J.col(j).tail<3>() - w).norm(), 1e-7) << tip << " joint " << j;
      }
    }
  }
}

TEST(Chain, BatchEqualsSingleAndLinkPosesEndAtTheTip) {
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "right_gripper");
  KDL::ChainFkSolverPos_recursive kdl_fk(chain->to_kdl());
  std::mt19937_64 rng(8);
  const int count = 50;
  std::vector<double> q(static_cast<std::size_t>(count * 7)),
      X(static_cast<std::size_t>(count * 16));
  for (int i = 0; i < count; ++i) {
    Eigen::Map<Eigen::VectorXd>(&q[static_cast<std::size_t>(7 * i)], 7) =
        random_within_limits(*chain, rng);
  }
  chain->forward_kinematics_batch(q.data(), count, X.data());
  const std::size_t links = chain->link_names().size();
  std::vector<double> poses(16 * links);
  for (int i = 0; i < count; ++i) {
    const Eigen::Map<const Eigen::VectorXd> qi(&q[static_cast<std::size_t>(7 * i)], 7);
    const Eigen::Isometry3d single = chain->forward_kinematics(qi);
    EXPECT_TRUE(row_major_pose(&X[static_cast<std::size_t>(16 * i)]).isApprox(single, 1e-15));
    chain->link_poses(qi, poses.data());
    EXPECT_TRUE(row_major_pose(&poses[16 * (links - 1)]).isApprox(single, 1e-14));
    KDL::JntArray kq(7);
    kq.data = qi;
    for (std::size_t k = 0; k < links; ++k) {
      KDL::Frame f;
      ASSERT_GE(kdl_fk.JntToCart(kq, f, static_cast<int>(k) + 1), 0);
      EXPECT_TRUE(row_major_pose(&poses[16 * k]).isApprox(from_kdl(f), 1e-12))
          << chain->link_names()[k];
    }
  }
  EXPECT_EQ(chain->link_index("right_wrist"), 8);
  EXPECT_THROW(chain->link_index("left_wrist"), Error);
}

TEST(Chain, ReachBoundsEveryConfiguration) {
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper");
  std::mt19937_64 rng(2);
  double farthest = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::VectorXd q = random_within_limits(*chain, rng);
    farthest = std::max(
        farthest, (chain->forward_kinematics(q).translation() - chain->p_BaseFirstJoint()).norm());
  }
  EXPECT_LE(farthest, chain->reach());
  EXPECT_GT(farthest, 0.85 * chain->reach());  // and is not uselessly loose
}

}  // namespace
}  // namespace cogbaxter::kinematics
