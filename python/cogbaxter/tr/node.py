"""The TR node: a TeleoR program as a cognitive node of the formalism (Definition 1).

=========================  =================================================================
formalism                  TR node
=========================  =================================================================
belief state s             :class:`TRBelief`: the agent state (percept and remembered facts,
                           every task's call chain, the resource queue) and the time
observations O             percept facts in world names, ``("on", "A", "B")``: the complete
                           set each cycle; the node works out what changed
observation update τ       the percepts replace the previous ones; the time moves on
task parameters T          :class:`TaskRequest`\\ s: the tasks a node above (or the user) wants
                           running. Like actions they are durative: a task runs while it is
                           requested, starts when it first is and is killed when it no longer is
policy selection λ         the policy that runs exactly the requested tasks (λ({}) = π⁰ runs
                           the node's initial tasks)
policy π                   re-evaluates the running tasks against the belief and returns the
                           union of their robotic actions, in world names
action update γ            the belief after that re-evaluation: tasks started and killed,
                           chains and resource queue advanced, ``++`` updates applied
=========================  =================================================================

All progress is in the belief: the interpreter's per-task state is part of it, and γ advances
it. Both π and γ are pure; γ needs the re-evaluation π made, which depends on the selected
policy's task set, so π remembers it on the belief it was given (a value derived from that
belief alone, never reused for another one) and γ takes it from there.

Time comes from the injected ``clock`` when there is one, otherwise each observation update
advances it by ``period`` seconds.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from cogbaxter.hierarchy import (
    ANYTHING,
    CognitiveLanguage,
    CognitiveNode,
    FiniteSet,
    LanguageError,
    OfType,
    Policy,
)
from cogbaxter.tr.agent import Agent, AgentState
from cogbaxter.tr.naming import fact_to_term, term_to_action
from cogbaxter.tr.program import Program
from cogbaxter.tr.terms import format_term

_MAX_ENUMERATED = 10


@dataclass(frozen=True)
class TaskRequest:
    """A task a node above asks the TR node to run.

    Attributes:
        name: the task's name (unique among the requests).
        call: its procedure call in TeleoR syntax, e.g. ``makeTower(left, [a, b], left_table)``.
    """

    name: str
    call: str


@dataclass(frozen=True, eq=False)
class TRBelief:
    """The TR node's belief: the interpreter's complete state at a time.

    The state is never modified once the belief exists; every update makes a new belief.

    Attributes:
        state: the agent state (belief store, tasks and their call chains, resource queue).
        time: the time of the belief, seconds.
        cycles: observation updates so far.
    """

    state: AgentState
    time: float
    cycles: int = 0
    _reactions: dict[frozenset[TaskRequest], tuple[frozenset[tuple[str, ...]], TRBelief]] = field(
        default_factory=dict, repr=False
    )

    @property
    def tasks(self) -> tuple[str, ...]:
        """The running tasks' names."""
        return tuple(self.state.tasks)

    def actions_by_task(self) -> dict[str, tuple[str, ...]]:
        """Each running task's current robotic actions, in TeleoR syntax."""
        return {
            name: tuple(format_term(a) for a in task.actions)
            for name, task in self.state.tasks.items()
        }


def _subsets(requests: tuple[TaskRequest, ...]) -> Iterable[frozenset[TaskRequest]]:
    for size in range(len(requests) + 1):
        for chosen in itertools.combinations(requests, size):
            yield frozenset(chosen)


def tr_node(
    program: Program,
    name: str = "tr",
    *,
    requests: Iterable[TaskRequest] = (),
    initial: Iterable[TaskRequest] = (),
    task_sets: Iterable[Iterable[TaskRequest]] | None = None,
    period: float = 0.05,
    clock: Callable[[], float] | None = None,
) -> CognitiveNode[Any, Any, Any, Any]:
    """A cognitive node running ``program``.

    Args:
        program: the loaded TR program.
        name: the node's name in its hierarchy (``tr`` in the Baxter hierarchy).
        requests: every task the node may be asked to run (its task parameters T).
        initial: the tasks run when no task parameters arrive (π⁰), e.g. for a top node.
        task_sets: the sets of requests that may be asked for at once (one policy each);
            by default every subset of ``requests`` (at most 10 requests).
        period: seconds per cycle when there is no clock.
        clock: the time source, a zero-argument callable giving seconds.

    Raises:
        ValueError: for bad requests (unknown procedure, repeated name) or too many requests
            to enumerate their subsets.
    """
    if period <= 0:
        raise ValueError(f"period must be positive, got {period}")
    initial_set = frozenset(initial)
    accepted = tuple(dict.fromkeys([*requests, *initial_set]))
    names = [request.name for request in accepted]
    if len(set(names)) != len(names):
        raise ValueError(f"task requests must have distinct names, got {sorted(names)}")
    probe = Agent(program)
    for request in accepted:
        probe.start_task(request.call, request.name)  # validates the call
    if task_sets is None:
        if len(accepted) > _MAX_ENUMERATED:
            raise ValueError(
                f"{len(accepted)} requests: pass task_sets, the combinations that may be requested"
            )
        sets = set(_subsets(accepted))
    else:
        sets = {frozenset(chosen) for chosen in task_sets} | {frozenset()}
    sets.add(initial_set)

    def react(
        tasks: frozenset[TaskRequest], belief: TRBelief
    ) -> tuple[frozenset[tuple[str, ...]], TRBelief]:
        found = belief._reactions.get(tasks)  # what π already computed for this belief
        if found is not None:
            return found
        agent = Agent(program, state=belief.state.copy())
        wanted = {request.name: request for request in tasks}
        for running in list(agent.state.tasks):
            if running not in wanted:
                agent.kill_task(running)
        for request in tasks:
            if request.name not in agent.state.tasks:
                agent.start_task(request.call, request.name)
        reaction = agent.react(belief.time)
        actions = frozenset(term_to_action(action) for action in reaction.action_set)
        found = (actions, TRBelief(agent.state, belief.time, belief.cycles))
        belief._reactions[tasks] = found
        return found

    def policy_for(tasks: frozenset[TaskRequest]) -> Policy[TRBelief, tuple[str, ...]]:
        label = ", ".join(sorted(request.name for request in tasks)) or "none"
        return Policy(f"run tasks: {label}", lambda belief: react(tasks, belief)[0])

    policies = {tasks: policy_for(tasks) for tasks in sets}
    initial_policy = policies[initial_set]

    def select(parameters: frozenset[TaskRequest]) -> Policy[TRBelief, tuple[str, ...]]:
        if not parameters:
            return initial_policy
        policy = policies.get(frozenset(parameters))
        if policy is None:
            raise LanguageError(
                f"node {name!r}: the task set "
                f"{sorted(r.name for r in parameters)} is not one it accepts"
            )
        return policy

    declared = {
        (key[0], key[1])
        for key, info in program.symbols.relations.items()
        if info.kind == "percept"
    }

    def percept(value: object) -> bool:
        return (
            isinstance(value, tuple)
            and len(value) >= 1
            and isinstance(value[0], str)
            and (value[0], len(value) - 1) in declared
            and all(isinstance(arg, str) for arg in value[1:])
        )

    def observe(percepts: frozenset[tuple[str, ...]], belief: TRBelief) -> TRBelief:
        state = belief.state.copy()
        agent = Agent(program, state=state)
        try:
            agent.set_percepts([fact_to_term(fact) for fact in sorted(percepts)])
        except ValueError as exc:
            raise LanguageError(f"node {name!r}: {exc}") from exc
        now = (
            float(clock())
            if clock is not None
            else (belief.time + period if belief.cycles else 0.0)
        )
        return TRBelief(state, now, belief.cycles + 1)

    def act(actions: frozenset[tuple[str, ...]], belief: TRBelief) -> TRBelief:
        for chosen, after in reversed(list(belief._reactions.values())):  # latest π first
            if chosen == actions:
                return after
        current = frozenset(
            TaskRequest(n, format_term(t.call)) for n, t in belief.state.tasks.items()
        )
        chosen, after = react(current, belief)
        if chosen != actions:
            raise LanguageError(
                f"node {name!r}: the actions {sorted(actions)} are not what "
                "its program chose for this belief"
            )
        return after

    language = CognitiveLanguage(
        belief_states=OfType(TRBelief, description="TR beliefs"),
        actions=ANYTHING,
        task_parameters=FiniteSet(accepted),
        observations=OfType(tuple, percept, "percepts the program declares"),
    )
    return CognitiveNode(
        name=name,
        language=language,
        initial_belief=TRBelief(AgentState(program.new_beliefs()), 0.0),
        initial_policy=initial_policy,
        policies=policies.values(),
        select_policy=select,
        observation_update=observe,
        action_update=act,
    )
