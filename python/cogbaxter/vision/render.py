"""Rendering simulated camera frames of a box scene.

The renderer is a software rasteriser in the compiled core (see ``cpp/vision/renderer.h``):
depth-buffered, perspective-correct, with printed labels on block faces, wood-grain tables,
flat-shaded robot parts and hands, Lambert lighting with a brightness gain, optional optical
blur and seeded Gaussian sensor noise. It draws from any camera pose, so the same class makes
hand-camera frames and third-person views.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cogbaxter._core import vision as _vision
from cogbaxter.vision.camera import CameraModel
from cogbaxter.vision.scene import BoxScene

# The compiled defaults: Lighting's fields read them, so they cannot drift from C++.
_DEFAULTS = _vision.RenderOptions()


@dataclass(frozen=True)
class Lighting:
    """Lighting and sensor settings of a frame.

    Attributes:
        brightness: exposure gain; 1 nominal, 0.4 a dim room, 1.2 bright (paper saturates).
        ambient: fraction of the light reaching faces turned away from the lamp, 0..1.
        light_direction: direction the light travels, world frame (from above by default).
        noise_sigma: Gaussian sensor noise, grey levels (0..64).
        blur_sigma: Gaussian optical blur, pixels (0 = none, up to 10).
        seed: seed of the noise; the same seed and scene give the same frame.
        background: RGB seen where no box is (the distant floor).
    """

    brightness: float = _DEFAULTS.brightness
    ambient: float = _DEFAULTS.ambient
    light_direction: tuple[float, float, float] = tuple(_DEFAULTS.light_direction_World)
    noise_sigma: float = _DEFAULTS.noise_sigma
    blur_sigma: float = _DEFAULTS.blur_sigma
    seed: int = _DEFAULTS.seed
    background: tuple[int, int, int] = tuple(_DEFAULTS.background)

    def options(self) -> _vision.RenderOptions:
        """These settings as the compiled core's options, checked.

        Raises:
            ValueError: naming the first setting out of range.
        """
        o = _vision.RenderOptions()
        o.brightness = float(self.brightness)
        o.ambient = float(self.ambient)
        o.light_direction_World = np.asarray(self.light_direction, dtype=np.float64)
        o.noise_sigma = float(self.noise_sigma)
        o.blur_sigma = float(self.blur_sigma)
        if not 0 <= int(self.seed) < 2**64:
            raise ValueError(f"Lighting: seed must be in [0, 2**64), got {self.seed}")
        o.seed = int(self.seed)
        o.background = tuple(int(c) for c in self.background)
        o.validate()
        return o


class Renderer:
    """Renders box scenes for one camera, into new or caller-supplied arrays.

    Calls on one renderer are serialised (a lock in the compiled core: the instance owns its
    depth buffer), so sharing one between threads is safe but not parallel; give each thread
    its own renderer to draw in parallel.

    Args:
        camera: the camera whose frames are drawn (size, intrinsics, distortion).
        color: RGB frames (h, w, 3) if true, else grey (h, w).
    """

    def __init__(self, camera: CameraModel, color: bool = False) -> None:
        self._core = _vision.Renderer(camera, color)
        self._lighting: Lighting | None = None
        self._options = _vision.RenderOptions()

    @property
    def camera(self) -> CameraModel:
        """The camera this renderer draws for."""
        return self._core.camera

    @property
    def color(self) -> bool:
        """Whether frames are RGB."""
        return bool(self._core.color)

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the frames: (h, w) or (h, w, 3)."""
        camera = self._core.camera
        return (camera.height, camera.width, 3) if self.color else (camera.height, camera.width)

    def render(
        self,
        X_WorldCamera: ArrayLike,
        scene: BoxScene,
        lighting: Lighting | None = None,
        seed: int | None = None,
        out: NDArray[np.uint8] | None = None,
    ) -> NDArray[np.uint8]:
        """Draws ``scene`` seen from the camera pose ``X_WorldCamera``.

        Args:
            X_WorldCamera: 4x4 pose of the camera's optical frame in the world.
            scene: the boxes: checked, then copied for the frame (about 200 bytes a box), so
                another thread changing the arrays meanwhile cannot affect it.
            lighting: lighting and sensor settings (defaults: nominal light, no noise).
            seed: overrides ``lighting.seed`` (e.g. a frame counter), without a new Lighting.
            out: a C-contiguous uint8 array of :attr:`shape` to draw into (reused buffers).

        Returns:
            ``out``, or a new array of :attr:`shape`.

        Raises:
            TypeError: an array has the wrong dtype.
            ValueError: a shape, pose, scene row, glyph or lighting setting is invalid.
        """
        lighting = lighting if lighting is not None else _NOMINAL
        if lighting is not self._lighting:
            self._options = lighting.options()
            self._lighting = lighting
        if seed is not None:
            if not 0 <= int(seed) < 2**64:
                raise ValueError(f"render: seed must be in [0, 2**64), got {seed}")
            self._options.seed = int(seed)
        else:
            self._options.seed = int(lighting.seed)
        return self._core.render(
            X_WorldCamera,
            scene.pose,
            scene.size,
            scene.color,
            scene.glyphs,
            scene.kind,
            self._options,
            out,
        )

    def face_ids(self) -> NDArray[np.int32]:
        """Per pixel of the last frame, the face seen as ``box * 6 + face``, or -1 (nothing).

        This is ground truth for tests and benchmarks (visibility, occlusion), not something a
        robot could observe.
        """
        return self._core.face_ids()


_NOMINAL = Lighting()
