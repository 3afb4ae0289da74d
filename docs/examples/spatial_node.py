# docs/examples/spatial_node.py
from cogbaxter.baxter.layout import HOMES, TABLE_TOP_Z
from cogbaxter.nodes.records import ControllerReport, GoalState, GoalStatus, SeenBlock
from cogbaxter.nodes.spatial import goals_for, percepts, spatial_node
from cogbaxter.spatial import GripperState

node = spatial_node()
z = TABLE_TOP_Z + 0.025                         # a 5 cm cube's centre on a table
seen = (SeenBlock("A", True, (0.42, 0.70, z), 0.0, 0.0),
        SeenBlock("B", True, (0.42, 0.70, z + 0.05), 0.1, 0.0))
report = ControllerReport("left", 0.0, seen, None, HOMES["left"].p_BaseGripper, 3.14,
                          GripperState.OPEN, (0.0, 0.0, 0.0), GoalStatus(None, GoalState.RUNNING))
belief = node.initial_belief
for _ in range(20):                             # a second of cycles: the blocks settle
    belief = node.observation_update(frozenset({report}), belief)
print(sorted(percepts(belief)))                 # on(B, A), on_table(A, left_table)
actions = node.select_policy(frozenset({("pickup", "left", "B", "left_table")}))(belief)
print(goals_for("left")(actions))               # {Pick(arm='left', block='B', ...)}
