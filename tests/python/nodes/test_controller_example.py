"""The Controller page's example runs as written."""

import ast

from cogbaxter.world import BaxterWorld, load_scenario


def test_the_example_looks_over_the_left_table_and_sees_what_stands_there(run_example):
    out = run_example("controller.py").output.splitlines()
    assert out[0] == "['succeeded', 'succeeded']"
    # What the controller reports is what really stands on the left table in that scenario.
    truth = BaxterWorld(load_scenario("quiet")).truth.piles()["left_table"]
    seen = ast.literal_eval(out[1].rsplit(" ", 1)[0])  # the printed list of names
    assert seen and set(seen) <= set("".join(truth))
    assert out[1].endswith(" OPEN")
