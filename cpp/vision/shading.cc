#include "vision/shading.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "vision/label.h"

namespace cogbaxter::vision::kernels {

namespace {

#define COGBAXTER_INLINE inline __attribute__((always_inline))

// Copies n ids in blocks of eight: reads and writes up to seven past the end (the buffers'
// padding; a write past a gather run is overwritten by the next run).
COGBAXTER_INLINE void copy_ids(const FaceId* __restrict from, int n, FaceId* __restrict to) {
#if defined(__SSE2__)
  for (int k = 0; k < n; k += 8) {
    _mm_storeu_si128(reinterpret_cast<__m128i*>(to + k),
                     _mm_loadu_si128(reinterpret_cast<const __m128i*>(from + k)));
  }
#else
  std::memcpy(to, from, sizeof(FaceId) * static_cast<std::size_t>(n));
#endif
}

// Bit k (of 8) set where ids[k] != ids[k + 1].
COGBAXTER_INLINE unsigned changes8(const FaceId* ids) {
#if defined(__SSE2__)
  const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(ids));
  const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(ids + 1));
  // One bit per lane from the byte mask of the 16-bit compare.
  const __m128i equal = _mm_packs_epi16(_mm_cmpeq_epi16(a, b), _mm_setzero_si128());
  return ~static_cast<unsigned>(_mm_movemask_epi8(equal)) & 0xFFu;
#else
  unsigned mask = 0;
  for (int k = 0; k < 8; ++k) mask |= static_cast<unsigned>(ids[k] != ids[k + 1]) << k;
  return mask;
#endif
}

template <int kChannels>
COGBAXTER_INLINE void fill(std::uint8_t* __restrict out, int n, const std::uint8_t* value) {
  if (kChannels == 1) {
    std::memset(out, value[0], static_cast<std::size_t>(n));
  } else {
    for (int k = 0; k < n; ++k) {
      for (int c = 0; c < kChannels; ++c) out[k * kChannels + c] = value[c];
    }
  }
}

// Wood: the texel under each pixel (nearest, in the mip level the face's footprint chose),
// through the face's tint table.
template <int kChannels>
COGBAXTER_INLINE void shade_wood(const ShadedFace& face, const float* __restrict rx,
                                 const float* __restrict ry, int n,
                                 std::int32_t* __restrict index, std::uint8_t* __restrict out) {
  const float U0 = face.forms.U[0], U1 = face.forms.U[1], U2 = face.forms.U[2];
  const float V0 = face.forms.V[0], V1 = face.forms.V[1], V2 = face.forms.V[2];
  const float W0 = face.forms.W[0], W1 = face.forms.W[1], W2 = face.forms.W[2];
  const int width_log2 = face.texture_log2;
  const int u_mask = (1 << width_log2) - 1, v_mask = (1 << face.texture_height_log2) - 1;
  const int tile_shift = width_log2 - 3;
  // The forms carry a positive offset, so truncation towards zero is a floor.
  for (int k = 0; k < n; ++k) {
    const float x = rx[k], y = ry[k];
    const float iw = 1.0f / (W0 * x + W1 * y + W2);
    const int u = static_cast<int>((U0 * x + U1 * y + U2) * iw) & u_mask;
    const int v = static_cast<int>((V0 * x + V1 * y + V2) * iw) & v_mask;
    // 8x8 tiles (WoodTexture::tiled_index).
    index[k] = ((((v >> 3) << tile_shift) | (u >> 3)) << 6) | ((v & 7) << 3) | (u & 7);
  }
  const std::uint8_t* __restrict texture = face.texture;
  const std::uint8_t* __restrict tint = face.tint;
  if (kChannels == 1) {
    for (int k = 0; k < n; ++k) out[k] = tint[4 * texture[index[k]]];
  } else {
    // Four bytes per pixel, each overlapping the next pixel's first byte; the last pixel of
    // the run writes its three only.
    for (int k = 0; k + 1 < n; ++k) std::memcpy(out + 3 * k, tint + 4 * texture[index[k]], 4);
    std::memcpy(out + 3 * (n - 1), tint + 4 * texture[index[n - 1]], 3);
  }
}

// A label face: the block's colour, the paper and the ring everywhere (analytic coverage),
// then the glyph (bilinear ink from the mip level) over the stretch of pixels that can reach it.
template <int kChannels>
COGBAXTER_INLINE void shade_label(const ShadedFace& face, const float* __restrict rx,
                                  const float* __restrict ry, int n, const ShadeJob& job,
                                  std::uint8_t* __restrict out) {
  constexpr float kPaperHalf = static_cast<float>(label::kPaper / 2);
  constexpr float kOuterHalf = static_cast<float>(label::kRingOuter / 2);
  constexpr float kInnerHalf = static_cast<float>(label::kRingInner / 2);
  constexpr float kGlyphHalf = static_cast<float>(label::kGlyphBox / 2);
  constexpr float kInvGlyph = static_cast<float>(1.0 / label::kGlyphBox);
  float* __restrict u = job.row_u;
  float* __restrict v = job.row_v;
  float* __restrict paper = job.row_paper;
  float* __restrict ink = job.row_ink;
  const float U0 = face.forms.U[0], U1 = face.forms.U[1], U2 = face.forms.U[2];
  const float V0 = face.forms.V[0], V1 = face.forms.V[1], V2 = face.forms.V[2];
  const float W0 = face.forms.W[0], W1 = face.forms.W[1], W2 = face.forms.W[2];
  const float inv_aa = 1.0f / face.aa;
  for (int k = 0; k < n; ++k) {
    const float x = rx[k], y = ry[k];
    const float iw = 1.0f / (W0 * x + W1 * y + W2);
    const float uk = (U0 * x + U1 * y + U2) * iw;
    const float vk = (V0 * x + V1 * y + V2) * iw;
    u[k] = uk;
    v[k] = vk;
    const float d = std::max(std::abs(uk), std::abs(vk));
    const float p = (kPaperHalf - d) * inv_aa + 0.5f;
    const float a = (d - kInnerHalf) * inv_aa + 0.5f;
    const float b = (kOuterHalf - d) * inv_aa + 0.5f;
    paper[k] = std::min(std::max(p, 0.0f), 1.0f);
    ink[k] = std::min(std::max(a, 0.0f), 1.0f) * std::min(std::max(b, 0.0f), 1.0f);
  }
  // The pixels that can see glyph ink lie between the first and the last within reach.
  const float reach = kGlyphHalf + face.aa;
  int first = n, last = -1;
  for (int k = 0; k < n; ++k) {
    const bool near = std::max(std::abs(u[k]), std::abs(v[k])) < reach;
    first = near ? std::min(first, k) : first;
    last = near ? std::max(last, k) : last;
  }
  const int edge = 1 << face.texture_log2;
  const int stride = edge + 2;  // the glyph level's zero frame
  const float texels = static_cast<float>(edge);
  for (int k = first; k <= last; ++k) {
    if (std::abs(u[k]) >= reach || std::abs(v[k]) >= reach) continue;
    // Bilinear ink coverage; texel centres at (i + 0.5) / edge, row 0 at the glyph's top.
    // The clamp keeps lookups on the level's zero frame.
    const float tx = std::clamp((u[k] * kInvGlyph + 0.5f) * texels - 0.5f, -1.0f, texels - 0.001f);
    const float ty = std::clamp((0.5f - v[k] * kInvGlyph) * texels - 0.5f, -1.0f, texels - 0.001f);
    const int x0 = static_cast<int>(std::floor(tx)), y0 = static_cast<int>(std::floor(ty));
    const float ax = tx - x0, ay = ty - y0;
    const std::uint8_t* t0 = face.texture + y0 * stride + x0;
    const std::uint8_t* t1 = t0 + stride;
    const float top = t0[0] + (t0[1] - t0[0]) * ax;
    const float bottom = t1[0] + (t1[1] - t1[0]) * ax;
    ink[k] = std::max(ink[k], (top + (bottom - top) * ay) * (1.0f / 255.0f));
  }
  for (int c = 0; c < kChannels; ++c) {
    const float base = face.base[c], paper_colour = face.paper[c], ink_colour = face.ink[c];
    for (int k = 0; k < n; ++k) {
      const float surface = base + (paper_colour - base) * paper[k];
      const float value = surface + (ink_colour - surface) * ink[k] + 0.5f;
      out[k * kChannels + c] = static_cast<std::uint8_t>(std::min(std::max(value, 0.0f), 255.0f));
    }
  }
}

template <int kChannels>
COGBAXTER_INLINE void shade_span(const ShadeJob& job, FaceId id, const float* rx,
                                 const float* ry, int n, std::uint8_t* out) {
  if (id == kNoFace) {
    fill<kChannels>(out, n, job.background);
    return;
  }
  const ShadedFace& face = job.faces[id];
  switch (face.shading) {
    case Shading::kFlat:
      fill<kChannels>(out, n, face.flat);
      break;
    case Shading::kWood:
      shade_wood<kChannels>(face, rx, ry, n, job.row_index, out);
      break;
    case Shading::kLabel:
      shade_label<kChannels>(face, rx, ry, n, job, out);
      break;
  }
}

template <int kChannels>
COGBAXTER_INLINE void shade_rows(const ShadeJob& job) {
  const int width = job.width;
  for (int y = 0; y < job.height; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * width;
    std::uint8_t* line = job.out + row * kChannels;
    const float* rx;
    const float* ry;
    if (job.runs != nullptr) {
      rx = job.ray_x + row;
      ry = job.ray_y + row;
    } else {
      std::fill(job.row_y, job.row_y + width, job.ray_y[y]);
      rx = job.ray_x;
      ry = job.row_y;
    }
    const FaceId* ids;
    if (job.runs != nullptr) {
      for (std::int32_t r = job.row_start[y]; r < job.row_start[y + 1]; ++r) {
        const GatherRun& run = job.runs[r];
        copy_ids(job.ids + run.source, run.length, job.row_ids + run.x);
      }
      ids = job.row_ids;
    } else {
      ids = job.ids + row;
    }
    // One span per run of equal ids: the runs end where an id differs from the next. (The
    // span is not a lambda: that would be a function of its own, built for the baseline.)
    int x0 = 0;
    for (int base = 0; base + 1 < width; base += 8) {
      unsigned changes = changes8(ids + base);
      if (base + 9 > width) changes &= (1u << (width - 1 - base)) - 1;  // ids past the row
      while (changes != 0) {
        const int x = base + __builtin_ctz(changes) + 1;
        shade_span<kChannels>(job, ids[x0], rx + x0, ry + x0, x - x0, line + x0 * kChannels);
        x0 = x;
        changes &= changes - 1;
      }
    }
    shade_span<kChannels>(job, ids[x0], rx + x0, ry + x0, width - x0, line + x0 * kChannels);
    if (job.noise != nullptr) job.noise->add(line);
  }
}

}  // namespace

COGBAXTER_KERNEL
void shade_frame(const ShadeJob& job) {
  if (job.channels == 3) {
    shade_rows<3>(job);
  } else {
    shade_rows<1>(job);
  }
}

}  // namespace cogbaxter::vision::kernels
