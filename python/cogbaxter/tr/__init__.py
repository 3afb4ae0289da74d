"""The TR language: a TeleoR-compatible, multi-tasking teleo-reactive interpreter.

Load a program, start tasks, feed percepts, react::

    from cogbaxter import tr

    program = tr.load_file("towers.qlg")          # every load-time error, or a Program
    agent = tr.Agent(program)
    agent.start_task("makeTower(left, [a, b], left_table)", "t1")
    agent.set_percepts(["on_table(a, left_table)", "on_table(b, shared_table)"])
    reaction = agent.react(now=0.0)                # re-evaluates what is due at t = 0
    reaction.actions["t1"]                          # (('pickup', 'left', 'b', 'shared_table'),)
    agent.chain("t1")                              # the fired rules, outermost call first

The stages, each in its own module: :mod:`~cogbaxter.tr.lexer`, :mod:`~cogbaxter.tr.parser`
(building :mod:`~cogbaxter.tr.tree`), :mod:`~cogbaxter.tr.symbols` and
:mod:`~cogbaxter.tr.checker` (load-time checks), :mod:`~cogbaxter.tr.compiler` (the
deductive engine, compiling relations to Python), :mod:`~cogbaxter.tr.evaluator` (TR
procedures), :mod:`~cogbaxter.tr.scheduler` (resources) and :mod:`~cogbaxter.tr.agent`.
Run-time terms are described in :mod:`~cogbaxter.tr.terms`.
"""

from cogbaxter.tr.agent import (
    Agent,
    AgentState,
    Firing,
    Reaction,
    ResourceState,
    TaskError,
    TaskState,
)
from cogbaxter.tr.program import (
    Program,
    ProgramError,
    Skipped,
    Summary,
    TermError,
    check_text,
    load,
    load_file,
)
from cogbaxter.tr.runtime import EvalError
from cogbaxter.tr.terms import (
    NIL,
    QString,
    Term,
    format_term,
    list_items,
    make_list,
    to_python,
)

__all__ = [
    "NIL",
    "Agent",
    "AgentState",
    "EvalError",
    "Firing",
    "Program",
    "ProgramError",
    "QString",
    "Reaction",
    "ResourceState",
    "Skipped",
    "Summary",
    "TaskError",
    "TaskState",
    "Term",
    "TermError",
    "check_text",
    "format_term",
    "list_items",
    "load",
    "load_file",
    "make_list",
    "to_python",
]
