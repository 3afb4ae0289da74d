# docs/examples/data.py
from cogbaxter import data, tr

print(data.scenario_names())              # ('hostile', 'paper', 'poor_lighting', 'quiet', ...)
print(data.scenario_path("paper").name)   # paper.toml, in cogbaxter/data/worlds/
print(data.program_names())               # ('nilsson_tower', 'one_arm_towers', 'two_arm_towers')
program = tr.load_file(data.program_path("two_arm_towers"))
text = data.program_text("nilsson_tower")
print(data.urdf_path().name)              # baxter.urdf, in cogbaxter/data/
