#include "kinematics/ik.h"

#include <Eigen/Cholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace cogbaxter::kinematics {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;
// Levenberg-Marquardt iterations per attempt before a restart.
constexpr int kMaxIterations = 60;
// Every kWindow iterations an attempt whose squared error did not fall below kStall times its
// value kWindow iterations earlier is abandoned as stuck in a local minimum.
constexpr int kWindow = 6;
constexpr double kStall = 0.5;
// Damping = kDamping |e|^2 + kDampingFloor: Sugihara's error-proportional damping (he uses
// 1/2), with a smaller factor that took a third fewer iterations on the TRAC-IK protocol
// (bench/ik.py), and a floor for singular poses.
constexpr double kDamping = 0.05;
constexpr double kDampingFloor = 1e-9;
// A limit-free attempt that stalls farther than this from the target is evidence that the
// target is out of reach; kUnreachableAfter of those, and none that converged, settle it.
constexpr double kFar = 1e-3;
constexpr int kUnreachableAfter = 6;
// A seed this far outside a limit is taken as the limit (measured positions may overshoot).
constexpr double kSeedSlack = 1e-9;

using Clock = std::chrono::steady_clock;

double now_seconds() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// The pose error as a twist in the base frame: position difference, then the rotation vector
// of R_target R^T (KDL's diff(X, X_target)).
void pose_error(const Eigen::Isometry3d& X, const Eigen::Isometry3d& X_target,
                Eigen::Matrix<double, 6, 1>& e) {
  e.head<3>() = X_target.translation() - X.translation();
  const Eigen::Matrix3d E = X_target.linear() * X.linear().transpose();
  // Log map: E - E^T = 2 sin(angle) [axis]x. Away from a half turn, atan2 of sine and cosine is
  // accurate at every angle, including tiny ones; near a half turn the sine carries no axis
  // information and Eigen's quaternion route is used instead.
  const double cosine = 0.5 * (E.trace() - 1.0);
  const Eigen::Vector3d v(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
  if (cosine > -0.99) {
    const double two_sine = v.norm();
    const double angle = std::atan2(0.5 * two_sine, cosine);
    e.tail<3>() = two_sine > 1e-300 ? (angle / two_sine) * v : 0.5 * v;
  } else {
    const Eigen::AngleAxisd rotation(E);
    e.tail<3>() = rotation.angle() * rotation.axis();
  }
}

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double uniform01(std::uint64_t& state) {
  return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
}

std::string joint_report(const Chain& chain, const Eigen::VectorXd& q) {
  // The joint farthest outside its limits, for the "joint limits" message.
  int worst = -1;
  double excess = 0.0;
  for (int j = 0; j < chain.num_joints(); ++j) {
    const double over = std::max(chain.lower()(j) - q(j), q(j) - chain.upper()(j));
    if (over > excess) {
      excess = over;
      worst = j;
    }
  }
  if (worst < 0) return "";
  std::ostringstream s;
  s << " (e.g. " << chain.joint_names()[static_cast<std::size_t>(worst)] << " = " << q(worst)
    << ", limits [" << chain.lower()(worst) << ", " << chain.upper()(worst) << "])";
  return s.str();
}

}  // namespace

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::success: return "success";
    case IkStatus::unreachable: return "unreachable";
    case IkStatus::joint_limits: return "joint_limits";
    case IkStatus::timeout: return "timeout";
  }
  return "unknown";
}

struct IkSolver::Attempt {
  bool converged = false;
  bool timed_out = false;
  double error = std::numeric_limits<double>::infinity();  // max-abs component at the end
  double squared_norm = std::numeric_limits<double>::infinity();
  int iterations = 0;
};

IkSolver::IkSolver(std::shared_ptr<const Chain> chain) : chain_(std::move(chain)) {
  if (!chain_) throw std::invalid_argument("IkSolver: chain is null");
  const int n = chain_->num_joints();
  J_.resize(6, n);
  J_step_.resize(6, n);
  q_.resize(n);
  q_trial_.resize(n);
  dq_.resize(n);
  theta_.resize(n);
  best_q_.resize(n);
  free_q_.resize(n);
  scale_.resize(n);
}

Eigen::Isometry3d IkSolver::top_down_pose(const Eigen::Vector3d& p_BaseTip, double yaw) {
  // Rz(yaw) Rx(pi): x = (cos, sin, 0), y = (sin, -cos, 0), z = (0, 0, -1).
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << c, s, 0, s, -c, 0, 0, 0, -1;
  X.translation() = p_BaseTip;
  return X;
}

void IkSolver::check_seed(const Eigen::Ref<const Eigen::VectorXd>& seed,
                          Eigen::VectorXd& out) const {
  const Chain& chain = *chain_;
  if (seed.size() != chain.num_joints()) {
    throw std::invalid_argument("seed: expected " + std::to_string(chain.num_joints()) +
                                " joint values, got " + std::to_string(seed.size()));
  }
  out = seed;
  for (int j = 0; j < chain.num_joints(); ++j) {
    const std::string& name = chain.joint_names()[static_cast<std::size_t>(j)];
    if (!std::isfinite(seed(j))) throw std::invalid_argument("seed: " + name + " is not finite");
    if (seed(j) < chain.lower()(j) - kSeedSlack || seed(j) > chain.upper()(j) + kSeedSlack) {
      std::ostringstream s;
      s << "seed: " << name << " = " << seed(j) << " is outside its limits [" << chain.lower()(j)
        << ", " << chain.upper()(j) << "] (clip measured joints to the limits first)";
      throw std::invalid_argument(s.str());
    }
    out(j) = std::clamp(seed(j), chain.lower()(j), chain.upper()(j));
  }
}

void IkSolver::random_configuration(Eigen::VectorXd& q) {
  const Chain& chain = *chain_;
  for (int j = 0; j < chain.num_joints(); ++j) {
    double lo = chain.lower()(j), hi = chain.upper()(j);
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      lo = -kPi;
      hi = kPi;
    }
    q(j) = lo + (hi - lo) * uniform01(rng_state_);
  }
}

bool IkSolver::wrap_into_limits(Eigen::VectorXd& q) const {
  // Angles move by whole turns to the value nearest the middle of their range; the pose is
  // unchanged. True if every joint then lies within its limits.
  const Chain& chain = *chain_;
  bool inside = true;
  for (int j = 0; j < chain.num_joints(); ++j) {
    const double lo = chain.lower()(j), hi = chain.upper()(j);
    if (chain.is_angle()[static_cast<std::size_t>(j)] && std::isfinite(lo) && std::isfinite(hi)) {
      const double mid = 0.5 * (lo + hi);
      q(j) -= kTwoPi * std::round((q(j) - mid) / kTwoPi);
    }
    inside = inside && q(j) >= lo && q(j) <= hi;
  }
  return inside;
}

void IkSolver::project_into_limits(Eigen::VectorXd& q) const {
  // An angle past a limit is first tried a whole turn away (Baxter's e0, w0 and w2 cover all
  // but 10 degrees of the circle); only then is it clamped, to the nearer limit around the
  // circle.
  const Chain& chain = *chain_;
  for (int j = 0; j < chain.num_joints(); ++j) {
    const double lo = chain.lower()(j), hi = chain.upper()(j);
    double v = q(j);
    if (v >= lo && v <= hi) continue;
    if (chain.is_angle()[static_cast<std::size_t>(j)] && std::isfinite(lo) && std::isfinite(hi)) {
      const double mid = 0.5 * (lo + hi);
      v -= kTwoPi * std::round((v - mid) / kTwoPi);
      if (v < lo || v > hi) {
        // v lies in the gap (hi, lo + 2 pi) or (hi - 2 pi, lo); pick the nearer end.
        const double to_hi = std::remainder(v - hi, kTwoPi);
        const double to_lo = std::remainder(lo - v, kTwoPi);
        v = std::abs(to_hi) <= std::abs(to_lo) ? hi : lo;
      }
    } else {
      v = std::clamp(v, lo, hi);
    }
    q(j) = v;
  }
}

IkSolver::Attempt IkSolver::run_attempt(Mode mode, const Eigen::Isometry3d& X_BaseTarget,
                                        double tolerance, double deadline) {
  const Chain& chain = *chain_;
  const int n = chain.num_joints();
  Attempt out;
  if (mode == Mode::smooth) {
    for (int j = 0; j < n; ++j) {
      const double lo = chain.lower()(j), hi = chain.upper()(j);
      if (std::isfinite(lo) && std::isfinite(hi) && hi > lo) {
        const double s = (2.0 * q_(j) - (lo + hi)) / (hi - lo);
        theta_(j) = std::asin(std::clamp(s, -1.0, 1.0));
      } else {
        theta_(j) = q_(j);
      }
    }
  }
  double window_norm = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it) {
    const Eigen::Isometry3d X = chain.pose_and_jacobian(q_, J_);
    pose_error(X, X_BaseTarget, e_);
    out.error = e_.cwiseAbs().maxCoeff();
    out.squared_norm = e_.squaredNorm();
    out.iterations = it;
    if (out.error < tolerance) {
      out.converged = true;
      return out;
    }
    if (it >= kMaxIterations) return out;
    if (it % kWindow == 0) {
      if (out.squared_norm > kStall * window_norm) return out;
      window_norm = out.squared_norm;
    }
    if (now_seconds() > deadline) {
      out.timed_out = true;
      return out;
    }
    const double damping = kDamping * out.squared_norm + kDampingFloor;
    switch (mode) {
      case Mode::free: {
        A_.noalias() = J_.lazyProduct(J_.transpose());
        A_.diagonal().array() += damping;
        dq_.noalias() = J_.transpose().lazyProduct(A_.llt().solve(e_));
        q_ += dq_;
        break;
      }
      case Mode::clamped: {
        A_.noalias() = J_.lazyProduct(J_.transpose());
        A_.diagonal().array() += damping;
        dq_.noalias() = J_.transpose().lazyProduct(A_.llt().solve(e_));
        q_trial_ = q_ + dq_;
        // Joints that the step drives into a limit they already sit on are dropped from the
        // step, which is then recomputed with the remaining joints.
        bool pinned = false;
        for (int j = 0; j < n; ++j) {
          const bool at_lower = q_(j) <= chain.lower()(j) && dq_(j) < 0.0;
          const bool at_upper = q_(j) >= chain.upper()(j) && dq_(j) > 0.0;
          if (at_lower || at_upper) {
            if (!pinned) J_step_ = J_;
            J_step_.col(j).setZero();
            pinned = true;
          }
        }
        if (pinned) {
          A_.noalias() = J_step_.lazyProduct(J_step_.transpose());
          A_.diagonal().array() += damping;
          dq_.noalias() = J_step_.transpose().lazyProduct(A_.llt().solve(e_));
          q_trial_ = q_ + dq_;
        }
        project_into_limits(q_trial_);
        q_ = q_trial_;
        break;
      }
      case Mode::smooth: {
        for (int j = 0; j < n; ++j) {
          const double lo = chain.lower()(j), hi = chain.upper()(j);
          scale_(j) =
              std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (hi - lo) * std::cos(theta_(j)) : 1.0;
        }
        J_step_.noalias() = J_ * scale_.asDiagonal();
        A_.noalias() = J_step_.lazyProduct(J_step_.transpose());
        A_.diagonal().array() += damping;
        dq_.noalias() = J_step_.transpose().lazyProduct(A_.llt().solve(e_));
        theta_ += dq_;
        for (int j = 0; j < n; ++j) {
          const double lo = chain.lower()(j), hi = chain.upper()(j);
          // The clamp only guards against rounding past a limit.
          q_(j) = std::isfinite(lo) && std::isfinite(hi)
                      ? std::clamp(0.5 * (lo + hi) + 0.5 * (hi - lo) * std::sin(theta_(j)), lo, hi)
                      : theta_(j);
        }
        break;
      }
    }
  }
}

IkResult IkSolver::search(const Eigen::Isometry3d& X_BaseTarget, const Eigen::VectorXd& seed,
                          const IkOptions& options, double timeout) {
  const Chain& chain = *chain_;
  const double start = now_seconds();
  const double deadline = start + timeout;
  rng_state_ = options.random_seed;
  IkResult result;
  result.X_BaseTarget = X_BaseTarget;
  best_q_ = seed;
  double best_norm = std::numeric_limits<double>::infinity();
  bool free_reached = false;
  int free_attempts = 0, free_far = 0;
  bool timed_out = false;

  const auto finish = [&](IkStatus status, const Eigen::VectorXd& q, std::string message) {
    result.status = status;
    result.q = q;
    const Eigen::Isometry3d X = chain.forward_kinematics(q);
    result.position_error = (X_BaseTarget.translation() - X.translation()).norm();
    result.rotation_error =
        Eigen::AngleAxisd(X_BaseTarget.linear() * X.linear().transpose()).angle();
    result.message = std::move(message);
    result.elapsed = now_seconds() - start;
    return result;
  };

  const double distance = (X_BaseTarget.translation() - chain.p_BaseFirstJoint()).norm();
  if (distance > chain.reach() + options.tolerance) {
    std::ostringstream s;
    s << "the target is " << distance << " m from the first joint, beyond the chain's reach of "
      << chain.reach() << " m";
    return finish(IkStatus::unreachable, seed, s.str());
  }

  for (int attempt = 0; options.max_attempts == 0 || attempt < options.max_attempts; ++attempt) {
    // Attempts 0 and 1 start from the seed; then restarts cycle clamped, smooth, clamped, free.
    Mode mode = Mode::clamped;
    if (attempt == 1) mode = Mode::smooth;
    if (attempt >= 2) {
      const int phase = (attempt - 2) % 4;
      mode = phase == 1 ? Mode::smooth : phase == 3 ? Mode::free : Mode::clamped;
    }
    if (attempt < 2) {
      q_ = seed;
    } else {
      random_configuration(q_);
    }
    const Attempt run = run_attempt(mode, X_BaseTarget, options.tolerance, deadline);
    result.attempts = attempt + 1;
    result.iterations += run.iterations;
    if (run.converged) {
      if (mode != Mode::free) return finish(IkStatus::success, q_, "");
      if (wrap_into_limits(q_)) return finish(IkStatus::success, q_, "");
      free_reached = true;
      free_q_ = q_;
    } else if (mode == Mode::free) {
      ++free_attempts;
      if (run.error > kFar) ++free_far;
    } else if (run.squared_norm < best_norm) {
      best_norm = run.squared_norm;
      best_q_ = q_;
    }
    if (run.timed_out || now_seconds() > deadline) {
      timed_out = true;
      break;
    }
    if (!free_reached && free_far >= kUnreachableAfter && free_far == free_attempts) break;
  }

  if (free_reached) {
    return finish(
        IkStatus::joint_limits, best_q_,
        "the pose is attained only outside the joint limits" + joint_report(chain, free_q_));
  }
  if (free_far >= kUnreachableAfter && free_far == free_attempts) {
    std::ostringstream s;
    s << "no configuration found that attains the pose, even ignoring the joint limits ("
      << free_attempts << " limit-free attempts stalled more than " << kFar << " from it)";
    return finish(IkStatus::unreachable, best_q_, s.str());
  }
  std::ostringstream s;
  s << "no solution found within the " << (timed_out ? "time" : "attempt") << " budget ("
    << result.attempts << " attempts, " << result.iterations << " iterations)";
  return finish(IkStatus::timeout, best_q_, s.str());
}

namespace {

void check_pose(const Eigen::Isometry3d& X, const char* name) {
  if (!X.matrix().allFinite()) {
    throw std::invalid_argument(std::string(name) + ": pose is not finite");
  }
  const Eigen::Matrix3d R = X.linear();
  const double orthogonality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality > 1e-6 || R.determinant() < 0.0) {
    std::ostringstream s;
    s << name << ": rotation part is not a rotation matrix (|R^T R - I| = " << orthogonality
      << ", det = " << R.determinant() << ")";
    throw std::invalid_argument(s.str());
  }
}

}  // namespace

void check_options(const IkOptions& options) {
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance)) {
    throw std::invalid_argument("options.tolerance must be a positive finite number");
  }
  if (!(options.timeout > 0.0)) {
    throw std::invalid_argument("options.timeout must be positive (seconds; inf for none)");
  }
  if (options.max_attempts < 0) {
    throw std::invalid_argument("options.max_attempts must be >= 0 (0 for no limit)");
  }
  if (std::isinf(options.timeout) && options.max_attempts == 0) {
    throw std::invalid_argument(
        "options.timeout = inf with options.max_attempts = 0 leaves the solve without any "
        "budget; give a finite timeout or a positive max_attempts");
  }
}

IkResult IkSolver::solve(const Eigen::Isometry3d& X_BaseTarget,
                         const Eigen::Ref<const Eigen::VectorXd>& seed, const IkOptions& options) {
  check_options(options);
  check_pose(X_BaseTarget, "target");
  Eigen::VectorXd start;
  check_seed(seed, start);
  return search(X_BaseTarget, start, options, options.timeout);
}

IkResult IkSolver::solve_top_down(const Eigen::Vector3d& p_BaseTip, double yaw, int yaw_symmetry,
                                  const Eigen::Ref<const Eigen::VectorXd>& seed,
                                  const IkOptions& options) {
  check_options(options);
  if (!p_BaseTip.allFinite()) throw std::invalid_argument("position: not finite");
  if (!std::isfinite(yaw)) throw std::invalid_argument("yaw: not finite");
  if (yaw_symmetry < 1 || yaw_symmetry > 360) {
    throw std::invalid_argument("yaw_symmetry must be in 1..360, got " +
                                std::to_string(yaw_symmetry));
  }
  Eigen::VectorXd start;
  check_seed(seed, start);

  const double t0 = now_seconds();
  IkResult best;
  bool have_best = false;
  double best_distance = std::numeric_limits<double>::infinity();
  int attempts = 0, iterations = 0;
  IkResult fallback;  // the most informative failure: joint limits, then timeout, unreachable
  int fallback_rank = -1;
  for (int i = 0; i < yaw_symmetry; ++i) {
    const double remaining = options.timeout - (now_seconds() - t0);
    if (!(remaining > 0.0)) break;
    const double candidate_yaw = yaw + kTwoPi * i / yaw_symmetry;
    IkResult r = search(top_down_pose(p_BaseTip, candidate_yaw), start, options,
                        remaining / (yaw_symmetry - i));
    attempts += r.attempts;
    iterations += r.iterations;
    if (r.ok()) {
      const double distance = (r.q - start).norm();
      if (distance < best_distance) {
        best_distance = distance;
        best = std::move(r);
        have_best = true;
      }
      continue;
    }
    const int rank = r.status == IkStatus::joint_limits ? 2 : r.status == IkStatus::timeout ? 1 : 0;
    if (rank > fallback_rank) {
      fallback_rank = rank;
      fallback = std::move(r);
    }
  }
  IkResult out = have_best ? std::move(best) : std::move(fallback);
  if (!have_best && fallback_rank < 0) {  // the budget ran out before any yaw was tried
    out.status = IkStatus::timeout;
    out.q = start;
    out.X_BaseTarget = top_down_pose(p_BaseTip, yaw);
    out.message = "no time left to try any yaw";
  }
  out.attempts = attempts;
  out.iterations = iterations;
  out.elapsed = now_seconds() - t0;
  return out;
}

}  // namespace cogbaxter::kinematics
