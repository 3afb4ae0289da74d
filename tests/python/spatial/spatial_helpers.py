"""Scenes the spatial tests build: a table whose top is z = 0, towers, top-down grippers."""

from __future__ import annotations

import numpy as np

from cogbaxter.spatial import Scene, SceneConfig

BLOCK = 0.05
GRASP_HEIGHT = 0.01  # fingertips 1 cm above the table
HOVER = 0.15


def at(x: float, y: float, z: float, yaw: float = 0.0) -> np.ndarray:
    X = np.eye(4)
    c, s = np.cos(yaw), np.sin(yaw)
    X[:2, :2] = [[c, -s], [s, c]]
    X[:3, 3] = (x, y, z)
    return X


def top_down(x: float, y: float, z: float) -> np.ndarray:
    """A gripper tip pose pointing down, closing along the world's y."""
    X = np.diag([1.0, -1.0, -1.0, 1.0])
    X[:3, 3] = (x, y, z)
    return X


def table_scene(**config: object) -> Scene:
    scene = Scene(SceneConfig(**config))
    scene.add_table("table", at(0, 0, -0.025), size=[1.2, 1.2, 0.05])
    return scene


def add_tower(scene: Scene, letters: str, x: float, y: float, mass: float = 0.1) -> None:
    for i, letter in enumerate(letters):
        scene.add_block(letter, at(x, y, BLOCK / 2 + BLOCK * i), mass=mass)


def seconds(scene: Scene, t: float) -> int:
    return round(t / scene.substep)


def move_gripper(scene: Scene, arm: str, X: np.ndarray, t: float) -> None:
    scene.set_gripper_pose(arm, X)
    scene.step(seconds(scene, t))


def pick(scene: Scene, x: float, y: float) -> None:
    """Hover, descend, close and lift: the top-down pick-up a controller runs."""
    scene.add_gripper("left", top_down(x, y, HOVER))
    move_gripper(scene, "left", top_down(x, y, GRASP_HEIGHT), 0.5)
    scene.command_gripper("left", close=True)
    scene.step(seconds(scene, 0.4))
    move_gripper(scene, "left", top_down(x, y, HOVER), 0.5)
