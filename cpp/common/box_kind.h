#pragma once
// The box-scene contract shared by the spatial module (which produces box scenes from its
// bodies) and the vision renderer (which draws them): what a box is and how its faces are
// numbered. The values are part of the contract: numpy arrays carry them as int32.

#include <cstdint>

namespace cogbaxter {

/// What a box is, which decides how the renderer draws it.
enum class BoxKind : std::int32_t {
  kBlock = 0,  ///< a lettered block: each face its colour with a printed label
  kTable = 1,  ///< a table: wood grain tinted by the box's colour
  kRobot = 2,  ///< arm links and gripper parts: flat colour
  kHand = 3,   ///< the human's hand (an occluder): flat colour
};
constexpr std::int32_t kBoxKindCount = 4;

/// Whether an int32 read from a scene array names a box kind.
constexpr bool is_box_kind(std::int32_t value) { return value >= 0 && value < kBoxKindCount; }

/// The six faces of a box, in the order of the `glyphs` array's columns.
enum class BoxFace : int { kPlusX = 0, kMinusX, kPlusY, kMinusY, kPlusZ, kMinusZ };
constexpr int kFacesPerBox = 6;

}  // namespace cogbaxter
