"""The world as N₀: its language, policy family and action update, the sensing function of
the world -> controller edge, and a one-node hierarchy driving an arm through it."""

import dataclasses
import math

import numpy as np
import pytest
from world_helpers import CHEAP_CAMERA, make_world

from cogbaxter.baxter.records import ArmReading, CameraFrame, GripperCommand, JointTargets
from cogbaxter.hierarchy import (
    ActiveHierarchy,
    CognitiveHierarchy,
    CognitiveNode,
    Connection,
    LanguageError,
    Policy,
    Recorder,
    run,
    update,
)
from cogbaxter.kinematics import baxter_chain
from cogbaxter.spatial import GripperState
from cogbaxter.world.cameras import CameraSettings
from cogbaxter.world.demo import Waypoint, reach_hierarchy
from cogbaxter.world.node import APPLY, WORLD, arm_sensing, arm_settings, world_node
from cogbaxter.world.scenario import CalibrationSettings, Stack

CAMERA = CameraSettings(mode=(320, 200), rate=20.0, noise=1.0)


def one_node_hierarchy(world, policy):
    """N₀ and a node above it whose policy sends fixed actions; it keeps what it sensed."""
    top = CognitiveNode(
        name="top",
        initial_belief=frozenset(),
        initial_policy=Policy("send", policy),
        observation_update=lambda observations, _belief: observations,
    )
    sense_left, sense_right = arm_sensing("left"), arm_sensing("right")
    left, right = arm_settings("left"), arm_settings("right")
    return CognitiveHierarchy(
        [world_node(world), top],
        WORLD,
        [
            Connection(
                WORLD,
                "top",
                lambda w: sense_left(w) | sense_right(w),
                lambda a: left(a) | right(a),
            )
        ],
    )


def sensed_left(world):
    """The left arm's reading and frame, through the sensing function of its edge."""
    observations = arm_sensing("left")(world)
    readings = [o for o in observations if isinstance(o, ArmReading)]
    frames = [o for o in observations if isinstance(o, CameraFrame)]
    assert len(readings) == 1 and len(frames) == 1 and len(observations) == 2
    return readings[0], frames[0]


def test_the_sensing_function_returns_that_arms_reading_and_frame_only():
    world = make_world(Stack("left_table", "A", position=(0.40, 0.70)), camera=CAMERA)
    world.step()
    reading, frame = sensed_left(world)
    assert reading.arm == "left" and frame.arm == "left"
    assert reading.time == pytest.approx(world.time) and frame.capture_time <= world.time
    assert len(reading.joints) == 7 and len(reading.effort) == 3
    assert reading.gripper is GripperState.OPEN


def test_readings_are_hashable_frozen_values():
    world = make_world(camera=CAMERA)
    world.step()
    reading, _ = sensed_left(world)
    assert hash(reading) == hash(dataclasses.replace(reading))
    assert reading == dataclasses.replace(reading)
    with pytest.raises(dataclasses.FrozenInstanceError):
        reading.time = 0.0


def test_frames_compare_by_identity_and_are_read_only():
    world = make_world(camera=CAMERA)
    world.step()
    _, frame = sensed_left(world)
    assert frame != CameraFrame(
        frame.arm, frame.sequence, frame.capture_time, frame.image, frame.camera
    )
    assert not frame.image.flags.writeable


def test_what_crosses_the_edge_is_what_the_robot_senses_never_ground_truth():
    assert {f.name for f in dataclasses.fields(ArmReading)} == {
        "arm",
        "time",
        "joints",
        "gripper",
        "effort",
    }
    assert {f.name for f in dataclasses.fields(CameraFrame)} == {
        "arm",
        "sequence",
        "capture_time",
        "image",
        "camera",
    }


def test_sensing_an_unknown_arm_is_an_error():
    with pytest.raises(ValueError, match="arm"):
        arm_sensing("middle")


def test_joint_readings_are_the_encoders_plus_noise_not_the_true_angles():
    world = make_world(
        camera=CHEAP_CAMERA, calibration=CalibrationSettings(miss=(0.01, 0.02), seed=3)
    )
    chain = baxter_chain("right")
    errors, misses = [], []
    for _ in range(40):
        world.step()
        q = world.reading("right").q
        errors.append(q - world.truth.encoder_joints("right"))
        # Against the physics, not the arm's bookkeeping: the scene's spring-mounted gripper
        # is where the fingertips truly are, and dead reckoning from the readings misses it
        # by the calibration error, far more than by the reading noise.
        misses.append(
            np.linalg.norm(chain.fk(q)[:3, 3] - world.truth.X_BaseGripper("right")[:3, 3])
        )
    errors = np.array(errors)
    noise = world.scenario.arms.joint_noise
    assert np.std(errors) == pytest.approx(noise, rel=0.2)
    assert np.max(np.abs(np.mean(errors, axis=0))) < noise  # unbiased
    assert min(misses) > 0.005


def test_world_node_language_and_policy_family():
    world = make_world(camera=CHEAP_CAMERA)
    node = world_node(world)
    assert node.initial_belief is world
    assert node.initial_policy == APPLY(frozenset())
    assert node.policy_for(frozenset()) == node.initial_policy
    q = tuple(world.reading("left").joints)
    settings = frozenset({JointTargets("left", q), GripperCommand("left", True)})
    policy = node.policy_for(settings)
    assert policy == APPLY(frozenset(settings)) and policy in node.policies
    assert policy(world) == settings  # π_θ(s) = θ
    assert "left gripper close" in policy.name
    with pytest.raises(LanguageError, match="two settings for one actuator"):
        node.policy_for(frozenset({GripperCommand("left", True), GripperCommand("left", False)}))
    with pytest.raises(ValueError, match="7 finite numbers"):
        JointTargets("left", (0.0,) * 6)
    with pytest.raises(ValueError, match="arm"):
        GripperCommand("up", True)


def test_the_action_update_applies_settings_and_advances_one_cycle_in_place():
    world = make_world(camera=CHEAP_CAMERA)
    chain = baxter_chain("left")
    target = tuple(world.reading("left").q + np.array([0.05, 0, 0, 0, 0, 0, 0.1]))
    h = one_node_hierarchy(
        world, lambda _b: frozenset({JointTargets("left", target), GripperCommand("left", True)})
    )
    x = ActiveHierarchy.initial(h)
    recorder = Recorder()
    y = update(x, recorder)
    assert y.belief(WORLD) is world and x.belief(WORLD) is world  # one world, changed in place
    assert world.time == pytest.approx(world.cycle_period)
    assert y.active[0].policy == APPLY(
        frozenset({JointTargets("left", target), GripperCommand("left", True)})
    )
    assert world.truth.target("left") == pytest.approx(np.clip(target, chain.lower, chain.upper))
    z = run(y, 30)
    assert world.truth.gripper("left").state is GripperState.CLOSED_EMPTY
    np.testing.assert_allclose(world.truth.encoder_joints("left"), target, atol=1e-12)
    # The top node senses the world as the last cycle left it, before N₀ advances it again.
    sensed = arm_sensing("left")(world) | arm_sensing("right")(world)
    assert update(z).belief("top") == sensed


def test_with_no_settings_the_arms_hold_where_they_are():
    world = make_world(camera=CHEAP_CAMERA)
    far = tuple(world.reading("left").q + np.array([0.5, 0.3, 0, 0, 0, 0, 0]))
    sent = {"on": True}
    h = one_node_hierarchy(
        world, lambda _b: frozenset({JointTargets("left", far)}) if sent["on"] else frozenset()
    )
    x = run(ActiveHierarchy.initial(h), 3)
    sent["on"] = False
    released = world.truth.encoder_joints("left")
    x = update(x)
    assert x.active[0].policy == APPLY(frozenset())
    # The arm brakes at its acceleration limits, then stays where it stopped, short of far.
    x = run(x, 10)
    stopped = world.truth.encoder_joints("left")
    assert not np.allclose(stopped, far)
    arm = world.simulated_arm("left")
    braking = arm.velocity**2 / (2 * 0.9 * arm.acceleration)
    assert np.all(np.abs(stopped - released) <= braking + 1e-9)
    run(x, 10)
    np.testing.assert_array_equal(world.truth.encoder_joints("left"), stopped)


def test_a_reach_node_drives_an_arm_by_dead_reckoning_and_sees_its_frames():
    world = make_world(
        Stack("left_table", "A", position=(0.42, 0.72), yaw=0.0),
        camera=CAMERA,
        calibration=CalibrationSettings(miss=(0.01, 0.02), seed=1),
    )
    hover = (0.42, 0.72, -0.03)
    h = reach_hierarchy(world, {"left": [Waypoint(hover, yaw=math.pi, dwell=0.3)]})
    x = ActiveHierarchy.initial(h)
    cycles = 0
    while cycles < 60:
        cycles += 1
        x = update(x)
        if x.belief("reach").of("left").index == 1:
            break
    progress = x.belief("reach").of("left")
    assert progress.index == 1 and progress.failures == 0
    assert progress.frames == cycles  # a new frame every cycle (the first at t = 0)
    assert cycles * world.cycle_period > 0.3  # it dwelt at the waypoint
    # It saw the frame of the cycle before last; N₀ has advanced once since.
    assert progress.last_frame.sequence == world.frame("left").sequence - 1
    # The model says the fingertips are at the waypoint; in truth they miss it by 1-2 cm.
    model = world.simulated_arm("left").X_BaseGripper()[:3, 3]
    np.testing.assert_allclose(model, hover, atol=2e-3)
    true = world.truth.X_BaseGripper("left")[:3, 3]
    assert 0.009 < np.linalg.norm((true - hover)[:2]) < 0.021
    # The block below is in the frame, under the fingers.
    p = world.truth.block_pose("A")[:3, 3] + [0, 0, 0.025]
    assert world.truth.visibility_of(p[None], "left").status[0] == 0
    # The right arm was given nothing: it held still at home.
    np.testing.assert_allclose(
        world.truth.encoder_joints("right"),
        world.scenario.workspace.homes["right"].joints,
        atol=1e-12,
    )
