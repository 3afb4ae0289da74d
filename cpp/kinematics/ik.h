#pragma once
// Inverse kinematics of a Chain under its joint limits: full 6-D poses, and the top-down grasp
// of the blocks world (tip z axis straight down, at a position, with a yaw or with any of the
// yaws a symmetric object allows).
//
// The solver runs Levenberg-Marquardt iterations (damping proportional to the squared error,
// after Sugihara 2011) on the exact kinematics and Jacobian, in three flavours of attempt that
// fail in different places: joint limits as a box the step is projected onto (with joints
// pinned at a limit dropped from the step), limits as a smooth change of variables
// q = mid + half_range sin(theta), and limits ignored (the answer is then wrapped by 2 pi into
// the limits if possible, and otherwise tells "blocked by the joint limits" apart from
// "unreachable"). The first attempts start from the seed, so the answer is the solution the
// seed leads to, usually the nearest; later attempts restart from pseudo-random
// configurations drawn from a generator seeded by IkOptions::random_seed, so a solve is a
// deterministic function of its inputs unless it ends by timeout.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>

#include "kinematics/chain.h"

namespace cogbaxter::kinematics {

enum class IkStatus {
  success,  ///< q attains the target within the tolerance and respects the limits
  /// the target is beyond the chain's reach, or several limit-free attempts from random
  /// configurations all stalled away from it: no configuration attains it, even ignoring the
  /// joint limits (a verdict from the search, not a proof, unless beyond the reach)
  unreachable,
  joint_limits,  ///< configurations outside the joint limits attain it; none inside was found
  timeout,       ///< the time or attempt budget ran out before either answer was established
};

/// "success", "unreachable", "joint_limits" or "timeout".
const char* to_string(IkStatus status);

/// The settings of one solve. A solve always ends: with a solution, with a verdict
/// (unreachable, joint_limits), or when one of its two budgets runs out. The search restarts
/// from random configurations and has no end of its own on a target that is attained only
/// outside the joint limits, or not at all, so at least one budget must be finite: a timeout
/// of +infinity with max_attempts = 0 is refused. A solve does not look at Python's signals
/// (the bindings release the GIL meanwhile), so Ctrl-C waits for the budget to run out.
struct IkOptions {
  /// Success when every component of the pose error is below this: position in m and the
  /// rotation vector in rad, both in the base frame (KDL's and TRAC-IK's criterion).
  double tolerance = 1e-5;
  /// Wall-clock budget of one solve, in seconds; +infinity for none (max_attempts then
  /// bounds the solve).
  double timeout = 5e-3;
  /// Budget of attempts (the first from the seed, then restarts), each at most 61
  /// Levenberg-Marquardt iterations; 0 for no limit (the timeout then bounds the solve). With
  /// an infinite timeout this makes every solve deterministic.
  int max_attempts = 0;
  /// Seeds the generator of restart configurations; each solve starts it afresh.
  std::uint64_t random_seed = 0;
};

/// Checks `options` as every solve does.
/// @throws std::invalid_argument naming the option: a tolerance that is not positive and
///   finite, a timeout that is not positive (NaN included), a negative max_attempts, or no
///   finite budget at all (timeout = +infinity with max_attempts = 0).
void check_options(const IkOptions& options);

struct IkResult {
  IkStatus status = IkStatus::timeout;
  /// The solution on success; otherwise the configuration within the limits that came
  /// closest to the target.
  Eigen::VectorXd q;
  /// The pose solved for (for a top-down solve, at the yaw that was chosen).
  Eigen::Isometry3d X_BaseTarget = Eigen::Isometry3d::Identity();
  double position_error = 0.0;  ///< |p_target - p_tip(q)|, m
  double rotation_error = 0.0;  ///< angle of R_target R_tip(q)^T, rad
  int attempts = 0;             ///< attempts made (1 = solved from the seed)
  int iterations = 0;           ///< Levenberg-Marquardt iterations over all attempts
  double elapsed = 0.0;         ///< wall-clock seconds spent
  std::string message;          ///< why it failed, in words ('' on success)

  bool ok() const { return status == IkStatus::success; }
};

/// Solver workspace for one chain: buffers and the restart generator. Not thread-safe; use one
/// IkSolver per thread (they may share the Chain).
class IkSolver {
 public:
  /// @throws std::invalid_argument if `chain` is null.
  explicit IkSolver(std::shared_ptr<const Chain> chain);

  const Chain& chain() const { return *chain_; }
  const std::shared_ptr<const Chain>& chain_ptr() const { return chain_; }

  /// Configuration q within the limits with X_BaseTip(q) = X_BaseTarget, searched from `seed`.
  /// @param seed num_joints() values within the limits (values within 1e-9 outside are
  ///   taken as the limit).
  /// @throws std::invalid_argument for a seed of the wrong size, outside the limits or not
  ///   finite, a target that is not a finite rigid transform, or bad options.
  IkResult solve(const Eigen::Isometry3d& X_BaseTarget,
                 const Eigen::Ref<const Eigen::VectorXd>& seed, const IkOptions& options = {});

  /// Top-down grasp: the tip at `p_BaseTip` with its z axis pointing straight down (-z of the
  /// base) and its x axis at angle `yaw` from the base x axis about the base z axis (so the
  /// fingers close along (sin yaw, -cos yaw, 0)). With `yaw_symmetry` k > 1 the yaws
  /// yaw + 2 pi i / k (i = 0..k-1) are all acceptable (k = 4 for a cube) and the solution
  /// nearest the seed (Euclidean in joint space) among those found is returned; each yaw gets
  /// an equal share of the timeout and the whole attempt budget.
  /// @throws std::invalid_argument as solve, or for a non-finite position or yaw, or
  ///   yaw_symmetry outside 1..360.
  IkResult solve_top_down(const Eigen::Vector3d& p_BaseTip, double yaw, int yaw_symmetry,
                          const Eigen::Ref<const Eigen::VectorXd>& seed,
                          const IkOptions& options = {});

  /// The top-down target pose solve_top_down solves for.
  static Eigen::Isometry3d top_down_pose(const Eigen::Vector3d& p_BaseTip, double yaw);

 private:
  struct Attempt;
  enum class Mode { clamped, smooth, free };

  IkResult search(const Eigen::Isometry3d& X_BaseTarget, const Eigen::VectorXd& seed,
                  const IkOptions& options, double timeout);
  Attempt run_attempt(Mode mode, const Eigen::Isometry3d& X_BaseTarget, double tolerance,
                      double deadline);
  void random_configuration(Eigen::VectorXd& q);
  bool wrap_into_limits(Eigen::VectorXd& q) const;
  void project_into_limits(Eigen::VectorXd& q) const;
  void check_seed(const Eigen::Ref<const Eigen::VectorXd>& seed, Eigen::VectorXd& out) const;

  std::shared_ptr<const Chain> chain_;
  // Workspace, sized once for the chain.
  Jacobian J_, J_step_;
  Eigen::VectorXd q_, q_trial_, dq_, theta_, best_q_, free_q_, scale_;
  Eigen::Matrix<double, 6, 1> e_;
  Eigen::Matrix<double, 6, 6> A_;
  std::uint64_t rng_state_ = 0;
};

}  // namespace cogbaxter::kinematics
