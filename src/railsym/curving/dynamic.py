"""Dynamic curving: the nonlinear vehicle run in time over a track layout (straight,
transition, curve, ...), railsym issue 32 item 5.

At time t the vehicle's reference x = 0 stands at s0(t) = s_start + (distance run by
t) on the layout. Each curve input of the generated model (its station x_i ahead of
x = 0, GeneratedModel.stations) takes the layout's station input there (u, chi, theta,
kappa of the track at s0 + x_i in the tangent frame at s0: TrackLayout.stations_along),
its rate V d/ds0 (exact, not differenced), and each wheel's rail turns at V kappa cos
theta at its axle's station (the curving creepages, as in steady curving). These are
sampled once on a grid of the distance run (RECORD_STEP_M) into a CurveRecord
(railsym.nonlinear.inputs) the simulation interpolates. The vehicle runs on laterally
rigid track, as steady curving does (steady.rigid_track: its module docstring says why),
and each axle on its own body (steady._check_stations): a rigid bogie's axles would need
their own track yaw, which the nonlinear contacts do not take.

On the circular part a run settles on the steady solution of steady_curving for the same
curve and speed (tests/curving/test_dynamic_curving.py).
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError
from ..nonlinear.inputs import CurveRecord, SpeedProfile
from ..nonlinear.simulate import simulate
from .steady import _check_stations, rigid_track

#: Grid of the curve record [m]: the cubic Hermite interpolation between samples whose
#: values and slopes are exact errs by O(step^4) on smooth track; at a transition's end
#: (a kink in curvature and cant) within one step.
RECORD_STEP_M = 0.1


#: The straights and transitions of a run through one curve [m] (the curve is as long
#: as the run needs, CURVE_M at least).
STRAIGHT_M, TRANSITION_M, CURVE_M = 50.0, 60.0, 50.0


def curve_run(nonlinear, *, radius_m, cant_mm, cant_base_mm, direction="left",
              transition_m=TRANSITION_M, distance_m):  # fmt: skip
    """The layout of a run `distance_m` long through one curve (straight, transition,
    the curve, transition, straight; TrackLayout.curve), checked to hold the run."""
    from .layout import TrackLayout

    behind, ahead = extent(nonlinear)
    length = distance_m + ahead - behind
    curve = max(CURVE_M, length - 2 * (STRAIGHT_M + transition_m))
    layout = TrackLayout.curve(radius_m=radius_m, cant_mm=cant_mm, cant_base_mm=cant_base_mm,
                               direction=direction, transition_m=transition_m,
                               straight_m=STRAIGHT_M, curve_m=curve)  # fmt: skip
    check_run(nonlinear, layout, distance_m=distance_m)
    return layout


def station_offsets(nonlinear):
    """(each curve input's station, each contact's axle station) ahead of x = 0 [m]."""
    return np.asarray(nonlinear.linear.stations(), dtype=float), nonlinear.parts.constants[:, 0]


def extent(nonlinear):
    """(rearmost, foremost) station about x = 0 [m] (x = 0 itself included)."""
    stations, axles = station_offsets(nonlinear)
    return min(0.0, stations.min(), axles.min()), max(0.0, stations.max(), axles.max())


def first_start(nonlinear, layout) -> float:
    """The least s_start [m]: the rearmost station on the layout's first point."""
    return float(layout.distance_m[0] - extent(nonlinear)[0])


def check_run(nonlinear, layout, *, distance_m, start_m=None) -> float:
    """s_start [m] of a run of `distance_m` over `layout` (None: first_start), or
    ParameterError (one line) for a model with an axle off its body's centre or a
    layout that does not hold the vehicle over the run."""
    _check_stations(nonlinear)
    start = first_start(nonlinear, layout) if start_m is None else float(start_m)
    behind, ahead = extent(nonlinear)
    first, last = layout.distance_m[0], layout.distance_m[-1]
    if start + behind < first - 1e-9 or start + distance_m + ahead > last + 1e-9:
        raise ParameterError(
            f"{layout.source} runs from {first:g} to {last:g} m; the run needs "
            f"{start + behind:g} to {start + distance_m + ahead:g} m (the vehicle from "
            f"{behind:+g} to {ahead:+g} m about its reference, from {start:g} m over "
            f"{distance_m:.1f} m): a longer layout, a later start or a shorter run"
        )
    return start


def curve_record(nonlinear, layout, *, start_m, distance_m, step_m=RECORD_STEP_M) -> CurveRecord:
    """The CurveRecord of `layout` for `nonlinear` with its reference at `start_m` at
    t = 0 (None: first_start) running `distance_m` > 0 (module docstring), on a grid of
    at most `step_m`; ParameterError as check_run."""
    start_m = check_run(nonlinear, layout, distance_m=distance_m, start_m=start_m)
    stations, axles = station_offsets(nonlinear)
    intervals = max(1, int(np.ceil(distance_m / step_m - 1e-9)))
    step = distance_m / intervals  # at most step_m, the run's end on the grid's last sample
    reference = start_m + step * np.arange(intervals + 1)
    values, rates = layout.stations_along(reference, stations)
    quantity = [c.quantity for c in nonlinear.linear.model.curve_inputs]
    column = np.arange(len(quantity))
    inputs = np.array([values[q][:, j] for j, q in zip(column, quantity, strict=True)])
    input_rates = np.array([rates[q][:, j] for j, q in zip(column, quantity, strict=True)])
    turn, turn_rate = _rail_turn(layout, reference, axles)
    centre, centre_rate = _reference_track(layout, reference)
    return CurveRecord(
        step=step,
        values=np.vstack([inputs, turn, centre]),
        slopes=np.vstack([input_rates, turn_rate, centre_rate]),
        inputs=len(quantity),
        contacts=len(axles),
        start_m=float(start_m),
        source=layout.source,
    )


def _rail_turn(layout, reference, axles):
    """Each wheel's track-frame turn per metre kappa cos(theta) at its axle's station,
    and its d/ds0: (contacts, samples) each."""
    wheel, rate = layout.stations_along(reference, axles)
    kappa, theta = wheel["curvature"], wheel["cant"]
    turn = kappa * np.cos(theta)
    turn_rate = rate["curvature"] * np.cos(theta) - kappa * np.sin(theta) * rate["cant"]
    return turn.T, turn_rate.T


def _reference_track(layout, reference):
    """Curvature [1/m] and cant [mm] at the vehicle's reference, and their d/ds0."""
    centre, rate = layout.stations_along(reference, [0.0])
    theta = centre["cant"][:, 0]
    cant_mm = layout.cant_base_mm * np.abs(np.sin(theta))
    cant_rate = layout.cant_base_mm * np.sign(theta) * np.cos(theta) * rate["cant"][:, 0]
    return (
        np.array([centre["curvature"][:, 0], cant_mm]),
        np.array([rate["curvature"][:, 0], cant_rate]),
    )


def simulate_layout(nonlinear, layout, *, speed, duration, start_m=None, **options):
    """A run over a track layout on laterally rigid track: each curve input of the
    generated model takes the layout's value at its station.

    Parameters
    ----------
    nonlinear : NonlinearVehicle
        The vehicle.
    layout : TrackLayout
        The layout.
    speed : float
        The speed [m/s].
    duration : float
        The run's length [s].
    start_m : float, optional
        Where the vehicle's reference starts [m] (None: the whole vehicle on the
        layout's first point).
    **options
        Those of ``railsym.simulate`` (end_speed, kick, track, method, rtol, sample_rate,
        initial, progress).

    Returns
    -------
    Simulation
        The run.

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.NonlinearVehicle(railsym.load("wheelset_restrained"))
    >>> layout = railsym.TrackLayout.curve(radius_m=600.0, cant_mm=0.0, cant_base_mm=1500.0)
    >>> railsym.simulate_layout(wheelset, layout, speed=20.0, duration=2.0).event is None
    True
    """
    end_speed = options.get("end_speed")
    profile = SpeedProfile(float(speed), float(speed if end_speed is None else end_speed),
                           float(duration))  # fmt: skip
    distance = float(profile.distance(profile.duration))
    vehicle = rigid_track(nonlinear)
    record = curve_record(vehicle, layout, start_m=start_m, distance_m=distance)
    return simulate(vehicle, speed=speed, duration=duration, curve=record, **options)
