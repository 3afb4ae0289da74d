#include "vision/raster_kernels.h"

#include <algorithm>

namespace cogbaxter::vision::kernels {

COGBAXTER_KERNEL
void depth_span(float* __restrict depth, FaceId* __restrict ids, int begin, int end, float a,
                float base, FaceId id) {
  for (int x = begin; x < end; ++x) {
    const float iz = a * static_cast<float>(x) + base;
    const bool nearer = iz > depth[x];
    depth[x] = nearer ? iz : depth[x];
    ids[x] = nearer ? id : ids[x];
  }
}

COGBAXTER_KERNEL
void add_noise(std::uint8_t* __restrict data, const std::int8_t* __restrict noise, int n,
               std::int32_t scale) {
  // (data * 256 + noise * scale + 128) >> 8 is data + ((noise * scale + 128) >> 8). With
  // |scale| < 256 the product and the rounding stay within 16 bits (any int8 noise), so the
  // loop runs on 16-bit lanes, twice as many per instruction.
  if (scale > -256 && scale < 256) {
    const auto s = static_cast<std::int16_t>(scale);
    for (int k = 0; k < n; ++k) {
      const auto product = static_cast<std::int16_t>(noise[k] * s);
      const auto delta = static_cast<std::int16_t>(static_cast<std::int16_t>(product + 128) >> 8);
      const auto value = static_cast<std::int16_t>(data[k] + delta);
      data[k] = static_cast<std::uint8_t>(std::clamp<std::int16_t>(value, 0, 255));
    }
    return;
  }
  for (int k = 0; k < n; ++k) {
    const std::int32_t value = data[k] + ((noise[k] * scale + 128) >> 8);
    data[k] = static_cast<std::uint8_t>(std::clamp(value, 0, 255));
  }
}

}  // namespace cogbaxter::vision::kernels
