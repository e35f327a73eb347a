"""The simulation page without a browser (`railsym simulate --view`): its frames are the
run's own samples at the stated rate, its q the run's states and its forces the run's
histories at those frames, in the scene's wheel order; a diverged run carries its event;
the page is self-contained and stays under 2 MB at the frame cap. The browser tests are
in test_viewer_browser.py."""

import re

import numpy as np
import pytest
from conftest import embedded_data, needs_compiler

import railsym
from railsym.errors import InputError
from railsym.nonlinear import NonlinearVehicle, results, simulate
from railsym.present import scene as drawing
from railsym.present import viewer
from railsym.present.output import OutputFolder

KMH = railsym.KMH


def test_frames_are_the_samples_nearest_each_frame_time_and_the_last():
    time = np.arange(2001) / 200.0  # 10 s at 200 samples a second
    shown, rate = viewer.frames(time, frame_rate=50.0)
    assert rate == 50.0 and len(shown) == 10 * 50 + 1
    assert time[shown] == pytest.approx(np.arange(len(shown)) / 50.0)
    uneven = time[:1997]  # 9.98 s: the last frame time is not a multiple of 1/50 s
    shown, _ = viewer.frames(uneven, frame_rate=50.0)
    assert shown[-1] == len(uneven) - 1 and np.all(np.diff(shown) > 0)


def test_a_long_run_is_shown_at_a_lower_rate_within_the_cap():
    time = np.arange(100_001) / 1000.0  # 100 s at 1 kHz
    shown, rate = viewer.frames(time, frame_rate=50.0, max_frames=400)
    assert len(shown) <= 400 and rate < 50.0
    assert np.diff(time[shown])[:-1] == pytest.approx(1 / rate, abs=1e-3)


def test_samples_sparser_than_the_frames_are_each_shown_once():
    time = np.arange(101) / 10.0
    shown, _ = viewer.frames(time, frame_rate=50.0)
    assert shown.tolist() == list(range(101))


@pytest.mark.parametrize(
    "options, says", [({"frame_rate": 0.0}, "frame rate"), ({"max_frames": 1}, "max_frames")]
)
def test_bad_frame_options_are_refused(options, says):
    with pytest.raises(InputError, match=says):
        viewer.frames(np.arange(10.0), **options)


@pytest.fixture(scope="module")
def run():
    """icf37 at 200 km/h for 10 s, a 3 mm kick, the default saturating creep."""
    coach = NonlinearVehicle(railsym.load("icf37"), creep="shen-hedrick-elkins", friction=0.4)
    return simulate(coach, speed=200 * KMH, duration=10.0, kick=3e-3)


@pytest.fixture(scope="module")
def columns(run):
    return results.histories(run)


@needs_compiler
def test_the_page_plays_the_runs_own_states_and_forces(run, columns):
    data = viewer.simulation_data(run, columns=columns)
    history = data["history"]
    shown, rate = viewer.frames(run.time)
    assert len(history["time_s"]) == len(shown) == 501 and history["frame_rate_hz"] == rate
    assert history["time_s"] == pytest.approx(run.time[shown], abs=1e-6)
    assert data["coordinates"] == list(run.vehicle.coordinates)
    q = np.array(history["q"])
    assert q.shape == (501, run.vehicle.n)
    assert q == pytest.approx(run.states[shown, : run.vehicle.n], abs=0.5e-6 + 1e-12)
    leading = data["coordinates"].index("front_leading_wheelset.y")
    lateral = columns["front_leading_wheelset.lateral_mm"][shown] * 1e-3
    assert q[:, leading] == pytest.approx(lateral, abs=0.5e-6 + 1e-12)  # smooth track
    scene = drawing.scene(run.vehicle.linear)
    assert [w["contact"] for w in history["wheels"]] == [w.contact for w in scene.wheels]
    for wheel in history["wheels"]:
        for force in ("Q_kN", "Y_kN"):
            expected = columns[f"{wheel['contact']}.{force}"][shown]
            assert wheel[force] == pytest.approx(expected, abs=0.005 + 1e-9), wheel["contact"]
    assert history["speed_km_h"] == pytest.approx([200.0] * 501)
    assert history["event"] is None and history["run"]["contact"] == "cone on knife edge"


@needs_compiler
def test_the_page_is_self_contained_and_small(run, columns, tmp_path):
    path = viewer.write_simulation_page(run, OutputFolder(tmp_path), columns=columns)
    html = path.read_text()
    assert path.name == "simulation.html" and 'data-page="simulation"' in html
    assert not re.search(r"https?://|\bsrc=|\bhref=|@import|url\(", html)
    for script in ("viewer.js", "modes.js", "simulation.js"):
        assert "</" not in (viewer.PAGE / script).read_text()  # they are inlined in <script>
    assert html.count("<script") == 2
    assert embedded_data(html)["history"]["time_s"][-1] == pytest.approx(10.0)
    assert "function setFrame" in html and "function selectMode" not in html
    assert path.stat().st_size < 300_000
    print(f"icf37, 10 s at 50 frames/s: {path.stat().st_size / 1e3:.0f} kB")


@needs_compiler
def test_a_run_at_the_frame_cap_stays_under_two_megabytes(tmp_path):
    coach = NonlinearVehicle(railsym.load("icf37"), creep="shen-hedrick-elkins", friction=0.4)
    duration = 1.2 * viewer.MAX_FRAMES / viewer.FRAME_RATE_HZ
    sim = simulate(coach, speed=200 * KMH, duration=duration, kick=3e-3)
    path = viewer.write_simulation_page(sim, OutputFolder(tmp_path))
    history = embedded_data(path.read_text())["history"]
    assert viewer.MAX_FRAMES - 1 <= len(history["time_s"]) <= viewer.MAX_FRAMES
    assert history["frame_rate_hz"] < viewer.FRAME_RATE_HZ
    assert path.stat().st_size < 2_000_000
    print(f"icf37, {duration:g} s, {viewer.MAX_FRAMES} frames: {path.stat().st_size / 1e3:.0f} kB")


@needs_compiler
def test_a_diverged_run_carries_its_event_to_the_last_frame():
    """The free wheelset is unstable at every speed (test_simulate_cli): its run stops."""
    free = NonlinearVehicle(railsym.load("wheelset_free"), creep="linear")
    sim = simulate(free, speed=100 * KMH, duration=20.0, kick=2e-3)
    assert sim.diverged
    history = viewer.simulation_data(sim)["history"]
    assert history["event"] == sim.event.as_dict()
    assert history["time_s"][-1] == pytest.approx(sim.time[-1], abs=1e-6)
    assert history["time_s"][-1] < 20.0
