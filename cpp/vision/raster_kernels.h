#pragma once
// The renderer's per-pixel loops outside the shading pass (shading.h): the depth test and the
// sensor noise, written so the compiler vectorises them (no branches, no aliasing, contiguous
// data) and built twice: for the baseline x86-64 instruction set and for AVX2, chosen at load
// time by the CPU (GCC target_clones). Pure functions of their arguments.

#include <cstdint>

// Marks a kernel compiled for the x86-64 baseline and for AVX2 (with FMA); the dynamic loader
// picks one for the running CPU. Elsewhere a single plain version is built.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define COGBAXTER_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define COGBAXTER_KERNEL
#endif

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

/// data[k] += noise[k] * scale / 256, rounded and saturated. With noise[k] = 16 z (z a
/// standard-normal sample) and scale = 16 sigma, that adds z sigma grey levels.
void add_noise(std::uint8_t* data, const std::int8_t* noise, int n, std::int32_t scale);

}  // namespace cogbaxter::vision::kernels
