"""Baxter's URDF as shipped with cogbaxter, and the chains of its arms."""

from __future__ import annotations

import functools

from cogbaxter.baxter.names import check_arm
from cogbaxter.data import urdf_path
from cogbaxter.kinematics.chain import Chain

baxter_urdf_path = urdf_path
"""Path of the Baxter model shipped with cogbaxter (:func:`cogbaxter.data.urdf_path`)."""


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
    check_arm(arm)
    return Chain.from_urdf(baxter_urdf_path(), base, f"{arm}_{tip}")
