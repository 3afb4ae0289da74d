"""The worlds the Baxter hierarchy acts in.

- :mod:`cogbaxter.world.layout`: the three tables and the arms' home poses (proven reachable).
- :mod:`cogbaxter.world.symbolic`: a symbolic blocks world, with no geometry or physics.
- The simulated Baxter world, N₀ of the hierarchy:
  :mod:`~cogbaxter.world.simulation` (:class:`BaxterWorld`: physics, arms, cameras, human),
  :mod:`~cogbaxter.world.scenario` (scenario files), :mod:`~cogbaxter.world.node` (the world
  as a cognitive node), :mod:`~cogbaxter.world.records` (what crosses its edges),
  :mod:`~cogbaxter.world.truth` (ground truth for tests and video),
  :mod:`~cogbaxter.world.human`, :mod:`~cogbaxter.world.robot`,
  :mod:`~cogbaxter.world.cameras`, :mod:`~cogbaxter.world.calibration`,
  :mod:`~cogbaxter.world.placement`, and :mod:`~cogbaxter.world.demo` (a one-node hierarchy
  on it).

Nothing is imported here, so that the symbolic world loads without the compiled core.
"""
