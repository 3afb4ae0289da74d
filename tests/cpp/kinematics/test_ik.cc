// The IK solver: round trips over random reachable poses, the failure statuses and their
// reasons, determinism, the seed preference, the top-down grasp, and argument checks.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "kinematics/ik.h"
#include "test_util.h"

namespace cogbaxter::kinematics {
namespace {

using testing::baxter_urdf;
using testing::random_within_limits;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// Every component of the pose error twist below `tolerance`, as the solver promises.
void expect_attains(const Chain& chain, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_target,
                    double tolerance) {
  for (int j = 0; j < chain.num_joints(); ++j) {
    EXPECT_GE(q(j), chain.lower()(j)) << chain.joint_names()[j];
    EXPECT_LE(q(j), chain.upper()(j)) << chain.joint_names()[j];
  }
  const Eigen::Isometry3d X = chain.forward_kinematics(q);
  const Eigen::Vector3d dp = X_target.translation() - X.translation();
  const Eigen::AngleAxisd dR(X_target.linear() * X.linear().transpose());
  EXPECT_LT(dp.cwiseAbs().maxCoeff(), tolerance);
  EXPECT_LT((dR.angle() * dR.axis()).cwiseAbs().maxCoeff(), tolerance);
}

IkOptions deterministic(int max_attempts = 500) {
  IkOptions options;
  options.timeout = kInf;
  options.max_attempts = max_attempts;
  return options;
}

TEST(Ik, RoundTripsOverRandomReachablePosesFromTheNominalSeed) {
  for (const char* tip : {"left_gripper", "right_gripper"}) {
    const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", tip);
    IkSolver solver(chain);
    std::mt19937_64 rng(21);
    const Eigen::VectorXd nominal = chain->mid_configuration();
    for (int i = 0; i < 300; ++i) {
      const Eigen::Isometry3d X = chain->forward_kinematics(random_within_limits(*chain, rng));
      const IkResult r = solver.solve(X, nominal, deterministic());
      ASSERT_TRUE(r.ok()) << tip << " sample " << i << ": " << r.message;
      expect_attains(*chain, r.q, X, 1e-5);
      EXPECT_LT(r.position_error, 1e-5 * std::sqrt(3.0));
      EXPECT_TRUE(r.message.empty());
    }
  }
}

TEST(Ik, TighterToleranceIsHonoured) {
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper");
  IkSolver solver(chain);
  std::mt19937_64 rng(4);
  IkOptions options = deterministic();
  options.tolerance = 1e-10;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Isometry3d X = chain->forward_kinematics(random_within_limits(*chain, rng));
    const IkResult r = solver.solve(X, chain->mid_configuration(), options);
    ASSERT_TRUE(r.ok()) << r.message;
    expect_attains(*chain, r.q, X, 1e-10);
  }
}

TEST(Ik, SameSeedGivesTheSameAnswer) {
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper");
  IkSolver a(chain), b(chain);
  std::mt19937_64 rng(9);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Isometry3d X = chain->forward_kinematics(random_within_limits(*chain, rng));
    IkOptions options = deterministic();
    options.random_seed = 1234;
    const IkResult first = a.solve(X, chain->mid_configuration(), options);
    b.solve(chain->forward_kinematics(chain->mid_configuration()), chain->mid_configuration(),
            options);
    const IkResult second = b.solve(X, chain->mid_configuration(), options);  // b has history
    ASSERT_TRUE(first.ok());
    EXPECT_EQ(first.q, second.q);  // bit for bit
    EXPECT_EQ(first.attempts, second.attempts);
    EXPECT_EQ(first.iterations, second.iterations);
  }
}

TEST(Ik, StaysNearASeedCloseToASolution) {
  // Controllers seed with the current joints; a nearby target must give a nearby answer, not
  // another branch of the arm's redundancy.
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "right_gripper");
  IkSolver solver(chain);
  std::mt19937_64 rng(12);
  std::normal_distribution<double> noise(0.0, 0.05);
  int near = 0;
  const int trials = 200;
  for (int i = 0; i < trials; ++i) {
    Eigen::VectorXd q_true = random_within_limits(*chain, rng);
    // Keep away from the limits so that the perturbed seed is inside them.
    q_true = 0.8 * q_true + 0.2 * chain->mid_configuration();
    Eigen::VectorXd seed = q_true;
    for (int j = 0; j < 7; ++j) seed(j) += noise(rng);
    const IkResult r = solver.solve(chain->forward_kinematics(q_true), seed, deterministic());
    ASSERT_TRUE(r.ok()) << r.message;
    if ((r.q - q_true).norm() < 0.3) ++near;
  }
  EXPECT_GE(near, trials * 95 / 100);
}

TEST(Ik, TargetBeyondTheReachIsUnreachableAtOnce) {
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper");
  IkSolver solver(chain);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(2.0, 1.0, 0.5);
  const IkResult r = solver.solve(X, chain->mid_configuration());
  EXPECT_EQ(r.status, IkStatus::unreachable);
  EXPECT_NE(r.message.find("beyond the chain's reach"), std::string::npos) << r.message;
  EXPECT_EQ(r.attempts, 0);
  EXPECT_LT(r.elapsed, 5e-3);
  EXPECT_EQ(r.q, chain->mid_configuration());
}

TEST(Ik, TargetJustOutOfReachIsUnreachableWithinTheTimeout) {
  // Inside the (loose) reach bound, but farther than the stretched arm can get.
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper");
  IkSolver solver(chain);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d direction = Eigen::Vector3d(1.0, 1.0, 0.0).normalized();
  X.translation() = chain->p_BaseFirstJoint() + 0.97 * chain->reach() * direction;
  IkOptions options;
  options.timeout = 1.0;  // the verdict takes about 1.5 ms; a loaded machine must not change it
  const IkResult r = solver.solve(X, chain->mid_configuration(), options);
  EXPECT_EQ(r.status, IkStatus::unreachable) << r.message;
  EXPECT_NE(r.message.find("even ignoring the joint limits"), std::string::npos) << r.message;
  EXPECT_LT(r.elapsed, options.timeout);
  for (int j = 0; j < 7; ++j) {
    EXPECT_GE(r.q(j), chain->lower()(j));
    EXPECT_LE(r.q(j), chain->upper()(j));
  }
}

TEST(Ik, PoseOnlyOutsideTheLimitsIsReportedAsJointLimits) {
  // One joint (s0): every orientation of the upper shoulder fixes s0, and 2.5 rad is past its
  // 1.70 rad limit (2.5 - 2 pi too).
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "left_upper_shoulder");
  ASSERT_EQ(chain->num_joints(), 1);
  IkSolver solver(chain);
  const Eigen::Isometry3d X = chain->forward_kinematics(Eigen::VectorXd::Constant(1, 2.5));
  IkOptions options;  // attempts, not time: the verdict must not depend on the machine's load
  options.timeout = kInf;
  options.max_attempts = 12;
  const IkResult r = solver.solve(X, Eigen::VectorXd::Zero(1), options);
  EXPECT_EQ(r.status, IkStatus::joint_limits) << r.message;
  EXPECT_NE(r.message.find("left_s0 = 2.5"), std::string::npos) << r.message;
  EXPECT_NEAR(r.q(0), chain->upper()(0), 1e-9);  // the closest the limits allow
}

TEST(Ik, ExhaustedBudgetIsATimeout) {
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper");
  IkSolver solver(chain);
  std::mt19937_64 rng(1);
  const Eigen::Isometry3d X = chain->forward_kinematics(random_within_limits(*chain, rng));
  IkOptions options;
  options.timeout = 1e-7;
  const IkResult r = solver.solve(X, chain->mid_configuration(), options);
  EXPECT_EQ(r.status, IkStatus::timeout) << r.message;
  EXPECT_NE(r.message.find("time budget"), std::string::npos) << r.message;
  // One attempt at a pose that the limits forbid: too few to tell why it failed.
  const auto shoulder = Chain::from_urdf_file(baxter_urdf(), "base", "left_upper_shoulder");
  IkSolver shoulder_solver(shoulder);
  const IkResult s =
      shoulder_solver.solve(shoulder->forward_kinematics(Eigen::VectorXd::Constant(1, 2.5)),
                            Eigen::VectorXd::Zero(1), deterministic(1));
  EXPECT_EQ(s.status, IkStatus::timeout) << s.message;
  EXPECT_EQ(s.attempts, 1);
  EXPECT_NE(s.message.find("attempt budget"), std::string::npos) << s.message;
}

TEST(Ik, TopDownPointsTheTipStraightDownAtTheRequestedYaw) {
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper");
  IkSolver solver(chain);
  const Eigen::Vector3d p(0.6, 0.4, -0.13);
  const double yaw = 0.3;
  const Eigen::Isometry3d target = IkSolver::top_down_pose(p, yaw);
  EXPECT_TRUE(target.linear().col(2).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(target.linear().col(0).isApprox(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0)));
  EXPECT_NEAR(target.linear().determinant(), 1.0, 1e-12);
  const IkResult r = solver.solve_top_down(p, yaw, 1, chain->mid_configuration(), deterministic());
  ASSERT_TRUE(r.ok()) << r.message;
  expect_attains(*chain, r.q, target, 1e-5);
  EXPECT_TRUE(r.X_BaseTarget.isApprox(target));
}

TEST(Ik, SymmetricYawReturnsTheCandidateNearestTheSeed) {
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "right_gripper");
  IkSolver solver(chain);
  const Eigen::Vector3d p(0.65, -0.35, -0.08);
  const Eigen::VectorXd seed = solver
                                   .solve_top_down(p + Eigen::Vector3d(0, 0, 0.15), 0.2, 1,
                                                   chain->mid_configuration(), deterministic())
                                   .q;
  // Ask for a yaw a quarter turn off the seed's: with cube symmetry the solver may keep the
  // seed's yaw instead, which is nearer in joint space than any of the four single-yaw answers.
  double nearest_single = kInf;
  for (int i = 0; i < 4; ++i) {
    const IkResult single =
        solver.solve_top_down(p, 0.2 + kPi / 2 + i * kPi / 2, 1, seed, deterministic());
    if (single.ok()) nearest_single = std::min(nearest_single, (single.q - seed).norm());
  }
  const IkResult r = solver.solve_top_down(p, 0.2 + kPi / 2, 4, seed, deterministic());
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_NEAR((r.q - seed).norm(), nearest_single, 1e-9);
  const Eigen::Matrix3d R = r.X_BaseTarget.linear();
  const double chosen = std::atan2(R(1, 0), R(0, 0));
  const double offset = std::remainder(chosen - (0.2 + kPi / 2), kPi / 2);
  EXPECT_NEAR(offset, 0.0, 1e-9);  // one of the four candidate yaws
  expect_attains(*chain, r.q, r.X_BaseTarget, 1e-5);
}

TEST(Ik, BadArgumentsAreRejected) {
  const auto chain = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper");
  IkSolver solver(chain);
  const Eigen::Isometry3d X = chain->forward_kinematics(chain->mid_configuration());
  const Eigen::VectorXd seed = chain->mid_configuration();
  EXPECT_THROW(solver.solve(X, Eigen::VectorXd::Zero(6)), std::invalid_argument);
  Eigen::VectorXd outside = seed;
  outside(3) = -0.2;  // e1 below -0.05
  EXPECT_THROW(solver.solve(X, outside), std::invalid_argument);
  Eigen::VectorXd nan = seed;
  nan(0) = std::nan("");
  EXPECT_THROW(solver.solve(X, nan), std::invalid_argument);
  Eigen::Isometry3d sheared = X;
  sheared.linear()(0, 1) += 0.1;
  EXPECT_THROW(solver.solve(sheared, seed), std::invalid_argument);
  Eigen::Isometry3d mirrored = X;
  mirrored.linear().col(0) *= -1.0;
  EXPECT_THROW(solver.solve(mirrored, seed), std::invalid_argument);
  IkOptions bad;
  bad.tolerance = 0.0;
  EXPECT_THROW(solver.solve(X, seed, bad), std::invalid_argument);
  bad = IkOptions{};
  bad.timeout = std::nan("");
  EXPECT_THROW(solver.solve(X, seed, bad), std::invalid_argument);
  bad = IkOptions{};
  bad.max_attempts = -1;
  EXPECT_THROW(solver.solve(X, seed, bad), std::invalid_argument);
  EXPECT_THROW(solver.solve_top_down(Eigen::Vector3d(0.6, 0.3, std::nan("")), 0.0, 1, seed),
               std::invalid_argument);
  EXPECT_THROW(solver.solve_top_down(Eigen::Vector3d(0.6, 0.3, 0.0), 0.0, 0, seed),
               std::invalid_argument);
  EXPECT_THROW(IkSolver(nullptr), std::invalid_argument);
  // A seed a hair outside a limit (a measured position) is taken as the limit.
  Eigen::VectorXd hair = seed;
  hair(3) = chain->lower()(3) - 1e-12;
  EXPECT_NO_THROW(solver.solve(X, hair, deterministic()));
}

TEST(Ik, EverySolveEndsWithinItsBudgetAndNoBudgetIsRefused) {
  const auto shoulder = Chain::from_urdf_file(baxter_urdf(), "base", "left_upper_shoulder");
  IkSolver solver(shoulder);
  const Eigen::Isometry3d X = shoulder->forward_kinematics(Eigen::VectorXd::Constant(1, 2.5));
  // Attained only outside the limits: this ran for ever with neither budget.
  IkOptions unbounded;
  unbounded.timeout = kInf;
  unbounded.max_attempts = 0;
  try {
    check_options(unbounded);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("options.timeout = inf with options.max_attempts = 0"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(solver.solve(X, Eigen::VectorXd::Zero(1), unbounded), std::invalid_argument);
  EXPECT_THROW(solver.solve_top_down(Eigen::Vector3d(0.5, 0.5, 0), 0, 4, Eigen::VectorXd::Zero(1),
                                     unbounded),
               std::invalid_argument);
  // Either budget alone ends the search, which keeps looking for a solution within the limits
  // until the budget is spent.
  const IkResult by_attempts = solver.solve(X, Eigen::VectorXd::Zero(1), deterministic(40));
  EXPECT_EQ(by_attempts.status, IkStatus::joint_limits) << by_attempts.message;
  EXPECT_EQ(by_attempts.attempts, 40);
  // A tolerance nothing attains: every limit-free attempt stalls near the target.
  const auto arm = Chain::from_urdf_file(baxter_urdf(), "base", "left_gripper");
  std::mt19937_64 rng(4);
  IkOptions unattainable = deterministic(25);
  unattainable.tolerance = 1e-300;
  const IkResult r = IkSolver(arm).solve(arm->forward_kinematics(random_within_limits(*arm, rng)),
                                         arm->mid_configuration(), unattainable);
  EXPECT_EQ(r.status, IkStatus::timeout) << r.message;
  EXPECT_EQ(r.attempts, 25);
}

}  // namespace
}  // namespace cogbaxter::kinematics
