#include "vision/image_kernels.h"

#include <algorithm>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define COGBAXTER_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define COGBAXTER_KERNEL
#endif

namespace cogbaxter::vision::kernels {

COGBAXTER_KERNEL
void rgb_to_grey(const std::uint8_t* __restrict rgb, std::size_t n, std::uint8_t* __restrict grey) {
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t v = 4899u * rgb[3 * i] + 9617u * rgb[3 * i + 1] + 1868u * rgb[3 * i + 2];
    grey[i] = static_cast<std::uint8_t>((v + 8192u) >> 14);
  }
}

COGBAXTER_KERNEL
void decimate2_row(const std::uint8_t* __restrict a, const std::uint8_t* __restrict b,
                   int out_width, std::uint8_t* __restrict out) {
  for (int x = 0; x < out_width; ++x) {
    const unsigned sum = a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1];
    out[x] = static_cast<std::uint8_t>((sum + 2) >> 2);
  }
}

COGBAXTER_KERNEL
void min_max_accumulate(const std::uint8_t* __restrict row, int n, std::uint8_t* __restrict lo,
                        std::uint8_t* __restrict hi) {
  for (int x = 0; x < n; ++x) {
    lo[x] = std::min(lo[x], row[x]);
    hi[x] = std::max(hi[x], row[x]);
  }
}

COGBAXTER_KERNEL
void below(const std::uint8_t* __restrict row, const std::uint8_t* __restrict threshold, int n,
           std::uint8_t* __restrict out) {
  for (int x = 0; x < n; ++x) out[x] = row[x] < threshold[x] ? 255 : 0;
}

COGBAXTER_KERNEL
float dot(const float* __restrict a, const float* __restrict b, int n) {
  // Eight partial sums: a fixed reassociation the compiler may vectorise.
  float partial[8] = {};
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    for (int k = 0; k < 8; ++k) partial[k] += a[i + k] * b[i + k];
  }
  float sum = 0.0f;
  for (float p : partial) sum += p;
  for (; i < n; ++i) sum += a[i] * b[i];
  return sum;
}

}  // namespace cogbaxter::vision::kernels
