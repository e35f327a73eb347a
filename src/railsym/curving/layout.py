"""Track geometry along the distance s [m]: curvature, cant and the centreline, and the
track-following inputs the vehicle's stations need (railsym issue 32, item 1).

A layout is straights, transitions and circular curves. Curvature kappa [1/m] is signed,
positive for a curve to the LEFT (in the direction of increasing s). Cant h [mm] >= 0 is
the superelevation of the OUTER rail over the cant base b [mm] (the distance between the
rail-head centres); it is a number that carries no side: the outer rail is the right one
on a left curve. A transition is a clothoid: curvature linear in s, and the cant ramps
linearly over the same length. The layout is held as points joined linearly (distance,
curvature, cant, gauge widening): a straight or a curve is two points with equal values,
a transition the line between its neighbours' values.

Sign of the cant angle (the model's convention, generator/frames.py): theta is the roll of
the track plane, LEFT rail up positive, so a left curve (kappa > 0, right rail raised) has
theta = -asin(h/b) < 0 and a right curve theta = +asin(h/b) > 0.

Centreline: heading psi(s) = integral of kappa (0 at the first point), position
(X, Y) = integral of (cos psi, sin psi) from (0, 0), exactly: in closed form on straights
and circles, by 12-point Gauss-Legendre quadrature on clothoid pieces short enough that
the heading turns at most 0.5 rad on each (error far below a micrometre).

Gauge widening [mm] is carried as a value per point and evaluated, but nothing in railsym
uses it yet.

Two file formats (read_layout chooses by the suffix):

CSV (.csv): a header row naming the columns WITH their units, then one row per point;
blank lines and lines starting with '#' are skipped. Columns: distance_m, either
curvature_1_m (signed, 0 on straight track) or radius_m (signed, positive to the left;
inf on straight track: 0 is refused, being no radius), cant_mm, and optionally
gauge_widening_mm. A CSV carries no cant base: read_layout(path, cant_base_mm=1750).

    distance_m,radius_m,cant_mm
    0,inf,0
    50,inf,0
    110,600,100
    310,600,100
    370,inf,0
    420,inf,0

TOML (.toml): the cant base and a list of segments, laid end to end from s = 0:

    cant_base_mm = 1750          # 1676 mm broad gauge
    [[segment]]
    kind = "straight"
    length_m = 50
    [[segment]]
    kind = "transition"          # joins the curvature and cant of its neighbours
    length_m = 60
    [[segment]]
    kind = "curve"
    length_m = 200
    radius_m = 600               # > 0: the side is the direction
    direction = "left"           # or "right"
    cant_mm = 100
    gauge_widening_mm = 0        # optional
    [[segment]]
    kind = "transition"
    length_m = 60
    [[segment]]
    kind = "straight"
    length_m = 50

Checks (ParameterError, one line naming the file, line or segment and the value):
distances strictly increasing; every value finite; radius >= MIN_RADIUS_M; 0 <= cant <=
MAX_CANT_MM, and no cant where the curvature is 0 (which rail would be raised?); the
curvature keeps its sign between two points (a reverse curve passes through a point of
zero curvature and cant); a change of curvature or cant between segments needs a
transition; a transition lies between two straights or curves (not first, not last, not
beside another transition); at most MAX_POINTS points, MAX_SEGMENTS segments,
MAX_LENGTH_M of track and MAX_FILE_BYTES of file; unknown columns and keys are refused.
"""

from __future__ import annotations

import csv
import dataclasses
import math
import tomllib
from functools import cached_property
from pathlib import Path

import numpy as np

from ..errors import ParameterError
from ..files import write_atomically

#: The model's track-following kinematics take the body's yaw relative to the track,
#: about a/R with a <= ~10 m (half the bogie-centre distance), as small: 0.067 rad at
#: 150 m. Sharper curves (tramway, sidings) are outside what the model says.
MIN_RADIUS_M = 150.0
#: A sanity bound, not a design limit: above the 165 mm maximum cant of Indian broad gauge
#: (textbook value, e.g. Rangwala, Railway Engineering; the IRPWM itself not read) and the
#: 180 mm of EN 13803 for standard gauge (as commonly quoted; the standard not read).
MAX_CANT_MM = 200.0
#: Cant base of standard gauge (1435 mm): 1500 mm, the convention of EN 13803 as commonly
#: quoted (UNCHECKED: the standard itself not read).
STANDARD_GAUGE_CANT_BASE_MM = 1500.0
#: Cant base of 1676 mm Indian broad gauge: 1750 mm between the rail-head centres, as the
#: GATE CE 2019 examination takes it ("the gauge as centre-to-centre distance between the
#: rail heads, equal to 1750 mm"; a secondary source: the IRPWM itself not read).
BROAD_GAUGE_CANT_BASE_MM = 1750.0
#: From metre gauge (about 1060 mm between rail-head centres) to broad gauge, with margin:
#: outside, the value is a typing mistake (the gauge for the cant base, a unit).
MIN_CANT_BASE_MM, MAX_CANT_BASE_MM = 900.0, 2000.0
#: Estimate: gauge widening on the sharpest curves is a few tens of millimetres at most;
#: more is a typing mistake.
MAX_GAUGE_WIDENING_MM = 30.0
#: A surveyed line has a point every metre or so: 100 km. More is a mistake.
MAX_POINTS = 100_000
MAX_SEGMENTS = 10_000
#: Longer than any line a curving study covers at once (1000 km): a unit mistake.
MAX_LENGTH_M = 1_000_000.0
#: 100 000 rows of five numbers take about 6 MB.
MAX_FILE_BYTES = 20_000_000
DIRECTIONS = {"left": 1.0, "right": -1.0}
CSV_COLUMNS = ("distance_m", "curvature_1_m", "radius_m", "cant_mm", "gauge_widening_mm")
#: Keys of a TOML segment, by kind, and those it must have.
SEGMENT_KEYS = {
    "straight": ({"kind", "length_m"}, {"kind", "length_m"}),
    "transition": ({"kind", "length_m"}, {"kind", "length_m"}),
    "curve": (
        {"kind", "length_m", "radius_m", "direction", "cant_mm", "gauge_widening_mm"},
        {"kind", "length_m", "radius_m", "direction", "cant_mm"},
    ),
}
#: Heading turned on one quadrature piece of a clothoid at most [rad].
_MAX_TURN_PER_PIECE = 0.5
_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(12)


@dataclasses.dataclass(frozen=True, eq=False)
class TrackPoint:
    """The track at some distances (arrays shaped as the distances)."""

    curvature: np.ndarray  # kappa [1/m], positive to the left
    cant: np.ndarray  # theta [rad], roll of the track plane, left rail up positive
    heading: np.ndarray  # psi_t [rad], 0 at the layout's first point
    x: np.ndarray  # centreline [m], from the first point along its tangent
    y: np.ndarray  # centreline [m], to the left of that tangent
    gauge_widening_mm: np.ndarray  # carried only: nothing uses it yet


@dataclasses.dataclass(frozen=True, eq=False, kw_only=True)
class TrackLayout:
    """A track layout: points joined linearly (straights, clothoid transitions with linear
    cant ramps, circles). Build one with ``curve()``, ``from_points()`` or
    ``railsym.curving.layout.read_layout()``, which check it (so does the constructor,
    naming points by number).

    Parameters
    ----------
    distance_m : ndarray
        The points' distance along the track [m], increasing.
    curvature_1_m : ndarray
        The curvature at each point [1/m] (positive to the left).
    cant_mm : ndarray
        The cant at each point [mm].
    gauge_widening_mm : ndarray
        The gauge widening at each point [mm].
    cant_base_mm : float
        The distance the cant is measured over [mm].
    source : str
        Where it comes from, in words.

    Examples
    --------
    >>> import railsym
    >>> layout = railsym.TrackLayout.curve(radius_m=600.0, cant_mm=0.0, cant_base_mm=1500.0)
    >>> float(layout.distance_m[-1])
    420.0
    """

    distance_m: np.ndarray
    curvature_1_m: np.ndarray
    cant_mm: np.ndarray
    gauge_widening_mm: np.ndarray
    cant_base_mm: float
    source: str = "track layout"

    def __post_init__(self):
        arrays = _checked_points(
            self.distance_m,
            self.curvature_1_m,
            self.cant_mm,
            self.gauge_widening_mm,
            where=lambda i: f"{self.source} point {i + 1}",
        )
        for name, values in zip(
            ("distance_m", "curvature_1_m", "cant_mm", "gauge_widening_mm"), arrays, strict=True
        ):
            values.setflags(write=False)
            object.__setattr__(self, name, values)
        _check_cant_base(self.cant_base_mm, where=self.source)
        object.__setattr__(self, "cant_base_mm", float(self.cant_base_mm))

    @classmethod
    def from_points(
        cls,
        distance_m,
        curvature_1_m,
        cant_mm,
        *,
        cant_base_mm,
        gauge_widening_mm=None,
        source="track layout",
    ) -> TrackLayout:
        """Points joined linearly: curvature and cant are linear in s between them."""
        if gauge_widening_mm is None:
            gauge_widening_mm = np.zeros(np.shape(distance_m))
        return cls(
            distance_m=distance_m,
            curvature_1_m=curvature_1_m,
            cant_mm=cant_mm,
            gauge_widening_mm=gauge_widening_mm,
            cant_base_mm=cant_base_mm,
            source=source,
        )

    @classmethod
    def curve(
        cls,
        *,
        radius_m,
        cant_mm,
        cant_base_mm,
        direction="left",
        transition_m=60.0,
        straight_m=50.0,
        curve_m=200.0,
        gauge_widening_mm=0.0,
    ) -> TrackLayout:
        """Straight, transition, circular curve, transition, straight. No default cant
        base: 1500 mm (standard gauge) and 1750 mm (broad gauge) give cant angles 15 %
        apart, so the caller says which (STANDARD_GAUGE_CANT_BASE_MM, ...)."""
        for name, value in (
            ("straight_m", straight_m),
            ("transition_m", transition_m),
            ("curve_m", curve_m),
        ):
            if not _is_number(value) or not 0 < value <= MAX_LENGTH_M:
                raise ParameterError(
                    f"TrackLayout.curve: {name} = {value!r}, expected a length > 0 m"
                )
        circle = {"kind": "curve", "length_m": curve_m, "radius_m": radius_m}
        circle.update(direction=direction, cant_mm=cant_mm)
        circle.update(gauge_widening_mm=gauge_widening_mm)
        straight = {"kind": "straight", "length_m": straight_m}
        transition = {"kind": "transition", "length_m": transition_m}
        tables = (straight, transition, circle, transition, straight)
        return _layout_from_tables(
            tables, cant_base_mm=cant_base_mm, source="TrackLayout.curve", label="segment"
        )

    @property
    def length_m(self) -> float:
        return float(self.distance_m[-1] - self.distance_m[0])

    @cached_property
    def _grid(self):
        """The points, clothoid intervals cut into quadrature pieces; heading and
        position at each (positions as complex numbers X + iY)."""
        s, kappa = _quadrature_pieces(self.distance_m, self.curvature_1_m)
        length = np.diff(s)
        rate = np.diff(kappa) / length
        turn = kappa[:-1] * length + 0.5 * rate * length**2
        heading = np.concatenate(([0.0], np.cumsum(turn)))
        step = _advance(heading[:-1], kappa[:-1], rate, length)
        position = np.concatenate(([0j], np.cumsum(step)))
        return s, kappa, rate, heading, position

    def at(self, distance_m) -> TrackPoint:
        """The track at distances inside the layout (any array shape)."""
        s = self._inside(distance_m, what="distance")
        grid, kappa, rate, heading, position = self._grid
        k = np.clip(np.searchsorted(grid, s, side="right") - 1, 0, grid.size - 2)
        t = s - grid[k]
        shape = np.shape(distance_m)
        signed_cant = np.interp(s, self.distance_m, self.cant_mm * np.sign(self.curvature_1_m))
        centre = position[k] + _advance(heading[k], kappa[k], rate[k], t)
        return TrackPoint(
            curvature=(kappa[k] + rate[k] * t).reshape(shape),
            cant=0.0 - np.arcsin(signed_cant / self.cant_base_mm).reshape(shape),
            heading=(heading[k] + kappa[k] * t + 0.5 * rate[k] * t**2).reshape(shape),
            x=centre.real.reshape(shape),
            y=centre.imag.reshape(shape),
            gauge_widening_mm=np.interp(s, self.distance_m, self.gauge_widening_mm).reshape(shape),
        )

    def station_inputs(self, distance_m, offsets_m) -> dict:
        """The track-following inputs of stations at distances s0 + x_i (x_i: a body's
        longitudinal position, positive forward; the vehicle reference at s0), in the frame
        of the track tangent at s0 (origin on the centreline there, x along the tangent,
        y left): track_lateral u_i [m] and track_yaw chi_i [rad] of the track at
        s0 + x_i, its cant theta_i [rad] and curvature kappa_i [1/m].

        The stations lie at ARC LENGTH x_i from s0: on a circle u = (1 - cos(kappa x))/kappa
        and chi = kappa x exactly, the track point's own x being sin(kappa x)/kappa, which
        differs from x_i by kappa^2 x^3/6 (0.07 mm at 10 m and 150 m radius)."""
        reference = self._inside(distance_m, what="vehicle distance")
        if reference.size != 1:
            raise ParameterError(f"vehicle distance must be one number, got {reference.size}")
        values, _ = self.stations_along(reference, offsets_m)
        return {name: value[0] for name, value in values.items()}

    def stations_along(self, distances_m, offsets_m) -> tuple[dict, dict]:
        """station_inputs of the vehicle at each of the references s0 (r of them) and
        their derivatives d/ds0 (what a vehicle running at V meets: V d/ds0), each
        {quantity: (r, stations)}. With chi_i = psi(s0 + x_i) - psi(s0) and the station's
        position relative to s0's frame w_i (u_i = Im w_i): d chi_i/ds0 = kappa_i -
        kappa(s0), d u_i/ds0 = sin chi_i - kappa(s0) Re w_i; cant and curvature change
        along s at the slope of the points' lines (a transition's, 0 elsewhere)."""
        reference = self._inside(distances_m, what="vehicle distance")
        offsets = _offsets(offsets_m)
        for end in (reference.min(), reference.max()):
            self._stations(end, offsets)
        here = self.at(reference)
        there = self.at(reference[:, None] + offsets[None, :])
        turn = there.heading - here.heading[:, None]
        relative = ((there.x - here.x[:, None]) + 1j * (there.y - here.y[:, None])) * np.exp(
            -1j * here.heading[:, None]
        )
        values = {
            "track_lateral": relative.imag,
            "track_yaw": turn,
            "cant": there.cant,
            "curvature": there.curvature,
        }
        stations = reference[:, None] + offsets[None, :]
        signed = self.cant_mm * np.sign(self.curvature_1_m) / self.cant_base_mm
        rates = {
            "track_lateral": np.sin(turn) - here.curvature[:, None] * relative.real,
            "track_yaw": there.curvature - here.curvature[:, None],
            "cant": -self._line_slope(stations, signed) / np.cos(there.cant),
            "curvature": self._line_slope(stations, self.curvature_1_m),
        }
        return values, rates

    def _line_slope(self, s, values):
        """d/ds of `values` joined linearly between the points, at distances s (the
        slope of the line on the far side of a point: the one s runs onto)."""
        last = self.distance_m.size - 2
        k = np.clip(np.searchsorted(self.distance_m, s, side="right") - 1, 0, last)
        return (np.diff(values) / np.diff(self.distance_m))[k]

    def _stations(self, reference, offsets):
        stations = reference + offsets
        first, last = self.distance_m[0], self.distance_m[-1]
        outside = np.flatnonzero((stations < first) | (stations > last))
        if outside.size:
            i = outside[0]
            raise ParameterError(
                f"station at offset {offsets[i]:g} m from the vehicle at {reference:g} m "
                f"lies at {stations[i]:g} m, outside {self.source} ({first:g} to {last:g} m)"
            )
        return stations

    def _inside(self, distance_m, *, what):
        s = np.asarray(distance_m, dtype=float).ravel()
        first, last = self.distance_m[0], self.distance_m[-1]
        outside = np.flatnonzero(~np.isfinite(s) | (s < first) | (s > last))
        if outside.size:
            raise ParameterError(
                f"{what} {s[outside[0]]:g} m is outside {self.source} ({first:g} to {last:g} m)"
            )
        return s


def uniform_curve_inputs(offsets_m, *, curvature, cant_angle) -> dict:
    """station_inputs on an infinitely long circle of curvature kappa [1/m] (positive
    left) and cant angle theta [rad] (left rail up positive; a left curve's cant is < 0):
    the steady curving solver's inputs."""
    offsets = _offsets(offsets_m)
    if not (math.isfinite(curvature) and abs(curvature) <= 1 / MIN_RADIUS_M):
        raise ParameterError(
            f"curvature {curvature:g} 1/m: expected finite and at most 1/{MIN_RADIUS_M:g} m "
            "in size (the smallest radius the model takes)"
        )
    largest = math.asin(MAX_CANT_MM / STANDARD_GAUGE_CANT_BASE_MM)
    if not (math.isfinite(cant_angle) and abs(cant_angle) <= largest):
        raise ParameterError(
            f"cant_angle {cant_angle:g} rad: expected finite and at most {largest:.4f} rad "
            f"in size ({MAX_CANT_MM:g} mm over {STANDARD_GAUGE_CANT_BASE_MM:g} mm)"
        )
    turn = curvature * offsets
    return {
        # (1 - cos(kappa x))/kappa, without cancellation and finite at kappa = 0
        "track_lateral": offsets * np.sin(turn / 2) * np.sinc(turn / (2 * np.pi)),
        "track_yaw": turn,
        "cant": np.full(offsets.shape, float(cant_angle)),
        "curvature": np.full(offsets.shape, float(curvature)),
    }


def _offsets(offsets_m):
    offsets = np.asarray(offsets_m, dtype=float).ravel()
    if not 1 <= offsets.size <= MAX_POINTS or not np.all(np.isfinite(offsets)):
        raise ParameterError(
            f"station offsets must be 1 to {MAX_POINTS} finite distances [m], got "
            f"{np.asarray(offsets_m).ravel()[:5]}"
        )
    return offsets


def _advance(heading, curvature, rate, t):
    """X + iY travelled over [0, t] from heading psi with curvature kappa + rate * tau:
    exact chords where rate = 0, Gauss-Legendre on clothoid pieces (<= 0.5 rad)."""
    heading, curvature, rate, t = np.broadcast_arrays(heading, curvature, rate, t)
    turn = curvature * t
    travel = t * np.sinc(turn / (2 * np.pi)) * np.exp(1j * (heading + turn / 2))
    clothoid = rate != 0
    if np.any(clothoid):
        h, k, c, span = (a[clothoid] for a in (heading, curvature, rate, t))
        tau = 0.5 * span[:, None] * (_GAUSS_NODES + 1)
        phase = h[:, None] + k[:, None] * tau + 0.5 * c[:, None] * tau**2
        travel[clothoid] = 0.5 * span * (np.exp(1j * phase) @ _GAUSS_WEIGHTS)
    return travel


def _quadrature_pieces(s, kappa):
    """Cut each clothoid interval into pieces on which the heading turns <= 0.5 rad
    (the curvature stays on its line; circles and straights stay whole)."""
    length = np.diff(s)
    sloped = np.diff(kappa) != 0
    turn = np.maximum(np.abs(kappa[:-1]), np.abs(kappa[1:])) * length
    pieces = np.where(sloped, np.maximum(np.ceil(turn / _MAX_TURN_PER_PIECE), 1), 1)
    pieces = pieces.astype(int)
    first = np.repeat(np.cumsum(pieces) - pieces, pieces)
    fraction = (np.arange(pieces.sum()) - first) / np.repeat(pieces, pieces)
    cut = np.concatenate((np.repeat(s[:-1], pieces) + fraction * np.repeat(length, pieces), s[-1:]))
    return cut, np.interp(cut, s, kappa)


# --- checks -----------------------------------------------------------------------------


def _checked_points(distance, curvature, cant, widening, *, where):
    """The four columns as float arrays, or ParameterError naming where(i) of the first
    bad point."""
    columns = {"distance_m": distance, "curvature_1_m": curvature, "cant_mm": cant}
    columns["gauge_widening_mm"] = widening
    try:
        arrays = {name: np.array(v, dtype=float).ravel() for name, v in columns.items()}
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{where(0)}: the points are not numbers ({exc})") from None
    sizes = {a.size for a in arrays.values()}
    count = arrays["distance_m"].size
    if len(sizes) != 1:
        raise ParameterError(f"{where(0)}: the columns differ in length ({sorted(sizes)})")
    if not 2 <= count <= MAX_POINTS:
        raise ParameterError(f"{where(0)}: {count} points, expected 2 to {MAX_POINTS}")
    for name, values in arrays.items():
        _refuse_first(~np.isfinite(values), where, lambda i, n=name, v=values: f"{n} = {v[i]}")
    s, kappa, h, w = arrays.values()
    _refuse_first(
        np.concatenate(([False], np.diff(s) <= 0)),
        where,
        lambda i: f"distance_m = {s[i]:g} does not increase (before it {s[i - 1]:g})",
    )
    if s[-1] - s[0] > MAX_LENGTH_M:
        raise ParameterError(
            f"{where(count - 1)}: distance_m = {s[-1]:g} makes {s[-1] - s[0]:g} m of track, "
            f"more than {MAX_LENGTH_M:g} m (a unit mistake?)"
        )
    _refuse_first(
        np.abs(kappa) > 1 / MIN_RADIUS_M,
        where,
        lambda i: (
            f"curvature_1_m = {kappa[i]:g} (radius {1 / abs(kappa[i]):.4g} m) is "
            f"sharper than the {MIN_RADIUS_M:g} m radius the model takes"
        ),
    )
    _check_cant_and_widening(h, w, where=where)
    _check_sides(kappa, h, where=where)
    return s, kappa, h, w


def _check_cant_and_widening(cant, widening, *, where):
    _refuse_first(
        (cant < 0) | (cant > MAX_CANT_MM),
        where,
        lambda i: f"cant_mm = {cant[i]:g} is outside 0 to {MAX_CANT_MM:g} mm",
    )
    _refuse_first(
        (widening < 0) | (widening > MAX_GAUGE_WIDENING_MM),
        where,
        lambda i: (
            f"gauge_widening_mm = {widening[i]:g} is outside 0 to {MAX_GAUGE_WIDENING_MM:g} mm"
        ),
    )


def _check_sides(curvature, cant, *, where):
    """The outer rail is known only where the track curves, and stays on one side
    between two points."""
    _refuse_first(
        (curvature == 0) & (cant > 0),
        where,
        lambda i: f"cant_mm = {cant[i]:g} on straight track (curvature 0): no outer rail to raise",
    )
    _refuse_first(
        np.concatenate(([False], curvature[1:] * curvature[:-1] < 0)),
        where,
        lambda i: (
            f"curvature_1_m = {curvature[i]:g} after {curvature[i - 1]:g}: a reverse "
            "curve needs a point of zero curvature and cant between"
        ),
    )


def _refuse_first(bad, where, describe):
    found = np.flatnonzero(bad)
    if found.size:
        raise ParameterError(f"{where(found[0])}: {describe(found[0])}")


def _check_cant_base(value, *, where):
    if not (_is_number(value) and MIN_CANT_BASE_MM <= value <= MAX_CANT_BASE_MM):
        raise ParameterError(
            f"{where}: cant_base_mm = {value!r}: expected {MIN_CANT_BASE_MM:g} to "
            f"{MAX_CANT_BASE_MM:g} mm (rail-head centre distance: "
            f"{STANDARD_GAUGE_CANT_BASE_MM:g} standard gauge, {BROAD_GAUGE_CANT_BASE_MM:g} "
            "broad gauge)"
        )


def _curvature_from_radius(radius, *, where, name="radius_m"):
    """Signed radius [m] (inf: straight) -> curvature [1/m]."""
    if math.isinf(radius):
        return 0.0
    if radius == 0 or math.isnan(radius):
        raise ParameterError(f"{where}: {name} = {radius:g} is no radius (inf: straight track)")
    if abs(radius) < MIN_RADIUS_M:
        raise ParameterError(
            f"{where}: {name} = {radius:g} is sharper than the {MIN_RADIUS_M:g} m radius the "
            "model takes"
        )
    return 1.0 / radius


# --- segments (TOML, TrackLayout.curve) -----------------------------------------------------


@dataclasses.dataclass(frozen=True)
class _Segment:
    kind: str
    length_m: float
    label: str
    curvature_1_m: float = 0.0
    cant_mm: float = 0.0
    gauge_widening_mm: float = 0.0

    def values(self):
        return (self.curvature_1_m, self.cant_mm, self.gauge_widening_mm)

    def describe(self):
        return (
            f"{self.kind} of {self.label} (curvature {self.curvature_1_m:.6g} 1/m, cant "
            f"{self.cant_mm:g} mm, gauge widening {self.gauge_widening_mm:g} mm)"
        )


def _layout_from_tables(tables, *, cant_base_mm, source, label) -> TrackLayout:
    if not 1 <= len(tables) <= MAX_SEGMENTS:
        raise ParameterError(f"{source}: {len(tables)} segments, expected 1 to {MAX_SEGMENTS}")
    _check_cant_base(cant_base_mm, where=source)
    segments = [_segment(table, label=f"{source} {label} {n}") for n, table in enumerate(tables, 1)]
    _check_sequence(segments)
    distance, curvature, cant, widening = _points_of(segments)
    return TrackLayout.from_points(
        distance,
        curvature,
        cant,
        cant_base_mm=cant_base_mm,
        gauge_widening_mm=widening,
        source=source,
    )


def _segment(table, *, label) -> _Segment:
    if not isinstance(table, dict):
        raise ParameterError(f"{label}: expected a table of keys, got {table!r}")
    kind = table.get("kind")
    if not isinstance(kind, str) or kind not in SEGMENT_KEYS:
        raise ParameterError(
            f"{label}: kind = {kind!r}, expected one of {', '.join(map(repr, SEGMENT_KEYS))}"
        )
    allowed, required = SEGMENT_KEYS[kind]
    unknown = sorted(set(table) - allowed)
    missing = sorted(required - set(table))
    if unknown or missing:
        problem = f"unknown key(s) {', '.join(unknown)}" if unknown else ""
        problem += ("; " if unknown and missing else "") + (
            f"missing {', '.join(missing)}" if missing else ""
        )
        raise ParameterError(f"{label} ({kind}): {problem} (keys: {', '.join(sorted(allowed))})")
    length = _number(table, "length_m", where=label)
    if not 0 < length <= MAX_LENGTH_M:
        raise ParameterError(f"{label}: length_m = {length:g}, expected > 0 m")
    if kind != "curve":
        return _Segment(kind, length, label)
    radius = _number(table, "radius_m", where=label)
    if radius <= 0 or math.isinf(radius):
        raise ParameterError(f"{label}: radius_m = {radius:g}, expected > 0 (side: direction)")
    direction = table["direction"]
    if not isinstance(direction, str) or direction not in DIRECTIONS:
        raise ParameterError(f"{label}: direction = {direction!r}, expected 'left' or 'right'")
    curvature = DIRECTIONS[direction] * _curvature_from_radius(radius, where=label)
    cant = _number(table, "cant_mm", where=label)
    widening = _number(table, "gauge_widening_mm", where=label, default=0.0)
    _check_cant_and_widening(np.array([cant]), np.array([widening]), where=lambda _: label)
    return _Segment(kind, length, label, curvature, cant, widening)


def _is_number(value) -> bool:
    return isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool)


def _number(table, key, *, where, default=None) -> float:
    value = table.get(key, default)
    if not _is_number(value):
        raise ParameterError(f"{where}: {key} = {value!r} is not a number")
    if not math.isfinite(value):
        raise ParameterError(f"{where}: {key} = {value!r} is not finite")
    return float(value)


def _check_sequence(segments):
    """Straights and curves meet only where their values agree; a transition joins two of
    them, of curvature of one sign."""
    for n, segment in enumerate(segments):
        before = segments[n - 1] if n > 0 else None
        after = segments[n + 1] if n + 1 < len(segments) else None
        if segment.kind != "transition":
            if before and before.kind != "transition" and before.values() != segment.values():
                raise ParameterError(
                    f"{segment.label}: {segment.kind} after the {before.describe()}: "
                    "the change needs a transition"
                )
            continue
        if before is None or after is None:
            raise ParameterError(
                f"{segment.label}: a transition must lie between two straights or curves"
            )
        if after.kind == "transition":
            raise ParameterError(
                f"{after.label}: transition beside the transition of {segment.label}: "
                "transitions cannot overlap (each joins a straight or curve to another)"
            )
        if before.curvature_1_m * after.curvature_1_m < 0:
            raise ParameterError(
                f"{segment.label}: transition from a left to a right curve: put a straight "
                "between two transitions"
            )


def _points_of(segments):
    """Two points per straight or curve (a transition is the line between them)."""
    points, start = [], 0.0
    for segment in segments:
        end = start + segment.length_m
        if segment.kind != "transition":
            for s in (start, end):
                if not points or s != points[-1][0]:
                    points.append((s, *segment.values()))
        start = end
    return np.array(points, dtype=float).T


# --- files ----------------------------------------------------------------------------------


def read_layout(path, *, cant_base_mm=None) -> TrackLayout:
    """A layout from a .csv (points) or .toml (segments) file; see the module docstring.
    A CSV needs cant_base_mm; a TOML file gives its own (cant_base_mm, if given too, must
    agree)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".csv", ".toml"):
        raise ParameterError(f"track layout {path}: expected a .csv or .toml file")
    text = _read_text(path)
    if suffix == ".csv":
        return _read_csv(text, path=path, cant_base_mm=cant_base_mm)
    return _read_toml(text, path=path, cant_base_mm=cant_base_mm)


def _read_text(path: Path) -> str:
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise ParameterError(
                f"track layout {path}: larger than {MAX_FILE_BYTES / 1e6:g} MB, not a layout"
            )
        return path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise ParameterError(f"track layout {path} not found") from None
    except IsADirectoryError:
        raise ParameterError(f"track layout {path} is a folder, not a file") from None
    except UnicodeDecodeError:
        raise ParameterError(f"track layout {path}: not a text file (UTF-8)") from None
    except OSError as exc:
        raise ParameterError(f"cannot read track layout {path}: {exc.strerror}") from None


def _read_toml(text, *, path, cant_base_mm) -> TrackLayout:
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"track layout {path}: not valid TOML ({exc})") from None
    unknown = sorted(set(data) - {"cant_base_mm", "segment"})
    if unknown:
        raise ParameterError(
            f"track layout {path}: unknown key(s) {', '.join(unknown)} (keys: cant_base_mm, "
            "[[segment]])"
        )
    tables = data.get("segment")
    if not isinstance(tables, list):
        raise ParameterError(f"track layout {path}: no [[segment]] tables")
    file_base = data.get("cant_base_mm")
    if file_base is None and cant_base_mm is None:
        raise ParameterError(f"track layout {path}: cant_base_mm missing")
    if file_base is not None and cant_base_mm is not None and file_base != cant_base_mm:
        raise ParameterError(
            f"track layout {path}: cant_base_mm = {file_base!r} in the file, {cant_base_mm!r} given"
        )
    base = cant_base_mm if file_base is None else file_base
    return _layout_from_tables(tables, cant_base_mm=base, source=str(path), label="[[segment]]")


def _read_csv(text, *, path, cant_base_mm) -> TrackLayout:
    if cant_base_mm is None:
        raise ParameterError(
            f"track layout {path}: a CSV carries no cant base: give cant_base_mm "
            f"({STANDARD_GAUGE_CANT_BASE_MM:g} standard gauge, {BROAD_GAUGE_CANT_BASE_MM:g} "
            "1676 mm broad gauge)"
        )
    _check_cant_base(cant_base_mm, where=f"track layout {path}")
    lines = [
        (n, line)
        for n, line in enumerate(text.splitlines(), 1)
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if len(lines) - 1 > MAX_POINTS:
        raise ParameterError(f"track layout {path}: more than {MAX_POINTS} rows")
    if not lines:
        raise ParameterError(f"track layout {path}: empty (expected a header row)")
    header = [name.strip() for name in next(csv.reader([lines[0][1]]))]
    _check_header(header, path=path)
    columns = _csv_columns(header, lines[1:], path=path)
    numbers = [n for n, _ in lines[1:]] or [lines[0][0]]

    def where(i):
        return f"track layout {path} line {numbers[i]}"

    if "radius_m" in columns:
        columns["curvature_1_m"] = [
            _curvature_from_radius(r, where=where(i)) for i, r in enumerate(columns["radius_m"])
        ]
    widening = columns.get("gauge_widening_mm", [0.0] * len(columns["distance_m"]))
    points = (columns["distance_m"], columns["curvature_1_m"], columns["cant_mm"], widening)
    _checked_points(*points, where=where)
    return TrackLayout.from_points(
        *points[:3], cant_base_mm=cant_base_mm, gauge_widening_mm=widening, source=str(path)
    )


def _check_header(header, *, path):
    unknown = [name for name in header if name not in CSV_COLUMNS]
    expected = "distance_m, curvature_1_m or radius_m, cant_mm, optional gauge_widening_mm"
    if unknown:
        raise ParameterError(
            f"track layout {path}: unknown column(s) {', '.join(unknown)} (columns: {expected})"
        )
    repeated = sorted({name for name in header if header.count(name) > 1})
    missing = [name for name in ("distance_m", "cant_mm") if name not in header]
    curvatures = [name for name in ("curvature_1_m", "radius_m") if name in header]
    if repeated or missing or len(curvatures) != 1:
        problem = (
            f"column(s) {', '.join(repeated)} repeated"
            if repeated
            else f"missing {', '.join(missing)}"
            if missing
            else "expected one of curvature_1_m and radius_m"
        )
        raise ParameterError(f"track layout {path}: header {problem} (columns: {expected})")


def _csv_columns(header, rows, *, path):
    columns = {name: [] for name in header}
    for n, line in rows:
        cells = next(csv.reader([line]))
        if len(cells) != len(header):
            raise ParameterError(
                f"track layout {path} line {n}: {len(cells)} values, the header names "
                f"{len(header)} columns"
            )
        for name, cell in zip(header, cells, strict=True):
            try:
                columns[name].append(float(cell))
            except ValueError:
                raise ParameterError(
                    f"track layout {path} line {n}: {name} = {cell.strip()!r} is not a number"
                ) from None
    return columns


def write_layout_csv(layout: TrackLayout, path):
    """The layout's points as a CSV read_layout reads back exactly (the cant base is not
    in it: give it to read_layout)."""
    rows = ["distance_m,curvature_1_m,cant_mm,gauge_widening_mm"]
    for point in zip(
        layout.distance_m,
        layout.curvature_1_m,
        layout.cant_mm,
        layout.gauge_widening_mm,
        strict=True,
    ):
        rows.append(",".join(repr(float(value)) for value in point))
    write_atomically(Path(path), ("\n".join(rows) + "\n").encode())
