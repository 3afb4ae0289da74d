"""``cogbaxter run parking``: the paper's running example; prints a summary, draws the run.

The run is :func:`cogbaxter.examples.parking.scenario.simulate`; the chart is
:func:`cogbaxter.examples.parking.chart.chart` (it needs ``cogbaxter[plots]``).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from cogbaxter import plots
from cogbaxter.cli import arguments
from cogbaxter.cli.output import interrupted
from cogbaxter.examples.parking.hierarchy import ParkingSettings
from cogbaxter.examples.parking.scenario import Step, simulate, summary, table
from cogbaxter.examples.parking.world import CarSensors


def parser() -> argparse.ArgumentParser:
    """The scenario's options."""
    parser = argparse.ArgumentParser(
        prog="cogbaxter run parking",
        description="The paper's running example: a car parks 0.2-0.3 m from a wall.",
    )
    parser.add_argument(
        "--start",
        type=arguments.bounded_float(0.0, 1000.0),
        default=0.8,
        help="true initial distance, m",
    )
    parser.add_argument(
        "--steps", type=arguments.bounded_int(1, 10**6), default=300, help="update cycles to run"
    )
    parser.add_argument(
        "--seed", type=arguments.seed, default=0, help="seed of all sensor and motion noise"
    )
    parser.add_argument(
        "--camera-std",
        type=arguments.bounded_float(1e-6, 10.0),
        default=CarSensors.camera_std,
        metavar="M",
    )
    parser.add_argument(
        "--laser-std",
        type=arguments.bounded_float(1e-6, 10.0),
        default=CarSensors.laser_std,
        metavar="M",
    )
    parser.add_argument("--table", action="store_true", help="print every cycle")
    parser.add_argument(
        "--plot",
        type=arguments.writable_file(plots.FORMATS),
        default=Path("out/parking.png"),
        metavar="FILE",
        help="where to draw the run, .png, .pdf or .svg (default: %(default)s; needs "
        f"matplotlib: {plots.INSTALL})",
    )
    parser.add_argument("--no-plot", action="store_true", help="draw no chart")
    return parser


def main(argv: Sequence[str]) -> int:
    """Runs the scenario; returns the exit status."""
    args = parser().parse_args(argv)
    sensors = CarSensors(camera_std=args.camera_std, laser_std=args.laser_std, seed=args.seed)
    trace: list[Step] = []
    try:
        simulate(ParkingSettings(start=args.start, sensors=sensors), args.steps, trace)
    except KeyboardInterrupt:
        if trace:
            _report(trace, args)
        return interrupted(f"{len(trace)} of {args.steps} steps completed")
    _report(trace, args)
    return 0


def _report(trace: list[Step], args: argparse.Namespace) -> None:
    if args.table:
        print(table(trace))
    print(summary(trace))
    if not args.no_plot:
        # Imported here: the chart needs matplotlib, which the rest does not.
        from cogbaxter.examples.parking.chart import save_chart  # noqa: PLC0415

        print(f"parking: plot written to {save_chart(trace, args.plot)}")
