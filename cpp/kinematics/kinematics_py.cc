// Bindings of cpp/kinematics as cogbaxter._core.kinematics. Only argument adaptation: numpy
// arrays are checked (dtype, contiguity, shape, finiteness) by common/numpy.h and used in place;
// results are returned as new arrays. The public, documented API is cogbaxter.kinematics.

#include "kinematics/kinematics_py.h"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <string>

#include "common/numpy.h"
#include "kinematics/chain.h"
#include "kinematics/ik.h"

namespace py = pybind11;
namespace np = cogbaxter::numpy;
using cogbaxter::kinematics::Chain;
using cogbaxter::kinematics::IkOptions;
using cogbaxter::kinematics::IkResult;
using cogbaxter::kinematics::IkSolver;
using cogbaxter::kinematics::IkStatus;

namespace {

using ChainPtr = std::shared_ptr<Chain>;  // pybind11 holders cannot be shared_ptr<const T>

ChainPtr hold(std::shared_ptr<const Chain> chain) { return std::const_pointer_cast<Chain>(chain); }

Eigen::Map<const Eigen::VectorXd> joint_vector(const py::array_t<double, py::array::c_style>& a) {
  return {a.data(), a.shape(0)};
}

py::array_t<double> pose_array(const Eigen::Isometry3d& X) {
  py::array_t<double> out({4, 4});
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(out.mutable_data()) = X.matrix();
  return out;
}

Eigen::Isometry3d pose_from(py::handle obj, const char* name) {
  const auto a = np::checked_array<double>(obj, name, {4, 4});
  const Eigen::Matrix4d M =
      Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(a.data());
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
    throw py::value_error(std::string(name) + ": last row must be [0, 0, 0, 1]");
  }
  Eigen::Isometry3d X;
  X.matrix() = M;
  return X;
}

py::array_t<double> vector_array(const Eigen::VectorXd& v) {
  py::array_t<double> out(v.size());
  Eigen::Map<Eigen::VectorXd>(out.mutable_data(), v.size()) = v;
  return out;
}

}  // namespace

void register_kinematics(py::module_ m) {
  py::class_<Chain, ChainPtr>(m, "Chain",
                              "A serial chain of a URDF (see cogbaxter.kinematics.Chain).")
      .def_static(
          "from_urdf_file",
          [](const std::string& path, const std::string& base, const std::string& tip) {
            return hold(Chain::from_urdf_file(path, base, tip));
          },
          py::arg("path"), py::arg("base"), py::arg("tip"))
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, const std::string& base, const std::string& tip,
             const std::string& source) {
            return hold(Chain::from_urdf_string(xml, base, tip, source));
          },
          py::arg("xml"), py::arg("base"), py::arg("tip"), py::arg("source") = "<string>")
      .def_property_readonly("base", &Chain::base)
      .def_property_readonly("tip", &Chain::tip)
      .def_property_readonly("source", [](const Chain& c) { return c.description().source; })
      .def_property_readonly("num_joints", &Chain::num_joints)
      .def_property_readonly("joint_names", &Chain::joint_names)
      .def_property_readonly("link_names", &Chain::link_names)
      .def_property_readonly("lower", [](const Chain& c) { return vector_array(c.lower()); })
      .def_property_readonly("upper", [](const Chain& c) { return vector_array(c.upper()); })
      .def_property_readonly("velocity_limits",
                             [](const Chain& c) { return vector_array(c.velocity_limits()); })
      .def_property_readonly("effort_limits",
                             [](const Chain& c) { return vector_array(c.effort_limits()); })
      .def_property_readonly("reach", &Chain::reach)
      .def("mid_configuration", [](const Chain& c) { return vector_array(c.mid_configuration()); })
      .def("link_index", &Chain::link_index, py::arg("link"))
      .def(
          "fk",
          [](const Chain& c, py::handle q) {
            const auto a = np::checked_array<double>(q, "q", {c.num_joints()});
            return pose_array(c.forward_kinematics(joint_vector(a)));
          },
          py::arg("q"))
      .def(
          "fk_batch",
          [](const Chain& c, py::handle q, py::object out) {
            const auto a = np::checked_array<double>(q, "q", {np::kAny, c.num_joints()});
            const py::ssize_t count = a.shape(0);
            py::array_t<double, py::array::c_style> result;
            if (out.is_none()) {
              result =
                  py::array_t<double, py::array::c_style>({count, py::ssize_t{4}, py::ssize_t{4}});
            } else {
              // A list would be converted to a temporary array, and the caller's buffer left
              // unwritten.
              if (!py::isinstance<py::array>(out)) {
                throw py::type_error("out: expected a float64 numpy array to write into, got " +
                                     std::string(py::str(py::type::of(out).attr("__name__"))));
              }
              result = np::as_array<double>(out, "out");
              np::require_shape(result, {count, 4, 4}, "out");
              if (!result.writeable()) throw py::value_error("out: array is read-only");
            }
            const double* input = a.data();
            double* output = result.mutable_data();
            {
              py::gil_scoped_release release;
              c.forward_kinematics_batch(input, static_cast<std::size_t>(count), output);
            }
            return result;
          },
          py::arg("q"), py::arg("out") = py::none())
      .def(
          "link_poses",
          [](const Chain& c, py::handle q) {
            const auto a = np::checked_array<double>(q, "q", {c.num_joints()});
            const auto count = static_cast<py::ssize_t>(c.link_names().size());
            py::array_t<double> out({count, py::ssize_t{4}, py::ssize_t{4}});
            c.link_poses(joint_vector(a), out.mutable_data());
            return out;
          },
          py::arg("q"))
      .def(
          "jacobian",
          [](const Chain& c, py::handle q) {
            const auto a = np::checked_array<double>(q, "q", {c.num_joints()});
            cogbaxter::kinematics::Jacobian J(6, c.num_joints());
            c.pose_and_jacobian(joint_vector(a), J);
            py::array_t<double> out({py::ssize_t{6}, static_cast<py::ssize_t>(c.num_joints())});
            Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(
                out.mutable_data(), 6, c.num_joints()) = J;
            return out;
          },
          py::arg("q"));

  py::enum_<IkStatus>(m, "IkStatus")
      .value("success", IkStatus::success)
      .value("unreachable", IkStatus::unreachable)
      .value("joint_limits", IkStatus::joint_limits)
      .value("timeout", IkStatus::timeout);

  py::class_<IkOptions>(m, "IkOptions")
      .def(py::init([](double tolerance, double timeout, int max_attempts,
                       std::uint64_t random_seed) {
             IkOptions o;
             o.tolerance = tolerance;
             o.timeout = timeout;
             o.max_attempts = max_attempts;
             o.random_seed = random_seed;
             cogbaxter::kinematics::check_options(o);  // refused at construction, not at a solve
             return o;
           }),
           py::arg("tolerance") = IkOptions{}.tolerance, py::arg("timeout") = IkOptions{}.timeout,
           py::arg("max_attempts") = IkOptions{}.max_attempts,
           py::arg("random_seed") = IkOptions{}.random_seed)
      .def_readonly("tolerance", &IkOptions::tolerance)
      .def_readonly("timeout", &IkOptions::timeout)
      .def_readonly("max_attempts", &IkOptions::max_attempts)
      .def_readonly("random_seed", &IkOptions::random_seed);

  py::class_<IkResult>(m, "IkResult")
      .def_readonly("status", &IkResult::status)
      .def_property_readonly("q", [](const IkResult& r) { return vector_array(r.q); })
      .def_property_readonly("X_BaseTarget",
                             [](const IkResult& r) { return pose_array(r.X_BaseTarget); })
      .def_readonly("position_error", &IkResult::position_error)
      .def_readonly("rotation_error", &IkResult::rotation_error)
      .def_readonly("attempts", &IkResult::attempts)
      .def_readonly("iterations", &IkResult::iterations)
      .def_readonly("elapsed", &IkResult::elapsed)
      .def_readonly("message", &IkResult::message);

  py::class_<IkSolver>(m, "IkSolver")
      // The solver holds the chain through a shared_ptr, so the chain outlives it.
      .def(py::init([](ChainPtr chain) { return IkSolver(std::move(chain)); }), py::arg("chain"))
      .def_property_readonly("chain", [](const IkSolver& s) { return hold(s.chain_ptr()); })
      .def(
          "solve",
          [](IkSolver& s, py::handle target, py::handle seed, const IkOptions& options) {
            const Eigen::Isometry3d X = pose_from(target, "target");
            const auto a = np::checked_array<double>(seed, "seed", {s.chain().num_joints()});
            const Eigen::VectorXd q0 = joint_vector(a);
            py::gil_scoped_release release;
            return s.solve(X, q0, options);
          },
          py::arg("target"), py::arg("seed"), py::arg("options"))
      .def(
          "solve_top_down",
          [](IkSolver& s, py::handle position, double yaw, int yaw_symmetry, py::handle seed,
             const IkOptions& options) {
            const auto p = np::checked_array<double>(position, "position", {3});
            const Eigen::Vector3d p_BaseTip(p.data()[0], p.data()[1], p.data()[2]);
            const auto a = np::checked_array<double>(seed, "seed", {s.chain().num_joints()});
            const Eigen::VectorXd q0 = joint_vector(a);
            py::gil_scoped_release release;
            return s.solve_top_down(p_BaseTip, yaw, yaw_symmetry, q0, options);
          },
          py::arg("position"), py::arg("yaw"), py::arg("yaw_symmetry"), py::arg("seed"),
          py::arg("options"))
      .def_static(
          "top_down_pose",
          [](py::handle position, double yaw) {
            const auto p = np::checked_array<double>(position, "position", {3});
            if (!std::isfinite(yaw)) throw py::value_error("yaw: not finite");
            return pose_array(IkSolver::top_down_pose(
                Eigen::Vector3d(p.data()[0], p.data()[1], p.data()[2]), yaw));
          },
          py::arg("position"), py::arg("yaw"));
}
