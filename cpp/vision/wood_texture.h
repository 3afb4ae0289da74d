#pragma once
// A procedural wood-grain texture for table tops: growth rings bent by smooth noise, with fine
// fibres along the grain. Generated once per process (deterministic), tileable in both
// directions, stored as a brightness factor 0..255 that the renderer multiplies into the
// table's colour, with a chain of box-filtered mip levels. Levels are stored in 8x8-texel
// tiles (tiles row-major, texels row-major within a tile), so that a row of pixels crossing
// the grain reads nearby memory whichever way the table is turned.

#include <cstdint>
#include <vector>

namespace cogbaxter::vision {

class WoodTexture {
 public:
  /// Texels along the grain (u) and across it (v) at the finest level; powers of two.
  static constexpr int kWidthLog2 = 10;
  static constexpr int kHeightLog2 = 9;
  static constexpr int kWidth = 1 << kWidthLog2;
  static constexpr int kHeight = 1 << kHeightLog2;
  static constexpr int kLevels = 7;  // the coarsest is 16 x 8, one row of tiles
  /// Edge of one texel on the table, metres (the finest level spans 1.54 m x 0.77 m).
  static constexpr double kTexelSize = 0.0015;

  static const WoodTexture& instance();

  /// Bytes after each level, so that a 32-bit read at any texel stays inside (vector gathers).
  static constexpr int kPadding = 3;

  /// Level `level` (0 finest): (kWidth >> level) x (kHeight >> level) texels, tiled, then
  /// kPadding zero bytes; it starts on a 64-byte boundary, so each 8x8 tile is one cache line.
  const std::uint8_t* level(int level) const { return levels_[level]; }

  /// Where texel (u, v) of a level whose width is 2^width_log2 is stored.
  static constexpr int tiled_index(int u, int v, int width_log2) {
    return ((((v >> 3) << (width_log2 - 3)) | (u >> 3)) << 6) | ((v & 7) << 3) | (u & 7);
  }

 private:
  WoodTexture();
  std::vector<std::uint8_t> storage_;      // every level, each at a 64-byte boundary
  const std::uint8_t* levels_[kLevels]{};  // into storage_
};

}  // namespace cogbaxter::vision
