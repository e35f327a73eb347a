"""The contact table: every contact quantity on the shift grid, with interpolants the
linear and nonlinear models evaluate and differentiate, and the values at the centred
position that the linear model takes.

Keys carry their unit: *_mm, *_rad, *_per_mm (curvatures, 1/mm); delta_tan_contact_angle
is dimensionless; two_point_* are booleans. 'left' and 'right' are seen in the running
direction. The rows' shift y (ContactTable.shift_mm, in as_dict and files
rail_level_shift_mm) is the wheelset's lateral shift at rail level, the midpoint of its two
tape-circle points, positive towards the left rail (so y > 0 brings the left flange to its
rail); axle_shift_mm is the axle centre's, the same for the level wheelset (roll=False)
and y - r sin(roll) with roll=True. roll_angle_rad is positive raising the left wheel;
axle_height_mm is the height of the axle centre above the running surface (with roll=False
that of its midpoint, interpolated between the two wheels' heights at their contact
points) and vertical_mm its change from y = 0; contact_y_* is lateral in the track (positive to
the left, 0 at the track centre) and contact_z_* vertical from the running surface.
Contact angles are positive where the surface rises towards the track centre (tread and
flange of both wheels), so a symmetric pair has mirrored angles. wheel_contact_* and
rail_contact_* are the contact points' lateral coordinates in each profile's own frame.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property

import numpy as np
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator

from .errors import SetupError


@dataclasses.dataclass(frozen=True)
class Jump:
    """A contact-point jump of one wheel between two grid rows: where the linear and the
    smooth answers stop holding.

    Parameters
    ----------
    side : {"left", "right"}
        The wheel.
    shift_mm : tuple of float
        The two rows' shifts [mm].
    wheel_mm, rail_mm : tuple of float
        The contact point on the wheel and on the rail at each row [mm].
    delta_r_mm : tuple of float
        Δr at each row [mm].

    Examples
    --------
    >>> from railsym.contact import contact_table, track_setup
    >>> table = contact_table("S1002", "60E1", track_setup("standard"))
    >>> table.jumps[0].side, table.jumps[0].shift_mm
    ('right', (-6.65, -6.6))
    """

    side: str
    shift_mm: tuple[float, float]
    wheel_mm: tuple[float, float]
    rail_mm: tuple[float, float]
    delta_r_mm: tuple[float, float]


@dataclasses.dataclass(frozen=True, kw_only=True)
class NominalContact:
    """The contact at one shift, the centred position y = 0 (``ContactTable.nominal``)
    unless said otherwise (``contact_at``), for the linear model.

    The conicity is half the slope of Δr: for a cone of slope λ on any rail exactly λ
    with ``roll=False`` (the cone slope of the linear model's wheel, whose own geometry
    adds the roll coupling); with ``roll=True`` λ (1 + R dφ/dy) to first order on a crown
    of radius R, λ on a knife edge. The slopes are exact derivatives with respect to y;
    curvatures are positive where the surface is convex (1/mm).

    Parameters
    ----------
    conicity : float
        Half the slope of Δr.
    delta_r_mm : float
        Δr [mm].
    roll_slope_per_mm : float
        The wheelset roll angle's slope [rad/mm].
    contact_angle_slope_per_mm : float
        The contact-angle difference's slope [rad/mm].
    delta_tan_slope_per_mm : float
        The slope of the contact angles' tangents' difference [1/mm].
    contact_angle_left_rad, contact_angle_right_rad : float
        Each wheel's contact angle.
    rolling_radius_left_mm, rolling_radius_right_mm : float
        Each wheel's rolling radius.
    contact_half_distance_mm : float
        Half the lateral distance between the contact points.
    wheel_curvature_left_per_mm, wheel_curvature_right_per_mm : float
        Each wheel's profile curvature at its contact.
    rail_curvature_left_per_mm, rail_curvature_right_per_mm : float
        Each rail's head curvature at its contact.

    Examples
    --------
    >>> from railsym.contact import contact_table, track_setup
    >>> table = contact_table("S1002", "60E1", track_setup("standard"))
    >>> round(table.nominal.conicity, 4), round(table.nominal.rolling_radius_left_mm, 2)
    (0.107, 459.91)
    """

    conicity: float
    delta_r_mm: float
    roll_slope_per_mm: float
    contact_angle_slope_per_mm: float
    delta_tan_slope_per_mm: float
    contact_angle_left_rad: float
    contact_angle_right_rad: float
    rolling_radius_left_mm: float
    rolling_radius_right_mm: float
    contact_half_distance_mm: float
    wheel_curvature_left_per_mm: float
    wheel_curvature_right_per_mm: float
    rail_curvature_left_per_mm: float
    rail_curvature_right_per_mm: float

    @property
    def rolling_radius_mm(self) -> float:
        return 0.5 * (self.rolling_radius_left_mm + self.rolling_radius_right_mm)


@dataclasses.dataclass(frozen=True, eq=False, kw_only=True)
class ContactTable:
    """Contact quantities on the shift grid (see the module's docstring).

    ``interpolant(key)`` is a piecewise cubic through the rows with the exact
    derivatives of the geometry at the rows (where these are consistent with the
    neighbouring rows; shape-preserving ones next to contact jumps and folds), so its
    ``.derivative()`` is exact for the interpolant.

    Parameters
    ----------
    shift_mm : ndarray
        The wheelset's lateral shifts at rail level [mm].
    values : dict
        Each quantity's values on the grid, by name.
    slopes : dict
        Their exact derivatives with respect to the shift.
    jumps : tuple of Jump
        The contact-point jumps between rows.
    flange_contact_mm : tuple
        Where each wheel reaches flange contact [mm].
    setup : dict
        The profiles and track, in words and values.
    _cache : dict
        The interpolants made so far (internal).

    Examples
    --------
    >>> from railsym.contact import contact_table, track_setup
    >>> table = contact_table("S1002", "60E1", track_setup("standard"))
    >>> table.values["rolling_radius_left_mm"].shape == table.shift_mm.shape
    True
    """

    shift_mm: np.ndarray
    values: dict
    slopes: dict
    jumps: tuple
    flange_contact_mm: tuple
    setup: dict
    _cache: dict = dataclasses.field(default_factory=dict, repr=False)

    @property
    def range_mm(self) -> tuple[float, float]:
        return float(self.shift_mm[0]), float(self.shift_mm[-1])

    def keys(self):
        return ["rail_level_shift_mm", *self.values]

    def __getitem__(self, key) -> np.ndarray:
        if key in ("shift_mm", "rail_level_shift_mm"):
            return self.shift_mm
        try:
            return self.values[key]
        except KeyError:
            raise SetupError(f"no contact quantity {key!r} (known: {self.keys()})") from None

    def as_dict(self) -> dict:
        """Arrays keyed by quantity with the unit in the key, the rows' shift
        (rail_level_shift_mm) first."""
        return {key: np.array(self[key]) for key in self.keys()}

    def interpolant(self, key):
        if key not in self._cache:
            self._cache[key] = self._build(key)
        return self._cache[key]

    def __call__(self, key, y, nu=0):
        """The interpolant of `key` (or its nu-th derivative) at shifts y in mm."""
        y = np.asarray(y, dtype=float)
        low, high = self.range_mm
        if np.any((y < low - 1e-9) | (y > high + 1e-9)):
            raise SetupError(
                f"shift outside the contact table ({low:g} to {high:g} mm, up to flange contact)"
            )
        spline = self.interpolant(key)
        return spline(y) if nu == 0 else spline.derivative(nu)(y)

    def _build(self, key):
        values = self[key]
        if values.dtype == bool:
            raise SetupError(f"{key!r} is a flag, not a quantity to interpolate")
        if key not in self.slopes:
            return PchipInterpolator(self.shift_mm, values)
        return CubicHermiteSpline(self.shift_mm, values, _limited(self.shift_mm, values,
                                                                   self.slopes[key]))  # fmt: skip

    def rail_outline(self, side):
        """The rail of `side` ('left'/'right') in the track: (Y, Z) in mm, Y positive to
        the left from the track centre, Z up from the running surface."""
        k = _side_index(side)
        placed = self.setup["placed_rails"][k]
        y = np.linspace(*placed.y_range, 1500)
        u, v = placed.from_profile(y)
        return (u if k == 0 else -u), v

    def wheel_outline(self, side, shift_mm):
        """The wheel of `side` placed as the table has it at the shift (a grid row near
        it): (Y, Z) in mm like rail_outline."""
        k = _side_index(side)
        row = int(np.argmin(np.abs(self.shift_mm - shift_mm)))
        wheel, track = self.setup["profiles"][0][k], self.setup["track"]
        sign = 1.0 if k == 0 else -1.0
        phi = sign * self.values["roll_angle_rad"][row]
        contact_u = sign * self.values[f"contact_y_{side}_mm"][row]
        height = self.values["axle_height_mm"][row]
        if not self.setup["roll"]:  # each wheel at its own height, the wheelset level
            height, phi = height + phi * contact_u, 0.0
        s = np.linspace(*wheel.extent, 1500)
        p = 0.5 * track.flange_back_mm - wheel.back_face_mm + s
        q = wheel.height(s) - track.radius(k)
        y_a = sign * self.values["axle_shift_mm"][row]
        u = y_a + np.cos(phi) * p - np.sin(phi) * q
        v = height + np.sin(phi) * p + np.cos(phi) * q
        return (u if k == 0 else -u), v

    @cached_property
    def nominal(self) -> NominalContact:
        """The values and exact slopes at y = 0."""
        rows = np.flatnonzero(np.abs(self.shift_mm) < 1e-9)
        if not rows.size:
            raise SetupError("the contact table has no row at y = 0")
        i = int(rows[0])
        return _contact(lambda key: float(self.values[key][i]),
                        lambda key: float(self.slopes[key][i]))  # fmt: skip

    def contact_at(self, shift_mm) -> NominalContact:
        """The values and slopes at one shift, of the interpolants (y = 0: nominal, from
        the rows): the centred contact of a pair whose equilibrium lies off y = 0."""
        shift = float(shift_mm)
        return _contact(lambda key: float(self(key, shift)),
                        lambda key: float(self(key, shift, nu=1)))  # fmt: skip


def _contact(value, slope) -> NominalContact:
    """A NominalContact from value(key) and slope(key) at one shift."""
    return NominalContact(
        conicity=0.5 * slope("delta_r_mm"),
        delta_r_mm=value("delta_r_mm"),
        roll_slope_per_mm=slope("roll_angle_rad"),
        contact_angle_slope_per_mm=slope("contact_angle_difference_rad"),
        delta_tan_slope_per_mm=slope("delta_tan_contact_angle"),
        contact_angle_left_rad=value("contact_angle_left_rad"),
        contact_angle_right_rad=value("contact_angle_right_rad"),
        rolling_radius_left_mm=value("rolling_radius_left_mm"),
        rolling_radius_right_mm=value("rolling_radius_right_mm"),
        contact_half_distance_mm=0.5
        * (value("contact_y_left_mm") - value("contact_y_right_mm")),
        wheel_curvature_left_per_mm=value("wheel_curvature_left_per_mm"),
        wheel_curvature_right_per_mm=value("wheel_curvature_right_per_mm"),
        rail_curvature_left_per_mm=value("rail_curvature_left_per_mm"),
        rail_curvature_right_per_mm=value("rail_curvature_right_per_mm"),
    )  # fmt: skip


def as_table(table, function) -> ContactTable:
    """`table` where it is a ContactTable; else the InputError that says what to pass."""
    if not isinstance(table, ContactTable):
        raise SetupError(
            f"{function} takes a contact table, got {type(table).__name__} {table!r:.40}: "
            "give railsym.contact_table(wheel, rail, track)"
        )
    return table


def _side_index(side):
    if side not in ("left", "right"):
        raise SetupError(f"side must be 'left' or 'right', got {side!r}")
    return 0 if side == "left" else 1


def _limited(x, values, exact):
    """Node derivatives for the Hermite interpolant: the exact one where it agrees with
    the shape-preserving (Fritsch-Carlson, as scipy's PCHIP) estimate to within 30 % of
    the local slope scale, the PCHIP one elsewhere (next to jumps and folds, where one
    grid interval cannot follow the exact slope without overshooting)."""
    pchip = PchipInterpolator(x, values).derivative()(x)
    secant = np.diff(values) / np.diff(x)
    scale = np.maximum(np.abs(np.r_[secant[0], secant]), np.abs(np.r_[secant, secant[-1]]))
    agree = np.abs(exact - pchip) <= 0.3 * (np.abs(pchip) + scale)
    return np.where(agree & np.isfinite(exact), exact, pchip)
