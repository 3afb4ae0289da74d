"""A parking run: the hierarchy under update for some cycles, and what each cycle did.

``cogbaxter run parking`` (:mod:`cogbaxter.cli.parking`) runs it, prints :func:`summary` (and
:func:`table`) and draws the run with :func:`cogbaxter.examples.parking.chart.chart`.
"""

from __future__ import annotations

from dataclasses import dataclass

from cogbaxter.examples.parking.hierarchy import TARGET, ParkingSettings, parking_hierarchy
from cogbaxter.examples.parking.world import Gaussian
from cogbaxter.hierarchy import ActiveHierarchy, Recorder, update


@dataclass(frozen=True)
class Step:
    """One cycle of a parking run, as the table and the plot show it.

    Attributes:
        step: the cycle number, from 0.
        true_position: the car's distance at the start of the cycle (what the sensors saw).
        estimate: N₁'s belief after the sensing update.
        state: N₂'s belief after the sensing update.
        command: N₂'s actions.
        move: the actuator setting N₀ applied.
    """

    step: int
    true_position: float
    estimate: Gaussian
    state: str
    command: frozenset[str]
    move: float


def simulate(settings: ParkingSettings, steps: int, trace: list[Step] | None = None) -> list[Step]:
    """Runs ``steps`` update cycles and returns what each one did.

    Args:
        settings: the run.
        steps: update cycles to run.
        trace: the list to append each cycle's :class:`Step` to (a new one by default). It
            grows cycle by cycle, so a caller whose run is interrupted (Ctrl-C) keeps every
            complete cycle.
    """
    x = ActiveHierarchy.initial(parking_hierarchy(settings))
    recorder = Recorder()
    trace = [] if trace is None else trace
    for k in range(steps):
        position = x["world"].belief.position
        x = update(x, recorder)
        cycle = recorder.cycles[-1]
        trace.append(
            Step(
                step=k,
                true_position=position,
                estimate=cycle["estimator"].sensed_belief,
                state=cycle["symbolic"].sensed_belief,
                command=cycle["symbolic"].actions,
                move=next(iter(cycle["world"].actions)),
            )
        )
    return trace


def parked(trace: list[Step], settle: int = 20) -> bool:
    """Whether the car ends in the target interval and has stayed there since it first
    arrived (allowing ``settle`` cycles for the estimate to catch up with an overshoot)."""
    low, high = TARGET
    inside = [low <= s.true_position <= high for s in trace]
    if True not in inside:
        return False
    return all(inside[min(inside.index(True) + settle, len(inside) - 1) :])


def table(trace: list[Step]) -> str:
    """The run as a fixed-width table, one row per cycle."""
    rows = [
        f"{'step':>5} {'true x':>8} {'estimate':>17} {'N2 state':>10} {'N2 acts':>8} {'move':>6}"
    ]
    for s in trace:
        command = ",".join(sorted(s.command)) or "-"
        rows.append(
            f"{s.step:>5} {s.true_position:>8.4f} {s.estimate.mean:>8.4f} ± {s.estimate.std:<6.4f}"
            f" {s.state:>10} {command:>8} {s.move:>+6.2f}"
        )
    return "\n".join(rows)


def summary(trace: list[Step]) -> str:
    """One line: steps, the final true distance and the final estimate ± σ."""
    last = trace[-1]
    verdict = "parked" if parked(trace) else "NOT parked"
    return (
        f"parking: {len(trace)} steps, final true distance {last.true_position:.4f} m, "
        f"estimate {last.estimate.mean:.4f} ± {last.estimate.std:.4f} m, {verdict} "
        f"in [{TARGET[0]}, {TARGET[1]}] m"
    )
