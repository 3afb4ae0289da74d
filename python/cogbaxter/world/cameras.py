"""Baxter's hand cameras: frames rendered from the true camera pose, delivered after a latency.

A :class:`HandCamera` exposes a frame every ``1 / rate`` simulated seconds: the vision
renderer draws the physics scene's box snapshot (read in place, no copy) from the camera's
true pose, with sensor noise (a fresh seed every frame), the room's brightness and optional
blur. The frame is delivered ``latency`` seconds later (plus a seeded jitter, never
overtaking an earlier frame); the sensing side sees the newest delivered frame.

Frames are handed out as read-only views of image buffers the camera recycles: a buffer is
drawn into again only once no frame refers to it any more, so a frame an upper node keeps in
its belief never changes under it, and a world whose frames are dropped after use allocates
no image memory per frame (fresh 256 KB arrays cost more to fault in than a third of a
render).
"""

from __future__ import annotations

import collections
import sys
import threading
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from cogbaxter import spatial
from cogbaxter.baxter.records import CameraFrame
from cogbaxter.vision import BoxScene, CameraModel, Lighting, Renderer

MODES: tuple[tuple[int, int], ...] = ((320, 200), (640, 400), (1280, 800))
"""The camera modes a scenario may choose (windows of Baxter's 1280x800 sensor)."""


@dataclass(frozen=True)
class CameraSettings:
    """How both hand cameras are set up.

    Attributes:
        mode: (width, height), one of :data:`MODES`.
        rate: frames per second.
        latency: seconds from exposure to delivery.
        latency_jitter: extra delay drawn uniformly in [0, jitter] per frame (s).
        noise: Gaussian sensor noise, grey levels (Baxter's simulator: 0.007 of full scale).
        brightness: the room's nominal exposure gain (1 nominal; the human may dim it).
        blur: Gaussian optical blur, pixels (0 for none).
        color: RGB frames if true, grey otherwise.
    """

    mode: tuple[int, int] = (640, 400)
    rate: float = 20.0
    latency: float = 0.0
    latency_jitter: float = 0.0
    noise: float = 1.8
    brightness: float = 1.0
    blur: float = 0.0
    color: bool = False


_renderers = threading.local()
_lightings: dict[tuple[float, float, float], Lighting] = {}


def shared_renderer(mode: tuple[int, int], color: bool) -> Renderer:
    """This thread's renderer for a camera mode: building one precomputes the lens' pixel
    maps (a sizeable fraction of a second), so every camera of a thread shares it. Renderers
    are not thread-safe; each thread gets its own."""
    cache: dict[tuple[int, int, bool], Renderer] = _renderers.__dict__.setdefault("cache", {})
    key = (mode[0], mode[1], color)
    renderer = cache.get(key)
    if renderer is None:
        renderer = Renderer(CameraModel.baxter_hand(*mode), color=color)
        cache[key] = renderer
    return renderer


@dataclass(frozen=True)
class Capture:
    """Ground truth of one exposure: what the renderer was given (for tests and video).

    Attributes:
        sequence: the frame's number.
        time: when it was exposed.
        X_BaseCamera: the camera's true pose then.
        boxes: the box scene drawn (rows ``first_row`` on of ``snapshot``, not copied).
        snapshot: the physics scene's snapshot at that time (every body).
        first_row: the snapshot row of ``boxes``' first row.
        brightness: the exposure gain used.
    """

    sequence: int
    time: float
    X_BaseCamera: NDArray[np.float64]
    boxes: BoxScene
    snapshot: spatial.BoxScene
    first_row: int
    brightness: float

    @property
    def ids(self) -> list[str]:
        """The body id of each row of ``boxes``."""
        return self.snapshot.ids[self.first_row :]


class HandCamera:
    """One arm's hand camera.

    Args:
        arm: whose camera.
        settings: mode, rate, latency, noise, brightness, blur, colour.
        seed: seeds the sensor noise and the latency jitter.
    """

    def __init__(self, arm: str, settings: CameraSettings, seed: int) -> None:
        self.arm = arm
        self.settings = settings
        self.model: CameraModel = shared_renderer(settings.mode, settings.color).camera
        self._seed = seed & 0xFFFFFFFF
        self._jitter = np.random.default_rng([seed, 1])
        self._pending: collections.deque[tuple[float, CameraFrame]] = collections.deque()
        self._last_delivery = -np.inf
        self.sequence = 0
        self.frame: CameraFrame | None = None
        self.last_capture: Capture | None = None
        self._buffers: list[NDArray[np.uint8]] = []

    def _free_buffer(self, shape: tuple[int, ...]) -> NDArray[np.uint8]:
        """An image buffer no frame refers to (a frame's image is a view, which holds a
        reference to its buffer), or a new one."""
        for buffer in self._buffers:
            # References: the list, the loop variable and getrefcount's argument.
            if sys.getrefcount(buffer) <= 3:
                return buffer
        buffer = np.empty(shape, np.uint8)
        self._buffers.append(buffer)
        return buffer

    def _lighting_for(self, brightness: float) -> Lighting:
        # One Lighting object per setting, shared by the cameras: the renderer they share
        # converts its settings only when handed a different object.
        key = (brightness, self.settings.noise, self.settings.blur)
        lighting = _lightings.get(key)
        if lighting is None:
            lighting = Lighting(brightness=brightness, noise_sigma=key[1], blur_sigma=key[2])
            _lightings[key] = lighting
        return lighting

    def capture(
        self,
        time: float,
        X_BaseCamera: NDArray[np.float64],
        boxes: BoxScene,
        snapshot: spatial.BoxScene,
        *,
        first_row: int,
        dimming: float,
    ) -> None:
        """Exposes a frame at ``time`` of ``boxes`` (rows ``first_row`` on of ``snapshot``'s
        arrays, not copied) from ``X_BaseCamera``; ``dimming`` multiplies the nominal
        brightness."""
        brightness = self.settings.brightness * dimming
        # Looked up per call: the world may be stepped from another thread than built it.
        renderer = shared_renderer(self.settings.mode, self.settings.color)
        buffer = self._free_buffer(renderer.shape)
        # Seeds differ per camera and per frame, so no two frames share their noise.
        seed = (self._seed << 32) | (self.sequence & 0xFFFFFFFF)
        renderer.render(X_BaseCamera, boxes, self._lighting_for(brightness), seed, buffer)
        image = buffer.view()
        image.setflags(write=False)
        frame = CameraFrame(self.arm, self.sequence, time, image, self.model)
        delay = self.settings.latency
        if self.settings.latency_jitter > 0:
            delay += float(self._jitter.uniform(0.0, self.settings.latency_jitter))
        # A frame never overtakes the one before it.
        delivery = max(time + delay, self._last_delivery)
        self._last_delivery = delivery
        self._pending.append((delivery, frame))
        self.last_capture = Capture(
            self.sequence, time, X_BaseCamera, boxes, snapshot, first_row, brightness
        )
        self.sequence += 1

    def deliver(self, now: float) -> None:
        """Makes every frame due by ``now`` delivered; the newest becomes :attr:`frame`."""
        while self._pending and self._pending[0][0] <= now + 1e-9:
            self.frame = self._pending.popleft()[1]


__all__ = ["MODES", "CameraSettings", "Capture", "HandCamera"]
