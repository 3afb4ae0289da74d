"""Finding lettered blocks in camera frames.

The detector (``cpp/vision/detector.h``) looks for the printed label of every block face: a
dark square ring on light paper around a glyph. It identifies the glyph against an alphabet
whatever its rotation, measures the ring to sub-pixel accuracy and turns it into the block's
pose in the camera frame, using the known block size.

Yaw: a cube looks the same after a quarter turn about a face normal, so a detection's yaw is
defined modulo 90 degrees: the angle about the camera's optical axis from the camera's x axis
to the seen face's edge that is most parallel to the image plane, wrapped to [-45, 45)
degrees. For a camera looking down on a block resting on a table, this is the block's yaw
relative to the camera. The full orientation of the face is in ``X_CameraFace``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from cogbaxter._core import vision as _vision
from cogbaxter.vision.camera import CameraModel


class Detection(NamedTuple):
    """One block seen by the detector (an immutable record; cheap to build per frame).

    Attributes:
        letter: the identified glyph, or None when the symbol is not in the alphabet.
        best_letter: the alphabet glyph closest to the symbol (also when unknown).
        score: similarity to ``best_letter``, -1..1 (normalised cross-correlation).
        corners: (4, 2) pixel corners of the label's ring as seen (distorted image): the
            upright glyph's top-left, top-right, bottom-right, bottom-left, clockwise.
        X_CameraFace: (4, 4) pose of the face: origin at its centre, x along the glyph's
            reading direction, y along its up direction, z out of the face.
        p_CameraBlock: (3,) the block's centre in the camera frame, metres.
        yaw: block yaw about the optical axis modulo 90 degrees, radians in [-pi/4, pi/4).
        view_angle: angle between the face normal and the line of sight, radians.
        edge_rms: RMS distance of the ring's edge points from straight lines, pixels.
        reprojection_rms: RMS reprojection error of the ring's corners under the pose, pixels.
        alternative_rms: the same under the other branch of the planar ambiguity (the face
            tilted the other way about the line of sight); near reprojection_rms, the tilt,
            and so the block centre, is uncertain.
        p_CameraBlock_alternative: (3,) the block centre under that other branch.
    """

    letter: str | None
    best_letter: str
    score: float
    corners: NDArray[np.float64]
    X_CameraFace: NDArray[np.float64]
    p_CameraBlock: NDArray[np.float64]
    yaw: float
    view_angle: float
    edge_rms: float
    reprojection_rms: float
    alternative_rms: float
    p_CameraBlock_alternative: NDArray[np.float64]

    @property
    def unknown(self) -> bool:
        """True when the symbol is not in the detector's alphabet."""
        return self.letter is None


class Detector:
    """Detects lettered blocks in frames of one camera.

    Not thread-safe (the instance keeps its working buffers between frames).

    Args:
        camera: the camera that took the frames (size, intrinsics, distortion).
        alphabet: the glyphs to identify; others come back unknown (a symbol is unknown when
            it scores below ``min_score`` or when a capital letter or digit outside the
            alphabet matches it better). Glyphs that look alike under a quarter turn (e.g.
            "6" and "9") cannot both be in it.
        block_size: edge of the cubic blocks, metres.
        max_distance: farthest block distance to support, metres (sizes the search).
        min_score: similarity below which a symbol is unknown.
        max_view_angle: faces seen more obliquely than this (radians) are not reported.
        min_contrast: smallest ink-to-paper difference considered, grey levels.
        decimation: decimation of the candidate search (1, 2, 4), 0 for automatic.

    Raises:
        ValueError: for an invalid alphabet or setting (the message says which).
    """

    def __init__(
        self,
        camera: CameraModel,
        alphabet: str = "ABCLTO",
        *,
        block_size: float = 0.05,
        max_distance: float = 0.8,
        min_score: float = 0.75,
        max_view_angle: float = math.radians(60.0),
        min_contrast: float = 16.0,
        decimation: int = 0,
    ) -> None:
        config = _vision.DetectorConfig()
        config.alphabet = alphabet
        config.block_size = block_size
        config.max_distance = max_distance
        config.min_score = min_score
        config.max_view_angle = max_view_angle
        config.min_contrast = min_contrast
        config.decimation = decimation
        self._core = _vision.Detector(camera, config)
        self.alphabet = alphabet
        self.block_size = block_size

    @property
    def camera(self) -> CameraModel:
        """The camera whose frames this detector reads."""
        return self._core.camera

    @property
    def decimation(self) -> int:
        """The decimation of the candidate search in use."""
        return int(self._core.decimation)

    def statistics(self) -> tuple[dict[str, int], list[tuple[str, float, float]]]:
        """What happened to the last frame's candidates.

        Returns:
            Counts (``contrast_tiles``, ``candidates``, then rejections by reason:
            ``contrast``, ``edges``, ``straightness``, ``occluded``, ``oblique``, ``merged``,
            ``ambiguous``, ``glyph``: inside the ring of a label found in the frame)
            and each rejected candidate as ``(reason, x, y)``, its centre in pixels.
        """
        counts, rejections = self._core.statistics()
        return dict(counts), [(str(r), float(x), float(y)) for r, x, y in rejections]

    def detect(
        self, image: NDArray[np.uint8], up_Camera: ArrayLike | None = None
    ) -> list[Detection]:
        """Every block whose label is wholly visible in ``image``.

        Args:
            image: (h, w) grey or (h, w, 3) RGB uint8, C-contiguous, the camera's size.
            up_Camera: the world's up direction in the camera frame, if known (from the
                arm's kinematics). Blocks resting flat have level or upright faces, which
                settles the tilt of small, oblique faces; without it those are not reported.

        Returns:
            One detection per block, most frontal face first; empty if none is seen.

        Raises:
            TypeError: if ``image`` is not uint8.
            ValueError: if it is not C-contiguous, its shape does not match the camera, or
                up_Camera is not a finite, non-zero 3-vector.
        """
        code, best, score, corners, X, p, yaw, view, rms, rep, alt, p_alt = self._core.detect(
            image, up_Camera
        )
        letters = [chr(c) if c else None for c in code.tolist()]
        best_letters = [chr(c) for c in best.tolist()]
        return [
            Detection(*fields)
            for fields in zip(
                letters,
                best_letters,
                score.tolist(),
                corners,
                X,
                p,
                yaw.tolist(),
                view.tolist(),
                rms.tolist(),
                rep.tolist(),
                alt.tolist(),
                p_alt,
                strict=True,
            )
        ]
