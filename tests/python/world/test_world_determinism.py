"""The same scenario and seed give the same world in every process.

Each process draws the calibration offsets afresh (their IK cache is per process), so two
separate interpreters show whether anything in the world's construction or stepping depends
on wall-clock time or the machine's load.
"""

from __future__ import annotations

import subprocess
import sys

# Builds a seeded world with the scenario's calibration error, blocks and noise, moves both
# arms for a few cycles and prints every float exactly (hex).
SCRIPT = """
import numpy as np
from cogbaxter.baxter.names import ARMS
from cogbaxter.baxter.records import JointTargets
from cogbaxter.world.cameras import CameraSettings
from cogbaxter.world.scenario import CalibrationSettings, Stack, WorldScenario
from cogbaxter.world.simulation import BaxterWorld

scenario = WorldScenario(
    seed=7,
    stacks=(Stack("left_table", "AB"), Stack("shared_table", "C")),
    calibration=CalibrationSettings(miss=(0.01, 0.02), seed=7),
    camera=CameraSettings(mode=(320, 200), rate=5.0),
)
world = BaxterWorld(scenario)
out = []
for arm in ARMS:
    out += [v.hex() for v in world.truth.offsets(arm).tolist()]
targets = [
    JointTargets.of(arm, world.reading(arm).q + np.linspace(-0.2, 0.2, 7)) for arm in ARMS
]
for _ in range(6):
    world.step(targets)
    for arm in ARMS:
        r = world.reading(arm)
        out += [v.hex() for v in (*r.q, *r.effort, r.time)]
for letter, p in sorted(world.truth.block_positions().items()):
    out += [letter, *(v.hex() for v in p.tolist())]
print(" ".join(out))
"""


def _run() -> list[str]:
    done = subprocess.run(
        [sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True, timeout=300
    )
    return done.stdout.split()


def test_two_processes_build_and_step_identical_worlds() -> None:
    first, second = _run(), _run()
    # 14 offsets, 6 cycles of 2 readings of 11 values, 3 blocks of 4 tokens.
    assert len(first) == 14 + 6 * 2 * 11 + 3 * 4
    assert first == second
    offsets = [float.fromhex(v) for v in first[:14]]
    assert all(o != 0.0 for o in offsets)
