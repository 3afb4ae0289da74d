"""Small PNG charts drawn with OpenCV: stacked panels of lines, bands and step series.

Enough for the scenarios' plots (estimates with uncertainty bands, symbolic states over time)
without a plotting library. Colours are RGB tuples.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np

Color = tuple[int, int, int]

BLUE: Color = (31, 119, 180)
ORANGE: Color = (255, 127, 14)
GREEN: Color = (44, 160, 44)
RED: Color = (214, 39, 40)
GREY: Color = (127, 127, 127)
BLACK: Color = (0, 0, 0)

_FONT = cv2.FONT_HERSHEY_SIMPLEX
_MARGIN_LEFT, _MARGIN_RIGHT, _GAP = 110, 30, 50


def nice_ticks(low: float, high: float, count: int = 6) -> list[float]:
    """Round tick values (1, 2 or 5 times a power of ten apart) covering [low, high]."""
    if not high > low:
        return [low]
    raw = (high - low) / max(count - 1, 1)
    power = 10 ** math.floor(math.log10(raw))
    step = next(m * power for m in (1, 2, 5, 10) if m * power >= raw)
    first = math.ceil(low / step - 1e-9) * step
    return [first + k * step for k in range(int((high - first) / step + 1e-9) + 1)]


@dataclass
class _Item:
    kind: str
    xs: np.ndarray
    ys: np.ndarray
    color: Color
    label: str = ""
    extra: np.ndarray | None = None
    alpha: float = 1.0


@dataclass
class Panel:
    """One chart panel: a y axis (numeric, or categorical when ``categories`` is given)."""

    title: str
    ylabel: str = ""
    categories: Sequence[str] = ()
    weight: float = 1.0
    items: list[_Item] = field(default_factory=list)

    def line(self, xs: Sequence[float], ys: Sequence[float], color: Color, label: str = "") -> None:
        """A polyline through the points."""
        self.items.append(_Item("line", np.asarray(xs, float), np.asarray(ys, float), color, label))

    def band(
        self,
        xs: Sequence[float],
        low: Sequence[float],
        high: Sequence[float],
        color: Color,
        *,
        label: str = "",
        alpha: float = 0.25,
    ) -> None:
        """A translucent band between two curves."""
        self.items.append(
            _Item(
                "band",
                np.asarray(xs, float),
                np.asarray(low, float),
                color,
                label,
                np.asarray(high, float),
                alpha,
            )
        )

    def span(
        self, low: float, high: float, color: Color, label: str = "", alpha: float = 0.15
    ) -> None:
        """A translucent horizontal stripe across the panel, from y = low to y = high."""
        self.items.append(
            _Item("span", np.array([]), np.array([low, high], float), color, label, alpha=alpha)
        )

    def steps(
        self, xs: Sequence[float], values: Sequence[str], color: Color, label: str = ""
    ) -> None:
        """A step series of categorical values (each one of ``categories``)."""
        index = {c: k for k, c in enumerate(self.categories)}
        ys = np.array([index[v] for v in values], float)
        self.items.append(_Item("steps", np.asarray(xs, float), ys, color, label))

    def _y_range(self) -> tuple[float, float]:
        if self.categories:
            return -0.5, len(self.categories) - 0.5
        values = [
            np.concatenate([i.ys, i.extra]) if i.extra is not None else i.ys for i in self.items
        ]
        data = np.concatenate([v for v in values if v.size]) if values else np.array([0.0, 1.0])
        low, high = float(np.min(data)), float(np.max(data))
        pad = 0.05 * (high - low or 1.0)
        return low - pad, high + pad


class Chart:
    """Panels stacked vertically over a shared x axis."""

    def __init__(self, title: str, xlabel: str, width: int = 1100, height: int = 800) -> None:
        self.title, self.xlabel = title, xlabel
        self.width, self.height = width, height
        self.panels: list[Panel] = []

    def panel(
        self, title: str, ylabel: str = "", categories: Sequence[str] = (), weight: float = 1.0
    ) -> Panel:
        """Adds a panel below the existing ones and returns it."""
        panel = Panel(title, ylabel, tuple(categories), weight)
        self.panels.append(panel)
        return panel

    def render(self) -> np.ndarray:
        """The chart as an RGB image (height, width, 3) uint8."""
        image = np.full((self.height, self.width, 3), 255, np.uint8)
        cv2.putText(image, self.title, (_MARGIN_LEFT, 32), _FONT, 0.75, BLACK, 2, cv2.LINE_AA)
        xs = [i.xs for p in self.panels for i in p.items if i.xs.size]
        x_low = float(min(x.min() for x in xs)) if xs else 0.0
        x_high = float(max(x.max() for x in xs)) if xs else 1.0
        top, bottom = 80, self.height - 60
        usable = bottom - top - _GAP * (len(self.panels) - 1)
        total = sum(p.weight for p in self.panels) or 1.0
        y = top
        for k, panel in enumerate(self.panels):
            h = int(usable * panel.weight / total)
            last = k == len(self.panels) - 1
            self._draw_panel(image, panel, (y, y + h), (x_low, x_high), last)
            y += h + _GAP
        return image

    def save(self, path: str | Path) -> Path:
        """Renders the chart and writes it as a PNG; returns the path."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        if not cv2.imwrite(str(path), cv2.cvtColor(self.render(), cv2.COLOR_RGB2BGR)):
            raise OSError(f"{path}: could not write the PNG")
        return path

    def _draw_panel(
        self,
        image: np.ndarray,
        panel: Panel,
        rows: tuple[int, int],
        x_range: tuple[float, float],
        last: bool,
    ) -> None:
        frame = _Frame(_MARGIN_LEFT, self.width - _MARGIN_RIGHT, *rows, *x_range, *panel._y_range())
        for item in panel.items:
            if item.kind in ("band", "span"):
                _fill(image, frame, item)
        for item in panel.items:
            if item.kind in ("line", "steps"):
                _stroke(image, frame, item)
        _axes(image, frame, panel, self.xlabel if last else "")
        _legend(image, frame, [i for i in panel.items if i.label])


@dataclass(frozen=True)
class _Frame:
    """A panel's pixel rectangle and the data ranges it shows."""

    x0: int
    x1: int
    y0: int
    y1: int
    x_low: float
    x_high: float
    y_low: float
    y_high: float

    def px(self, x: np.ndarray | float) -> np.ndarray:
        span = (self.x_high - self.x_low) or 1.0
        return np.asarray(self.x0 + (np.asarray(x) - self.x_low) / span * (self.x1 - self.x0))

    def py(self, y: np.ndarray | float) -> np.ndarray:
        span = (self.y_high - self.y_low) or 1.0
        return np.asarray(self.y1 - (np.asarray(y) - self.y_low) / span * (self.y1 - self.y0))


def _text(
    image: np.ndarray, text: str, origin: tuple[int, int], scale: float = 0.45, color: Color = BLACK
) -> None:
    cv2.putText(image, text, origin, _FONT, scale, color, 1, cv2.LINE_AA)


def _fill(image: np.ndarray, f: _Frame, item: _Item) -> None:
    overlay = image.copy()
    if item.kind == "band":
        assert item.extra is not None
        upper = np.stack([f.px(item.xs), f.py(item.extra)], axis=1)
        lower = np.stack([f.px(item.xs), f.py(item.ys)], axis=1)[::-1]
        polygon = np.concatenate([upper, lower]).round().astype(np.int32)
    else:
        ya, yb = np.clip(f.py(item.ys), f.y0, f.y1).round().astype(int)
        polygon = np.array([[f.x0, ya], [f.x1, ya], [f.x1, yb], [f.x0, yb]], np.int32)
    cv2.fillPoly(overlay, [polygon], item.color, cv2.LINE_AA)
    cv2.addWeighted(overlay, item.alpha, image, 1 - item.alpha, 0, dst=image)


def _stroke(image: np.ndarray, f: _Frame, item: _Item) -> None:
    xs, ys = item.xs, item.ys
    if item.kind == "steps":
        xs, ys = np.repeat(xs, 2)[1:], np.repeat(ys, 2)[:-1]
    points = np.stack([f.px(xs), f.py(ys)], axis=1).round().astype(np.int32)
    cv2.polylines(image, [points], False, item.color, 2, cv2.LINE_AA)


def _axes(image: np.ndarray, f: _Frame, panel: Panel, xlabel: str) -> None:
    cv2.rectangle(image, (f.x0, f.y0), (f.x1, f.y1), BLACK, 1)
    cv2.putText(image, panel.title, (f.x0, f.y0 - 8), _FONT, 0.55, BLACK, 1, cv2.LINE_AA)
    if panel.categories:
        ticks = [(float(k), c) for k, c in enumerate(panel.categories)]
    else:
        ticks = [(v, f"{v:g}") for v in nice_ticks(f.y_low, f.y_high)]
    for value, text in ticks:
        row = round(float(f.py(value)))
        cv2.line(image, (f.x0 - 5, row), (f.x0, row), BLACK, 1)
        width = cv2.getTextSize(text, _FONT, 0.45, 1)[0][0]
        _text(image, text, (f.x0 - 8 - width, row + 5))
    if panel.ylabel:
        _text(image, panel.ylabel, (8, f.y0 + 14), color=GREY)
    for value in nice_ticks(f.x_low, f.x_high, 8):
        col = round(float(f.px(value)))
        cv2.line(image, (col, f.y1), (col, f.y1 + 5), BLACK, 1)
        if xlabel:
            width = cv2.getTextSize(f"{value:g}", _FONT, 0.45, 1)[0][0]
            _text(image, f"{value:g}", (col - width // 2, f.y1 + 22))
    if xlabel:
        _text(image, xlabel, ((f.x0 + f.x1) // 2 - 40, f.y1 + 45), 0.5)


def _legend(image: np.ndarray, f: _Frame, items: list[_Item]) -> None:
    col = f.x1 - 10
    for item in reversed(items):
        col -= cv2.getTextSize(item.label, _FONT, 0.45, 1)[0][0] + 30
        cv2.rectangle(image, (col, f.y0 + 10), (col + 18, f.y0 + 20), item.color, -1)
        _text(image, item.label, (col + 24, f.y0 + 20))
