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
policies Π                 a :class:`~cogbaxter.hierarchy.PolicyFamily`: π_θ runs exactly the
                           set θ of requested tasks
policy selection λ         λ(T) = π_T; λ({}) = π⁰ runs the node's initial tasks
policy π_θ                 re-evaluates the tasks θ against the belief and returns the union
                           of their robotic actions, in world names, plus
                           :class:`RunningTasks` (θ), which only the node itself reads
action update γ            the belief after that re-evaluation: tasks started and killed,
                           chains and resource queue advanced, ``++`` updates applied
=========================  =================================================================

All progress is in the belief: the interpreter's per-task state is part of it, and γ advances
it. γ needs to know which tasks π_θ ran, so π_θ says so in its actions
(:class:`RunningTasks`); the connections below pass on :func:`robotic_actions` only. The
re-evaluation is a pure function of (θ, belief); γ repeats it from a small cache instead of
recomputing it.

Time comes from the injected ``clock`` when there is one, otherwise each observation update
advances it by ``period`` seconds.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from cogbaxter.hierarchy import (
    CognitiveLanguage,
    CognitiveNode,
    FiniteSet,
    LanguageError,
    OfType,
    Policy,
    PolicyFamily,
)
from cogbaxter.tr.agent import Agent, AgentState, Reaction
from cogbaxter.tr.naming import fact_to_term, term_to_action
from cogbaxter.tr.program import Program
from cogbaxter.tr.terms import format_term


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
        reaction: what the last re-evaluation reported (which chains changed, the errors it
            ended tasks with); None in a belief no action update has made yet.
    """

    state: AgentState
    time: float
    cycles: int = 0
    reaction: Reaction | None = None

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


@dataclass(frozen=True)
class RunningTasks:
    """The TR node's own action: the set of tasks its policy ran this cycle.

    Only the node's action update reads it; connections below take :func:`robotic_actions`.
    """

    tasks: frozenset[TaskRequest]


def robotic_actions(actions: frozenset[Any]) -> frozenset[tuple[str, ...]]:
    """The robot's part of the TR node's actions (everything but :class:`RunningTasks`)."""
    return frozenset(a for a in actions if not isinstance(a, RunningTasks))


Fact = tuple[str, ...]
"""A percept fact in world names, ``("on", "A", "B")``."""


class PerceptFilter:
    """The percepts a program declares: which facts its TR node can observe.

    A sensing function into a TR node passes the facts it reads through the filter, so that
    the node receives exactly the percepts its program declares (a world usually knows
    more, such as the arm-location percepts another program uses).

    Args:
        program: the loaded TR program.
    """

    def __init__(self, program: Program) -> None:
        self.declared = frozenset(
            key for key, info in program.symbols.relations.items() if info.kind == "percept"
        )

    def accepts(self, value: object) -> bool:
        """Whether ``value`` is a fact of a declared percept, with string arguments."""
        # Checked for every percept of every cycle: exact types first, the lookup last.
        return (
            type(value) is tuple
            and len(value) >= 1
            and all(type(part) is str for part in value)
            and (value[0], len(value) - 1) in self.declared
        )

    def __call__(self, facts: Iterable[Fact]) -> frozenset[Fact]:
        """The facts among ``facts`` that the program declares as percepts."""
        declared = self.declared
        return frozenset(fact for fact in facts if (fact[0], len(fact) - 1) in declared)


def tr_node(
    program: Program,
    name: str = "tr",
    *,
    requests: Iterable[TaskRequest] = (),
    initial: Iterable[TaskRequest] = (),
    period: float = 0.05,
    clock: Callable[[], float] | None = None,
) -> CognitiveNode[Any, Any, Any, Any]:
    """A cognitive node running ``program``.

    Args:
        program: the loaded TR program.
        name: the node's name in its hierarchy (``tr`` in the Baxter hierarchy).
        requests: every task the node may be asked to run (its task parameters T).
        initial: the tasks run when no task parameters arrive (π⁰), e.g. for a top node.
        period: seconds per cycle when there is no clock.
        clock: the time source, a zero-argument callable giving seconds.

    Raises:
        ValueError: for bad requests (unknown procedure, repeated name).
    """
    if not (math.isfinite(period) and period > 0):
        raise ValueError(f"period must be positive and finite, got {period}")
    initial_tasks = tuple(dict.fromkeys(initial))
    initial_set = frozenset(initial_tasks)
    accepted = tuple(dict.fromkeys([*requests, *initial_tasks]))
    names = [request.name for request in accepted]
    if len(set(names)) != len(names):
        raise ValueError(f"task requests must have distinct names, got {sorted(names)}")
    probe = Agent(program)
    for request in accepted:
        probe.start_task(request.call, request.name)  # validates the call
    accepted_set = frozenset(accepted)
    # Tasks start in the order they were accepted, whatever the order of the set that asks
    # for them: the resource queue serves tasks first come, first served.
    rank = {request: index for index, request in enumerate(accepted)}

    @functools.lru_cache(maxsize=4)
    def react(
        tasks: frozenset[TaskRequest], belief: TRBelief
    ) -> tuple[frozenset[tuple[str, ...]], TRBelief]:
        # Pure in (tasks, belief): beliefs are never modified, so caching by identity is safe,
        # and it saves γ repeating the evaluation π has just made.
        agent = Agent(program, state=belief.state.copy())
        wanted = {request.name: request for request in tasks}
        for running in list(agent.state.tasks):
            if running not in wanted:
                agent.kill_task(running)
        for request in sorted(tasks, key=rank.__getitem__):
            if request.name not in agent.state.tasks:
                agent.start_task(request.call, request.name)
        reaction = agent.react(belief.time)
        actions = frozenset(term_to_action(action) for action in reaction.action_set)
        return actions, TRBelief(agent.state, belief.time, belief.cycles, reaction)

    run_tasks: PolicyFamily[frozenset[TaskRequest], TRBelief, Any] = PolicyFamily(
        "run tasks",
        lambda tasks, belief: react(tasks, belief)[0] | {RunningTasks(tasks)},
        OfType(frozenset, accepted_set.issuperset, "sets of the accepted task requests"),
        label=lambda tasks: ", ".join(sorted(r.name for r in tasks)) or "none",
    )
    initial_policy = run_tasks(initial_set)

    def select(parameters: frozenset[TaskRequest]) -> Policy[TRBelief, Any]:
        return run_tasks(frozenset(parameters)) if parameters else initial_policy

    declared = PerceptFilter(program)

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

    def act(actions: frozenset[Any], belief: TRBelief) -> TRBelief:
        running = [a for a in actions if isinstance(a, RunningTasks)]
        if len(running) != 1:
            raise LanguageError(
                f"node {name!r}: its actions must name the tasks its policy ran "
                f"(one RunningTasks), got {sorted(map(repr, actions))}"
            )
        return react(running[0].tasks, belief)[1]

    language = CognitiveLanguage(
        belief_states=OfType(TRBelief, description="TR beliefs"),
        actions=OfType((tuple, RunningTasks), description="robotic actions and RunningTasks"),
        task_parameters=FiniteSet(accepted),
        observations=OfType(tuple, declared.accepts, "percepts the program declares"),
    )
    return CognitiveNode(
        name=name,
        language=language,
        initial_belief=TRBelief(AgentState(program.new_beliefs()), 0.0),
        initial_policy=initial_policy,
        policies=run_tasks,
        select_policy=select,
        observation_update=observe,
        action_update=act,
    )
