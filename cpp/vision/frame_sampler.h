#pragma once
// Bilinear samples of the grey frame the detector reads, at sub-pixel positions.

#include <opencv2/core.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace cogbaxter::vision {

/// Bilinear interpolation at a point known to have its 2x2 neighbourhood inside the image.
inline float bilinear_inside(const std::uint8_t* data, std::size_t step, float x, float y) {
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float ax = x - x0, ay = y - y0;
  const std::uint8_t* p = data + y0 * step + x0;
  const float top = p[0] + (p[1] - p[0]) * ax;
  const float bottom = p[step] + (p[step + 1] - p[step]) * ax;
  return top + (bottom - top) * ay;
}

/// Bilinear interpolation anywhere, clamped at the border (NaN positions read the top-left).
inline float bilinear_clamped(const cv::Mat& image, float xf, float yf) {
  // std::clamp passes NaN through; max(0, NaN) in this order gives 0, keeping reads inside.
  const float x = std::min(std::max(0.0f, xf), image.cols - 1.001f);
  const float y = std::min(std::max(0.0f, yf), image.rows - 1.001f);
  return bilinear_inside(image.ptr<std::uint8_t>(), image.step[0], x, y);
}

/// Samples of one frame for one candidate: unclamped when the candidate's whole label lies
/// well inside the frame (the common case, and the cheaper one), clamped otherwise.
struct FrameSampler {
  const cv::Mat* grey = nullptr;
  bool inside = false;

  float operator()(float x, float y) const {
    return inside ? bilinear_inside(grey->ptr<std::uint8_t>(), grey->step[0], x, y)
                  : bilinear_clamped(*grey, x, y);
  }
};

}  // namespace cogbaxter::vision
