#pragma once
// The renderer's per-pixel loops, written so the compiler vectorises them (no branches, no
// aliasing, contiguous data) and built twice: for the baseline x86-64 instruction set and for
// AVX2, chosen at load time by the CPU (GCC target_clones). Pure functions of their arguments.

#include <cstdint>

namespace cogbaxter::vision::kernels {

/// The rational form of a face's texture coordinates for undistorted rays d = (x, y, 1):
/// u = (d . U) / (d . W), v = (d . V) / (d . W).
struct FaceForms {
  float U[3], V[3], W[3];
};

/// Face ids in the renderer's buffers; kNoFace where nothing was drawn.
using FaceId = std::uint16_t;
constexpr FaceId kNoFace = 0xFFFF;

/// Depth test of one span: for x in [begin, end), iz = a x + base; where iz > depth[x], write
/// iz and id.
void depth_span(float* depth, FaceId* ids, int begin, int end, float a, float base, FaceId id);

/// u and v of n pixels with rays (rx[k], ry[k]).
void face_uv(const FaceForms& forms, const float* rx, const float* ry, int n, float* u, float* v);

/// Indices into an 8x8-tiled texture (WoodTexture::tiled_index) of the texels of n pixels,
/// wrapped to the texture's 2^width_log2 x 2^height_log2 texels. The forms carry a positive
/// offset, so truncation towards zero is a floor.
void texel_indices(const FaceForms& forms, const float* rx, const float* ry, int n,
                   int width_log2, int height_log2, std::int32_t* index);

/// The printed label at label coordinates (u[k], v[k]) (label.h): coverage of the paper
/// (against the block's colour around it) and of the ring's ink, each anti-aliased over
/// aa = 1 / inv_aa label units.
void label_coverage(const float* u, const float* v, int n, float inv_aa, float* paper, float* ink);

/// out[k * stride] = surface + (ink_colour - surface) * ink[k], rounded and saturated, where
/// surface = base + (paper_colour - base) * paper[k].
void blend_label(const float* paper, const float* ink, int n, float base, float paper_colour,
                 float ink_colour, std::uint8_t* out, int stride);

/// For each of n pixels and each channel c < channels: out[k * channels + c] =
/// (texture[index[k]] * gain[c] + 128) >> 8, saturated (gain in 1/256 per texture level).
void shade_texels(const std::uint8_t* texture, const std::int32_t* index, int n, const int* gain,
                  int channels, std::uint8_t* out);

/// The length of the run of equal values starting at ids[0] (at least 1, at most n).
int run_length(const FaceId* ids, int n);

/// data[k] += noise[k] * scale / 256, rounded and saturated. With noise[k] = 16 z (z a
/// standard-normal sample) and scale = 16 sigma, that adds z sigma grey levels.
void add_noise(std::uint8_t* data, const std::int8_t* noise, int n, std::int32_t scale);

}  // namespace cogbaxter::vision::kernels
