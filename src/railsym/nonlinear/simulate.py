"""Time-domain simulation of the nonlinear vehicle: a speed (constant or a ramp), an
initial lateral kick of the leading wheelset and/or a track-irregularity record.

Integrators: the compiled Dormand-Prince 5(4) loop (rhs.c, the default where a C
compiler exists: J. R. Dormand & P. J. Prince, J. Comput. Appl. Math. 6 (1980) 19-26,
step control and dense output as in E. Hairer, S. P. Norsett & G. Wanner, Solving
Ordinary Differential Equations I, 2nd ed. 1993, II.4-II.6), or scipy.integrate.solve_ivp
on the same right-hand side: explicit RK45 / DOP853, or stiff Radau / BDF with the exact
Jacobian (for very stiff models, such as knife-edge rails on 1e13 N/m supports, and at
low speed where creep damping f/V grows). A run stops at the first divergence: a wheel
lifting (its normal force falls to 0), a wheel passing the steepest point of its flange
(flange climb: the contact leaves the table, which ends there), or a state that is no
longer finite; the Simulation says when, which wheel and what happened.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import AnalysisError, InputError
from . import compiled
from .inputs import CHANNELS, SpeedProfile, TrackInputs, check_kick
from .system import RIGID_TRACK_VALUE, lateral_track

#: Default output rate [Hz]: 200 samples a second resolve the hunting (1-10 Hz) and the
#: bodies' accelerations up to the ride band's 30 Hz... at 6 samples a cycle or better.
SAMPLE_RATE_HZ = 200.0
MAX_SAMPLE_RATE_HZ = 10_000.0
METHODS = ("dopri5", "RK45", "DOP853", "Radau", "BDF", "LSODA")
#: Tolerances: relative, and absolute per state as the relative one times a scale of the
#: motions that matter (positions 1 mm or 1 mrad, rates 0.1 m/s or rad/s): at the default
#: 1e-6, 1 nm and 0.1 um/s.
RTOL = 1e-6
POSITION_SCALE = 1e-3
RATE_SCALE = 1e-1
#: A kicked wheelset's height and roll (on_rails): Newton's iterations at most, and the
#: largest load error accepted, a fraction of the static wheel load (on the stiffest
#: bundled track, 1e13 N/m under 50 kN, a gap of 5e-18 m: rounding of the 0.05 conicity's
#: rise, 1e-16 of 5e-5 m at a 1 mm kick, lies below it).
KICK_ITERATIONS = 20
LOAD_TOLERANCE = 1e-9


@dataclass(frozen=True)
class Event:
    """Why a run stopped early: the run keeps its files and the command line exits 2,
    saying when, which wheel and what happened.

    Parameters
    ----------
    time : float
        When [s].
    contact : str
        The wheel.
    kind : str
        What happened ('lift', 'flange climb', 'not finite').
    detail : str
        In words.

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.NonlinearVehicle(railsym.load("wheelset_restrained"))  # the cone
    >>> railsym.simulate(wheelset, speed=100 / 3.6, duration=0.5).event is None  # ran through
    True
    """

    time: float
    contact: str
    kind: str  # "wheel lift", "flange climb", "left the contact geometry", "not finite"
    detail: str

    def as_dict(self):
        return {
            "time_s": self.time,
            "wheel": self.contact,
            "what": self.kind,
            "detail": self.detail,
        }


@dataclass
class Simulation:
    """One run: states at the sample times, and what stopped it (None: it ran through).

    Parameters
    ----------
    vehicle : NonlinearVehicle
        What ran.
    speed : SpeedProfile
        V(t).
    time : ndarray
        The sample times [s].
    states : ndarray
        (q, q') at each sample.
    event : Event or None
        What stopped it.
    track : TrackRecord, optional
        The irregularities it ran over.
    stats : dict
        The integrator's counts (steps, rejected steps, seconds).
    kick : float, optional
        The kick it started from [m].
    curve : CurveRecord, optional
        The curve inputs it ran over.

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.NonlinearVehicle(railsym.load("wheelset_restrained"))  # the cone
    >>> run = railsym.simulate(wheelset, speed=100 / 3.6, duration=1.0)
    >>> float(run.time[-1]), run.speed.start == run.speed.end
    (1.0, True)
    """

    vehicle: object
    speed: SpeedProfile
    time: np.ndarray
    states: np.ndarray  # (samples, 2n)
    event: Event | None
    track: object = None
    stats: dict = field(default_factory=dict)
    kick: float | None = None  # the leading wheelset's lateral kick [m]; None: given state
    curve: object = None  # the CurveRecord run over (None: straight track)

    @property
    def diverged(self) -> bool:
        return self.event is not None


class Drive:
    """The right-hand side of one run: the vehicle at the speed of the moment with the
    track its contacts meet then: irregularities (a TrackRecord) and/or a curve (a
    CurveRecord)."""

    def __init__(self, vehicle, speed: SpeedProfile, track=None, curve=None):
        self.vehicle, self.speed, self.track, self.curve = vehicle, speed, track, curve
        self.channel, self.delay = input_layout(vehicle)
        self.rail_channels, self.rail_delay = rail_layout(vehicle)
        self.evaluations = 0

    def _channels(self, t, channel, delay):
        """(value, rate) of the given rail channels, met `delay` [m] behind the leading
        axle, at time(s) t: (..., len(channel)) each."""
        t = np.asarray(t, dtype=float)
        s = self.speed.distance(t)[..., None] - delay
        value, slope = (np.moveaxis(a, 0, -1) for a in self.track.at(s))
        k = np.arange(len(channel))
        return value[..., k, channel], slope[..., k, channel] * self.speed.at(t)[..., None]

    def inputs(self, t):
        """TrackInputs at time(s) t, or None on smooth straight track."""
        if self.track is None and self.curve is None:
            return None
        t = np.asarray(t, dtype=float)
        if self.track is None:
            xi = np.zeros((*t.shape, len(self.channel)))
            zero = np.zeros((*t.shape, len(self.rail_delay)))
            xi_rate, rails = xi, (zero, zero, zero, zero)
        else:
            xi, xi_rate = self._channels(t, self.channel, self.delay)
            vertical, vertical_rate = self._channels(t, self.rail_channels[0], self.rail_delay)
            lateral, lateral_rate = self._channels(t, self.rail_channels[1], self.rail_delay)
            rails = (vertical, vertical_rate, lateral, lateral_rate)
        if self.curve is None:
            return TrackInputs(xi, xi_rate, rails)
        value, slope = (np.moveaxis(a, 0, -1) for a in self.curve.at(self.speed.distance(t)))
        v, m = self.speed.at(t)[..., None], self.curve.inputs
        turn = value[..., m : m + self.curve.contacts] * v
        return TrackInputs(xi, xi_rate, (*rails, turn), value[..., :m], slope[..., :m] * v)

    def reference(self, t):
        """(distance along the layout [m], curvature [1/m], cant [mm]) at the vehicle's
        reference at time(s) t; None on straight track."""
        if self.curve is None:
            return None
        d = self.speed.distance(np.asarray(t, dtype=float))
        value, _ = self.curve.at(d)
        return self.curve.start_m + d, value[-2], value[-1]

    def __call__(self, t, x):
        self.evaluations += 1
        return self.vehicle.derivative(x, float(self.speed.at(t)), self.inputs(t))

    def jacobian(self, t, x):
        return self.vehicle.jacobian(x, float(self.speed.at(t)), self.inputs(t))


def input_layout(vehicle):
    """(rail channel, distance behind the leading axle [m]) of each of the model's inputs."""
    _, points = vehicle.linear.geometry()
    channel = []
    for name, point in zip(vehicle.input_names, points, strict=True):
        side = "left" if point[1] > 0 else "right"
        channel.append(CHANNELS.index(f"{side}_{name.rsplit('.', 1)[1]}"))
    lead = vehicle.parts.constants[:, 0].max()
    return np.array(channel, dtype=int), lead - points[:, 0] if len(points) else np.zeros(0)


def rail_layout(vehicle):
    """((vertical channels, lateral channels), distance behind the leading axle [m]) of
    each contact's rail."""
    sides = ["left" if s > 0 else "right" for s in vehicle.contacts.side]
    vertical = np.array([CHANNELS.index(f"{s}_vertical") for s in sides])
    lateral = np.array([CHANNELS.index(f"{s}_lateral") for s in sides])
    x = vehicle.parts.constants[:, 0]
    return (vertical, lateral), x.max() - x


def leading_coordinate(vehicle) -> int:
    """Index of the lateral coordinate of the leading contact body (the wheelset, or the
    bogie carrying the axles, farthest forward)."""
    constants = vehicle.parts.constants
    body = vehicle.parts.flags["body"][int(np.argmax(constants[:, 0]))]
    return list(vehicle.coordinates).index(f"{body}.y")


def initial_state(vehicle, kick):
    """The state at t = 0 of a kick: the leading contact body shifted `kick` [m]
    sideways on its rails (on_rails), everything else at rest."""
    x = np.zeros(2 * vehicle.n)
    lead = leading_coordinate(vehicle)
    x[lead] = check_kick(kick)
    _check_within_geometry(vehicle, x[: vehicle.n], lead)
    x[: vehicle.n] = on_rails(vehicle, x[: vehicle.n], lead)
    return x


def _check_within_geometry(vehicle, q, kicked):
    """Refuse a kick that puts the kicked body's wheels past their contact geometry (the
    flange-climb point of the profile tables, or a cone's extent): such a run would stop
    at t = 0 with nothing learnt."""
    parts, geometry = vehicle.parts, vehicle.contacts
    body = vehicle.coordinates[kicked].rpartition(".")[0]
    wheels = np.flatnonzero(np.asarray(parts.flags["body"]) == body)
    pose, *_ = parts.pose(q)
    if not np.any(geometry.outside(pose[:, 1])[wheels]):
        return
    low, high = geometry.range_m[wheels, 0].max(), geometry.range_m[wheels, 1].min()
    limit = "its flange-climb point" if vehicle.table is not None else "the cone's extent"
    raise InputError(
        f"kick {q[kicked] * 1e3:g} mm puts {body} past {limit} (a lateral shift from "
        f"{low * 1e3:.3g} to {high * 1e3:.3g} mm): give a smaller kick"
    )


def on_rails(vehicle, q, kicked):
    """q with the coordinates of the body of coordinate `kicked` that lift or roll its
    wheels (a wheelset's height and roll; a bogie's also its pitch) solved so that each
    of its wheels on a track spring keeps its static load N0: its gap over the rail g = 0,
    so N = N0 - k_v g = N0 (forces module), read from the run's contact geometry (the
    cone or the profile tables, geometry module). Newton (Gauss-Newton where a body has
    more loaded wheels than such coordinates: the least squares of k_v g).

    A shift alone would raise one wheel by about its slope x kick off the rail and press
    the other in: on stiff track (1e9-1e13 N/m) more than the static deflection, a wheel
    lift at t = 0 that no dynamics caused. Static loads rather than the body's
    quasi-static equilibrium at the shift (the others at rest): this state depends on the
    contact geometry alone, the same at every speed, law and suspension; the equilibrium
    holds the load transfer of a wheelset held at the shift against its lateral track
    springs and primary suspension (icf37 on the cone at 5 mm: 24 % of N0; manchester1:
    6 %), but nothing holds it: released, it moves back at once, and from static loads
    the loads stay nearer N0 (over the first 0.5 s at 30 m/s, N/N0 within 0.91-1.09
    against 0.76-1.24 for icf37, 0.82-1.18 against 0.77-1.23 for manchester1)."""
    parts, contacts = vehicle.parts, vehicle.contacts
    body = vehicle.coordinates[kicked].rpartition(".")[0]
    wheels = np.flatnonzero(
        (np.asarray(parts.flags["body"]) == body) & (contacts.track_stiffness > 0)
    )
    pose, jacobian, _ = parts.pose(q)
    own = [k for k, name in enumerate(vehicle.coordinates) if name.startswith(f"{body}.")]
    free = [k for k in own if k != kicked and np.any(jacobian[wheels, 2:4, k] != 0)]
    if not len(wheels) or not free:
        return q
    q = q.copy()
    stiffness = contacts.track_stiffness[wheels]
    scale = np.sqrt(stiffness)  # least squares of k_v g^2: the track springs' energy
    for _ in range(KICK_ITERATIONS):
        pose, jacobian, _ = parts.pose(q)
        gap, grad = contacts.gap(pose)
        if np.all(np.abs(stiffness * gap[wheels]) <= LOAD_TOLERANCE * contacts.static_load[wheels]):
            return q
        by_pose = np.stack([np.zeros_like(gap), grad[0], np.ones_like(gap), grad[1], grad[2]])
        slope = np.einsum("ac,can->cn", by_pose, jacobian)[np.ix_(wheels, free)]
        step, *_ = np.linalg.lstsq(scale[:, None] * slope, scale * gap[wheels], rcond=None)
        q[free] -= step
    raise AnalysisError(
        f"kick {q[kicked] * 1e3:g} mm: no height and roll of {body} put its wheels on the "
        f"rails within {KICK_ITERATIONS} Newton steps"
    )


def sample_times(duration, rate):
    if not (np.isfinite(rate) and 0 < rate <= MAX_SAMPLE_RATE_HZ):
        raise InputError(f"sample rate must be in (0, {MAX_SAMPLE_RATE_HZ:g}] Hz, got {rate:g}")
    count = int(np.floor(duration * rate + 1e-9)) + 1
    return np.arange(count) / rate


def simulate(
    vehicle,
    *,
    speed,
    duration,
    end_speed=None,
    kick=1e-3,
    track=None,
    curve=None,
    method="dopri5",
    rtol=RTOL,
    sample_rate=SAMPLE_RATE_HZ,
    initial=None,
    progress=None,
) -> Simulation:
    """A time-domain run of the nonlinear vehicle, from a kick of its leading wheelset,
    until the end or until it diverges (a wheel lifting, flange climb, a state no longer
    finite).

    Parameters
    ----------
    vehicle : NonlinearVehicle
        The vehicle.
    speed : float
        The speed [m/s] (the ramp's start with `end_speed`).
    duration : float
        The run's length [s].
    end_speed : float, optional
        The speed at the end of a linear ramp [m/s].
    kick : float
        The leading wheelset's lateral shift on its rails at t = 0 [m], with the height
        and roll that keep each wheel's static load.
    track : TrackRecord, optional
        Rail irregularities (`read_record`, `synthesised`); None is smooth track.
    curve : CurveRecord, optional
        Curve inputs (``railsym.simulate_layout`` builds them); None is straight track.
    method : str
        'dopri5' (the compiled Dormand–Prince loop) or scipy's 'RK45', 'DOP853', 'Radau',
        'BDF' (these two with the exact Jacobian).
    rtol : float
        The relative tolerance.
    sample_rate : float
        Samples per second of the stored states [Hz].
    initial : ndarray, optional
        A start state instead of the kick.
    progress : callable, optional
        Called with the fraction done (compiled path).

    Returns
    -------
    Simulation
        The states at the sample times and ``.event``, what stopped the run (None: it
        ran through).

    Raises
    ------
    railsym.InputError
        A setting off its domain, naming it.

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.NonlinearVehicle(railsym.load("wheelset_restrained"))  # the cone
    >>> run = railsym.simulate(wheelset, speed=100 / 3.6, duration=1.0, kick=1e-3)
    >>> run.event, run.states.shape  # below its critical speed: no divergence
    (None, (201, 4))
    """
    if method not in METHODS:
        raise InputError(f"unknown integration method {method!r}; choose from {', '.join(METHODS)}")
    profile = SpeedProfile(
        float(speed), float(speed if end_speed is None else end_speed), float(duration)
    )
    if not (np.isfinite(rtol) and 1e-12 <= rtol <= 1e-2):
        raise InputError(f"relative tolerance must be in [1e-12, 1e-2], got {rtol:g}")
    x0 = initial_state(vehicle, kick) if initial is None else np.asarray(initial, dtype=float)
    times = sample_times(profile.duration, sample_rate)
    _check_covers(vehicle, profile, track, curve)
    drive = Drive(vehicle, profile, track, curve)
    kind = _diverged(drive, 0.0, x0)
    if kind:  # both paths: no step from a state already past a limit
        event = _describe(drive, kind, 0.0, x0)
        stats = {"method": method, "evaluations": 0, "seconds": 0.0, "steps": 0}
        run = Simulation(vehicle, drive.speed, times[:1], x0[None], event, drive.track, stats)
    elif method == "dopri5":
        run = _compiled(drive, x0, times, rtol=rtol, progress=progress)
    else:
        run = _solve_ivp(drive, x0, times, method=method, rtol=rtol)
    run.kick = float(kick) if initial is None else None
    run.curve = curve
    return run


def _check_covers(vehicle, speed, track, curve):
    """Refuse a curve record made for another model or shorter than the run (a track
    record reads zero beyond its end: cli/simulate.py checks its length), and a curve on
    flexible lateral track (railsym.curving.steady's docstring says why)."""
    if curve is None:
        return
    shape = (len(vehicle.linear.model.curve_inputs), len(vehicle.contacts.side))
    if (curve.inputs, curve.contacts) != shape:
        raise InputError(
            f"curve record {curve.source}: {curve.inputs} curve inputs and {curve.contacts} "
            f"contacts, model '{vehicle.name}' has {shape[0]} and {shape[1]}"
        )
    springs = [n for n, v in lateral_track(vehicle.linear).items() if v > RIGID_TRACK_VALUE]
    if springs:
        raise InputError(
            f"model '{vehicle.name}' holds its wheelsets with lateral track springs "
            f"({springs[0]}), which on a curve pull them back from where they roll: run it "
            "through railsym.curving.dynamic.simulate_layout (laterally rigid track)"
        )
    distance = float(speed.distance(speed.duration))
    if curve.length < distance * (1 - 1e-12):
        raise InputError(
            f"curve record {curve.source} covers {curve.length:.1f} m, the run {distance:.1f} m"
        )


def _compiled(drive, x0, times, *, rtol, progress=None, chunks=40):
    """simulate()'s compiled path in `chunks` pieces (progress(fraction) after each; an
    interrupt between them stops the run), or scipy's DOP853 without a compiler."""
    vehicle = drive.vehicle
    if not compiled.available(vehicle):
        return _solve_ivp(drive, x0, times, method="DOP853", rtol=rtol)
    loop = compiled.CompiledVehicle(vehicle)
    loop.drive(drive)
    atol = absolute_tolerance(vehicle.n, rtol)
    x, step, totals = np.asarray(x0, dtype=float), 1e-4, {}
    states, result = [np.asarray(x0, dtype=float)[None]], None
    start = time.perf_counter()
    bounds = np.unique(np.linspace(0, len(times) - 1, chunks + 1).round().astype(int))
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        got, x, result = loop.integrate(x, times[a : b + 1], rtol=rtol, atol=atol, first_step=step)
        states.append(got[1:])
        step = result.step
        for key in ("steps", "rejected", "evaluations"):
            totals[key] = totals.get(key, 0) + int(getattr(result, key))
        if progress is not None:
            progress(b / (len(times) - 1))
        if result.status:
            break
    states = np.concatenate(states)
    elapsed = time.perf_counter() - start
    event = None
    if result is not None and result.status:
        kind = compiled.STATUS[result.status]
        if kind in ("wheel lift", "geometry"):
            event = _describe(drive, kind, result.time, x)
        else:
            event = Event(result.time, "", kind, f"the integration stopped: {kind}")
    stats = {"method": "dopri5 (compiled)", **totals, "seconds": elapsed}
    return Simulation(vehicle, drive.speed, times[: len(states)], states, event, drive.track, stats)


def simulate_speeds(vehicle, speeds, **options):
    """One run per speed, one after the other on the compiled loop, which is faster per run
    than integrating them together with one shared step (each speed's adaptive steps
    differ; a shared step takes the smallest).

    Parameters
    ----------
    vehicle : NonlinearVehicle
        The vehicle.
    speeds : sequence of float
        The speeds [m/s].
    **options
        As `simulate` takes them (duration, kick, ...).

    Returns
    -------
    list of Simulation
        One run per speed, in order.

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.NonlinearVehicle(railsym.load("wheelset_restrained"))  # the cone
    >>> from railsym.nonlinear import simulate_speeds
    >>> [run.event for run in simulate_speeds(wheelset, [15.0, 30.0], duration=0.5)]
    [None, None]
    """
    return [simulate(vehicle, speed=float(v), **options) for v in np.atleast_1d(speeds)]


def absolute_tolerance(n, rtol):
    return rtol * np.r_[np.full(n, POSITION_SCALE), np.full(n, RATE_SCALE)]


def _solve_ivp(drive, x0, times, *, method, rtol):
    """scipy.integrate.solve_ivp on the NumPy right-hand side, with terminal events."""
    from scipy.integrate import solve_ivp

    vehicle = drive.vehicle
    events = _events(drive)
    options = {"jac": drive.jacobian} if method in ("Radau", "BDF", "LSODA") else {}
    start = time.perf_counter()
    solution = solve_ivp(
        drive,
        (0.0, times[-1]),
        x0,
        method=method,
        t_eval=times,
        rtol=rtol,
        atol=absolute_tolerance(vehicle.n, rtol),
        events=events,
        **options,
    )
    elapsed = time.perf_counter() - start
    event = None
    for k, hit in enumerate(solution.t_events):
        if len(hit):
            event = _describe(drive, events[k].kind, hit[0], solution.y_events[k][0])
    if event is None and solution.status == -1:
        event = Event(
            float(solution.t[-1]) if solution.t.size else 0.0, "", "not finite", solution.message
        )
    return Simulation(
        vehicle,
        drive.speed,
        solution.t,
        solution.y.T,
        event,
        drive.track,
        {
            "method": method,
            "evaluations": drive.evaluations,
            "seconds": elapsed,
            "steps": int(solution.nfev),
        },
    )


def _events(drive):
    """Terminal event functions: least normal force (wheel lift) and least distance of a
    contact to the end of its geometry (flange climb or leaving a cone's extent)."""

    loaded = drive.vehicle.contacts.track_stiffness > 0  # N varies only on a track spring

    def lift(t, x):
        contact, *_ = drive.vehicle.state(x, float(drive.speed.at(t)), drive.inputs(t))
        return float(np.min(np.real(contact.normal_unclipped)[loaded]))

    def edge(t, x):
        shift = _relative_shift(drive, t, x)
        low, high = drive.vehicle.contacts.range_m.T
        return float(np.min(np.minimum(shift - low, high - shift)))

    for fn, kind in ((lift, "wheel lift"), (edge, "geometry")):
        fn.terminal, fn.direction, fn.kind = True, -1, kind
    return [lift, edge] if loaded.any() else [edge]


def _diverged(drive, t, x):
    """'wheel lift', 'geometry' or '' for state x at time t: the compiled loop's check
    after each step (rhs.c, diverged), here for a state no step has been taken from."""
    contact, *_ = drive.vehicle.state(x, float(drive.speed.at(t)), drive.inputs(t))
    loaded = drive.vehicle.contacts.track_stiffness > 0
    lifted = loaded & ~(np.real(contact.normal_unclipped) > 0)
    low, high = drive.vehicle.contacts.range_m.T
    shift = _relative_shift(drive, t, x)
    outside = ~((shift >= low) & (shift <= high))
    for k in range(len(loaded)):
        if lifted[k] or outside[k]:
            return "wheel lift" if lifted[k] else "geometry"
    return ""


def _describe(drive, kind, t, x):
    """The Event of a divergence found at time t in state x."""
    vehicle = drive.vehicle
    names = vehicle.parts.contacts
    if kind == "wheel lift":
        contact, *_ = vehicle.state(x, float(drive.speed.at(t)), drive.inputs(t))
        loaded = vehicle.contacts.track_stiffness > 0
        k = int(np.argmin(np.where(loaded, np.real(contact.normal_unclipped), np.inf)))
        return Event(float(t), names[k], "wheel lift", "its normal force fell to 0")
    shifts = _relative_shift(drive, t, x)
    low, high = vehicle.contacts.range_m.T
    k = int(np.argmin(np.minimum(shifts - low, high - shifts)))
    shift = shifts[k]
    if vehicle.table is None:
        return Event(
            float(t),
            names[k],
            "left the contact geometry",
            f"lateral shift {shift * 1e3:.1f} mm beyond the cone's extent",
        )
    side = vehicle.contacts.side[k]
    climbing = "left" if shift > 0 else "right"
    wheel = names[k] if np.sign(shift) == side else _partner(names, k)
    return Event(
        float(t),
        wheel,
        "flange climb",
        f"lateral shift {shift * 1e3:.2f} mm: the {climbing} wheel passed the steepest "
        "point of its flange",
    )


def _relative_shift(drive, t, x):
    """Each contact's lateral shift on its rail [m] (its axle's, less the rail's)."""
    pose, _, _ = drive.vehicle.parts.pose(x[: drive.vehicle.n])
    inputs = drive.inputs(t)
    return pose[:, 1] if inputs is None else pose[:, 1] - inputs.rail[2]


def _partner(names, k):
    """The other wheel of contact k's axle (named <axle>.left_contact / right_contact)."""
    axle, _, wheel = names[k].rpartition(".")
    other = "right_contact" if wheel.startswith("left") else "left_contact"
    return f"{axle}.{other}"
