// Validation of the scene's settings and body specifications (declared in scene.h).

#include <cmath>
#include <stdexcept>
#include <string>

#include "spatial/scene.h"

namespace cogbaxter::spatial {

namespace {

void require(bool ok, const std::string& where, const std::string& what) {
  if (!ok) throw std::invalid_argument(where + ": " + what);
}

bool positive(double value) { return std::isfinite(value) && value > 0; }
bool non_negative(double value) { return std::isfinite(value) && value >= 0; }

void require_glyphs(const Glyphs& glyphs, const std::string& where) {
  for (int face = 0; face < 6; ++face) {
    const std::int32_t code = glyphs[static_cast<std::size_t>(face)];
    require(code >= 0 && code <= 0x10FFFF && !(code >= 0xD800 && code <= 0xDFFF), where,
            "glyphs[" + std::to_string(face) + "] = " + std::to_string(code) +
                " is not a Unicode code point");
  }
}

void require_size(const Eigen::Vector3d& size, const std::string& where) {
  require(positive(size.x()) && positive(size.y()) && positive(size.z()), where,
          "every edge of size must be positive and finite");
}

}  // namespace

void SceneConfig::validate() const {
  const std::string where = "scene config";
  require(positive(substep_rate), where, "substep_rate must be positive");
  require(solver_iterations >= 1 && solver_iterations <= 1000, where,
          "solver_iterations must be in [1, 1000], got " + std::to_string(solver_iterations));
  require(non_negative(sleep_linear_velocity), where, "sleep_linear_velocity must be >= 0");
  require(non_negative(sleep_angular_velocity), where, "sleep_angular_velocity must be >= 0");
  require(std::isfinite(gravity), where, "gravity must be finite");
  require(non_negative(contact_tolerance), where, "contact_tolerance must be >= 0");
  require(std::isfinite(support_max_tilt) && support_max_tilt >= 0 &&
              support_max_tilt < M_PI / 2,
          where, "support_max_tilt must be in [0, pi/2)");
}

void BlockSpec::validate() const {
  const std::string where = "block spec";
  require(positive(size), where, "size must be positive and finite");
  require(positive(mass), where, "mass must be positive and finite");
  require(non_negative(friction), where, "friction must be >= 0");
  if (glyphs) require_glyphs(*glyphs, where);
}

void TableSpec::validate() const {
  require_size(size, "table spec");
  require(non_negative(friction), "table spec", "friction must be >= 0");
}

void RobotBodySpec::validate() const {
  const std::string where = "robot body spec";
  require_size(size, where);
  require(non_negative(friction), where, "friction must be >= 0");
  require(kind == BodyKind::kRobot || kind == BodyKind::kHand, where,
          "kind must be robot or hand");
  require(shape == Shape::kBox || shape == Shape::kCylinder, where, "unknown shape");
  if (shape == Shape::kCylinder) {
    require(size.x() == size.y(), where,
            "a cylinder's size.x and size.y are its diameter and must be equal");
  }
}

}  // namespace cogbaxter::spatial
