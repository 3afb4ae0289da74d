"""``cogbaxter run parking``: run the parking example, print a summary, plot the run."""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

from cogbaxter import plot
from cogbaxter.examples.parking.hierarchy import TARGET, ParkingSettings, parking_hierarchy
from cogbaxter.examples.parking.symbolic import STATES
from cogbaxter.examples.parking.world import CarSensors, Gaussian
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


def simulate(settings: ParkingSettings, steps: int) -> list[Step]:
    """Runs ``steps`` update cycles and returns what each one did."""
    x = ActiveHierarchy.initial(parking_hierarchy(settings))
    recorder = Recorder()
    positions = []
    for _ in range(steps):
        positions.append(x["world"].belief.position)
        x = update(x, recorder)
    return [
        Step(
            step=k,
            true_position=position,
            estimate=cycle["estimator"].sensed_belief,
            state=cycle["symbolic"].sensed_belief,
            command=cycle["symbolic"].actions,
            move=next(iter(cycle["world"].actions)),
        )
        for k, (position, cycle) in enumerate(zip(positions, recorder.cycles, strict=True))
    ]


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


def chart(trace: list[Step]) -> plot.Chart:
    """True position, estimate with a ±2σ band, and the symbolic state over time."""
    steps = [s.step for s in trace]
    means = [s.estimate.mean for s in trace]
    stds = [s.estimate.std for s in trace]
    figure = plot.Chart("Parking: the cognitive hierarchy of Figure 2(b)", "step")
    distance = figure.panel("distance to the wall", "metres", weight=2.0)
    distance.span(*TARGET, plot.GREEN, label="target")
    distance.band(
        steps,
        [m - 2 * d for m, d in zip(means, stds, strict=True)],
        [m + 2 * d for m, d in zip(means, stds, strict=True)],
        plot.ORANGE,
        label="+-2 sigma",
    )
    distance.line(steps, means, plot.ORANGE, "N1 estimate")
    distance.line(steps, [s.true_position for s in trace], plot.BLUE, "true")
    sigma = figure.panel("N1 standard deviation", "metres")
    sigma.line(steps, stds, plot.ORANGE, "sigma")
    state = figure.panel("N2 symbolic state", categories=STATES)
    state.steps(steps, [s.state for s in trace], plot.RED, "N2 belief")
    return figure


def main(argv: list[str]) -> int:
    """Entry point of ``cogbaxter run parking``."""
    parser = argparse.ArgumentParser(
        prog="cogbaxter run parking",
        description="The paper's running example: a car parks 0.2-0.3 m from a wall.",
    )
    parser.add_argument("--start", type=float, default=0.8, help="true initial distance, m")
    parser.add_argument("--steps", type=int, default=300, help="update cycles to run")
    parser.add_argument("--seed", type=int, default=0, help="seed of all sensor and motion noise")
    parser.add_argument("--camera-std", type=float, default=CarSensors.camera_std, metavar="M")
    parser.add_argument("--laser-std", type=float, default=CarSensors.laser_std, metavar="M")
    parser.add_argument("--table", action="store_true", help="print every cycle")
    parser.add_argument(
        "--plot",
        type=Path,
        default=Path("out/parking.png"),
        metavar="PNG",
        help="where to write the plot (default: %(default)s)",
    )
    parser.add_argument("--no-plot", action="store_true", help="write no plot")
    args = parser.parse_args(argv)
    if args.start < 0 or args.steps < 1 or args.camera_std <= 0 or args.laser_std <= 0:
        parser.error("--start must be >= 0, --steps >= 1 and the standard deviations > 0")
    sensors = CarSensors(camera_std=args.camera_std, laser_std=args.laser_std, seed=args.seed)
    trace = simulate(ParkingSettings(start=args.start, sensors=sensors), args.steps)
    if args.table:
        print(table(trace))
    print(summary(trace))
    if not args.no_plot:
        print(f"parking: plot written to {chart(trace).save(args.plot)}")
    return 0
