"""What the shipped scenarios build and run, apart from the command line that drives them.

- :mod:`.symbolic_run`: tower-building runs of a TR node over the symbolic blocks world.
- :mod:`.world_run`: an open-loop run of the simulated Baxter world that writes frames.

The parking example lives in :mod:`cogbaxter.examples.parking`; the command line that runs
them all is :mod:`cogbaxter.cli`.
"""
