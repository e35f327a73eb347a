"""Track and wheelset set-up: gauge, the height it is measured at, flange-back distance,
rail inclination, the two wheels' nominal rolling radii; and the placing of a rail profile
in the track by its gauge point.

Track gauge is the distance between the gauge faces of the two rails measured a stated
height below the running surface, 14 mm in EN 13848-1 and EN 15302; the flange-back
distance is the distance between the inner faces of the two wheels of a wheelset.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.optimize import brentq

from .errors import SetupError
from .profiles import Profile, parse_inclination

#: Track gauges by name (mm).
GAUGES = {"standard": 1435.0, "indian-broad": 1676.0, "metre": 1000.0}
#: Nominal flange-back distances (mm) where a source gives one for the gauge:
#: standard gauge 1360 mm (EN 13260 / EN 15313, 1357-1363 mm; also the Manchester
#: benchmark set-up); Indian broad gauge 1600 mm (+2/-1 mm), the Indian Railways' "wheel
#: gauge" of broad-gauge coaches and wagons (IRIMEE wheel-set training notes as quoted in
#: public Indian Railways tools; IRCA Part III is the rule book behind them).
FLANGE_BACK = {1435.0: 1360.0, 1676.0: 1600.0}
#: EN 13848-1, EN 15302: gauge measured 14 mm below the running surface.
GAUGE_HEIGHT_MM = 14.0

#: The domains [mm, or the tangent] a track set-up is checked against.
GAUGE_RANGE_MM = (500.0, 2000.0)
ROLLING_RADIUS_RANGE_MM = (150.0, 800.0)
MAX_INCLINATION = 0.1


@dataclasses.dataclass(frozen=True)
class Track:
    """A track and wheelset set-up, lengths in mm, checked on creation.

    Parameters
    ----------
    gauge_mm : float
        The track gauge.
    flange_back_mm : float
        The wheelset's flange-back distance.
    inclination : float
        The tangent of the rails' cant towards the track centre (1:40 is 0.025).
    rolling_radius_left_mm, rolling_radius_right_mm : float
        The wheels' nominal rolling radii.
    gauge_height_mm : float
        How far below the running surface the gauge is measured.

    Raises
    ------
    railsym.contact.SetupError
        A value off its physical domain.

    Examples
    --------
    >>> from railsym.contact import Track
    >>> Track(gauge_mm=1000.0, flange_back_mm=930.0).gauge_mm
    1000.0
    """

    gauge_mm: float = 1435.0
    flange_back_mm: float = 1360.0
    inclination: float = 1 / 40
    rolling_radius_left_mm: float = 460.0
    rolling_radius_right_mm: float = 460.0
    gauge_height_mm: float = GAUGE_HEIGHT_MM

    def __post_init__(self):
        _check("gauge_mm", self.gauge_mm, *GAUGE_RANGE_MM, "a railway track gauge")
        _check(
            "flange_back_mm",
            self.flange_back_mm,
            0.8 * self.gauge_mm,
            self.gauge_mm - 10.0,
            f"a flange-back distance for gauge {self.gauge_mm:g} mm",
        )
        _check(
            "inclination",
            self.inclination,
            -MAX_INCLINATION,
            MAX_INCLINATION,
            "a rail cant (1:40 is 0.025)",
        )
        for side in ("left", "right"):
            name = f"rolling_radius_{side}_mm"
            _check(name, getattr(self, name), *ROLLING_RADIUS_RANGE_MM, "a wheel rolling radius")
        _check("gauge_height_mm", self.gauge_height_mm, 1.0, 30.0, "a gauge measuring height")
        if abs(self.rolling_radius_left_mm - self.rolling_radius_right_mm) > 20.0:
            raise SetupError(
                argument="rolling_radius_right_mm",
                value=self.rolling_radius_right_mm,
                reason=f"differs from the left wheel's {self.rolling_radius_left_mm:g} mm by "
                "more than 20 mm: no wheelset runs on such wheels",
            )

    @property
    def mean_radius_mm(self) -> float:
        return 0.5 * (self.rolling_radius_left_mm + self.rolling_radius_right_mm)

    def radius(self, side) -> float:
        return self.rolling_radius_left_mm if side == 0 else self.rolling_radius_right_mm


def _check(name, value, low, high, what):
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise SetupError(argument=name, value=value, reason="is not a number") from None
    if not (np.isfinite(value) and low <= value <= high):
        raise SetupError(
            argument=name, value=value, reason=f"is not {what} (expected {low:g} to {high:g})"
        )


def track_setup(
    gauge="standard",
    *,
    flange_back_mm=None,
    inclination="1:40",
    rolling_radius_mm=460.0,
    rolling_radius_right_mm=None,
    gauge_height_mm=GAUGE_HEIGHT_MM,
) -> Track:
    """A Track from a gauge name or value, with the gauge's nominal flange-back distance
    where a source gives it.

    Parameters
    ----------
    gauge : str or float
        'standard' (1435), 'indian-broad' (1676), 'metre' (1000) or a gauge in mm.
    flange_back_mm : float, optional
        The wheelset's flange-back distance [mm]; default the gauge's nominal one.
    inclination : str or float
        The rails' cant, '1:40' or a tangent (0.025).
    rolling_radius_mm : float
        The wheels' nominal rolling radius [mm] (the left one's where the right is given).
    rolling_radius_right_mm : float, optional
        The right wheel's [mm] (EN 15302 Annex E's cases with unlike wheels).
    gauge_height_mm : float
        How far below the running surface the gauge is measured [mm].

    Returns
    -------
    Track
        The set-up, checked.

    Raises
    ------
    railsym.contact.SetupError
        A value off its physical domain, or no nominal flange-back for that gauge.

    Examples
    --------
    >>> import railsym
    >>> broad = railsym.track_setup("indian-broad")
    >>> broad.gauge_mm, broad.flange_back_mm, broad.inclination
    (1676.0, 1600.0, 0.025)
    """
    gauge_mm = GAUGES.get(str(gauge).lower()) if isinstance(gauge, str) else gauge
    if gauge_mm is None:
        raise SetupError(
            argument="gauge", value=gauge, reason=f"is not {', '.join(GAUGES)} or a value in mm"
        )
    _check("gauge_mm", gauge_mm, *GAUGE_RANGE_MM, "a railway track gauge")
    if flange_back_mm is None:
        flange_back_mm = FLANGE_BACK.get(float(gauge_mm))
        if flange_back_mm is None:
            raise SetupError(
                argument="flange_back_mm",
                reason=f"is needed: no nominal flange-back distance is known for gauge "
                f"{float(gauge_mm):g} mm",
            )
    right = rolling_radius_mm if rolling_radius_right_mm is None else rolling_radius_right_mm
    return Track(
        gauge_mm=float(gauge_mm),
        flange_back_mm=float(flange_back_mm),
        inclination=parse_inclination(inclination),
        rolling_radius_left_mm=float(rolling_radius_mm),
        rolling_radius_right_mm=float(right),
        gauge_height_mm=float(gauge_height_mm),
    )


def as_track(track) -> Track:
    """A Track from a Track, a gauge name or value in mm (track_setup's other defaults),
    or None (the default Track): what every function taking a track accepts."""
    if track is None:
        return Track()
    if isinstance(track, Track):
        return track
    if isinstance(track, str | int | float | np.integer | np.floating) and not isinstance(
        track, bool
    ):
        return track_setup(track)
    raise SetupError(
        argument="track",
        value=track,
        reason="is not a track: give railsym.track_setup(...) (a Track), a gauge name "
        f"({', '.join(GAUGES)}) or a gauge in mm",
    )


@dataclasses.dataclass(frozen=True, eq=False)
class PlacedRail:
    """A rail in its side frame: u lateral from the track centre towards the field side, v
    up from the running surface. The profile's points turned by `angle` (towards the track
    centre) and moved by (shift_u, shift_v); height() inverts the turn exactly, over the
    part of the profile that is the upper envelope (y_range)."""

    profile: Profile
    angle: float
    shift_u: float
    shift_v: float
    y_range: tuple[float, float]
    guide: tuple[np.ndarray, np.ndarray]  # (u, y) samples: the starting guess of profile_y

    @property
    def u_range(self) -> tuple[float, float]:
        u, _ = self.from_profile(np.array(self.y_range))
        return float(u[0]), float(u[1])

    def from_profile(self, y):
        z = self.profile.height(y)
        c, s = np.cos(self.angle), np.sin(self.angle)
        return c * y - s * z + self.shift_u, s * y + c * z + self.shift_v

    def profile_y(self, u):
        """The profile's lateral coordinate of the envelope point above u (Newton)."""
        w = np.asarray(u, dtype=float) - self.shift_u
        if self.angle == 0.0:
            return w
        c, s = np.cos(self.angle), np.sin(self.angle)
        y = np.interp(w, *self.guide)
        for _ in range(3):
            z, z1, _ = self.profile.surface(y)
            y = np.clip(y - (c * y - s * z - w) / (c - s * z1), *self.y_range)
        return y

    def height(self, u, nu=0):
        return self.heights(u)[nu]

    def heights(self, u):
        """v(u), dv/du and d2v/du2 of the turned profile z(y): with c, s the cosine and
        sine of the angle, dv/du = (s + c z')/(c - s z'), d2v/du2 = z''/(c - s z')^3."""
        y = self.profile_y(u)
        z, z1, z2 = self.profile.surface(y)
        if self.angle == 0.0:
            return z + self.shift_v, z1, z2
        c, s = np.cos(self.angle), np.sin(self.angle)
        d = c - s * z1
        return s * y + c * z + self.shift_v, (s + c * z1) / d, z2 / d**3

    def profile_slope(self, u):
        """d(profile y)/du at the envelope point above u."""
        if self.angle == 0.0:
            return np.ones_like(np.asarray(u, dtype=float))
        z1 = self.profile.spline(self.profile_y(u), 1)
        return 1.0 / (np.cos(self.angle) - np.sin(self.angle) * z1)

    def to_profile(self, u, v):
        """Track-side (u, v) back to the rail profile's own coordinates."""
        du, dv = u - self.shift_u, v - self.shift_v
        c, s = np.cos(self.angle), np.sin(self.angle)
        return c * du + s * dv, -s * du + c * dv


def place_rail(rail: Profile, track: Track, *, step=0.01) -> PlacedRail:
    """Turn the rail profile to the track's inclination (less the cant already in its
    points), find its gauge point gauge_height_mm below the running surface on the gauge
    side, and move it so that this point lies at gauge_mm / 2 from the track centre."""
    angle = float(np.arctan(track.inclination) - np.arctan(rail.inclination))
    y = np.linspace(*rail.extent, int(np.ptp(rail.y) / step) + 2)
    z = rail.height(y)
    c, s = np.cos(angle), np.sin(angle)
    u, v = c * y - s * z, s * y + c * z
    top = int(np.argmax(v))
    level = v[top] if (rail.top_mm is None or angle != 0.0) else rail.top_mm
    lo, hi = _upper_envelope(u, top)
    height = level - track.gauge_height_mm
    k = _gauge_index(v[lo : hi + 1], height, rail, track) + lo
    t = brentq(lambda x: s * x + c * rail.height(x) - height, y[k], y[k + 1], xtol=1e-12)
    gauge_u = c * t - s * rail.height(t)
    return PlacedRail(
        profile=rail,
        angle=angle,
        shift_u=float(0.5 * track.gauge_mm - gauge_u),
        shift_v=float(-level),
        y_range=(float(y[lo]), float(y[hi])),
        guide=(u[lo : hi + 1], y[lo : hi + 1]),
    )


def _upper_envelope(u, top):
    """Index range around the top over which u keeps moving on: beyond it the turned
    profile overhangs (an undercut gauge face after canting), hidden under the head."""
    back = np.flatnonzero(np.diff(u[: top + 1]) <= 0)
    ahead = np.flatnonzero(np.diff(u[top:]) <= 0)
    lo = back[-1] + 1 if back.size else 0
    hi = top + ahead[0] if ahead.size else len(u) - 1
    return lo, hi


def _gauge_index(v, height, rail, track):
    """Sample index where the gauge side, followed from the top, first drops below
    `height` (the crossing lies between it and the next sample)."""
    top = int(np.argmax(v))
    below = np.flatnonzero(v[: top + 1] <= height)
    if not below.size:
        raise SetupError(
            f"rail profile '{rail.name}' does not reach {track.gauge_height_mm:g} mm below "
            "its running surface on the gauge side: the gauge cannot be measured on it"
        )
    return int(below[-1])
