# docs/examples/thermostat.py
from cogbaxter.hierarchy import (ActiveHierarchy, CognitiveHierarchy, CognitiveNode,
                                 Connection, Policy, run)

heat = {on: Policy(f"heater {on}", lambda s, on=on: frozenset({on})) for on in (True, False)}
room = CognitiveNode(name="room", initial_belief=15.0, initial_policy=heat[False],
                     policies=heat.values(), select_policy=lambda t: heat[True in t],
                     observation_update=lambda o, s: s,
                     action_update=lambda a, s: s + (0.5 if True in a else -0.1))
want = Policy("hold 20", lambda s: frozenset({s < 20.0}))
thermostat = CognitiveNode(name="thermostat", initial_belief=0.0, initial_policy=want,
                           observation_update=lambda o, s: max(o, default=s))
h = CognitiveHierarchy([room, thermostat], room,
                       [Connection("room", "thermostat", lambda s: frozenset({s}), frozenset)])
print(run(ActiveHierarchy.initial(h), 60).belief("room"))   # about 20
