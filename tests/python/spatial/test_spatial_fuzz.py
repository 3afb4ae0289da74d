"""Any input from Python gives a result or a clear exception, never a crash or a NaN pose."""

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from spatial_helpers import at, table_scene

from cogbaxter import CogbaxterError

FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=64)
EXPECTED = (CogbaxterError, ValueError, TypeError)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(arrays(np.float64, (4, 4), elements=FLOATS))
def test_any_matrix_as_a_pose_is_taken_or_refused(X):
    scene = table_scene()
    try:
        scene.add_block("A", X)
    except ValueError:
        assert not scene.has("A")
        return
    scene.step(24)
    assert np.isfinite(scene.pose("A")).all()


OPERATIONS = st.lists(
    st.tuples(
        st.sampled_from(["add", "move", "remove", "step", "pose", "supports", "snapshot"]),
        st.sampled_from(["A", "B", "C", "table", "left_gripper_palm", ""]),
        st.tuples(st.floats(-1, 1), st.floats(-1, 1), st.floats(-0.2, 1), st.floats(-3.2, 3.2)),
    ),
    max_size=25,
)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(OPERATIONS)
def test_any_sequence_of_operations_keeps_the_scene_sound(operations):
    scene = table_scene()
    scene.add_gripper("left", at(0.5, 0.5, 0.5))
    for name, id_, (x, y, z, yaw) in operations:
        try:
            if name == "add":
                scene.add_block(id_, at(x, y, z, yaw))
            elif name == "move":
                scene.move_block(id_, at(x, y, z, yaw))
            elif name == "remove":
                scene.remove(id_)
            elif name == "step":
                scene.step(12)
            elif name == "pose":
                scene.pose(id_)
            elif name == "supports":
                scene.supports()
            else:
                scene.snapshot()
        except EXPECTED:
            pass
    snapshot = scene.snapshot()
    assert np.isfinite(snapshot.pose).all()
    assert len(snapshot) == len(scene.ids())
