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
  for (int k = 0; k < n; ++k) {
    const std::int32_t value = ((static_cast<std::int32_t>(data[k]) << 8) + noise[k] * scale + 128) >> 8;
    data[k] = static_cast<std::uint8_t>(std::clamp(value, 0, 255));
  }
}


}  // namespace cogbaxter::vision::kernels
