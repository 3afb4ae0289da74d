#pragma once
// The detector's whole-image loops, written to vectorise (restrict pointers, no branches) and
// built for the x86-64 baseline and AVX2 like the renderer's kernels. Pure functions.

#include <cstddef>
#include <cstdint>

namespace cogbaxter::vision::kernels {

/// BT.601 luma of n RGB pixels, in OpenCV's RGB2GRAY fixed point (14-bit weights).
void rgb_to_grey(const std::uint8_t* rgb, std::size_t n, std::uint8_t* grey);

/// One row of a 2x2 area average: out[x] = mean of a[2x], a[2x+1], b[2x], b[2x+1], rounded.
void decimate2_row(const std::uint8_t* a, const std::uint8_t* b, int out_width, std::uint8_t* out);

/// Element-wise running minimum and maximum: lo = min(lo, row), hi = max(hi, row).
void min_max_accumulate(const std::uint8_t* row, int n, std::uint8_t* lo, std::uint8_t* hi);

/// out[x] = 255 where row[x] < threshold[x], else 0.
void below(const std::uint8_t* row, const std::uint8_t* threshold, int n, std::uint8_t* out);

/// Dot product of two float vectors of length n.
float dot(const float* a, const float* b, int n);

}  // namespace cogbaxter::vision::kernels
