# docs/examples/world.py
from cogbaxter.baxter.records import GripperCommand, JointTargets
from cogbaxter.world import BaxterWorld, load_scenario

world = BaxterWorld(load_scenario("paper"))      # a shipped scenario, or a path to a file
reading = world.reading("left")                  # ArmReading: joints, gripper, effort
world.step([JointTargets("left", reading.joints), GripperCommand("left", True)])
frame = world.frame("left")                      # CameraFrame: image, capture_time, camera
print(frame.capture_time, frame.image.shape, world.reading("left").gripper.name)
print(world.truth.piles(), world.truth.events)   # ground truth: never for the nodes
