// Times cogbaxter's IK solver and KDL's ChainIkSolverPos_NR_JL on the same targets, the same
// way, in one process (no Python in the timed loop), and prints the figures as JSON for
// bench/ik.py. Also times forward kinematics and the Jacobian, cogbaxter's against KDL's.
//
//   ik_bench --urdf baxter.urdf --base base --tip left_gripper [--samples 10000] [--seed 1]
//            [--timeout 0.005] [--tolerance 1e-5] [--targets poses.f64 --seeds seeds.f64]
//
// Without --targets it follows the TRAC-IK protocol (ik_tests): `samples` joint vectors
// uniform within the limits, target = FK, every solve seeded from the mid-range ("nominal")
// configuration. With --targets/--seeds it solves the given poses (N x 16 row-major float64)
// from the given seeds (N x num_joints float64) instead. KDL is used the way TRAC-IK's "KDL"
// column uses it: NR_JL with one iteration per call, called in a loop from its own last result
// until it converges or the timeout passes. The two solvers alternate target by target, so
// machine load affects both alike. Every success is checked independently with KDL's FK.

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "kinematics/chain.h"
#include "kinematics/ik.h"

namespace kin = cogbaxter::kinematics;
using Clock = std::chrono::steady_clock;

namespace {

struct Args {
  std::string urdf, base = "base", tip = "left_gripper", targets, seeds;
  int samples = 10000;
  unsigned long long seed = 1;
  double timeout = 0.005;
  double tolerance = 1e-5;
  bool kdl = true;  // --no-kdl skips the baseline (for quick looks at cogbaxter's solver alone)
};

[[noreturn]] void usage(const std::string& problem) {
  std::cerr << "ik_bench: " << problem
            << "\nusage: ik_bench --urdf PATH [--base L] [--tip L] [--samples N] [--seed S]"
               " [--timeout SEC] [--tolerance T] [--targets FILE --seeds FILE] [--no-kdl]\n";
  std::exit(2);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--no-kdl") {
      a.kdl = false;
      continue;
    }
    if (i + 1 >= argc) usage("missing value after " + flag);
    const std::string value = argv[++i];
    if (flag == "--urdf")
      a.urdf = value;
    else if (flag == "--base")
      a.base = value;
    else if (flag == "--tip")
      a.tip = value;
    else if (flag == "--targets")
      a.targets = value;
    else if (flag == "--seeds")
      a.seeds = value;
    else if (flag == "--samples")
      a.samples = std::stoi(value);
    else if (flag == "--seed")
      a.seed = std::stoull(value);
    else if (flag == "--timeout")
      a.timeout = std::stod(value);
    else if (flag == "--tolerance")
      a.tolerance = std::stod(value);
    else
      usage("unknown option " + flag);
  }
  if (a.urdf.empty()) usage("--urdf is required");
  if (a.targets.empty() != a.seeds.empty()) usage("--targets and --seeds go together");
  if (a.samples < 1) usage("--samples must be >= 1");
  return a;
}

std::vector<double> read_doubles(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) usage("cannot read " + path);
  std::vector<double> values;
  double v;
  while (in.read(reinterpret_cast<char*>(&v), sizeof v)) values.push_back(v);
  return values;
}

KDL::Frame to_kdl(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

struct Stats {
  std::vector<double> times;  // seconds, every run
  int successes = 0;
  double success_time = 0.0;
  int rejected = 0;                        // claimed successes that failed the independent check
  long long iterations = 0, attempts = 0;  // cogbaxter's solver only

  void add(bool ok, double t) {
    times.push_back(t);
    if (ok) {
      ++successes;
      success_time += t;
    }
  }
  std::string json() const {
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    const auto quantile = [&](double p) {
      const double pos = p * static_cast<double>(sorted.size() - 1);
      const auto lo = static_cast<std::size_t>(std::floor(pos));
      const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
      return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
    };
    double total = 0.0;
    for (double t : times) total += t;
    std::ostringstream s;
    s.precision(9);
    s << "{\"runs\": " << times.size() << ", \"successes\": " << successes
      << ", \"rejected\": " << rejected
      << ", \"solve_rate\": " << static_cast<double>(successes) / static_cast<double>(times.size())
      << ", \"mean_all\": " << total / static_cast<double>(times.size())
      << ", \"mean_success\": " << (successes ? success_time / successes : 0.0)
      << ", \"p25\": " << quantile(0.25) << ", \"p50\": " << quantile(0.5)
      << ", \"p75\": " << quantile(0.75) << ", \"p99\": " << quantile(0.99)
      << ", \"max\": " << sorted.back() << ", \"iterations_mean\": "
      << static_cast<double>(iterations) / static_cast<double>(times.size())
      << ", \"attempts_mean\": "
      << static_cast<double>(attempts) / static_cast<double>(times.size()) << "}";
    return s.str();
  }
};

// Median seconds per call of `f` over `reps` repetitions of `count` calls.
template <typename F>
double per_call(F&& f, int count, int reps = 7) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < count; ++i) f(i);
    t.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / count);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  std::shared_ptr<const kin::Chain> chain;
  try {
    chain = kin::Chain::from_urdf_file(args.urdf, args.base, args.tip);
  } catch (const std::exception& e) {
    std::cerr << "ik_bench: " << e.what() << "\n";
    return 1;
  }
  const KDL::Chain& kdl_chain = chain->to_kdl();
  const int n = chain->num_joints();
  KDL::JntArray lower(n), upper(n), nominal(n);
  lower.data = chain->lower();
  upper.data = chain->upper();
  nominal.data = chain->mid_configuration();
  KDL::ChainFkSolverPos_recursive kdl_fk(kdl_chain);
  KDL::ChainJntToJacSolver kdl_jac(kdl_chain);
  KDL::ChainIkSolverVel_pinv kdl_vel(kdl_chain);
  KDL::ChainIkSolverPos_NR_JL kdl_ik(kdl_chain, lower, upper, kdl_fk, kdl_vel, 1, args.tolerance);
  kin::IkSolver solver(chain);
  kin::IkOptions options;
  options.tolerance = args.tolerance;
  options.timeout = args.timeout;

  // Targets and seeds.
  std::vector<Eigen::Isometry3d> targets;
  std::vector<Eigen::VectorXd> seeds;
  std::vector<Eigen::VectorXd> samples;
  if (args.targets.empty()) {
    std::mt19937_64 rng(args.seed);
    for (int i = 0; i < args.samples; ++i) {
      Eigen::VectorXd q(n);
      for (int j = 0; j < n; ++j) {
        const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
        q(j) = lower(j) + u * (upper(j) - lower(j));
      }
      KDL::JntArray kq(n);
      kq.data = q;
      KDL::Frame f;
      kdl_fk.JntToCart(kq, f);
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) X.linear()(r, c) = f.M(r, c);
        X.translation()(r) = f.p(r);
      }
      samples.push_back(q);
      targets.push_back(X);
      seeds.push_back(nominal.data);
    }
  } else {
    const std::vector<double> poses = read_doubles(args.targets);
    const std::vector<double> seed_values = read_doubles(args.seeds);
    if (poses.empty() || poses.size() % 16 != 0 || seed_values.size() / n != poses.size() / 16 ||
        seed_values.size() % n != 0) {
      usage("--targets must hold N x 16 and --seeds N x num_joints float64 values");
    }
    for (std::size_t i = 0; i < poses.size() / 16; ++i) {
      Eigen::Matrix4d M =
          Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(&poses[16 * i]);
      targets.emplace_back(M);
      seeds.push_back(Eigen::Map<const Eigen::VectorXd>(&seed_values[n * i], n));
    }
  }

  // An independent check of a claimed solution: KDL's FK, the same tolerance, the limits.
  const auto verified = [&](const Eigen::VectorXd& q, const Eigen::Isometry3d& X_target) {
    KDL::JntArray kq(n);
    kq.data = q;
    KDL::Frame f;
    kdl_fk.JntToCart(kq, f);
    const KDL::Twist error = KDL::diff(f, to_kdl(X_target));
    for (int j = 0; j < n; ++j) {
      if (q(j) < lower(j) || q(j) > upper(j)) return false;
    }
    return KDL::Equal(error, KDL::Twist::Zero(), args.tolerance);
  };

  Stats ours, kdl;
  int ours_better = 0;
  KDL::JntArray q_kdl(n), result(n);
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Eigen::Isometry3d& X = targets[i];
    {
      const auto t0 = Clock::now();
      const kin::IkResult r = solver.solve(X, seeds[i], options);
      const double t = std::chrono::duration<double>(Clock::now() - t0).count();
      bool ok = r.ok();
      if (ok && !verified(r.q, X)) {
        ok = false;
        ++ours.rejected;
      }
      if (!ok && args.targets.empty()) {  // protocol targets are reachable by construction
        std::cerr << "ik_bench: cogbaxter failed on target " << i << ": "
                  << kin::to_string(r.status) << " after " << r.attempts << " attempts, " << t * 1e3
                  << " ms: " << r.message << "\n";
      }
      ours.add(ok, t);
      ours.iterations += r.iterations;
      ours.attempts += r.attempts;
    }
    if (args.kdl) {
      const KDL::Frame target = to_kdl(X);
      result.data = seeds[i];
      int rc = -1;
      const auto t0 = Clock::now();
      double elapsed = 0.0;
      do {
        q_kdl = result;
        rc = kdl_ik.CartToJnt(q_kdl, target, result);
        elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      } while (rc < 0 && elapsed < args.timeout);
      bool ok = rc >= 0;
      if (ok && !verified(result.data, X)) {
        ok = false;
        ++kdl.rejected;
      }
      kdl.add(ok, elapsed);
    }
    if (args.kdl && ours.times.back() < kdl.times.back()) ++ours_better;
  }

  // Forward kinematics and Jacobian, per call, over the configurations (or seeds).
  const std::vector<Eigen::VectorXd>& qs = samples.empty() ? seeds : samples;
  const int count = static_cast<int>(qs.size());
  std::vector<KDL::JntArray> kqs(qs.size(), KDL::JntArray(n));
  for (std::size_t i = 0; i < qs.size(); ++i) kqs[i].data = qs[i];
  double sink = 0.0;
  KDL::Frame frame;
  KDL::Jacobian kjac(n);
  kin::Jacobian jac(6, n);
  const double fk_kdl = per_call(
      [&](int i) {
        kdl_fk.JntToCart(kqs[i], frame);
        sink += frame.p(0);
      },
      count);
  const double fk_ours =
      per_call([&](int i) { sink += chain->forward_kinematics(qs[i]).translation()(0); }, count);
  const double jac_kdl = per_call(
      [&](int i) {
        kdl_jac.JntToJac(kqs[i], kjac);
        sink += kjac(0, 0);
      },
      count);
  const double jac_ours = per_call(
      [&](int i) { sink += chain->pose_and_jacobian(qs[i], jac).translation()(0) + jac(0, 0); },
      count);
  std::vector<double> flat(qs.size() * n), out(qs.size() * 16);
  for (std::size_t i = 0; i < qs.size(); ++i) Eigen::Map<Eigen::VectorXd>(&flat[i * n], n) = qs[i];
  const double fk_batch = per_call(
                              [&](int) {
                                chain->forward_kinematics_batch(flat.data(), qs.size(), out.data());
                                sink += out[3];
                              },
                              1) /
                          count;

  std::printf(
      "{\"chain\": \"%s -> %s\", \"joints\": %d, \"targets\": %zu, \"timeout\": %g, \"tolerance\": "
      "%g,\n"
      " \"ours\": %s,\n \"kdl\": %s,\n \"ours_faster_fraction\": %.6f,\n"
      " \"fk_per_call\": {\"ours\": %.4e, \"kdl\": %.4e, \"ours_batch\": %.4e},\n"
      " \"jacobian_per_call\": {\"ours\": %.4e, \"kdl\": %.4e}, \"sink\": %g}\n",
      args.base.c_str(), args.tip.c_str(), n, targets.size(), args.timeout, args.tolerance,
      ours.json().c_str(), args.kdl ? kdl.json().c_str() : "null",
      static_cast<double>(ours_better) / static_cast<double>(targets.size()), fk_ours, fk_kdl,
      fk_batch, jac_ours, jac_kdl, sink == 12345.678 ? 1.0 : 0.0);
  return 0;
}
