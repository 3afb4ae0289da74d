"""The vision example (docs/examples/vision.py) renders a block and the detector finds it."""

import numpy as np


def test_the_vision_example_finds_block_a_where_it_was_put(run_example):
    example = run_example("vision.py")
    assert example.output.split() == ["A", "0.38"]
    d = example.namespace["d"]
    X_WorldCamera = example.namespace["X_WorldCamera"]
    p_WorldBlock = X_WorldCamera[:3, :3] @ d.p_CameraBlock + X_WorldCamera[:3, 3]
    np.testing.assert_allclose(p_WorldBlock, [0.75, 0.0, -0.13], atol=3e-3)
