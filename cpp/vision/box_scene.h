#pragma once
// The box scene (the contract between the renderer and the spatial module's snapshot): one row
// per box in five C-contiguous arrays. BoxSceneView points into arrays owned elsewhere (numpy
// arrays from Python, a snapshot buffer in C++); it never copies and never owns.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/box_kind.h"

namespace cogbaxter::vision {

// The kinds and face numbering of the box-scene contract (common/box_kind.h).
using cogbaxter::BoxFace;
using cogbaxter::BoxKind;
using cogbaxter::kBoxKindCount;
using cogbaxter::kFacesPerBox;

/// A face's frame in its box's frame: the outward normal, and the directions in which a glyph
/// printed on it reads (right) and stands (up), with right x up = normal. Side faces stand
/// their glyphs upright along the box's +z; the top face reads along +x, the bottom along -x.
struct FaceAxes {
  int normal_axis;  ///< 0, 1, 2 for x, y, z
  double normal_sign;
  int right_axis;
  double right_sign;
  int up_axis;
  double up_sign;
};

inline constexpr std::array<FaceAxes, kFacesPerBox> kFaceAxes{{
    {0, +1.0, 1, +1.0, 2, +1.0},  // +x: right = +y, up = +z
    {0, -1.0, 1, -1.0, 2, +1.0},  // -x: right = -y, up = +z
    {1, +1.0, 0, -1.0, 2, +1.0},  // +y: right = -x, up = +z
    {1, -1.0, 0, +1.0, 2, +1.0},  // -y: right = +x, up = +z
    {2, +1.0, 0, +1.0, 1, +1.0},  // +z: right = +x, up = +y
    {2, -1.0, 0, -1.0, 1, +1.0},  // -z: right = -x, up = +y
}};

/// A non-owning view of a box scene. Row i of each array describes box i.
struct BoxSceneView {
  const double* pose = nullptr;          ///< (n, 4, 4) X_WorldBox, row-major
  const double* size = nullptr;          ///< (n, 3) full edge lengths, metres
  const std::uint8_t* color = nullptr;   ///< (n, 3) RGB
  const std::int32_t* glyphs = nullptr;  ///< (n, 6) code point per face, 0 = none
  const std::int32_t* kind = nullptr;    ///< (n,) BoxKind
  std::size_t count = 0;

  /// X_WorldBox of box i (the array is row-major, Eigen's default is column-major).
  Eigen::Matrix4d X_WorldBox(std::size_t i) const {
    return Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(pose + 16 * i);
  }
};

/// An owning copy of a box scene, for a caller whose arrays may change while a frame is drawn
/// (a Python caller's numpy arrays, once the GIL is released). Its buffers keep their
/// capacity, so copying a scene no larger than any before allocates nothing.
class BoxSceneCopy {
 public:
  /// Copies every row of `scene`.
  void assign(const BoxSceneView& scene);
  /// A view of the copy, valid until the next assign() or the copy's end.
  BoxSceneView view() const {
    return {pose_.data(), size_.data(), color_.data(), glyphs_.data(), kind_.data(), count_};
  }

 private:
  std::vector<double> pose_, size_;
  std::vector<std::uint8_t> color_;
  std::vector<std::int32_t> glyphs_, kind_;
  std::size_t count_ = 0;
};

/// Largest translation and box size a scene may hold, metres: ten kilometres, far beyond any
/// workspace, and near enough that every projected coordinate stays a modest number.
constexpr double kMaxSceneExtent = 1e4;

/// Checks every row of a scene: rigid, finite poses within kMaxSceneExtent; positive sizes up
/// to kMaxSceneExtent; known kinds.
/// Glyph code points are checked by whoever draws them (the renderer knows its glyph set).
/// @throws std::invalid_argument naming the first bad row and field.
void validate_scene(const BoxSceneView& scene);

/// Checks that a 4x4 row-major matrix is a finite rigid transform (orthonormal rotation with
/// determinant +1 to 1e-6, last row 0 0 0 1) whose translation is within kMaxSceneExtent.
/// @throws std::invalid_argument naming `what`.
void validate_rigid(const double* X, const std::string& what);

}  // namespace cogbaxter::vision
