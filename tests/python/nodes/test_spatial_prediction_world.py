"""Does predicting a put prevent misplacements? The prediction against the world's physics.

Seeded trials: a tower of one to three blocks on the left table, believed through reports
made from the truth (report_maker.py: biased, noisy, the lower blocks never seen). A put onto
the tower's top, off its centre by 0-4 cm in a random direction (a placement error, or a belief
off by that much), is predicted in the node's imagination scene; then the same put, at the
same offset from the *true* top, is carried out in the world's own scene through the ground
truth, and the world says whether the block stands. The test prints the confusion table and
how many of the world's misplacements the prediction would have prevented.
"""

from __future__ import annotations

import math

import numpy as np
from report_maker import ReportMaker

from cogbaxter.baxter.placement import yaw_pose
from cogbaxter.nodes.spatial import MindsEye, SpatialBelief, SpatialConfig
from cogbaxter.nodes.spatial.prediction import predict_put
from cogbaxter.nodes.spatial.sensing import sense
from cogbaxter.world import BaxterWorld, CalibrationSettings, Stack, WorldScenario
from cogbaxter.world.cameras import CameraSettings

EDGE = 0.05
SPOTS = ((0.32, 0.66), (0.32, 0.80), (0.36, 0.62))  # in the left camera's view from home


def trial(ws: MindsEye, seed: int) -> tuple[bool, bool]:
    rng = np.random.default_rng(seed)
    letters = "ABC"[: 1 + seed % 3]
    x, y = SPOTS[seed % len(SPOTS)]
    world = BaxterWorld(
        WorldScenario(
            seed=seed,
            stacks=(Stack("left_table", letters, (x, y), float(rng.uniform(-0.3, 0.3))),),
            calibration=CalibrationSettings(miss=(0.01, 0.02), seed=seed),
            camera=CameraSettings(mode=(640, 400), rate=5.0, noise=0.0),
        )
    )
    maker = ReportMaker(world, seed=seed)
    belief = SpatialBelief(ws.initial_state())
    for _ in range(30):
        world.step()
        belief = sense(ws, sorted(maker.reports(), key=lambda r: r.arm), belief)
    top = letters[0]
    angle, offset = rng.uniform(0, 2 * math.pi), rng.uniform(0.0, 0.04)
    dx, dy = offset * math.cos(angle), offset * math.sin(angle)
    yaw = float(rng.uniform(-0.4, 0.4))
    bx, by, bz = belief.poses[top].position
    predicted = predict_put(ws, belief, (bx + dx, by + dy, bz + EDGE), yaw).stands
    scene = world.truth.scene
    tx, ty, tz = world.truth.block_pose(top)[:3, 3]
    target = np.array([tx + dx, ty + dy, tz + EDGE])
    before = {b: scene.pose(b)[:3, 3].copy() for b in letters}
    scene.add_block("Z", yaw_pose(*target[:2], target[2] + 0.002, yaw), size=EDGE, mass=0.1)
    scene.step(360)
    after = scene.pose("Z")
    moved = max(np.linalg.norm(scene.pose(b)[:3, 3] - p) for b, p in before.items())
    stands = (
        np.linalg.norm(after[:3, 3] - target) <= 0.01
        and after[2, 2] > math.cos(0.1)
        and moved <= 0.01
    )
    return predicted, bool(stands)


def test_the_prediction_agrees_with_the_world_and_prevents_misplacements() -> None:
    ws = MindsEye(SpatialConfig())
    table = {(p, w): 0 for p in (True, False) for w in (True, False)}
    for seed in range(24):
        table[trial(ws, seed)] += 1
    falls = table[(True, False)] + table[(False, False)]
    prevented = table[(False, False)]
    agree = table[(True, True)] + table[(False, False)]
    print(
        f"\npredicted stands/world stands {table[(True, True)]}, predicted falls/world falls "
        f"{table[(False, False)]}, predicted stands/world falls {table[(True, False)]}, "
        f"predicted falls/world stands {table[(False, True)]}; the prediction would have "
        f"prevented {prevented} of {falls} misplacements"
    )
    assert falls >= 3 and table[(True, True)] >= 3  # both outcomes occur in the trials
    assert agree >= 0.9 * sum(table.values())
