# docs/examples/tower.py
import numpy as np
from cogbaxter.spatial import Scene

scene = Scene()                                          # 240 Hz substeps
scene.add_table("shared_table", np.eye(4), size=[0.6, 0.9, 0.05])   # top at z = 0.025
for letter, z in (("A", 0.06), ("B", 0.12)):             # two 5 cm cubes, let go just above
    X_WorldBlock = np.eye(4)
    X_WorldBlock[:3, 3] = (0.0, 0.0, z)
    scene.add_block(letter, X_WorldBlock)
scene.step(240)                                          # one simulated second
print(sorted((s.upper, s.lower) for s in scene.supports()))   # [('A', 'shared_table'), ('B', 'A')]
