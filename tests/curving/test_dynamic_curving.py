"""Dynamic curving (railsym.curving.dynamic): the nonlinear vehicle run in time over a
track layout. On the circular part a run settles on steady curving's equilibrium for the
same curve and speed; a straight layout is today's run; a right curve mirrors a left one;
the compiled loop's curve inputs are the NumPy right-hand side's; the layout's rates are
its values' derivatives; and the refusals say what is wrong in one line."""

import math

import numpy as np
import pytest
from conftest import axle_poses, needs_compiler

import railsym
from railsym.curving.curve import SteadyCurve
from railsym.curving.dynamic import curve_record, first_start, simulate_layout
from railsym.curving.layout import TrackLayout
from railsym.curving.steady import rigid_track, steady_curving
from railsym.errors import InputError, ParameterError
from railsym.nonlinear import compiled
from railsym.nonlinear.inputs import SpeedProfile
from railsym.nonlinear.results import histories
from railsym.nonlinear.simulate import Drive, simulate
from railsym.nonlinear.system import NonlinearVehicle

RADIUS_M, CANT_MM, BASE_MM, SPEED = 600.0, 100.0, 1750.0, 20.0


def layout(direction="left", curve_m=1000.0):
    return TrackLayout.curve(radius_m=RADIUS_M, cant_mm=CANT_MM, cant_base_mm=BASE_MM,
                             direction=direction, straight_m=30.0, transition_m=40.0,
                             curve_m=curve_m)  # fmt: skip


def on_profiles(model):
    from railsym import contact_table, track_setup

    setup = track_setup("indian-broad", rolling_radius_mm=457.5, flange_back_mm=1600)
    table = contact_table("S1002", "60E1", setup)
    return NonlinearVehicle(railsym.load(model), table=table, creep="shen-hedrick-elkins",
                            friction=0.4, contact_smoothing=5e-4)  # fmt: skip


def assert_settles(nonlinear, duration, *, method="dopri5"):
    """After `duration` s (all of it on the circle but the first 3.5 s) each axle's
    lateral shift and yaw lie within 1 % of steady_curving's."""
    sim = simulate_layout(nonlinear, layout(), speed=SPEED, duration=duration, kick=0.0,
                          method=method)  # fmt: skip
    assert sim.event is None
    steady = steady_curving(nonlinear, SteadyCurve(RADIUS_M, CANT_MM, SPEED, "left", BASE_MM))
    assert steady.converged
    columns = histories(sim)
    assert columns["curvature_1_m"][-1] == pytest.approx(1 / RADIUS_M)
    assert columns["cant_mm"][-1] == pytest.approx(CANT_MM)
    for got, want in zip(axle_poses(sim.vehicle, sim.states[-1, : sim.vehicle.n]),
                         axle_poses(steady.vehicle, steady.q), strict=True):  # fmt: skip
        np.testing.assert_allclose(got, want, rtol=0.01)
    return sim, steady


def test_a_restrained_wheelset_settles_on_the_steady_solution():
    """Both paths (the compiled loop where a compiler is, else scipy's DOP853)."""
    nonlinear = NonlinearVehicle(railsym.load("wheelset_restrained"), creep="linear")
    assert_settles(nonlinear, 8.0)


@needs_compiler
def test_icf37_on_the_cone_settles_on_the_steady_solution():
    nonlinear = NonlinearVehicle(railsym.load("icf37"), creep="linear")
    sim, steady = assert_settles(nonlinear, 30.0)
    shift, _ = axle_poses(steady.vehicle, steady.q)
    assert np.all(shift < -1e-3)  # the left curve's outer rail is the right one: y < 0


@needs_compiler
def test_icf37_on_profiles_settles_on_the_steady_solution():
    """S1002 on 60E1, Indian broad gauge, saturating creep: a lightly damped body mode
    takes some 40 s to fall under 1 % of the trailing axles' small yaw."""
    assert_settles(on_profiles("icf37"), 40.0)


@needs_compiler
def test_the_compiled_curve_is_the_numpy_one():
    """The C right-hand side with the curve (inputs, forces by power of V, each rail's
    turn rate) against NonlinearVehicle.derivative, in a transition, at a state off rest."""
    nonlinear = rigid_track(on_profiles("icf37"))
    speed = SpeedProfile(SPEED, SPEED, 10.0)
    record = curve_record(nonlinear, layout(), start_m=first_start(nonlinear, layout()),
                          distance_m=200.0)  # fmt: skip
    drive = Drive(nonlinear, speed, curve=record)
    loop = compiled.CompiledVehicle(nonlinear)
    loop.drive(drive)
    rng = np.random.default_rng(3)
    x = np.r_[rng.normal(0, 1e-3, nonlinear.n), rng.normal(0, 1e-2, nonlinear.n)]
    for t in (0.0, 2.6, 3.3, 6.0):  # straight, transition, transition, circle
        np.testing.assert_allclose(loop.derivative(t, x), drive(t, x), rtol=1e-9, atol=1e-9)
    assert np.any(drive.inputs(3.3).rail[4] != 0)


def test_a_straight_layout_is_todays_run():
    """Zero curve inputs and turn rates change nothing: the same states to the last bit,
    on laterally rigid track (which simulate_layout runs on)."""
    nonlinear = rigid_track(NonlinearVehicle(railsym.load("icf37"), creep="linear"))
    straight = TrackLayout.from_points([0.0, 200.0], [0.0, 0.0], [0.0, 0.0], cant_base_mm=1500)
    options = {"speed": 30.0, "duration": 2.0, "kick": 1e-3}
    curved = simulate_layout(nonlinear, straight, **options)
    today = simulate(nonlinear, **options)
    np.testing.assert_array_equal(curved.states, today.states)


@needs_compiler
def test_a_right_curve_mirrors_a_left_one():
    """To within the profiles' own asymmetry (the left and right wheels' Y/Q differ by
    ~1e-5 at rest on the straight) and the steps' rounding."""
    nonlinear = on_profiles("icf37")
    runs = {}
    for direction in ("left", "right"):
        sim = simulate_layout(nonlinear, layout(direction, 200.0), speed=SPEED, duration=8.0,
                              kick=0.0)  # fmt: skip
        runs[direction] = histories(sim)
    left, right = runs["left"], runs["right"]
    scale = np.max(np.abs(left["front_leading_wheelset.lateral_mm"]))
    assert scale > 1.0
    for name in left:
        if name.endswith(("lateral_mm", "yaw_mrad", "curvature_1_m")):
            np.testing.assert_allclose(right[name], -left[name], atol=1e-5 * scale)
        if name.endswith("left_contact.Y_over_Q"):
            mirror = name.replace("left_contact", "right_contact")
            np.testing.assert_allclose(right[mirror], left[name], atol=1e-4)
    np.testing.assert_allclose(right["cant_mm"], left["cant_mm"])


def test_the_layouts_rates_are_the_derivatives_of_its_inputs():
    track, offsets, h = layout(), np.array([-8.8, -5.9, 0.0, 5.9, 8.8]), 1e-4
    for s0 in (25.0, 45.0, 66.0, 300.0):  # straight to transition, into the circle, circle
        _, rates = track.stations_along([s0], offsets)
        ahead, behind = (track.station_inputs(s0 + d, offsets) for d in (h, -h))
        for name, rate in rates.items():
            numeric = (ahead[name] - behind[name]) / (2 * h)
            np.testing.assert_allclose(rate[0], numeric, rtol=1e-5, atol=1e-9)


def test_the_record_interpolates_its_samples_and_their_slopes():
    nonlinear = NonlinearVehicle(railsym.load("icf37"), creep="linear")
    record = curve_record(nonlinear, layout(), start_m=first_start(nonlinear, layout()),
                          distance_m=120.0)  # fmt: skip
    d = record.step * np.arange(record.values.shape[1])
    value, slope = record.at(d)
    np.testing.assert_allclose(value, record.values, atol=1e-15)
    np.testing.assert_allclose(slope, record.slopes, rtol=1e-9, atol=1e-12)
    between = 60.0 + record.step * np.array([0.3, 0.7])  # in the transition
    a, _ = record.at(between + 1e-5)
    b, _ = record.at(between - 1e-5)
    np.testing.assert_allclose(record.at(between)[1], (a - b) / 2e-5, rtol=1e-5, atol=1e-9)


def test_refusals_name_the_problem():
    restrained = NonlinearVehicle(railsym.load("wheelset_restrained"), creep="linear")
    with pytest.raises(ParameterError, match="runs from 0 to 340 m; the run needs 0 to 400 m"):
        simulate_layout(restrained, layout(curve_m=200.0), speed=SPEED, duration=20.0)
    bogie = NonlinearVehicle(railsym.load("bogie_rigid"), creep="linear")
    with pytest.raises(ParameterError, match="needs each axle on its own body"):
        simulate_layout(bogie, layout(), speed=SPEED, duration=1.0)
    icf37 = NonlinearVehicle(railsym.load("icf37"), creep="linear")
    record = curve_record(restrained, layout(), start_m=0.0, distance_m=10.0)
    with pytest.raises(InputError, match="curve inputs and 2 contacts, model 'icf37' has"):
        simulate(icf37, speed=SPEED, duration=0.1, curve=record)
    with pytest.raises(InputError, match="covers 10.0 m, the run 20.0 m"):
        simulate(restrained, speed=SPEED, duration=1.0, curve=record)
    record = curve_record(icf37, layout(), start_m=None, distance_m=10.0)
    with pytest.raises(InputError, match="lateral track springs .*simulate_layout"):
        simulate(icf37, speed=SPEED, duration=0.1, curve=record)  # flexible track
    simulate(rigid_track(icf37), speed=SPEED, duration=0.1, curve=record)


def test_the_reference_distance_starts_with_the_vehicle_on_the_layout():
    nonlinear = NonlinearVehicle(railsym.load("icf37"), creep="linear")
    rearmost = min(nonlinear.linear.stations())
    assert rearmost < -8.0  # the rear bogie's trailing axle
    assert math.isclose(first_start(nonlinear, layout()) + rearmost, 0.0, abs_tol=1e-12)


@needs_compiler
def test_icf37_on_two_points_settles_on_the_steady_solution():
    """The same with a tread and a flange point per wheel (railsym.nonlinear.forces)."""
    nonlinear = on_profiles("icf37")
    two = NonlinearVehicle(nonlinear.linear, table=nonlinear.table, creep=nonlinear.law,
                           contact_smoothing=5e-4, two_point=True)  # fmt: skip
    assert two.contacts.points == 2
    assert_settles(two, 40.0)
