#include "vision/wood_texture.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace cogbaxter::vision {

namespace {

// Periodic value noise: a lattice of pseudo-random values (a hash of the cell), smoothly
// interpolated; periodic with `period` cells in both directions, so the texture tiles.
double lattice(int x, int y, int period, std::uint32_t salt) {
  x = ((x % period) + period) % period;
  y = ((y % period) + period) % period;
  std::uint32_t h = static_cast<std::uint32_t>(x) * 374761393u +
                    static_cast<std::uint32_t>(y) * 668265263u + salt * 2246822519u;
  h = (h ^ (h >> 13)) * 1274126177u;
  h ^= h >> 16;
  return (h & 0xFFFFFF) / static_cast<double>(0xFFFFFF);
}

double value_noise(double x, double y, int period, std::uint32_t salt) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const double a = lattice(x0, y0, period, salt), b = lattice(x0 + 1, y0, period, salt);
  const double c = lattice(x0, y0 + 1, period, salt), d = lattice(x0 + 1, y0 + 1, period, salt);
  return (a + (b - a) * sx) * (1 - sy) + (c + (d - c) * sx) * sy;
}

// Fractal sum of octaves over a [0, 1)^2 tile with `period` base cells.
double fbm(double u, double v, int period, int octaves, std::uint32_t salt) {
  double sum = 0.0, amplitude = 0.5, norm = 0.0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * value_noise(u * period, v * period, period, salt + o);
    norm += amplitude;
    amplitude *= 0.5;
    period *= 2;
  }
  return sum / norm;
}

}  // namespace

WoodTexture::WoodTexture() {
  std::vector<std::vector<std::uint8_t>> levels(kLevels);
  levels[0].resize(static_cast<std::size_t>(kWidth) * kHeight);
  constexpr int kRings = 18;  // growth rings across the tile
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const double u = (x + 0.5) / kWidth, v = (y + 0.5) / kHeight;
      // Rings run along u; smooth low-frequency noise bends them, as in sawn planks.
      const double bend = fbm(u, v, 2, 3, 11) - 0.5;
      const double phase = (v + 0.35 * bend) * kRings;
      const double ring = 0.5 + 0.5 * std::cos(2 * M_PI * phase);
      const double late_wood = std::pow(ring, 6.0);  // thin dark bands
      // Fibres: noise stretched along the grain.
      const double fibre = value_noise(u * 64, v * 1024, 64, 23) - 0.5;
      const double blotch = fbm(u, v, 4, 3, 37) - 0.5;
      const double factor = 0.86 - 0.16 * late_wood + 0.05 * fibre + 0.10 * blotch;
      levels[0][static_cast<std::size_t>(y) * kWidth + x] =
          static_cast<std::uint8_t>(std::clamp(std::lround(factor * 255.0), 0L, 255L));
    }
  }
  for (int l = 1; l < kLevels; ++l) {
    const int w = kWidth >> l, h = kHeight >> l;
    levels[l].resize(static_cast<std::size_t>(w) * h);
    const std::uint8_t* src = levels[l - 1].data();
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::uint8_t* s = src + static_cast<std::size_t>(2 * y) * (2 * w) + 2 * x;
        levels[l][static_cast<std::size_t>(y) * w + x] =
            static_cast<std::uint8_t>((s[0] + s[1] + s[2 * w] + s[2 * w + 1] + 2) / 4);
      }
    }
  }
  // Built row-major above; stored tiled, with the padding.
  for (int l = 0; l < kLevels; ++l) {
    const int w_log2 = kWidthLog2 - l, w = 1 << w_log2, h = kHeight >> l;
    std::vector<std::uint8_t> tiled(levels[l].size() + kPadding, 0);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x)
        tiled[tiled_index(x, y, w_log2)] = levels[l][static_cast<std::size_t>(y) * w + x];
    }
    levels[l].swap(tiled);
  }
  // One buffer, each level at a 64-byte boundary: the renderer's gathers then never read a
  // tile from two cache lines.
  constexpr std::size_t kAlign = 64;
  std::size_t offsets[kLevels];
  std::size_t total = 0;
  for (int l = 0; l < kLevels; ++l) {
    offsets[l] = total;
    total += (levels[l].size() + kAlign - 1) / kAlign * kAlign;
  }
  storage_.assign(total + kAlign - 1, 0);
  const auto address = reinterpret_cast<std::uintptr_t>(storage_.data());
  std::uint8_t* base = storage_.data() + (kAlign - address % kAlign) % kAlign;
  for (int l = 0; l < kLevels; ++l) {
    std::copy(levels[l].begin(), levels[l].end(), base + offsets[l]);
    levels_[l] = base + offsets[l];
  }
}

const WoodTexture& WoodTexture::instance() {
  static const WoodTexture texture;
  return texture;
}

}  // namespace cogbaxter::vision
