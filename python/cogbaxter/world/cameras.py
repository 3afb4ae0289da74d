"""Baxter's hand cameras: frames rendered from the true camera pose, delivered after a latency.

A :class:`HandCamera` exposes a frame every ``1 / rate`` simulated seconds: the vision
renderer draws the physics scene's box snapshot (read in place, no copy) from the camera's
true pose, with sensor noise (a fresh seed every frame), the room's brightness and optional
blur. The frame is delivered ``latency`` seconds later (plus a seeded jitter, never
overtaking an earlier frame); the sensing side sees the newest delivered frame.

Each frame gets its own new image array, which is handed out read-only: a frame an upper
node keeps in its belief never changes under it.
"""

from __future__ import annotations

import collections
import threading
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from cogbaxter import spatial
from cogbaxter.vision import BoxScene, CameraModel, Lighting, Renderer
from cogbaxter.world.records import CameraFrame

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
    """Ground truth of one exposure: what the renderer was given (for tests and video)."""

    sequence: int
    time: float
    X_BaseCamera: NDArray[np.float64]
    boxes: BoxScene
    snapshot: spatial.BoxScene
    brightness: float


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
        self._lighting: dict[float, Lighting] = {}
        self._pending: collections.deque[tuple[float, CameraFrame]] = collections.deque()
        self._last_delivery = -np.inf
        self.sequence = 0
        self.frame: CameraFrame | None = None
        self.last_capture: Capture | None = None

    def _lighting_for(self, brightness: float) -> Lighting:
        lighting = self._lighting.get(brightness)
        if lighting is None:
            lighting = Lighting(
                brightness=brightness,
                noise_sigma=self.settings.noise,
                blur_sigma=self.settings.blur,
            )
            self._lighting[brightness] = lighting
        return lighting

    def capture(
        self,
        time: float,
        X_BaseCamera: NDArray[np.float64],
        boxes: BoxScene,
        snapshot: spatial.BoxScene,
        dimming: float,
    ) -> None:
        """Exposes a frame at ``time`` of ``boxes`` (the arrays of ``snapshot``, not copied)
        from ``X_BaseCamera``; ``dimming`` multiplies the nominal brightness."""
        brightness = self.settings.brightness * dimming
        # Looked up per call: the world may be stepped from another thread than built it.
        renderer = shared_renderer(self.settings.mode, self.settings.color)
        image = np.empty(renderer.shape, np.uint8)
        # Seeds differ per camera and per frame, so no two frames share their noise.
        seed = (self._seed << 32) | (self.sequence & 0xFFFFFFFF)
        renderer.render(X_BaseCamera, boxes, self._lighting_for(brightness), seed, image)
        image.setflags(write=False)
        frame = CameraFrame(self.arm, self.sequence, time, image, self.model)
        delay = self.settings.latency
        if self.settings.latency_jitter > 0:
            delay += float(self._jitter.uniform(0.0, self.settings.latency_jitter))
        # A frame never overtakes the one before it.
        delivery = max(time + delay, self._last_delivery)
        self._last_delivery = delivery
        self._pending.append((delivery, frame))
        self.last_capture = Capture(self.sequence, time, X_BaseCamera, boxes, snapshot, brightness)
        self.sequence += 1

    def deliver(self, now: float) -> None:
        """Makes every frame due by ``now`` delivered; the newest becomes :attr:`frame`."""
        while self._pending and self._pending[0][0] <= now + 1e-9:
            self.frame = self._pending.popleft()[1]


__all__ = ["MODES", "CameraSettings", "Capture", "HandCamera"]
