# docs/examples/grasp.py
from cogbaxter import kinematics

arm = kinematics.baxter_chain("left")                    # base -> left_gripper, 7 joints
solver = kinematics.IkSolver(arm)
result = solver.solve_top_down([0.45, 0.7, -0.13], yaw=0.3, seed=arm.mid_configuration())
print(result.status.name, arm.fk(result.q)[:3, 3].round(3))   # SUCCESS [ 0.45  0.7  -0.13]
