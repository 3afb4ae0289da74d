"""TR procedure semantics, point by point (reference manual sections 1.3, 6.4 and 4.10.8)."""

import pytest

from cogbaxter.tr import Agent, EvalError, format_term, load

DECLS = """\
def thing ::= a | b | c
tel_percept sees(thing), near(thing), ready()
tel_action go(thing), turn(thing), stop(), beep()
dyn noted(thing)
dyn counter(nat)
"""


def agent_for(body, clock=None):
    return Agent(load(DECLS + body, "sem.qlg"), clock=clock)


def acts(reaction, task="t"):
    return [format_term(a) for a in reaction.actions[task]]


def statuses(agent, task="t"):
    return [(f.rule, f.status) for f in agent.chain(task)]


NESTED = """\
tel top()
top() {
    sees(X) & near(X) ~> ()
    sees(X) ~> approach(X)
    true ~> turn(a)
}
tel approach(thing)
approach(X) {
    ready() ~> go(X), beep()
    true ~> go(X)
}
"""


def test_guards_are_tried_top_down_and_the_deepest_rule_acts():
    agent = agent_for(NESTED)
    agent.start_task("top()", "t")
    assert acts(agent.react(0.0)) == ["turn(a)"]
    agent.set_percepts(["sees(b)"])
    reaction = agent.react(1.0)
    assert acts(reaction) == ["go(b)"]
    assert statuses(agent) == [(2, "fired"), (2, "fired")]
    agent.set_percepts(["sees(b)", "ready()"])
    reaction = agent.react(2.0)
    assert sorted(acts(reaction)) == ["beep()", "go(b)"]
    assert statuses(agent) == [(2, "continued"), (1, "fired")]
    agent.set_percepts(["sees(b)", "ready()", "near(b)"])
    assert acts(agent.react(3.0)) == []
    assert statuses(agent) == [(1, "fired")]


def test_the_same_rule_with_other_values_is_refired_and_with_the_same_continued():
    agent = agent_for(NESTED)
    agent.start_task("top()", "t")
    agent.set_percepts(["sees(a)"])
    agent.react(0.0)
    agent.set_percepts(["sees(a)", "near(c)"])
    reaction = agent.react(1.0)
    assert statuses(agent) == [(2, "continued"), (2, "continued")]
    assert reaction.changed == frozenset() and reaction.rechained == frozenset()
    agent.set_percepts(["sees(c)"])
    reaction = agent.react(2.0)
    assert statuses(agent) == [(2, "refired"), (2, "fired")]
    assert acts(reaction) == ["go(c)"]
    assert reaction.started == {("go", "c")} and reaction.stopped == {("go", "a")}


def test_nothing_is_evaluated_unless_beliefs_change_or_a_timeout_falls_due():
    agent = agent_for(NESTED)
    agent.start_task("top()", "t")
    assert agent.react(0.0).rounds == 1
    assert agent.react(5.0).rounds == 0
    agent.set_percepts([])
    assert agent.react(6.0).rounds == 0  # nothing changed
    agent.set_percepts(["near(a)"])
    assert agent.react(7.0).rounds == 1


def test_or_while_keeps_a_rule_while_its_condition_holds_unless_an_earlier_rule_fires():
    agent = agent_for("""\
tel p()
p() {
    sees(c) ~> stop()
    sees(X) or_while near(X) ~> go(X)
    true ~> turn(a)
}
""")
    agent.start_task("p()", "t")
    agent.set_percepts(["sees(a)", "near(a)"])
    assert acts(agent.react(0.0)) == ["go(a)"]
    agent.set_percepts(["near(a)"])  # guard false, or_while true: continue
    assert acts(agent.react(1.0)) == ["go(a)"]
    assert statuses(agent) == [(2, "continued")]
    agent.set_percepts(["near(a)", "sees(b)"])  # guard true for b, but a's or_while holds
    assert acts(agent.react(2.0)) == ["go(a)"]
    agent.set_percepts(["near(a)", "sees(c)"])  # an earlier rule fires
    assert acts(agent.react(3.0)) == ["stop()"]
    agent.set_percepts([])
    assert acts(agent.react(4.0)) == ["turn(a)"]


def test_commit_while_overrides_earlier_rules_but_only_within_its_procedure():
    agent = agent_for("""\
tel top()
top() {
    ready() ~> beep()
    true ~> inner()
}
tel inner()
inner() {
    sees(c) ~> stop()
    sees(X) commit_while near(X) ~> go(X)
    true ~> turn(a)
}
""")
    agent.start_task("top()", "t")
    agent.set_percepts(["sees(a)", "near(a)"])
    assert acts(agent.react(0.0)) == ["go(a)"]
    agent.set_percepts(["near(a)", "sees(c)"])  # an earlier rule of inner: committed
    assert acts(agent.react(1.0)) == ["go(a)"]
    agent.set_percepts(["near(a)", "sees(c)", "ready()"])  # a higher level still wins
    assert acts(agent.react(2.0)) == ["beep()"]


def test_min_time_keeps_a_rule_for_its_duration_then_refires_it():
    agent = agent_for("""\
tel p()
p() {
    sees(X) or_while min_time 5 ~> go(X)
    true ~> turn(a)
}
""")
    agent.start_task("p()", "t")
    agent.set_percepts(["sees(b)"])
    assert acts(agent.react(0.0)) == ["go(b)"]
    assert agent.next_timeout == 5.0
    agent.set_percepts([])
    assert acts(agent.react(2.0)) == ["go(b)"]  # held by min_time
    reaction = agent.react(5.0)  # the timeout falls due
    assert reaction.rounds == 1 and acts(reaction) == ["turn(a)"]
    agent.set_percepts(["sees(c)"])
    agent.react(6.0)
    reaction = agent.react(11.0)  # expired, guard still true: refire
    assert statuses(agent) == [(1, "refired")]
    assert agent.next_timeout == 16.0


def test_timed_sequences_step_and_repeat_or_persist_on_an_open_last_step():
    agent = agent_for("""\
tel p()
p() {
    ready() ~> [go(a):2, turn(b):3, stop()]
    true ~> [go(c):1, beep():1]
}
""")
    agent.start_task("p()", "t")
    timeline = []
    for now in [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]:
        timeline.append(acts(agent.react(now)))
    assert timeline == [
        ["go(c)"],
        ["go(c)"],
        ["beep()"],
        ["beep()"],
        ["go(c)"],
        ["go(c)"],
        ["beep()"],
    ]
    agent.set_percepts(["ready()"])
    assert acts(agent.react(3.5)) == ["go(a)"]
    assert [f.step for f in agent.chain("t")] == [1]
    assert acts(agent.react(5.5)) == ["turn(b)"]
    assert acts(agent.react(8.5)) == ["stop()"]
    assert agent.next_timeout is None
    assert acts(agent.react(100.0)) == ["stop()"]


def test_updates_run_after_every_task_has_been_re_evaluated():
    agent = agent_for("""\
tel writer()
writer() {
    noted(a) ~> ()
    true ~+> remember([noted(a)])
}
tel reader()
reader() {
    noted(a) ~> go(a)
    true ~> turn(a) ++ remember([noted(b)])
}
""")
    # Without tel_atomic procedures the newest task is evaluated first.
    agent.start_task("reader()", "r")
    agent.start_task("writer()", "w")
    reaction = agent.react(0.0)
    assert reaction.rounds == 2
    # In the first round the reader did not see the writer's update yet...
    assert "noted(b)" in [format_term(f) for f in agent.beliefs()]
    # ...and in the second it did.
    assert acts(reaction, "r") == ["go(a)"]


def test_forget_and_forget_remember():
    agent = agent_for("""\
tel p()
p() {
    counter(2) ~> stop()
    counter(1) ~+> forget_remember([counter(_)], [counter(2)])
    sees(a) ~+> forget([noted(_)]) ; remember([counter(1)])
    true ~> ()
}
""")
    agent.remember(["noted(a)", "noted(b)"])
    agent.start_task("p()", "t")
    agent.set_percepts(["sees(a)"])
    reaction = agent.react(0.0)
    assert acts(reaction) == ["stop()"]
    beliefs = [format_term(f) for f in agent.beliefs()]
    assert "counter(2)" in beliefs and "counter(1)" not in beliefs
    assert not any(b.startswith("noted") for b in beliefs)


def test_a_task_with_no_rule_to_fire_ends_with_an_error_and_the_others_carry_on():
    agent = agent_for("""\
tel fussy()
fussy() {
    sees(a) ~> go(a)
}
tel steady()
steady() {
    true ~> beep()
}
""")
    agent.start_task("fussy()", "f")
    agent.start_task("steady()", "s")
    agent.set_percepts(["sees(a)", "near(b)"])
    agent.react(0.0)
    agent.set_percepts(["near(b)"])
    reaction = agent.react(1.0)
    (error,) = reaction.errors
    assert error.task == "f" and format_term(error.call) == "fussy()"
    assert "no rule of fussy() fires" in str(error) and "near(b)" in str(error)
    assert error.beliefs == ("near(b)",)
    assert agent.task_names == ("s",)
    assert reaction.stopped == {("go", "a")}
    assert acts(reaction, "s") == ["beep()"]


def test_killed_tasks_stop_and_started_tasks_begin_at_the_next_reaction():
    agent = agent_for(NESTED)
    agent.start_task("top()", "t")
    agent.react(0.0)
    agent.kill_task("t")
    reaction = agent.react(1.0)
    assert reaction.stopped == {("turn", "a")} and "t" in reaction.changed
    assert agent.task_names == ()
    with pytest.raises(ValueError, match="no task named"):
        agent.kill_task("t")


def test_task_introspection():
    agent = agent_for("""\
tel p(thing)
p(X) {
    task(Other, p(Y)) & Other \\= X & Y \\= X ~> go(Y)
    true ~> ()
}
""")
    agent.start_task("p(a)", "a")
    reaction = agent.react(0.0)
    assert acts(reaction, "a") == []
    agent.start_task("p(b)", "b")
    reaction = agent.react(1.0)
    assert acts(reaction, "a") == ["go(b)"] and acts(reaction, "b") == ["go(a)"]


def test_time_comes_from_an_injected_clock():
    now = [0.0]
    agent = agent_for(
        """\
tel p()
p() {
    ready() or_while min_time 1 ~> beep()
    true ~> stop()
}
""",
        clock=lambda: now[0],
    )
    agent.start_task("p()", "t")
    agent.set_percepts(["ready()"])
    assert acts(agent.react()) == ["beep()"]
    agent.set_percepts([])
    now[0] = 0.5
    assert acts(agent.react()) == ["beep()"]
    now[0] = 1.0
    assert acts(agent.react()) == ["stop()"]
    now[0] = 0.9
    with pytest.raises(ValueError, match="time went backwards"):
        agent.react()
    with pytest.raises(ValueError, match="needs the time"):
        agent_for("tel q()\nq() { true ~> () }\n").react()


def test_tasks_are_calls_of_declared_procedures_with_arguments_of_their_types():
    agent = agent_for("tel p(thing)\np(X) { true ~> go(X) }\n")
    with pytest.raises(ValueError, match="not of type thing"):
        agent.start_task("p(z)")
    with pytest.raises(ValueError, match="not a TR procedure"):
        agent.start_task("q()")
    name = agent.start_task("p(a)")
    assert name == "task1"
    with pytest.raises(ValueError, match="in use"):
        agent.start_task("p(b)", name)


def test_bad_percepts_are_rejected():
    agent = agent_for("tel p()\np() { true ~> () }\n")
    with pytest.raises(ValueError, match="not of type thing"):
        agent.set_percepts(["sees(z)"])
    with pytest.raises(ValueError, match="not a declared percept"):
        agent.set_percepts(["flies(a)"])
    with pytest.raises(ValueError, match="dyn fact, not a percept"):
        agent.set_percepts(["noted(a)"])
    with pytest.raises(Exception, match="expected a ground term"):
        agent.set_percepts(["sees(X)"])


def test_terms_built_in_python_work_like_parsed_ones():
    agent = agent_for(NESTED)
    functor = "".join(["se", "es"])  # a string Python has not interned
    agent.start_task(("top",), "t")
    agent.set_percepts([(functor, "b")])
    assert acts(agent.react(0.0)) == ["go(b)"]
    with pytest.raises(ValueError, match="not a ground term"):
        agent.set_percepts([("sees", True)])


def test_an_update_that_remembers_an_ill_typed_fact_is_an_error():
    agent = agent_for("""\
counter(0)
tel p()
p() {
    counter(N) & N > 5 ~> ()
    counter(N) & M = N - 1 ~+> forget_remember([counter(N)], [counter(M)])
}
""")
    agent.start_task("p()", "t")
    with pytest.raises(EvalError, match="not of type nat"):
        agent.react(0.0)
