"""The Bullet scene's examples (docs/examples/spatial.py, tower.py) run and do what they say."""


def test_spatial_example_picks_up_the_block(run_example):
    assert run_example("spatial.py").output.split() == ["HOLDING", "A"]


def test_tower_example_stacks_b_on_a_on_the_table(run_example):
    example = run_example("tower.py")
    supports = {s.upper: s.lower for s in example.namespace["scene"].supports()}
    assert supports == {"A": "shared_table", "B": "A"}
    assert example.output.strip() == "[('A', 'shared_table'), ('B', 'A')]"
