"""The parking run drawn with matplotlib, and the message when matplotlib is missing."""

import sys

import cv2
import pytest

from cogbaxter.cli import main
from cogbaxter.examples.parking import ParkingSettings
from cogbaxter.examples.parking.chart import chart, save_chart
from cogbaxter.examples.parking.scenario import simulate
from cogbaxter.plots import PlotsUnavailableError


def test_the_chart_is_written_as_a_png_without_a_display(tmp_path, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    trace = simulate(ParkingSettings(start=0.9), 80)
    path = save_chart(trace, tmp_path / "sub" / "parking.png")
    image = cv2.imread(str(path))
    assert image is not None and image.shape == (800, 1100, 3)
    # Not a blank canvas: the curves and the target band colour a good part of it.
    assert (image.std(axis=2) > 30).mean() > 0.01


def test_the_chart_has_three_panels_with_the_run_on_them():
    trace = simulate(ParkingSettings(start=0.05), 40)
    figure = chart(trace)
    distance, sigma, state = figure.axes
    true = distance.get_lines()[1]
    assert list(true.get_ydata()) == [s.true_position for s in trace]
    assert list(sigma.get_lines()[0].get_ydata()) == [s.estimate.std for s in trace]
    assert [t.get_text() for t in state.get_yticklabels()] == [
        "too_close",
        "on_target",
        "too_far",
    ]


@pytest.mark.parametrize("suffix", [".svg", ".pdf"])
def test_other_formats_follow_the_extension(tmp_path, suffix):
    path = save_chart(simulate(ParkingSettings(), 10), tmp_path / f"run{suffix}")
    head = path.read_bytes()[:5]
    assert head == (b"%PDF-" if suffix == ".pdf" else b"<?xml")


def test_without_matplotlib_the_message_says_how_to_install_it(tmp_path, monkeypatch, capsys):
    for name in [m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib now fails
    png = tmp_path / "parking.png"
    with pytest.raises(PlotsUnavailableError, match=r"pip install cogbaxter\[plots\]"):
        chart(simulate(ParkingSettings(), 5))
    assert main(["run", "parking", "--steps", "5", "--plot", str(png)]) == 1
    captured = capsys.readouterr()
    assert captured.out.startswith("parking: 5 steps")  # the run itself still reports
    assert captured.err.strip() == (
        "cogbaxter: charts need matplotlib, which is not installed: pip install cogbaxter[plots]"
    )
    assert not png.exists()
    assert main(["run", "parking", "--steps", "5", "--no-plot"]) == 0
