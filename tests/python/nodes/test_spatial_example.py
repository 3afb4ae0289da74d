"""The Spatial node page's example runs as written."""


def test_the_example_abstracts_a_two_block_tower_and_turns_a_pickup_into_a_pick(run_example):
    run = run_example("spatial_node.py")
    out = run.output.splitlines()
    assert out[0] == "[('on', 'B', 'A'), ('on_table', 'A', 'left_table')]"
    (pick,) = run.namespace["goals_for"]("left")(run.namespace["actions"])
    assert (pick.arm, pick.block) == ("left", "B")
    # B's believed centre stays where it was reported, on top of A, after settling.
    assert abs(pick.position[0] - 0.42) < 0.005 and abs(pick.position[1] - 0.70) < 0.005
    assert abs(pick.position[2] - (-0.155 + 0.075)) < 0.005
