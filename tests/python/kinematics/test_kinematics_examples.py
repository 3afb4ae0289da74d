"""The kinematics examples (docs/examples/kinematics.py, grasp.py) run and reach their targets."""

import numpy as np


def test_the_api_tour_solves_both_targets(run_example):
    ns = run_example("kinematics.py").namespace
    arm, result = ns["arm"], ns["result"]
    assert ns["X"].shape == (1000, 4, 4)
    assert ns["poses"].shape == (len(arm.link_names), 4, 4)
    assert ns["J"].shape == (6, 7)
    assert result.ok
    X_BaseGripper = arm.fk(result.q)
    np.testing.assert_allclose(X_BaseGripper[:3, 3], [0.45, 0.7, -0.13], atol=1e-4)
    np.testing.assert_allclose(X_BaseGripper[:3, 2], [0.0, 0.0, -1.0], atol=1e-4)  # pointing down


def test_the_grasp_example_prints_what_its_comment_says(run_example):
    example = run_example("grasp.py")
    assert example.output.strip() == "SUCCESS [ 0.45  0.7  -0.13]"
    assert example.namespace["result"].ok
