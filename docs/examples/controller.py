# docs/examples/controller.py
from cogbaxter.nodes.records import Home, Look
from cogbaxter.nodes.scripted import run_goals
from cogbaxter.world import BaxterWorld, load_scenario

world = BaxterWorld(load_scenario("quiet"))
# N0, both Controller nodes and a scripted goal node, run by the formalism's update:
belief = run_goals(world, {"left": [Look("left", (0.40, 0.725, -0.155)), Home("left")]}, 15.0)
report = belief.report("left")                  # ControllerReport: what goes up to Spatial
print([status.state.value for status in belief.done("left")])
print(sorted(block.name for block in report.blocks), report.gripper.name)
