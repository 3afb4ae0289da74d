"""The parking example (Section 3's running example) end to end."""

import math

import cv2
import numpy as np
import pytest

from cogbaxter.cli import main as cli
from cogbaxter.examples.parking import ParkingSettings, parking_hierarchy
from cogbaxter.examples.parking.estimator import fuse, observation_update
from cogbaxter.examples.parking.hierarchy import TARGET, classify
from cogbaxter.examples.parking.scenario import parked, simulate
from cogbaxter.examples.parking.world import CameraLaser, CarSensors, Gaussian
from cogbaxter.hierarchy import ActiveHierarchy, LanguageError, Recorder, update


@pytest.mark.parametrize("seed", range(100))
def test_the_car_parks_from_any_start_and_stays_parked(seed):
    start = float(np.random.default_rng(1000 + seed).uniform(0.05, 2.0))
    trace = simulate(ParkingSettings(start=start, sensors=CarSensors(seed=seed)), 300)
    assert parked(trace), f"start {start:.3f} m: ended at {trace[-1].true_position:.3f} m"
    low, high = TARGET
    assert all(low <= s.true_position <= high for s in trace[-60:])
    assert trace[-1].state == "on_target"


def test_the_fused_variance_is_the_inverse_variance_sum_not_the_printed_formula():
    prior, c, laser = Gaussian(1.0, 0.1), Gaussian(1.2, 0.02), Gaussian(1.1, 0.005)
    fused = fuse(prior, CameraLaser(c, laser))
    assert fused.std == pytest.approx((1 / 0.1**2 + 1 / 0.02**2 + 1 / 0.005**2) ** -0.5)
    printed = c.std**2 * laser.std**2 * prior.std**2 / (c.std**2 + laser.std**2 + prior.std**2)
    assert not math.isclose(fused.std, printed, rel_tol=0.1)
    # The paper's mean formula, which is right.
    num = c.mean * prior.std**2 * laser.std**2 + laser.mean * prior.std**2 * c.std**2
    num += prior.mean * c.std**2 * laser.std**2
    den = prior.std**2 * laser.std**2 + prior.std**2 * c.std**2 + c.std**2 * laser.std**2
    assert fused.mean == pytest.approx(num / den)


def test_sigma_shrinks_under_observation_and_grows_with_each_move():
    settings = ParkingSettings(start=1.0)
    x = ActiveHierarchy.initial(parking_hierarchy(settings))
    recorder = Recorder()
    for _ in range(50):
        prior = x["estimator"].belief
        x = update(x, recorder)
        sensed = recorder.cycles[-1]["estimator"].sensed_belief
        assert sensed.std < prior.std
        assert x["estimator"].belief.std == pytest.approx(sensed.std + settings.growth)
    assert observation_update(frozenset(), Gaussian(0.5, 0.1)) == Gaussian(0.5, 0.1)


def test_the_symbolic_state_is_phi12_of_the_belief_at_every_step():
    x = ActiveHierarchy.initial(parking_hierarchy(ParkingSettings(start=0.05)))
    recorder = Recorder()
    for _ in range(150):
        x = update(x, recorder)
    states = set()
    for cycle in recorder.cycles:
        estimate = cycle["estimator"].sensed_belief
        assert cycle["symbolic"].sensed_belief == classify(estimate.mean)
        states.add(cycle["symbolic"].sensed_belief)
    assert states == {"too_close", "on_target"}


def test_phi12_boundaries():
    assert classify(0.1999) == "too_close"
    assert classify(0.2) == classify(0.25) == classify(0.3) == "on_target"
    assert classify(0.3001) == "too_far"


def test_the_world_rejects_contradictory_actuator_settings():
    world = parking_hierarchy(ParkingSettings()).node("world")
    with pytest.raises(LanguageError, match="contradictory actuator settings"):
        world.policy_for(frozenset({0.01, -0.01}))


def test_same_seed_same_run_other_seed_other_run():
    def final(seed):
        return simulate(ParkingSettings(start=1.3, sensors=CarSensors(seed=seed)), 80)[-1]

    assert final(3) == final(3)
    assert final(3) != final(4)


def test_command_line_prints_table_summary_and_writes_the_plot(tmp_path, capsys):
    png = tmp_path / "run.png"
    assert (
        cli(["run", "parking", "--start", "0.6", "--steps", "60", "--table", "--plot", str(png)])
        == 0
    )
    out = capsys.readouterr().out.splitlines()
    assert out[0].split()[:3] == ["step", "true", "x"]
    assert len([line for line in out if line[:5].strip().isdigit()]) == 60
    assert out[-2].startswith("parking: 60 steps, final true distance")
    image = cv2.imread(str(png))
    assert image is not None and image.shape[0] > 300 and image.shape[1] > 500


def test_command_line_rejects_bad_options(capsys):
    with pytest.raises(SystemExit) as exited:
        cli(["run", "parking", "--steps", "0"])
    assert exited.value.code == 2
    assert "--steps" in capsys.readouterr().err
