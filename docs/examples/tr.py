# docs/examples/tr.py
from cogbaxter import tr

program = tr.load_file("python/cogbaxter/data/programs/two_arm_towers.qlg")
agent = tr.Agent(program)                          # or Agent(program, clock=my_clock)
agent.start_task("makeTower(left, [a, b], left_table)", "t1")
agent.set_percepts(["on_table(a, left_table)", "on_table(b, shared_table)"])
reaction = agent.react(now=0.0)
print([tr.format_term(a) for a in reaction.actions["t1"]])  # ['pickup(left, b, shared_table)']
print(agent.chain("t1")[-1])                       # place(left, b, shared_table, ...) rule 5 fired
