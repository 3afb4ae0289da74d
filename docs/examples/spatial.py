# docs/examples/spatial.py
import numpy as np
from cogbaxter.spatial import Scene

def pose(x, y, z, down=False):               # down: a gripper tip frame pointing at the table
    X = np.diag([1.0, -1.0, -1.0, 1.0]) if down else np.eye(4)
    X[:3, 3] = (x, y, z)
    return X

scene = Scene()                                  # 240 Hz substeps, stacking solver, sleeping
scene.add_table("shared_table", pose(0.7, 0, -0.18), size=[0.6, 0.9, 0.05])  # top at z -0.155
scene.add_block("A", pose(0.7, 0, -0.13))        # a 5 cm, 0.1 kg cube with 'A' on every face
scene.add_gripper("left", pose(0.7, 0, 0.0, down=True))
scene.set_gripper_pose("left", pose(0.7, 0, -0.145, down=True))  # tips 1 cm above the table
scene.step(120)                                  # 0.5 s: the hand moves there at constant speed
scene.command_gripper("left", close=True)
scene.step(96)
scene.set_gripper_pose("left", pose(0.7, 0, 0.0, down=True))
scene.step(120)
print(scene.gripper("left").state.name, scene.gripper("left").held)   # HOLDING A
