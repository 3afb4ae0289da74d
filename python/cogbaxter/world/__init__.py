"""The simulated Baxter world (N0) and its workspace layout."""
