// The private extension module cogbaxter._core: one submodule per C++ module, each filled
// by that module's register_<module>() in <module>/<module>_py.cc.

#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include "common/error.h"
#include "kinematics/kinematics_py.h"
#include "spatial/spatial_py.h"
#include "vision/vision_py.h"

namespace py = pybind11;

namespace {

py::dict build_info() {
  py::dict info;
  info["compiler"] = __VERSION__;
  info["cplusplus"] = __cplusplus;
  info["eigen"] = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                  "." + std::to_string(EIGEN_MINOR_VERSION);
  info["pybind11"] = std::to_string(PYBIND11_VERSION_MAJOR) + "." +
                     std::to_string(PYBIND11_VERSION_MINOR) + "." +
                     std::to_string(PYBIND11_VERSION_PATCH);
#ifdef NDEBUG
  info["assertions"] = false;
#else
  info["assertions"] = true;
#endif
  return info;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "cogbaxter's compiled core (private: use cogbaxter.kinematics, .vision, .spatial).";

  // C++ cogbaxter::Error surfaces as a subclass of the Python root error, so one
  // `except cogbaxter.CogbaxterError` catches failures from either side of the boundary.
  const py::object root = py::module_::import("cogbaxter.errors").attr("CogbaxterError");
  py::register_exception<cogbaxter::Error>(m, "Error", root);

  register_kinematics(m.def_submodule("kinematics", "Chains of a URDF: FK, Jacobian, IK."));
  register_spatial(m.def_submodule("spatial", "The Bullet scene of the blocks world."));
  py::module_ vision =
      m.def_submodule("vision", "Camera model, box-scene renderer, block detector.");
  register_vision(vision);

  m.def("build_info", &build_info,
        "Versions and flags the compiled core was built with, for bug reports.");
}
