"""What the robot may know: Baxter's parts, its workspace and the records it exchanges.

Shared by the simulated world (N₀) and the nodes above it, this package holds no ground truth:

- :mod:`~cogbaxter.baxter.names`: the names of arms, tables and joints (imports nothing).
- :mod:`~cogbaxter.baxter.layout`: the three tables and each arm's home pose.
- :mod:`~cogbaxter.baxter.workspace`: :class:`~cogbaxter.baxter.workspace.Workspace`, the
  tables, homes and block size a run's robot is told.
- :mod:`~cogbaxter.baxter.robot`: the robot's bodies from its URDF and the gripper's spec.
- :mod:`~cogbaxter.baxter.placement`: poses and overlap tests of boxes on the tables.
- :mod:`~cogbaxter.baxter.records`: what crosses the world <-> controller edge.
- :mod:`~cogbaxter.baxter.scene`: :func:`~cogbaxter.baxter.scene.build_scene`, the Bullet scene
  of the tables, the robot's bodies and its grippers, which the world's physics and a node's
  mind's eye both start from.

Nothing is imported here: import the module you need, so that the names load without the
compiled core.
"""
