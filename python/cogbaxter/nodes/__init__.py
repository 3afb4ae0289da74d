"""The nodes of the Baxter hierarchy above the world: the arm Controllers and the Spatial node."""
