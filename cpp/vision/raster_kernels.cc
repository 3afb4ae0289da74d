#include "vision/raster_kernels.h"

#include <algorithm>
#include <cstring>

#include "vision/label.h"

// Each kernel is compiled for the x86-64 baseline and for AVX2 (with FMA); the dynamic loader
// picks one for the running CPU. Elsewhere a single plain version is built.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define COGBAXTER_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define COGBAXTER_KERNEL
#endif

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
void face_uv(const FaceForms& forms, const float* __restrict rx, const float* __restrict ry,
             int n, float* __restrict u, float* __restrict v) {
  const float U0 = forms.U[0], U1 = forms.U[1], U2 = forms.U[2];
  const float V0 = forms.V[0], V1 = forms.V[1], V2 = forms.V[2];
  const float W0 = forms.W[0], W1 = forms.W[1], W2 = forms.W[2];
  for (int k = 0; k < n; ++k) {
    const float x = rx[k], y = ry[k];
    const float iw = 1.0f / (W0 * x + W1 * y + W2);
    u[k] = (U0 * x + U1 * y + U2) * iw;
    v[k] = (V0 * x + V1 * y + V2) * iw;
  }
}

COGBAXTER_KERNEL
void texel_indices(const FaceForms& forms, const float* __restrict rx, const float* __restrict ry,
                   int n, int width_log2, int height_log2, std::int32_t* __restrict index) {
  const float U0 = forms.U[0], U1 = forms.U[1], U2 = forms.U[2];
  const float V0 = forms.V[0], V1 = forms.V[1], V2 = forms.V[2];
  const float W0 = forms.W[0], W1 = forms.W[1], W2 = forms.W[2];
  const int u_mask = (1 << width_log2) - 1, v_mask = (1 << height_log2) - 1;
  const int tile_shift = width_log2 - 3;
  for (int k = 0; k < n; ++k) {
    const float x = rx[k], y = ry[k];
    const float iw = 1.0f / (W0 * x + W1 * y + W2);
    const int u = static_cast<int>((U0 * x + U1 * y + U2) * iw) & u_mask;
    const int v = static_cast<int>((V0 * x + V1 * y + V2) * iw) & v_mask;
    index[k] = ((((v >> 3) << tile_shift) | (u >> 3)) << 6) | ((v & 7) << 3) | (u & 7);
  }
}

COGBAXTER_KERNEL
void label_coverage(const float* __restrict u, const float* __restrict v, int n, float inv_aa,
                    float* __restrict paper, float* __restrict ink) {
  constexpr float kPaperHalf = static_cast<float>(label::kPaper / 2);
  constexpr float kOuterHalf = static_cast<float>(label::kRingOuter / 2);
  constexpr float kInnerHalf = static_cast<float>(label::kRingInner / 2);
  for (int k = 0; k < n; ++k) {
    const float d = std::max(std::abs(u[k]), std::abs(v[k]));
    const float p = (kPaperHalf - d) * inv_aa + 0.5f;
    const float a = (d - kInnerHalf) * inv_aa + 0.5f;
    const float b = (kOuterHalf - d) * inv_aa + 0.5f;
    paper[k] = std::min(std::max(p, 0.0f), 1.0f);
    ink[k] = std::min(std::max(a, 0.0f), 1.0f) * std::min(std::max(b, 0.0f), 1.0f);
  }
}

COGBAXTER_KERNEL
void blend_label(const float* __restrict paper, const float* __restrict ink, int n, float base,
                 float paper_colour, float ink_colour, std::uint8_t* __restrict out, int stride) {
  for (int k = 0; k < n; ++k) {
    const float surface = base + (paper_colour - base) * paper[k];
    const float value = surface + (ink_colour - surface) * ink[k] + 0.5f;
    out[k * stride] = static_cast<std::uint8_t>(std::min(std::max(value, 0.0f), 255.0f));
  }
}

COGBAXTER_KERNEL
void shade_texels(const std::uint8_t* __restrict texture, const std::int32_t* __restrict index,
                  int n, const int* __restrict gain, int channels, std::uint8_t* __restrict out) {
  if (channels == 1) {
    const int g = gain[0];
    for (int k = 0; k < n; ++k) {
      out[k] = static_cast<std::uint8_t>(std::min((texture[index[k]] * g + 128) >> 8, 255));
    }
    return;
  }
  const int g0 = gain[0], g1 = gain[1], g2 = gain[2];
  for (int k = 0; k < n; ++k) {
    const int t = texture[index[k]];
    out[3 * k] = static_cast<std::uint8_t>(std::min((t * g0 + 128) >> 8, 255));
    out[3 * k + 1] = static_cast<std::uint8_t>(std::min((t * g1 + 128) >> 8, 255));
    out[3 * k + 2] = static_cast<std::uint8_t>(std::min((t * g2 + 128) >> 8, 255));
  }
}

int run_length(const FaceId* __restrict ids, int n) {
  const FaceId id = ids[0];
  // Sixteen ids (four 64-bit words) compared at a time: XOR with the id repeated, OR together.
  const std::uint64_t pattern = 0x0001000100010001ull * id;
  int end = 1;
  while (end + 16 <= n) {
    std::uint64_t w[4];
    std::memcpy(w, ids + end, sizeof w);
    if (((w[0] ^ pattern) | (w[1] ^ pattern) | (w[2] ^ pattern) | (w[3] ^ pattern)) != 0) break;
    end += 16;
  }
  while (end < n && ids[end] == id) ++end;
  return end;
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
