"""The parking run as a matplotlib figure: distance, the estimate's σ and N₂'s state.

Needs matplotlib (``pip install cogbaxter[plots]``); see :mod:`cogbaxter.plots`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from cogbaxter import plots
from cogbaxter.examples.parking.hierarchy import TARGET
from cogbaxter.examples.parking.scenario import Step
from cogbaxter.examples.parking.symbolic import STATES


def chart(trace: Sequence[Step]) -> Any:
    """True position, the estimate with a ±2σ band, σ, and the symbolic state over time.

    Returns:
        The matplotlib figure.

    Raises:
        PlotsUnavailableError: without matplotlib.
        ValueError: for an empty trace.
    """
    if not trace:
        raise ValueError("a chart needs at least one step")
    plt = plots.pyplot()
    steps = [s.step for s in trace]
    means = [s.estimate.mean for s in trace]
    stds = [s.estimate.std for s in trace]
    figure, (distance, sigma, state) = plt.subplots(
        3, 1, sharex=True, figsize=(11, 8), height_ratios=(2, 1, 1), layout="constrained"
    )
    figure.suptitle("Parking: the cognitive hierarchy of Figure 2(b)")
    distance.axhspan(*TARGET, color="tab:green", alpha=0.2, label="target")
    distance.fill_between(
        steps,
        [m - 2 * d for m, d in zip(means, stds, strict=True)],
        [m + 2 * d for m, d in zip(means, stds, strict=True)],
        color="tab:orange",
        alpha=0.25,
        label="±2σ",
    )
    distance.plot(steps, means, color="tab:orange", label="N₁ estimate")
    distance.plot(steps, [s.true_position for s in trace], color="tab:blue", label="true")
    distance.set_ylabel("distance to the wall (m)")
    distance.legend(loc="upper right")
    sigma.plot(steps, stds, color="tab:orange", label="σ")
    sigma.set_ylabel("N₁ σ (m)")
    level = {name: k for k, name in enumerate(STATES)}
    state.step(steps, [level[s.state] for s in trace], where="post", color="tab:red")
    state.set_yticks(range(len(STATES)), STATES)
    state.set_ylabel("N₂ state")
    state.set_xlabel("step")
    for axes in (distance, sigma, state):
        axes.grid(alpha=0.3)
    return figure


def save_chart(trace: Sequence[Step], path: Path) -> Path:
    """Draws :func:`chart` into ``path`` (PNG, PDF or SVG by its extension).

    Raises:
        PlotsUnavailableError: without matplotlib.
        OSError: if the file cannot be written.
    """
    return plots.save(chart(trace), path)
