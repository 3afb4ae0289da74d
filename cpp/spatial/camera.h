#pragma once
// The pinhole model the scene needs to answer "is this point in the camera's view": the
// project's one intrinsics type (common/pinhole.h). Lens distortion is ignored here: it moves
// points by a few pixels near the border, below what a visibility question cares about.

#include "common/pinhole.h"

namespace cogbaxter::spatial {

using CameraIntrinsics = cogbaxter::PinholeIntrinsics;

}  // namespace cogbaxter::spatial
