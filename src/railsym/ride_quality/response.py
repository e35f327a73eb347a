"""Ride: the vehicle's response to random track irregularities, and its ride indices.

The linear model M q'' + C q' + K q = F_d xi + F_v xi' (equation (2) of Sharma 2013) is
driven by the irregularities xi of the rails under each wheel. Wheelset j meets the track
a wheelbase delay tau_j = (x_lead - x_j) / V after the leading one, so in the frequency
domain xi_j = exp(-i w tau_j) eta_r(j)(w), eta the four rail channels (left and right
vertical, left and right lateral; railsym.track_spectra builds their cross-spectra from the
vertical profile, cross-level and alignment, mutually uncorrelated). Then

    H(w) = (K - w^2 M + i w C)^-1 (F_d + i w F_v) E(w)          (37 x 4 per frequency)

and the acceleration at a car-body point is -w^2 times its displacement, a linear
combination of the car body's coordinates (small rotations: lateral y + yaw dx - roll dz,
vertical z + roll dy - pitch dx, offsets from the c.g.). Its PSD is H S H^H; Sperling's Wz
and the ISO 2631-1 weighted rms come from it (railsym.comfort).

There is no stationary response where the linear model is unstable (any track input
excites the growing mode without bound): ride refuses such a speed, naming the mode.

What the numbers are not: the model is linear about the static equilibrium on straight
track, with linear creep and no flange or other wheel-rail non-linearity, and the track
spectrum is a statistical description, not a measured line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError, ParameterError, UnstableError
from ..linear.modal import modes
from ..units import KMH
from . import comfort
from . import spectra as track_spectra

DIRECTIONS = ("vertical", "lateral")
ISO_WEIGHTING = {"vertical": "Wk", "lateral": "Wd"}
DEFAULT_BAND_HZ = (0.1, 30.0)
DEFAULT_FREQUENCIES = 1200


@dataclass(frozen=True)
class FloorPoint:
    """A point of the car body, in vehicle axes [m]: x forward from the vehicle centre,
    y to the left, z above rail top."""

    name: str
    x: float
    y: float
    z: float


def parse_point(text) -> FloorPoint:
    """'NAME=x,y,z' (metres) -> FloorPoint."""
    name, sep, rest = str(text).partition("=")
    parts = rest.split(",")
    try:
        if not sep or not name.strip() or len(parts) != 3:
            raise ValueError
        x, y, z = (float(v) for v in parts)
    except ValueError:
        raise InputError(
            f"point '{text}': expected NAME=x,y,z in metres, e.g. 'seat=5.0,1.0,1.8'"
        ) from None
    if not all(math.isfinite(v) for v in (x, y, z)):
        raise InputError(f"point '{text}': coordinates must be finite")
    return FloorPoint(name.strip(), x, y, z)


@dataclass
class Layout:
    """Where the model meets the track and the car body: rail channel and x of each
    input, the car body's c.g. and its coordinate indices, the bogie centres."""

    channel: np.ndarray  # (inputs,) index into track_spectra.RAIL_CHANNELS
    x: np.ndarray  # (inputs,) nominal x of the contact [m]
    car_body: np.ndarray  # (3,) c.g. position
    car_coordinates: dict  # dof -> coordinate index
    bogie_x: tuple  # x of the bogie-frame (or bolster) centres, front first


def layout(vehicle) -> Layout:
    """From the generated geometry (the model's own positions, nothing typed in)."""
    model = vehicle.model
    bodies, points = vehicle.geometry()
    names = [i.name for i in model.meta.inputs]
    if not names:
        raise ParameterError(f"model '{model.name}' has no track inputs: no ride response")
    channel = []
    for name, point in zip(names, points, strict=True):
        direction = name.rsplit(".", 1)[1]
        side = "left" if point[1] > 0 else "right"
        channel.append(track_spectra.RAIL_CHANNELS.index(f"{side}_{direction}"))
    car = [b for b in model.meta.bodies if b.group == "car_body"]
    if not car:
        raise ParameterError(f"model '{model.name}' has no car body: no floor points")
    car = car[0]
    index = {c.name: k for k, c in enumerate(model.meta.coordinates)}
    coords = {dof: index[f"{car.name}.{dof}"] for dof in car.dofs}
    frames = [bodies[b.name][0] for b in model.meta.bodies if b.group in ("bogie_frame",)] or [
        bodies[b.name][0] for b in model.meta.bodies if b.group == "wheelset"
    ]
    return Layout(
        np.array(channel),
        points[:, 0].copy(),
        np.asarray(bodies[car.name]),
        coords,
        tuple(sorted(set(round(float(x), 6) for x in frames), reverse=True)),
    )


def default_points(vehicle, *, floor_height=None):
    """Car-body floor points: the centre and over each bogie centre, at `floor_height`
    above rail (default: the car body's c.g. height)."""
    where = layout(vehicle)
    z = float(where.car_body[2] if floor_height is None else floor_height)
    points = [FloorPoint("centre", 0.0, 0.0, z)]
    if len(where.bogie_x) == 2:
        front, rear = where.bogie_x
        points += [FloorPoint("over front bogie", front, 0.0, z)]
        points += [FloorPoint("over rear bogie", rear, 0.0, z)]
    return points


def check_points(vehicle, points):
    """Refuse a point off the car body's outline (the model's declared length, width and
    height above rail; a model that declares none accepts any point)."""
    car = next(b for b in vehicle.meta.bodies if b.group == "car_body")
    if not car.outline:
        return
    length, width, top, _ = car.outline
    x0 = float(layout(vehicle).car_body[0])
    for p in points:
        if abs(p.x - x0) <= length / 2 and abs(p.y) <= width / 2 and 0 <= p.z <= top:
            continue
        raise InputError(
            f"point '{p.name}' at ({p.x:g}, {p.y:g}, {p.z:g}) m lies off the car body "
            f"({length:g} m long, {width:g} m wide, up to {top:g} m above rail: "
            f"|x| <= {length / 2:g}, |y| <= {width / 2:g}, 0 <= z <= {top:g})"
        )


def output_rows(where: Layout, points, n):
    """(points x directions, n) rows: the displacement of each point in each direction."""
    rows = np.zeros((len(points), len(DIRECTIONS), n))
    c = where.car_coordinates
    for k, p in enumerate(points):
        dx, dy, dz = np.array([p.x, p.y, p.z]) - where.car_body
        vertical = {"z": 1.0, "roll": dy, "pitch": -dx}
        lateral = {"y": 1.0, "yaw": dx, "roll": -dz}
        for d, weights in enumerate((vertical, lateral)):
            for dof, w in weights.items():
                if dof in c:
                    rows[k, d, c[dof]] += w
    return rows


def _excitation(channel, delays, w):
    """(frequencies, inputs, 4): exp(-i w tau_j) of each input into its rail channel."""
    spread = np.zeros((len(channel), len(track_spectra.RAIL_CHANNELS)))
    spread[np.arange(len(channel)), channel] = 1.0
    return np.exp(-1j * w[:, None, None] * np.asarray(delays)[None, :, None]) * spread


@dataclass(frozen=True, kw_only=True)
class Excited:
    """The vehicle at one speed as the track drives it: M q'' + C q' + K q = F_d xi +
    F_v xi', each input xi_j its rail channel delayed by tau_j; `blocks` are index
    arrays of coordinates that M, C, K do not couple (solved one by one)."""

    vehicle: object
    speed: float
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    F_displacement: np.ndarray
    F_velocity: np.ndarray
    channel: np.ndarray
    delays: np.ndarray

    @property
    def blocks(self):
        return [b.states[: len(b.states) // 2] for b in self.vehicle.blocks]

    def transfer(self, f_hz):
        """Complex displacement response of every coordinate to each rail channel,
        (frequencies, n, 4), by a direct solve per frequency: (K - w^2 M + i w C) H =
        (F_d + i w F_v) E, E the delays exp(-i w tau_j) of each input summed into its
        channel."""
        w = 2 * np.pi * np.asarray(f_hz, dtype=float)
        E = _excitation(self.channel, self.delays, w)
        H = np.zeros((len(w), self.M.shape[0], E.shape[2]), dtype=complex)
        Fd, Fv = self.F_displacement, self.F_velocity
        for rows in self.blocks:
            if not (np.any(Fd[rows]) or np.any(Fv[rows])):
                continue
            ix = np.ix_(rows, rows)
            Z = (
                self.K[ix][None]
                - w[:, None, None] ** 2 * self.M[ix][None]
                + 1j * w[:, None, None] * self.C[ix][None]
            )
            B = Fd[rows] @ E + 1j * w[:, None, None] * (Fv[rows] @ E)
            H[:, rows, :] = np.linalg.solve(Z, B)
        return H

    def output_transfer(self, f_hz, rows):
        """rows @ transfer(f_hz): the response of a few outputs, (frequencies, outputs, 4).

        Through the eigen-decomposition of each block's state matrix (the vehicle's, shared
        with its other analyses): with x = (q, q'), (i w - A) x = (0, M^-1 B(w)), so
        R q = (R V_q) diag(1/(i w - lambda)) V^-1 (0, M^-1 B). The sum is checked against
        the direct solve at the band's ends and middle; where it disagrees
        (ill-conditioned eigenvectors) the direct solve answers instead."""
        w = 2 * np.pi * np.asarray(f_hz, dtype=float)
        E = _excitation(self.channel, self.delays, w)
        out = np.zeros((len(w), rows.shape[0], E.shape[2]), dtype=complex)
        Fd, Fv = self.F_displacement, self.F_velocity
        for k, block in enumerate(self.blocks):
            R = rows[:, block]
            if not np.any(R) or not (np.any(Fd[block]) or np.any(Fv[block])):
                continue
            lam, V, _ = self.vehicle.block_spectrum(k, self.speed, vectors=True)
            M = self.M[np.ix_(block, block)]
            out += _modal_sum((lam, V), M, (Fd[block], Fv[block]), R, E, w)
        check = np.unique([0, len(w) // 2, len(w) - 1])
        direct = np.einsum("on,fnr->for", rows, self.transfer(np.asarray(f_hz)[check]))
        scale = np.abs(direct).max() or 1.0
        if np.abs(out[check] - direct).max() > MODAL_CHECK_TOLERANCE * scale:
            return np.einsum("on,fnr->for", rows, self.transfer(f_hz))
        return out


MODAL_CHECK_TOLERANCE = 1e-7  # relative; beyond it the direct solve is used


def _modal_sum(eigen, M, forces, R, E, w):
    """R q for each frequency through the eigenvalues and vectors (lambda, V) of a
    block's state matrix."""
    n = M.shape[0]
    Fd, Fv = forces
    lam, V = eigen
    left = np.linalg.solve(V, np.vstack([np.zeros((n, n)), np.eye(n)]))  # V^-1 (0; I)
    f, inputs, cases = E.shape
    flat = E.transpose(1, 0, 2).reshape(inputs, f * cases)  # one product for all frequencies
    iw = np.repeat(1j * w, cases)
    both = np.vstack([left @ np.linalg.solve(M, Fd), left @ np.linalg.solve(M, Fv)]) @ flat
    modal = (both[: 2 * n] + iw * both[2 * n :]) / (iw - lam[:, None])  # (2n, f * cases)
    return (R @ V[:n] @ modal).reshape(-1, f, cases).transpose(1, 0, 2)


def excited(vehicle, speed, where) -> Excited:
    """The vehicle at `speed` [m/s] with its inputs' channels and wheelbase delays."""
    M, C, K = vehicle.matrices(speed)
    Fd, Fv = vehicle.input_matrices()
    delays = (where.x.max() - where.x) / speed
    return Excited(
        vehicle=vehicle, speed=speed, M=M, C=C, K=K, F_displacement=Fd, F_velocity=Fv,
        channel=where.channel, delays=delays,
    )  # fmt: skip


@dataclass
class RideResult:
    """Acceleration PSDs [(m/s^2)^2/Hz] and indices per floor point and direction."""

    model: str
    parameter_set: str
    speed: float  # m/s
    track: str
    f_hz: np.ndarray
    points: list
    psd: np.ndarray  # (points, directions, frequencies)
    missing: tuple = ()  # track components the spectrum does not give (zero)
    rms: np.ndarray = field(init=False)  # (points, directions) [m/s^2]
    sperling: np.ndarray = field(init=False)  # Wz
    iso: np.ndarray = field(init=False)  # ISO 2631-1 weighted rms [m/s^2]

    def __post_init__(self):
        shape = self.psd.shape[:2]
        self.rms, self.sperling, self.iso = (np.zeros(shape) for _ in range(3))
        for k in range(shape[0]):
            for d, direction in enumerate(DIRECTIONS):
                g = self.psd[k, d]
                self.rms[k, d] = math.sqrt(max(np.trapezoid(g, self.f_hz), 0.0))
                self.sperling[k, d] = comfort.sperling_index(self.f_hz, g, direction)
                self.iso[k, d] = comfort.weighted_rms(self.f_hz, g, ISO_WEIGHTING[direction])

    def rows(self):
        for k, p in enumerate(self.points):
            for d, direction in enumerate(DIRECTIONS):
                yield p, direction, self.rms[k, d], self.iso[k, d], self.sperling[k, d]

    def text(self, vehicle, track) -> str:
        """The ride at this speed of `vehicle` on `track` (a spectrum): a line a point and
        direction."""
        head = (f"{vehicle.title}; parameter set {vehicle.parameter_set}; {self.speed / KMH:g} "
                f"km/h on {track.title} (linear model, straight track)")  # fmt: skip
        return "\n".join([head, *self.table_lines()])

    def table_lines(self):
        band = f"{self.f_hz[0]:g}-{self.f_hz[-1]:g} Hz"
        lines = [
            f"{'point':<20} {'direction':<9} {'rms [m/s^2]':>12} "
            f"{'ISO 2631 aw [m/s^2]':>20} {'Sperling Wz':>12}"
        ]
        for p, direction, rms, iso, wz in self.rows():
            weighting = ISO_WEIGHTING[direction]
            lines.append(
                f"{p.name:<20} {direction:<9} {rms:>12.4f} {iso:>14.4f} ({weighting}) {wz:>12.2f}"
            )
        lines.append(f"(accelerations {band}, {len(self.f_hz)} frequencies)")
        if self.missing:
            lines.append(
                f"(the track file gives no {', '.join(self.missing)} spectrum: taken as zero)"
            )
        return lines

    def as_dict(self):
        return {
            "model": self.model,
            "parameter_set": self.parameter_set,
            "speed_km_h": round(self.speed / KMH, 6),
            "track": self.track,
            "track_components_missing": list(self.missing),
            "band_hz": [float(self.f_hz[0]), float(self.f_hz[-1])],
            "frequencies": len(self.f_hz),
            "points": [
                {
                    "name": p.name,
                    "position_m": [p.x, p.y, p.z],
                    **{
                        direction: {
                            "rms_m_s2": float(self.rms[k, d]),
                            "iso2631_weighted_rms_m_s2": float(self.iso[k, d]),
                            "iso2631_weighting": ISO_WEIGHTING[direction],
                            "sperling_wz": float(self.sperling[k, d]),
                        }
                        for d, direction in enumerate(DIRECTIONS)
                    },
                }
                for k, p in enumerate(self.points)
            ],
        }


@dataclass(frozen=True)
class RideAgainstSpeed:
    """Ride at each speed of a range: a result where the linear model is stable, the
    refusal (railsym.errors.UnstableError) where it is not."""

    results: list  # RideResult, ascending speed
    unstable: list  # UnstableError, ascending speed

    @property
    def speeds_refused(self):
        return [e.speed for e in self.unstable]

    def text(self, vehicle, track) -> str:
        """The ride indices a line a speed, point and direction."""
        lines = [f"{vehicle.title}; parameter set {vehicle.parameter_set}; track {track.title}",
                 f"{'speed [km/h]':>12}  {'point':<20} {'direction':<9} {'aw [m/s^2]':>11} "
                 f"{'Wz':>6}"]  # fmt: skip
        lines += [f"{r.speed / KMH:>12.1f}  {p.name:<20} {direction:<9} {iso:>11.4f} {wz:>6.2f}"
                  for r in self.results for p, direction, _, iso, wz in r.rows()]  # fmt: skip
        return "\n".join(lines)

    def refusal_text(self) -> str:
        """One line naming the unstable speeds and the least stable mode at the first."""
        if not self.unstable:
            return ""
        first = self.unstable[0]
        listed = ", ".join(f"{v / KMH:g}" for v in self.speeds_refused)
        return (
            f"no ride response at {listed} km/h: the linear model is unstable there "
            f"(at {first.speed / KMH:g} km/h {first.mode}, Re λ = {first.growth:+.4g} 1/s)"
        )

    def as_dict(self):
        return {
            "results": [r.as_dict() for r in self.results],
            "unstable": [
                {"speed_km_h": round(e.speed / KMH, 6), "mode": e.mode, "growth_1_s": e.growth}
                for e in self.unstable
            ],
        }


def speed_steps(low, high, step):
    """The speeds [m/s] from `low` to `high` by `step`, `high` the last."""
    inside = np.arange(low, high, step)  # `high` may round just above a step
    return np.append(inside[inside < high * (1 - 1e-9)], high)


def ride_against_speed(vehicle, speeds, track, **options) -> RideAgainstSpeed:
    """`ride` at each speed; the unstable speeds are kept as refusals, not dropped, so that
    a curve of Wz against speed shows where it stops.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    speeds : sequence of float
        The speeds [m/s].
    track : str, path or TrackSpectrum
        As for `ride`.
    **options
        Passed on to `ride` (points, band, count, floor_height).

    Returns
    -------
    RideAgainstSpeed
        One RideResult a stable speed, and the refused speeds with their reasons.

    Examples
    --------
    >>> import railsym
    >>> curve = railsym.ride_against_speed(railsym.load("icf37"), [20.0, 30.0], "fra-4",
    ...                                    count=100)
    >>> len(curve.results)
    2
    """
    results, unstable = [], []
    for speed in speeds:
        try:
            results.append(ride(vehicle, speed, track, **options))
        except UnstableError as refused:
            unstable.append(refused)
    return RideAgainstSpeed(results, unstable)


def spectrum(track):
    """A bundled track spectrum by name, or a user PSD table from a CSV file."""
    if isinstance(track, track_spectra.TrackSpectrum):
        return track
    if track in track_spectra.SPECTRA:
        return track_spectra.SPECTRA[track]
    if str(track).lower().endswith(".csv"):
        return track_spectra.user_spectrum(track)
    raise InputError(
        f"unknown track '{track}' (bundled: {', '.join(track_spectra.SPECTRA)}; "
        "or a CSV file of wavenumber and PSD columns)"
    )


def frequencies(*, band=DEFAULT_BAND_HZ, count=DEFAULT_FREQUENCIES):
    low, high = (float(v) for v in band)
    if not 0 < low < high or count < 2:
        raise InputError(
            f"frequency band must be 0 < low < high with >= 2 frequencies, got "
            f"{low:g}-{high:g} Hz, {count}"
        )
    return np.geomspace(low, high, int(count))


def ride(
    vehicle,
    speed,
    track,
    *,
    points=None,
    band=DEFAULT_BAND_HZ,
    count=DEFAULT_FREQUENCIES,
    floor_height=None,
) -> RideResult:
    """Ride at `speed` on `track`: acceleration PSDs, rms, ISO 2631-1 weighted rms and
    Sperling's Wz at each floor point, from the frequency response to random track
    irregularities.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    speed : float
        The speed [m/s].
    track : str, path or TrackSpectrum
        A bundled spectrum ('fra-1' ... 'fra-6', 'erri-low', 'erri-high') or a CSV file.
    points : dict, optional
        Floor points by name, ``{"seat": (x, y, z)}`` [m]; default the car body's centre
        and over each bogie.
    band : tuple of float
        The frequency band [Hz].
    count : int
        Frequencies in the band.
    floor_height : float, optional
        The height of the default points [m] (default: the car body's c.g.).

    Returns
    -------
    RideResult
        ``.psd``, ``.rms``, ``.iso``, ``.sperling`` (points x directions: vertical,
        lateral), ``.points``.

    Raises
    ------
    railsym.UnstableError
        The vehicle is unstable at `speed` (no steady response), naming the mode.

    Examples
    --------
    >>> import railsym
    >>> result = railsym.ride(railsym.load("icf37"), 80 / 3.6, "fra-4", count=200)
    >>> [point.name for point in result.points], result.sperling.shape
    (['centre', 'over front bogie', 'over rear bogie'], (3, 2))
    """
    if not speed > 0:
        raise InputError(f"speed must be > 0, got {speed / KMH:g} km/h")
    track = spectrum(track)
    f = frequencies(band=band, count=count)
    where = layout(vehicle)
    check_stable(vehicle, speed)
    points = list(points or default_points(vehicle, floor_height=floor_height))
    check_points(vehicle, points)
    response = point_response(vehicle, speed, f, where, points)
    # temporal cross-spectra of the rail channels, (m^2/Hz), at the wavenumbers w / V
    rails = track.rail_spectra(2 * np.pi * f / speed) * 2 * np.pi / speed
    psd = np.einsum("pdfr,frs,pdfs->pdf", response, rails, response.conj()).real
    return RideResult(
        vehicle.name, vehicle.parameter_set, speed, track.name, f, points, psd, track.missing
    )


def check_stable(vehicle, speed):
    """Refuse `speed` [m/s] where the linear model has an unstable mode: a PSD there would
    be the transfer function's value, not a response the vehicle ever settles to."""
    unstable = modes(vehicle, speed).unstable
    if not unstable:
        return
    worst = max(unstable, key=lambda m: m.eigenvalue.real)
    growth = worst.eigenvalue.real
    raise UnstableError(
        f"no ride response at {speed / KMH:g} km/h: the linear model is unstable there "
        f"({worst.name}, {worst.frequency_hz:.3g} Hz, Re λ = {growth:+.4g} 1/s); "
        "ride needs a stable vehicle (see railsym critical-speed)",
        speed=speed,
        mode=worst.name,
        growth=growth,
    )


def point_response(vehicle, speed, f_hz, where, points):
    """Acceleration response of each point and direction to each rail channel,
    (points, directions, frequencies, 4), in (m/s^2) per m of irregularity."""
    system = excited(vehicle, speed, where)
    rows = output_rows(where, points, vehicle.n)
    Y = system.output_transfer(f_hz, rows.reshape(-1, vehicle.n))
    w2 = (2 * np.pi * np.asarray(f_hz)) ** 2
    Y = -w2[:, None, None] * Y  # (f, outputs, 4) accelerations
    return np.moveaxis(Y.reshape(len(f_hz), *rows.shape[:2], -1), 0, 2)


RAIL_SHARE = {  # how one component enters the rail channels (z_L, z_R, y_L, y_R)
    "vertical": (1.0, 1.0, 0.0, 0.0),
    "cross_level": (0.5, -0.5, 0.0, 0.0),
    "alignment": (0.0, 0.0, 1.0, 1.0),
}


def time_domain_rms(vehicle, speed, track, *, points=None, length=4000.0, step=None, seed=0):
    """RMS accelerations (points, directions) from simulations over synthesised profiles
    with the track's spectrum in the ride band (scipy.signal.lsim, exact discretisation),
    each over the second of two passes of the periodic record: a cross-check of the
    frequency-domain result (Parseval). The components (vertical profile, cross-level,
    alignment) are uncorrelated, so they are simulated one at a time and their mean
    squares added: one realisation of them together would add cross terms that only
    vanish on average."""
    from scipy.signal import lsim

    track = spectrum(track)
    where = layout(vehicle)
    points = list(points or default_points(vehicle))
    low, high = DEFAULT_BAND_HZ
    step = step or speed / (8 * high)
    band = (2 * np.pi * low / speed, 2 * np.pi * high / speed)
    A, B, _, D = vehicle.state_space_matrices(speed)
    n = A.shape[0] // 2
    rows = output_rows(where, points, n).reshape(-1, n)
    # accelerations: the lower half of x' (the car body has no direct track input, so
    # the input-derivative part of q'' vanishes at its rows)
    if np.any(rows @ D[n:]):
        raise ParameterError("a floor point moves with a track input directly: no lsim form")
    system = (A, B, rows @ A[n:], rows @ B[n:])
    mean_square = 0.0
    for k, component in enumerate(track_spectra.COMPONENTS):
        s, profile = track_spectra.synthesise(track, component, length, step, seed + k, band)
        period = len(s) * step
        t = np.arange(2 * len(s)) * step / speed
        share = np.array(RAIL_SHARE[component])[where.channel]
        xi = np.column_stack(
            [
                w * np.interp(speed * t + x - where.x.min(), s, profile, period=period)
                for w, x in zip(share, where.x, strict=True)
            ]
        )
        _, y, _ = lsim(system, xi, t, interp=True)
        mean_square = mean_square + np.mean(y[len(s) :] ** 2, axis=0)
    return np.sqrt(mean_square).reshape(len(points), len(DIRECTIONS))
