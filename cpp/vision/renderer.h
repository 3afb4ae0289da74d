#pragma once
// A software rasteriser for box scenes: the simulated camera frames the detector sees, and
// third-person views of the workspace (any CameraModel, any pose).
//
// How a frame is made (all buffers are allocated at construction; a frame allocates nothing
// unless the scene has more boxes than any before):
//  1. Visibility. Every box face turned towards the camera is clipped at the near plane and
//     scan-converted into an ideal pinhole raster (depth buffer of inverse depth, face-id
//     buffer). Spans are computed from canonically ordered shared box corners, so neighbouring
//     faces of a box tile the image without cracks or double coverage.
//  2. Shading, once per output pixel. With lens distortion, each output pixel looks up the face
//     id at its undistorted position (a precomputed gather), and every pixel evaluates its own
//     exact ray, so textures and label edges are placed through the real lens model. Faces are
//     flat-shaded (Lambert + ambient) with a per-frame brightness gain. Labels (the ring and
//     glyph of label.h) are anti-aliased: the ring analytically, the glyph by a bilinear
//     lookup in the mip level matching the face's pixel footprint. Tables get wood grain.
//  3. Sensor. Optional Gaussian blur (the optics), then seeded Gaussian noise per pixel and
//     channel, rounding and saturation to 8 bits.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

#include "vision/box_scene.h"
#include "vision/camera.h"
#include "vision/raster_kernels.h"
#include "vision/sensor_noise.h"
#include "vision/shading.h"

namespace cogbaxter::vision {

/// Lighting and sensor settings of one frame.
struct RenderOptions {
  /// Exposure gain: 1 is nominal, 0.4 a dim room, 1.2 bright (saturates the labels' paper).
  double brightness = 1.0;
  /// Fraction of the light a face gets when turned away from the lamp.
  double ambient = 0.35;
  /// The direction the light travels, world frame (normalised on use); default from above.
  Eigen::Vector3d light_direction_World{0.25, 0.15, -1.0};
  /// Sensor noise, standard deviation in grey levels (0..64).
  double noise_sigma = 0.0;
  /// Optical blur, Gaussian standard deviation in pixels (0 = none, up to 10).
  double blur_sigma = 0.0;
  /// Seed of the noise stream: the same seed gives the same frame.
  std::uint64_t seed = 0;
  /// RGB of pixels that see no box (the floor, far away).
  std::array<std::uint8_t, 3> background{58, 60, 64};
};

/// @throws std::invalid_argument naming the first out-of-range field.
void validate_options(const RenderOptions& options);

/// Renders box scenes for one camera. Not thread-safe: one renderer per thread.
class Renderer {
 public:
  /// Face ids are 16-bit in the buffers (one value marks "nothing").
  static constexpr std::size_t kMaxBoxes = (kernels::kNoFace - 1) / kFacesPerBox;

  /// A renderer producing `color` (RGB, 3 channels) or grey (1 channel) frames for `camera`.
  explicit Renderer(const CameraModel& camera, bool color = false);

  const CameraModel& camera() const { return camera_; }
  bool color() const { return channels_ == 3; }
  int channels() const { return channels_; }

  /// Renders `scene` seen from X_WorldCamera (the camera's optical frame in the world) into
  /// `out`: height x width x channels bytes, row-major (RGB interleaved when in colour).
  /// Glyphs are printed on blocks only; other kinds ignore their glyphs.
  /// @throws std::invalid_argument if X_WorldCamera is not rigid, the scene or options are
  ///         invalid, a block glyph is not drawable (printable ASCII, '!' to '~'), or the scene
  ///         has more than kMaxBoxes boxes.
  void render(const Eigen::Matrix4d& X_WorldCamera, const BoxSceneView& scene,
              const RenderOptions& options, std::uint8_t* out);

  /// For each output pixel of the last frame, the face it sees as box * 6 + face (face in
  /// the order of BoxFace), or -1 for background. `out` holds width x height values. Before any
  /// render every pixel is -1.
  void face_ids(std::int32_t* out) const;

 private:
  void setup_faces(const Eigen::Matrix4d& X_WorldCamera, const BoxSceneView& scene,
                   const RenderOptions& options);
  void rasterize(const Eigen::Vector2d* vertices, int count, double A, double B, double C,
                 kernels::FaceId id);

  CameraModel camera_;
  int channels_;
  int width_;
  int height_;
  // The ideal pinhole raster the visibility pass draws into; with no distortion it is the
  // output raster itself.
  bool distorted_;
  int ideal_width_;
  int ideal_height_;
  double ideal_cx_;
  double ideal_cy_;
  std::vector<float> depth_;          // inverse depth, 0 = nothing
  std::vector<kernels::FaceId> ids_;  // face id, kNoFace = nothing
  std::vector<std::int32_t> gather_;  // output pixel -> ideal pixel (distorted only)
  // The gather as runs of output pixels that read consecutive ideal pixels (the lens bends
  // rows only slowly), for the shading pass.
  std::vector<kernels::GatherRun> gather_runs_;
  std::vector<std::int32_t> gather_row_start_;  // each output row's first run, plus an end
  std::vector<float> ray_x_;  // undistorted x per output pixel (distorted) or column
  std::vector<float> ray_y_;  // undistorted y per output pixel (distorted) or row
  // Per-frame scratch.
  std::vector<kernels::ShadedFace> faces_;  // indexed by face id
  std::vector<std::uint8_t> tints_;         // the wood faces' tint tables, 1 KiB each
  std::vector<kernels::FaceId> row_ids_;
  std::vector<float> row_y_;
  std::vector<float> row_u_, row_v_, row_paper_, row_ink_;
  std::vector<std::int32_t> row_index_;
  bool rendered_ = false;
};

}  // namespace cogbaxter::vision
