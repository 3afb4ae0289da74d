"""Kinematics of serial chains of a URDF, and of Baxter's arms in particular.

A :class:`Chain` is the immutable model of the links from a base link down to a tip link: its
joints and limits, forward kinematics of the tip (one configuration or a batch) and of every
link on the path, and the Jacobian. An :class:`IkSolver` holds the mutable workspace of the
inverse kinematics of one chain: 6-D poses and the top-down grasp of the blocks world, within
the joint limits, with a status and a reason when there is no answer.

Conventions: poses are 4x4 float64 homogeneous matrices (``X_BaseTip`` is the tip frame in
the base frame), configurations float64 vectors in the order of :attr:`Chain.joint_names`,
metres and radians. numpy arrays must already be float64 and C-contiguous (they are used in
place, never copied); lists are converted.

Example::

    from cogbaxter import kinematics

    arm = kinematics.baxter_chain("left")            # base -> left_gripper
    solver = kinematics.IkSolver(arm)
    result = solver.solve_top_down([0.6, 0.5, -0.13], yaw=0.0, seed=arm.mid_configuration(),
                                   yaw_symmetry=4)
    if result.ok:
        X_BaseGripper = arm.fk(result.q)
"""

from cogbaxter.baxter.names import ARMS
from cogbaxter.kinematics.baxter import baxter_chain, baxter_urdf_path
from cogbaxter.kinematics.chain import Chain
from cogbaxter.kinematics.ik import IkOptions, IkResult, IkSolver, IkStatus

__all__ = [
    "ARMS",
    "Chain",
    "IkOptions",
    "IkResult",
    "IkSolver",
    "IkStatus",
    "baxter_chain",
    "baxter_urdf_path",
]
