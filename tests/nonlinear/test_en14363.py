"""Running stability as EN 14363 judges it (railsym.nonlinear.assessment): the limits
against their formulas worked by hand, the band-pass against the Butterworth response in
closed form, sliding windows in metres of track on a speed ramp, the ICF coach passing
below its critical speed and failing on a hunting limit cycle, and railsym simulate's
report of it."""

import numpy as np
import pytest
from conftest import needs_compiler, vehicle

from railsym.errors import InputError, ParameterError
from railsym.nonlinear.assessment import (
    FILTER_ORDER,
    STEP_M,
    WINDOW_M,
    assess,
    band_about,
    band_pass,
    bogie_acceleration_rms_limit,
    bogies,
    sliding_rms,
    static_wheel_loads,
    sum_y_rms_limit_kn,
)
from railsym.nonlinear.inputs import SpeedProfile
from railsym.nonlinear.simulate import simulate
from railsym.nonlinear.system import NonlinearVehicle
from railsym.units import KMH

RATE_HZ = 200.0


def test_the_limits_are_the_formulas_worked_by_hand():
    """(sum Y)rms,lim = alpha (10 + 2 Q0/3)/2: Q0 = 60 kN gives (10 + 40)/2 = 25 kN,
    with alpha = 0.85 21.25 kN; (y'')rms,lim = (12 - m/5)/2: 5 t gives 5.5 m/s^2, 10 t
    5 m/s^2. Values outside their domain are refused, naming the quantity."""
    assert sum_y_rms_limit_kn(60.0) == pytest.approx(25.0, rel=1e-12)
    assert sum_y_rms_limit_kn(60.0, alpha=0.85) == pytest.approx(21.25, rel=1e-12)
    assert bogie_acceleration_rms_limit(5.0) == pytest.approx(5.5, rel=1e-12)
    assert bogie_acceleration_rms_limit(10.0) == pytest.approx(5.0, rel=1e-12)
    for bad in (0.0, -1.0, np.nan):
        with pytest.raises(ParameterError, match="static wheel load"):
            sum_y_rms_limit_kn(bad)
    with pytest.raises(ParameterError, match="alpha"):
        sum_y_rms_limit_kn(60.0, alpha=1.5)
    for bad in (0.0, 60.0, np.inf):
        with pytest.raises(ParameterError, match="bogie mass"):
            bogie_acceleration_rms_limit(bad)


def test_the_coach_limits_come_from_its_weight_and_its_bogie_masses():
    """icf37: Q0 is an eighth of the coach's weight (eight wheels on level track) from its
    parameter set, and each bogie is its frame, bolster and two wheelsets."""
    coach = vehicle("icf37")
    nonlinear = NonlinearVehicle(coach)
    p = dict(zip(coach.model.parameter_names, coach.vector, strict=True))
    mass = p["car_body_mass"] + 2 * (p["bolster_mass"] + p["bogie_frame_mass"])
    mass += 4 * p["wheelset_mass"]
    for q0 in static_wheel_loads(nonlinear).values():
        assert q0 == pytest.approx(mass * p["gravitational_acceleration"] / 8, rel=1e-12)
    found = bogies(nonlinear)
    assert sorted(found) == ["front_bogie_frame", "rear_bogie_frame"]
    for frame, (m, members) in found.items():
        bogie = frame.removesuffix("_bogie_frame")
        assert set(members) == {frame, f"{bogie}_bolster", f"{bogie}_leading_wheelset",
                                f"{bogie}_trailing_wheelset"}  # fmt: skip
        bogie_mass = p["bogie_frame_mass"] + p["bolster_mass"] + 2 * p["wheelset_mass"]
        assert m == pytest.approx(bogie_mass, rel=1e-12)


def butterworth_gain(f, band, rate):
    """|H(f)|^2 of the digital Butterworth band-pass in closed form: the analog prototype
    1 / (1 + w^2N) with w = (W^2 - W0^2) / (W B), the frequencies prewarped by the
    bilinear transform (W = tan(pi f / fs)); forwards and backwards the amplitude is
    multiplied by |H|^2."""
    warp = np.tan(np.pi * np.array([f, band.low_hz, band.high_hz]) / rate)
    w, low, high = warp
    x = (w * w - low * high) / (w * (high - low))
    return 1.0 / (1.0 + x ** (2 * FILTER_ORDER))


def test_a_sinusoid_in_the_band_keeps_its_rms_and_one_outside_is_rejected():
    """Sinusoids of amplitude A through the band f0 = 5 +/- 2 Hz: the windows away from
    the ends have rms A/sqrt(2) times the filter's gain in closed form to 1e-3, which is
    0.998 at f0 (so A/sqrt(2) within 0.2 %) and 0.015 at f0 + 8 Hz (rejected)."""
    speed, amplitude = 20.0, 3.0
    t = np.arange(int(60 * RATE_HZ)) / RATE_HZ
    band = band_about(5.0, RATE_HZ)
    for f in (5.0, 6.0, 13.0):
        x = amplitude * np.sin(2 * np.pi * f * t + 0.3)
        starts, rms = sliding_rms(band_pass(x, RATE_HZ, band), speed * t)
        inner = rms[(starts >= WINDOW_M) & (starts + 2 * WINDOW_M <= speed * t[-1])]
        expected = amplitude / np.sqrt(2) * butterworth_gain(f, band, RATE_HZ)
        assert inner == pytest.approx(expected, rel=1e-3)
    assert butterworth_gain(5.0, band, RATE_HZ) > 0.998  # at f0: A/sqrt(2)
    assert butterworth_gain(13.0, band, RATE_HZ) < 0.02  # 8 Hz off: rejected


def test_a_kicked_start_adds_nothing_the_signal_does_not_hold():
    """A run that starts at its largest value (a kick's transient, e^(-t/0.1 s)) through a
    low band (f0 = 0.9 Hz, a car body's sway): the largest band-passed window rms stays
    below the raw signal's (the default odd extension 2 x0 - x at the first sample made a
    step, and the first window three times the raw rms)."""
    speed = 55.0
    t = np.arange(int(10 * RATE_HZ)) / RATE_HZ
    x = 5.0 * np.exp(-t / 0.1)
    _, raw = sliding_rms(x, speed * t)
    _, filtered = sliding_rms(band_pass(x, RATE_HZ, band_about(0.9, RATE_HZ)), speed * t)
    assert filtered.max() <= raw.max()


def test_windows_on_a_speed_ramp_are_100_m_of_track():
    """A ramp from 10 to 40 m/s over 20 s runs 500 m: 41 windows of 100 m every 10 m. With
    x^2 = s (distance), the rms^2 over [a, a + 100 m] is a + 50 whichever the speed there;
    windows of equal time would give other values as the speed rises."""
    profile = SpeedProfile(10.0, 40.0, 20.0)
    t = np.arange(int(20 * RATE_HZ) + 1) / RATE_HZ
    s = profile.distance(t)
    starts, rms = sliding_rms(np.sqrt(s), s)
    assert len(starts) == 41 and np.allclose(starts, np.arange(41) * STEP_M)
    assert rms**2 == pytest.approx(starts + WINDOW_M / 2, rel=1e-5)


def test_a_run_shorter_than_one_window_is_refused():
    t = np.arange(200) / RATE_HZ
    with pytest.raises(InputError, match="less than one EN 14363 window of 100 m"):
        sliding_rms(np.ones_like(t), 20.0 * t)


@needs_compiler
def test_the_coach_passes_below_its_critical_speed_and_fails_when_hunting(
    en14363_coach, en14363_runs
):
    """The hunting case of the brief (conftest's en14363_runs: S1002 on 60E1 at 1676 mm,
    a 5 mm kick, 4 s). At 200 km/h the kick dies away: every criterion passes. At 450
    km/h the front bogie's wheelsets hunt on a 6.4 mm limit cycle: its sum Y and its
    frame's acceleration exceed their limits, the rear bogie (hardly moving) stays within
    them, and f0 is the cycle's frequency (its zero crossings) to the periodogram's resolution."""
    quiet, hunting = assess(en14363_runs[200.0]), en14363_runs[450.0]
    assert quiet.passes
    assert all(c.ratio < 0.2 for c in (*quiet.wheelsets, *quiet.bogie_frames))
    found = assess(hunting)
    assert not found.passes
    by_name = {c.name: c for c in (*found.wheelsets, *found.bogie_frames)}
    assert not by_name["front_trailing_wheelset"].passes
    assert not by_name["front_bogie_frame"].passes
    for name in ("rear_leading_wheelset", "rear_trailing_wheelset", "rear_bogie_frame"):
        assert by_name[name].ratio < 0.05
    q = hunting.states[:, list(en14363_coach.coordinates).index("front_leading_wheelset.y")]
    last = hunting.time >= 2.0
    rising = np.flatnonzero((q[last][:-1] < 0) & (q[last][1:] >= 0))
    cycle_hz = (len(rising) - 1) / np.ptp(hunting.time[last][rising])
    assert abs(found.band.centre_hz - cycle_hz) <= 1.0 / hunting.time[-1]


@needs_compiler
def test_the_default_coach_too_passes_at_200_km_h_and_fails_at_450(en14363_coach):
    """icf37's default set on the same track and kick: the same verdicts (as `railsym
    simulate` without --params gives them)."""
    coach = NonlinearVehicle(vehicle("icf37"), table=en14363_coach.table,
                             creep="shen-hedrick-elkins", friction=0.4)  # fmt: skip
    found = [assess(simulate(coach, speed=v * KMH, duration=4.0, kick=5e-3)) for v in (200, 450)]
    assert [a.passes for a in found] == [True, False]


@needs_compiler
def test_on_a_ramp_each_window_has_the_speed_of_its_middle(en14363_coach):
    """V(s) = sqrt(V0^2 + 2 a s) for uniform acceleration a: each window's speed is that
    at its middle, so the distance on a ramp is the profile's, not speed x time (to the
    linear interpolation between samples 5 ms apart)."""
    start, end, duration = 200 * KMH, 300 * KMH, 3.0
    ramp = simulate(en14363_coach, speed=start, end_speed=end, duration=duration, kick=1e-3)
    found = assess(ramp)
    middle = found.window_start_m + WINDOW_M / 2
    expected = np.sqrt(start**2 + 2 * (end - start) / duration * middle) / KMH
    assert found.window_speed_km_h == pytest.approx(expected, rel=1e-6)
