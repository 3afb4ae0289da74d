"""Baxter's URDF as installed with cogbaxter, and the chains of its arms."""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path

from cogbaxter.errors import CogbaxterError
from cogbaxter.kinematics.chain import Chain

ARMS: tuple[str, ...] = ("left", "right")
"""Baxter's arms, the prefix of every link and joint of that arm in the URDF."""


def baxter_urdf_path() -> Path:
    """Path of the Baxter model (``urdf/baxter.urdf`` of the source tree, installed with the
    package as ``cogbaxter/data/baxter.urdf``).

    Raises:
        CogbaxterError: if the installation lacks the file.
    """
    resource = resources.files("cogbaxter") / "data" / "baxter.urdf"
    if not resource.is_file():
        raise CogbaxterError(
            "cogbaxter/data/baxter.urdf is missing from the installed package; reinstall it "
            "(scripts/setup in a checkout)"
        )
    return Path(str(resource))


@functools.cache
def baxter_chain(arm: str, tip: str = "gripper", base: str = "base") -> Chain:
    """The chain of one of Baxter's arms, shared (chains are immutable).

    Args:
        arm: ``"left"`` or ``"right"``.
        tip: the arm link to end at, without the arm prefix: ``"gripper"`` (the fingertip frame
            the controllers target), ``"hand_camera"`` (the camera's optical frame),
            ``"hand"``, ``"gripper_base"``, ``"wrist"``, ...
        base: the link the poses are expressed in; ``"base"`` is the torso frame.

    Raises:
        ValueError: for an unknown arm.
        CogbaxterError: for a tip that is not a link of that arm below ``base``.
    """
    if arm not in ARMS:
        raise ValueError(f"arm: expected one of {ARMS}, got {arm!r}")
    return Chain.from_urdf(baxter_urdf_path(), base, f"{arm}_{tip}")
