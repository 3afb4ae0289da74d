"""Speed of the Controller node: one observation update, one action update, one pick-and-place.

Observation update: the left controller's τ on a 640x400 frame of six blocks on its table seen
from home (detection, FK of the joints at the capture time, placement in ``base``, the
disturbance check, persistence), against the detector alone on the same frame, measured in the
same run, interleaved call by call; printed as medians and p95 and their difference. Target:
at most 1.0 ms median, at most 0.3 ms more than the detector.

Action update: the policy π_goal and γ on the beliefs of a real pick-and-place (every cycle
of it: most cycles only check progress, some solve IK), and the IK solve alone as the baseline.

Accuracy: the reported block positions against ground truth at home and on the frame the
servo converged on (both carry the calibration bias), and the fingertips' true miss of the block
at the grasp (which servoing makes free of it).

Pick-and-place time: over seeded trials (:mod:`cogbaxter.nodes.trials`), the simulated time
from the pick goal to home after the put, against the least time the arm's velocity limits
allow for the joint-space path it commanded.

    .venv/bin/python bench/controller.py [--quick] [--frames N] [--trials N]
"""

from __future__ import annotations

import os

# One thread means one: numpy's BLAS worker threads would otherwise spin beside the timed
# loop (they must be limited before numpy loads).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import statistics
import time
from dataclasses import replace

import numpy as np

from cogbaxter.hierarchy import ActiveHierarchy, update
from cogbaxter.kinematics import IkSolver, baxter_chain
from cogbaxter.nodes.controller import Controller, ControllerBelief
from cogbaxter.nodes.controller.motion import IK_OPTIONS
from cogbaxter.nodes.records import Pick, Put
from cogbaxter.nodes.scripted import scripted_hierarchy
from cogbaxter.nodes.trials import run_trial
from cogbaxter.world import BaxterWorld, CalibrationSettings, Stack, WorldScenario
from cogbaxter.world.cameras import CameraSettings

SIX = (
    Stack("left_table", "A", position=(0.30, 0.62), yaw=0.2),
    Stack("left_table", "B", position=(0.30, 0.72), yaw=0.5),
    Stack("left_table", "C", position=(0.30, 0.82), yaw=-0.3),
    Stack("left_table", "L", position=(0.39, 0.62), yaw=0.1),
    Stack("left_table", "T", position=(0.39, 0.72), yaw=-0.6),
    Stack("left_table", "O", position=(0.39, 0.82), yaw=0.4),
)


def stats(values: list[float]) -> tuple[float, float]:
    """Median and p95 of ``values``."""
    return statistics.median(values), float(np.percentile(values, 95))


def ms(values: list[float]) -> str:
    median, p95 = stats(values)
    return f"median {median * 1e3:.3f} ms, p95 {p95 * 1e3:.3f} ms"


def world_of_six() -> BaxterWorld:
    return BaxterWorld(
        WorldScenario(
            seed=3,
            stacks=SIX,
            calibration=CalibrationSettings(miss=(0.01, 0.02), seed=3),
            camera=CameraSettings(mode=(640, 400), latency=0.05, noise=1.8),
        )
    )


def observation_update(frames: int) -> None:
    world = world_of_six()
    controller = Controller("left", world.camera_model("left"))
    belief = ControllerBelief("left")
    captured = []
    for _ in range(frames + 4):
        world.advance()
        belief = controller.observe(world.observations("left"), belief)
        captured.append((world.observations("left"), belief))
    seen = len(belief.view.sightings)
    print(f"observation update, 640x400, {seen} of 6 blocks detected per frame:")
    detector = controller.perception.detector
    chain = baxter_chain("left", "hand_camera")
    tau, alone = [], []
    for observations, after in captured[4:]:
        # The belief just before the frame: same tracks and history, the frame not yet seen.
        before = replace(after, view=None)
        frame = next(o for o in observations if hasattr(o, "image"))
        up = chain.fk(np.array(after.reading.joints))[:3, :3].T @ np.array([0.0, 0.0, 1.0])
        for _ in range(3):
            t0 = time.perf_counter()
            detector.detect(frame.image, up)
            t1 = time.perf_counter()
            controller.observe(observations, before)
            t2 = time.perf_counter()
            alone.append(t1 - t0)
            tau.append(t2 - t1)
    print(f"  τ (the node's observation update)   {ms(tau)}")
    print(f"  detector alone (baseline)           {ms(alone)}")
    difference = [a - b for a, b in zip(tau, alone, strict=True)]
    print(
        f"  τ - detector, paired                 median "
        f"{statistics.median(difference) * 1e3:.3f} ms"
        f"  (ratio {stats(tau)[0] / stats(alone)[0]:.2f})"
    )


def action_update() -> None:
    world = world_of_six()
    arm = "left"
    goals = [
        Pick(arm, "A", (0.30, 0.62, -0.13), 0.2),
        Put(arm, (0.35, 0.67, -0.13), 0.0),
    ]
    hierarchy, script = scripted_hierarchy(world, {arm: goals})
    x = ActiveHierarchy.initial(hierarchy)
    index = hierarchy.index["left_controller"]
    controller_node = hierarchy.nodes[index]
    samples = []
    for _ in range(400):
        x = update(x)
        samples.append((x.active[index].policy, x.belief("left_controller")))
        if script.finished(x.belief("script")):
            break
    solver_times, act_times = [], []
    for policy, belief in samples:
        t0 = time.perf_counter()
        actions = policy.act(belief)
        controller_node.action_update(actions, belief)
        act_times.append(time.perf_counter() - t0)
    solver = IkSolver(baxter_chain(arm))
    for _, belief in samples[:: max(1, len(samples) // 60)]:
        if belief.reading is None:
            continue
        t0 = time.perf_counter()
        solver.solve_top_down(
            [0.35, 0.67, -0.1], yaw=0.0, seed=np.array(belief.reading.joints), options=IK_OPTIONS
        )
        solver_times.append(time.perf_counter() - t0)
    print(f"action update (π and γ) over the {len(samples)} cycles of a pick-and-place:")
    print(f"  π + γ                              {ms(act_times)}")
    print(f"  one IK solve alone (baseline)      {ms(solver_times)}")


MIRROR = {"left": 1.0, "right": -1.0}


def accuracy(seeds: int) -> None:
    """Reported block positions against ground truth: at home, and during servoing (the
    frame on which the servo converged), and the fingertips' true miss of the block at the
    grasp, for worlds with the calibration error of each seed."""
    home, servo, grasp = [], [], []
    for seed in range(seeds):
        for arm in ("left", "right"):
            stacks = tuple(
                Stack(f"{arm}_table", s.blocks, (s.position[0], MIRROR[arm] * s.position[1]), s.yaw)
                for s in SIX[:3]
            )
            world = BaxterWorld(
                WorldScenario(
                    seed=seed,
                    stacks=stacks,
                    calibration=CalibrationSettings(miss=(0.01, 0.02), seed=seed),
                    camera=CameraSettings(mode=(640, 400), latency=0.05, noise=1.8),
                )
            )
            hierarchy, _ = scripted_hierarchy(world, {arm: []})
            x = ActiveHierarchy.initial(hierarchy)
            for _ in range(10):
                x = update(x)
            truth = world.truth.block_positions()
            report = x.belief("script").report(arm)
            home += [
                float(np.linalg.norm(np.subtract(b.position, truth[b.name]))) for b in report.blocks
            ]
            a = next((b for b in report.blocks if b.name == "A"), None)
            if a is None:
                continue
            hierarchy, _ = scripted_hierarchy(world, {arm: [Pick(arm, "A", a.position, a.yaw)]})
            x = ActiveHierarchy.initial(hierarchy)
            stage = ""
            for _ in range(200):
                x = update(x)
                belief = x.belief(f"{arm}_controller")
                new = belief.progress.stage
                if stage == "servo" and new == "descend":
                    s = next(s for s in belief.view.sightings if s.letter == "A")
                    servo.append(float(np.linalg.norm(np.subtract(s.position, truth["A"]))))
                if new == "grasp" and stage != "grasp":
                    tip = world.truth.X_BaseGripper(arm)[:2, 3]
                    grasp.append(float(np.linalg.norm(tip - world.truth.block_pose("A")[:2, 3])))
                    break
                stage = new
    print(f"reported positions against ground truth ({seeds} seeds x 2 arms):")
    for label, values in (("at home", home), ("on the servo's last frame", servo)):
        print(
            f"  {label:30s} median {statistics.median(values) * 1e3:.1f} mm, "
            f"max {max(values) * 1e3:.1f} mm (n={len(values)})"
        )
    print(
        f"  fingertips' true miss at grasp  median {statistics.median(grasp) * 1e3:.1f} mm, "
        f"max {max(grasp) * 1e3:.1f} mm (n={len(grasp)})"
    )


def pick_place(trials: int) -> None:
    seconds, motion = [], []
    for seed in range(trials):
        r = run_trial(seed, "left")
        if r.success:
            seconds.append(r.seconds)
            motion.append(r.motion_seconds)
    if not seconds:
        print("pick-and-place: no trial succeeded")
        return
    ratio = [s / m for s, m in zip(seconds, motion, strict=True)]
    print(f"pick-and-place, simulated time over {len(seconds)} successful trials of {trials}:")
    print(f"  home to home                       median {statistics.median(seconds):.2f} s")
    print(f"  velocity limits, same joint path   median {statistics.median(motion):.2f} s")
    print(f"  ratio                              median {statistics.median(ratio):.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="a short smoke run")
    parser.add_argument("--frames", type=int, help="frames timed (default 60)")
    parser.add_argument("--trials", type=int, help="pick-and-place trials (default 20)")
    parser.add_argument("--seeds", type=int, help="worlds for the accuracy (default 10)")
    args = parser.parse_args()
    observation_update(args.frames or (5 if args.quick else 60))
    action_update()
    accuracy(args.seeds or (1 if args.quick else 10))
    pick_place(args.trials or (2 if args.quick else 20))


if __name__ == "__main__":
    main()
