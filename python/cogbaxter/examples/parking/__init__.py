"""The paper's running example (Section 3): a self-driving car parks 0.2-0.3 m from a wall.

Three nodes: N₀ the simulated car (:mod:`.world`), N₁ a stochastic node tracking the car's
distance to the wall with a Kalman filter (:mod:`.estimator`), and N₂ a symbolic node that
decides whether the car is too far, too close or on target (:mod:`.symbolic`), connected as in
Figure 2(b) (:mod:`.hierarchy`). ``cogbaxter run parking`` runs it (:mod:`.scenario`).
"""

from cogbaxter.examples.parking.hierarchy import ParkingSettings, parking_hierarchy

__all__ = ["ParkingSettings", "parking_hierarchy"]
