#pragma once
// The box scene: the form in which the Bullet scene hands every body's pose and shape to the
// vision renderer. One row per box, in the layout of the project's box-scene contract
// (README, "Spatial"): pose (N,4,4) float64, size (N,3) float64, color (N,3) uint8,
// glyphs (N,6) int32, kind (N,) int32, all row-major and contiguous.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "common/box_kind.h"

namespace cogbaxter::spatial {

/// What a box is, for the renderer: the box-scene contract's kinds (common/box_kind.h).
using BodyKind = cogbaxter::BoxKind;

/// An RGB colour.
using Rgb = std::array<std::uint8_t, 3>;

/// Unicode code points printed on a box's faces, in the order +x, -x, +y, -y, +z, -z of the
/// box frame; 0 leaves a face blank.
using Glyphs = std::array<std::int32_t, cogbaxter::kFacesPerBox>;

/// A snapshot of every body as boxes. Immutable once made; rows follow the scene's body
/// order (the order bodies were added).
struct BoxScene {
  std::vector<std::string> ids;      ///< N body ids
  std::vector<double> pose;          ///< N x 16, X_WorldBox row-major
  std::vector<double> size;          ///< N x 3, full edge lengths (m)
  std::vector<std::uint8_t> color;   ///< N x 3
  std::vector<std::int32_t> glyphs;  ///< N x 6
  std::vector<std::int32_t> kind;    ///< N, BodyKind values

  std::size_t rows() const { return ids.size(); }
};

}  // namespace cogbaxter::spatial
