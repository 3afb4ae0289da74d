"""The recorded runs: program, tasks, initial world and human script of every golden trace."""

from __future__ import annotations

from dataclasses import dataclass

from .world import WorldSpec

__all__ = ["RUNS", "RunSpec"]


@dataclass(frozen=True)
class RunSpec:
    """One recording.

    Attributes:
        name: the trace file's stem.
        program: the program file, relative to the oracle folder.
        tasks: (task name, TeleoR call) pairs started at time 0 in this order.
        world: the initial world and the human script.
        steps: percept steps to record.
        description: what the run exercises.
        paced: deliver step k at ``k * period`` seconds of wall-clock time (needed when the
            program has timers); otherwise steps follow each other as soon as the agent is idle
            and their times are nominal.
        period: seconds between steps.
    """

    name: str
    program: str
    tasks: tuple[tuple[str, str], ...]
    world: WorldSpec
    steps: int
    description: str
    paced: bool = False
    period: float = 1.0


NILSSON = "nilsson_tower.qlg"
ONE_ARM = "one_arm_towers.qlg"
TWO_ARM = "two_arm_towers.qlg"
TIMED = "timed_guard.qlg"
CAUTIOUS = "cautious_deliveries.qlg"

TWO_ARM_REACH = {"left": ["left_table", "shared_table"], "right": ["right_table", "shared_table"]}
ONE_ARM_REACH = {"hand": ["work_table"]}
PASSIVE = ["watch", "wave", "rest"]

RUNS: tuple[RunSpec, ...] = (
    RunSpec(
        name="nilsson_tower.plain",
        program=NILSSON,
        tasks=(("tower", "make_tower([a, b, c, d])"),),
        world=WorldSpec(vocabulary="nilsson", initial={"table": [["c", "a"], ["b"], ["d", "e"]]}),
        steps=24,
        description="Build a four-block tower from three stacks; no interference.",
    ),
    RunSpec(
        name="nilsson_tower.undo",
        program=NILSSON,
        tasks=(("tower", "make_tower([a, b, c, d])"),),
        world=WorldSpec(
            vocabulary="nilsson",
            initial={"table": [["a", "b", "c", "d"]]},
            script=(
                {"at": 9, "move": "c", "to": "table:table"},
                {"at": 24, "add": "e", "to": "block:a"},
            ),
        ),
        steps=40,
        description="Reverse a stack; the human takes a placed block off the tower, later "
        "drops a new block on it.",
    ),
    RunSpec(
        name="nilsson_tower.snatch",
        program=NILSSON,
        tasks=(("tower", "make_tower([e, d, c, b, a])"),),
        world=WorldSpec(
            vocabulary="nilsson",
            initial={"table": [["b", "e"], ["a"], ["c", "d"], ["f"], ["g"]]},
            script=(
                {"at": 3, "snatch": "hand", "to": "block:a"},
                {"at": 12, "remove": "f"},
                {"at": 14, "move": "g", "to": "block:b"},
            ),
        ),
        steps=36,
        description="Five-block tower; the human snatches the held block and drops it where "
        "it is in the way, removes an unrelated block and covers part of the tower.",
    ),
    RunSpec(
        name="one_arm_towers.plain",
        program=ONE_ARM,
        tasks=(("t1", "make_tower(hand, [a, b, c])"), ("t2", "make_tower(hand, [d, e, f])")),
        world=WorldSpec(
            vocabulary="arms",
            reach=ONE_ARM_REACH,
            initial={"work_table": [["c", "d"], ["f", "a"], ["e", "b"]]},
        ),
        steps=28,
        description="Two towers, one arm: the tasks take turns at the arm, one atomic move "
        "or unpiling at a time, first come first served.",
    ),
    RunSpec(
        name="one_arm_towers.meddle",
        program=ONE_ARM,
        tasks=(("t1", "make_tower(hand, [a, b, c])"), ("t2", "make_tower(hand, [d, e, f])")),
        world=WorldSpec(
            vocabulary="arms",
            reach=ONE_ARM_REACH,
            initial={"work_table": [["c", "d"], ["f", "a"], ["e", "b"]]},
            script=(
                {"at": 13, "move": "b", "to": "table:work_table"},
                {"at": 17, "add": "g", "to": "block:e"},
                {"at": 27, "snatch": "hand", "to": "block:e"},
            ),
        ),
        steps=40,
        description="As plain, while the human undoes a placed block, covers a partial tower "
        "and drops the held block on the other tower.",
    ),
    RunSpec(
        name="one_arm_towers.three",
        program=ONE_ARM,
        tasks=(
            ("t1", "make_tower(hand, [a, b])"),
            ("t2", "make_tower(hand, [c, d])"),
            ("t3", "make_tower(hand, [e, f])"),
        ),
        world=WorldSpec(
            vocabulary="arms",
            reach=ONE_ARM_REACH,
            initial={"work_table": [["b", "e"], ["d", "a"], ["f", "c"]]},
            script=({"at": 13, "add": "h", "to": "block:f"},),
        ),
        steps=32,
        description="Three tasks queue for the one arm (first-in first-out); a new block "
        "lands on a tower base.",
    ),
    RunSpec(
        name="two_arm_towers.plain",
        program=TWO_ARM,
        tasks=(
            ("t1", "make_tower([a, b, c], left_table)"),
            ("t2", "make_tower([d, e, f], right_table)"),
        ),
        world=WorldSpec(
            vocabulary="arms",
            reach=TWO_ARM_REACH,
            initial={
                "left_table": [["d", "a"]],
                "right_table": [["b", "f"], ["c"]],
                "shared_table": [["e"]],
            },
        ),
        steps=38,
        description="A tower on each home table; blocks on the wrong side go through the "
        "shared table, fetched by the other arm.",
    ),
    RunSpec(
        name="two_arm_towers.three",
        program=TWO_ARM,
        tasks=(
            ("t1", "make_tower([a, b, c], left_table)"),
            ("t2", "make_tower([d, e], right_table)"),
            ("t3", "make_tower([f, g, h], shared_table)"),
        ),
        world=WorldSpec(
            vocabulary="arms",
            reach=TWO_ARM_REACH,
            initial={
                "left_table": [["e", "h"], ["b"]],
                "right_table": [["g", "a"], ["c", "d"]],
                "shared_table": [["f"]],
            },
            script=(
                {"at": 11, "snatch": "right", "to": "table:left_table"},
                {"at": 20, "move": "b", "to": "table:right_table"},
            ),
            duration=1,
        ),
        steps=34,
        description="Three towers, one per table, actions taking one step; the human takes a "
        "block from the right arm and puts it where it is needed (help), then carries a "
        "block to the wrong side (hindrance).",
    ),
    RunSpec(
        name="two_arm_towers.sixteen",
        program=TWO_ARM,
        tasks=(
            ("t1", "make_tower([a, b, c, d, e], left_table)"),
            ("t2", "make_tower([f, g, h, i, j], right_table)"),
            ("t3", "make_tower([k, l, m, n, o, p], shared_table)"),
        ),
        world=WorldSpec(
            vocabulary="arms",
            reach=TWO_ARM_REACH,
            initial={
                "left_table": [["e", "j", "a"], ["p", "o"], ["c"]],
                "right_table": [["d", "n"], ["i", "h", "b"], ["m"]],
                "shared_table": [["f", "k", "g"], ["l"]],
            },
            duration=1,
        ),
        steps=48,
        description="Sixteen blocks, three towers, actions taking one step: the scene the "
        "reaction-time figure is measured on.",
    ),
    RunSpec(
        name="timed_guard.watch",
        program=TIMED,
        tasks=(("guard", "guard_block(a)"),),
        world=WorldSpec(
            vocabulary="nilsson",
            initial={"table": [["a"], ["b"], ["c"], ["d", "e"]]},
            script=(
                {"at": 3, "move": "c", "to": "block:a"},
                {"at": 12, "move": "e", "to": "block:a"},
                {"at": 13, "move": "b", "to": "block:e"},
            ),
            passive_actions=PASSIVE,
        ),
        steps=24,
        paced=True,
        description="Blocks dropped on the guarded block are watched for 2.5 s (commit_while "
        "min_time), then removed (or_while keeps the removal going while the block is held); "
        "a timed sequence waves when idle.",
    ),
    RunSpec(
        name="timed_guard.flicker",
        program=TIMED,
        tasks=(("guard", "guard_block(a)"),),
        world=WorldSpec(
            vocabulary="nilsson",
            initial={"table": [["a"], ["b"], ["c"]]},
            script=(
                {"at": 2, "move": "b", "to": "block:a"},
                {"at": 3, "move": "b", "to": "table:table"},
                {"at": 6, "move": "c", "to": "block:a"},
                {"at": 11, "snatch": "hand", "to": "block:a"},
            ),
            passive_actions=PASSIVE,
        ),
        steps=18,
        paced=True,
        description="A block put on the guarded block and taken away at once: the committed "
        "watch outlasts it, then its seen fact is forgotten. The second block is snatched from "
        "the arm and dropped back on the guarded block: already seen, it is removed at once.",
    ),
    RunSpec(
        name="timed_guard.idle",
        program=TIMED,
        tasks=(("guard", "guard_block(b)"),),
        world=WorldSpec(
            vocabulary="nilsson",
            initial={"table": [["b"], ["a"], ["c", "d"]]},
            script=({"at": 5, "move": "d", "to": "block:b"},),
            passive_actions=PASSIVE,
        ),
        steps=20,
        paced=True,
        description="The whole timed sequence (wave high 1.5 s, wave low 2 s, then rest) runs "
        "out before a block arrives.",
    ),
    RunSpec(
        name="cautious_deliveries.cross",
        program=CAUTIOUS,
        tasks=(
            ("t1", "deliver(a, right_table)"),
            ("t2", "deliver(e, right_table)"),
            ("t3", "deliver(c, left_table)"),
        ),
        world=WorldSpec(
            vocabulary="arms",
            reach=TWO_ARM_REACH,
            initial={"left_table": [["a", "b"]], "right_table": [["c"], ["d", "e"]]},
        ),
        steps=24,
        description="Cross deliveries through the shared table. The user-defined overlap keeps "
        "t2 (right arm at its own table) waiting while t1's left arm works over the shared "
        "table, where the default intersection test would let them run together.",
    ),
    RunSpec(
        name="cautious_deliveries.queue",
        program=CAUTIOUS,
        tasks=(
            ("t1", "deliver(a, shared_table)"),
            ("t2", "deliver(b, shared_table)"),
            ("t3", "deliver(c, left_table)"),
            ("t4", "deliver(d, right_table)"),
        ),
        world=WorldSpec(
            vocabulary="arms",
            reach=TWO_ARM_REACH,
            initial={"left_table": [["a"], ["d"]], "right_table": [["b", "c"]]},
        ),
        steps=28,
        description="Four deliveries queue for arms and tables; first-in first-out order "
        "under the cautious overlap.",
    ),
    RunSpec(
        name="cautious_deliveries.meddle",
        program=CAUTIOUS,
        tasks=(("t1", "deliver(a, right_table)"), ("t2", "deliver(f, left_table)")),
        world=WorldSpec(
            vocabulary="arms",
            reach=TWO_ARM_REACH,
            initial={"left_table": [["a"], ["b"]], "right_table": [["f", "g"]]},
            script=(
                {"at": 3, "snatch": "left", "to": "table:right_table"},
                {"at": 12, "move": "b", "to": "block:f"},
            ),
        ),
        steps=22,
        description="The human completes a delivery by hand (snatching the block) and later "
        "covers the other task's block.",
    ),
)
