"""Baxter's body as scene bodies, and the gripper's specification.

The robot's geometry comes from its URDF (:func:`cogbaxter.data.urdf_path`): every
``<visual>`` box or cylinder becomes a kinematic robot body of the scene, in its material's
colour. The arm links ride on their links (posed from the joint angles every cycle); torso,
pedestal and head stand still. The gripper base, the fingers and the camera housing are left
out: the scene's spring-mounted gripper (:data:`WORLD_GRIPPER`) models the gripper base (its
palm) and the fingers, and the camera sits inside its housing.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from cogbaxter.baxter.names import ARMS
from cogbaxter.data import urdf_path
from cogbaxter.errors import CogbaxterError
from cogbaxter.kinematics import baxter_chain
from cogbaxter.spatial import GripperSpec, Scene, Shape

# The scene's gripper (palm and fingers, see WORLD_GRIPPER) stands for the gripper base and
# fingers; the camera sits inside its housing.
_SKIPPED_LINKS = ("gripper_base", "gripper_l_finger", "gripper_r_finger", "hand_camera")

WORLD_GRIPPER = GripperSpec(finger_size=[0.020, 0.010, 0.1127])
"""The gripper of the simulated Baxter: the scene's default electric gripper with the
URDF's extended narrow fingers (112.7 mm from the gripper base to the tips), so that the palm
sits where the gripper base is, beside the hand camera rather than in front of it."""


@dataclass(frozen=True)
class BodyGeometry:
    """One primitive of the robot's URDF, as a scene body.

    Attributes:
        id: the body's id in the scene (the link's name, with ``_1``, ``_2`` for further
            primitives of the same link).
        link: the URDF link it belongs to.
        X_LinkBody: its pose in the link frame (the visual's origin).
        shape: box, or cylinder along the body's z axis.
        size: bounding box edges (m); a cylinder's are (2r, 2r, length).
        color: RGB from the URDF material.
    """

    id: str
    link: str
    X_LinkBody: NDArray[np.float64]
    shape: Shape
    size: tuple[float, float, float]
    color: tuple[int, int, int]


def rpy_matrix(roll: float, pitch: float, yaw: float) -> NDArray[np.float64]:
    """URDF's fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def _origin(element: ET.Element | None) -> NDArray[np.float64]:
    X = np.eye(4)
    if element is None:
        return X
    xyz = [float(v) for v in element.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in element.get("rpy", "0 0 0").split()]
    X[:3, :3] = rpy_matrix(*rpy)
    X[:3, 3] = xyz
    return X


def _materials(root: ET.Element) -> dict[str, tuple[int, int, int]]:
    colors: dict[str, tuple[int, int, int]] = {}
    for material in root.iter("material"):
        color = material.find("color")
        if material.get("name") and color is not None:
            rgba = [float(v) for v in color.get("rgba", "0.5 0.5 0.5 1").split()]
            colors[material.get("name", "")] = tuple(  # type: ignore[assignment]
                round(255 * min(max(c, 0.0), 1.0)) for c in rgba[:3]
            )
    return colors


def urdf_bodies(path: Path | None = None) -> list[BodyGeometry]:
    """Every box and cylinder ``<visual>`` of the URDF, except the fingers and camera.

    Raises:
        CogbaxterError: if the file cannot be read or parsed.
    """
    path = path if path is not None else urdf_path()
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise CogbaxterError(f"{path}: cannot read the robot's geometry: {exc}") from exc
    colors = _materials(root)
    bodies: list[BodyGeometry] = []
    for link in root.iter("link"):
        name = link.get("name", "")
        if name.endswith(_SKIPPED_LINKS):
            continue
        for k, visual in enumerate(link.findall("visual")):
            geometry = visual.find("geometry")
            shape_element = None if geometry is None else next(iter(geometry), None)
            if shape_element is None:
                continue
            if shape_element.tag == "box":
                sx, sy, sz = (float(v) for v in shape_element.get("size", "").split())
                shape, size = Shape.BOX, (sx, sy, sz)
            elif shape_element.tag == "cylinder":
                r = float(shape_element.get("radius", "0"))
                length = float(shape_element.get("length", "0"))
                shape, size = Shape.CYLINDER, (2 * r, 2 * r, length)
            else:
                continue
            material = visual.find("material")
            color = colors.get("" if material is None else material.get("name", ""), (90, 90, 90))
            bodies.append(
                BodyGeometry(
                    f"{name}_{k}" if k else name,
                    name,
                    _origin(visual.find("origin")),
                    shape,
                    size,
                    color,
                )
            )
    return bodies


def static_link_poses(path: Path | None = None) -> dict[str, NDArray[np.float64]]:
    """X_BaseLink of every link reached from ``base`` through joints at zero (no arm links
    past the arm mounts, whose poses depend on the joint angles)."""
    path = path if path is not None else urdf_path()
    root = ET.parse(path).getroot()
    children: dict[str, list[tuple[str, NDArray[np.float64], str]]] = {}
    for joint in root.iter("joint"):
        parent, child = joint.find("parent"), joint.find("child")
        if parent is None or child is None:
            continue
        children.setdefault(parent.get("link", ""), []).append(
            (child.get("link", ""), _origin(joint.find("origin")), joint.get("type", ""))
        )
    poses = {"base": np.eye(4)}
    pending = ["base"]
    while pending:
        link = pending.pop()
        for child, X_ParentChild, kind in children.get(link, []):
            # The head pans about a fixed axis at zero; arm joints start the moving chains.
            if kind == "fixed" or (kind == "revolute" and child == "head"):
                poses[child] = poses[link] @ X_ParentChild
                pending.append(child)
    return poses


@dataclass(frozen=True)
class RobotGeometry:
    """Baxter's bodies, split by what moves them.

    Attributes:
        arms: per arm, the bodies riding on that arm's chain.
        static: bodies fixed in ``base`` (torso, pedestal, head), with their poses.
    """

    arms: dict[str, list[BodyGeometry]]
    static: list[tuple[BodyGeometry, NDArray[np.float64]]]


def baxter_geometry() -> RobotGeometry:
    """The robot bodies of Baxter's URDF, grouped by arm (links of ``baxter_chain(arm)``)."""
    bodies = urdf_bodies()
    fixed = static_link_poses()
    arms: dict[str, list[BodyGeometry]] = {}
    static: list[tuple[BodyGeometry, NDArray[np.float64]]] = []
    chain_links = {arm: set(baxter_chain(arm).link_names) for arm in ARMS}
    shared = chain_links["left"] & chain_links["right"]  # the torso: it does not move
    for body in bodies:
        if body.link in shared:
            static.append((body, fixed[body.link] @ body.X_LinkBody))
            continue
        owner = next((arm for arm, links in chain_links.items() if body.link in links), None)
        if owner is not None:
            arms.setdefault(owner, []).append(body)
        elif body.link in fixed:
            static.append((body, fixed[body.link] @ body.X_LinkBody))
    return RobotGeometry(arms, static)


def add_robot_bodies(scene: Scene, geometry: RobotGeometry, parked: NDArray[np.float64]) -> None:
    """Adds every robot body to ``scene``: the static ones in place, the arms' at ``parked``
    (posing the arms with ``teleport`` then puts them where they belong)."""
    for body, X_BaseBody in geometry.static:
        scene.add_robot_body(
            body.id, X_BaseBody, size=list(body.size), shape=body.shape, color=body.color
        )
    for bodies in geometry.arms.values():
        for body in bodies:
            scene.add_robot_body(
                body.id, parked, size=list(body.size), shape=body.shape, color=body.color
            )


__all__ = [
    "WORLD_GRIPPER",
    "BodyGeometry",
    "RobotGeometry",
    "add_robot_bodies",
    "baxter_geometry",
    "rpy_matrix",
    "static_link_poses",
    "urdf_bodies",
]
