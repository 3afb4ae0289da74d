# docs/examples/kinematics.py
import numpy as np
from cogbaxter import kinematics

arm = kinematics.baxter_chain("left")                      # base -> left_gripper, 7 joints
camera = kinematics.baxter_chain("left", tip="hand_camera")
q = arm.mid_configuration()
X_BaseGripper = arm.fk(q)                                  # 4x4
X = arm.fk_batch(np.zeros((1000, 7)))                      # (1000, 4, 4), GIL released
poses = arm.link_poses(q)                                  # (len(arm.link_names), 4, 4)
J = arm.jacobian(q)                                        # 6 x 7: linear rows, then angular

solver = kinematics.IkSolver(arm)                          # the mutable workspace
result = solver.solve(X_BaseGripper, seed=q)               # 6-D pose
result = solver.solve_top_down([0.45, 0.7, -0.13], yaw=0.3, seed=q, yaw_symmetry=4)
if result.ok:
    q = result.q
else:
    print(result.status, result.message)                   # UNREACHABLE, JOINT_LIMITS, TIMEOUT
