"""The wheel-rail geometry the nonlinear contact reads: per wheel, functions of the
lateral shift Y of its axle on the track, on a uniform grid, each a cubic Hermite
interpolant (value and node slope per row; C1, its derivatives exact for the
interpolant, complex-step safe).

From a contact table of the level wheelset (railsym.contact.contact_table, roll=False:
EN 15302's model, each wheel lowered onto its rail) the channels are, in the side frame
of each wheel (u lateral towards the field side, v up; railsym.contact.wheelrail):

    H   rise of the axle height at which the wheel touches, from its value at Y = 0
        (contact_z + rolling_radius; dH/dY = s tan(gamma) exactly, s = +1 left, -1 right)
    A1  p - r t              (p the contact's lateral distance from the axle centre,
                              r the rolling radius, t = tan(gamma) the contact slope)
    A2  t p - r (1 + 2 t^2) + w r^2 - (1 + t^2 - w r)^2 c
    B2  t A1
    R   r
    R1  t (r + (1 + t^2 - w r) c)
    P   p
    P1  -(r + (1 + t^2 - w r) c)
    T   t

with w = d2v/du2 of the wheel at the contact and c = 1/kappa, kappa = w - d2v/du2 of the
rail (> 0 for non-conforming contact; both from the table's curvatures). For a roll phi
(positive raising the left wheel) and yaw psi of the axle the gap of the wheel over its
rail, to second order in phi and psi about the exact level contact, is

    g = Z - H(Y) + s phi A1(Y) + phi^2 A2(Y) / 2 + psi^2 B2(Y) / 2

(Z the rise of the axle centre), the rolling radius r = R + s phi R1, the contact's
lateral distance p = P + s phi P1, and the contact point lies an angle
theta = arctan(s T sin psi) ahead of the axle's lowest point. Derivation: the gap is the
least of v - v_rail(u) over the wheel points, u = Y_s + cos(phi) p - sin(phi) q,
v = Z + sin(phi) p + cos(phi) q (q = -r the wheel's height below the axle); its first
derivatives follow from the envelope theorem (the tangency dg/ds = 0 at the contact),
its second ones add the contact point's movement ds/dphi = -dT/dphi / kappa from the
implicit-function theorem (the same relations railsym.contact.geometry uses for the
table's slopes). For yaw, a wheel circle of radius r at lateral position p over a rail
profile v_rail(y) has its lowest point over the rail at tan(theta) = t sin(psi), and
the gap rises by psi^2 t (p - r t) / 2 (the contact point fixed to first order).
Checked: for a cone of slope lambda on a knife edge (t = lambda, w = 0, c = 0) these are
the linear model's exact second-order geometry (generator/contact_geometry.py), and the
tests compare the Jacobian with its matrices.

A rigid table's contact point jumps (S1002 on 60E1: from the tread to the flange root at
a shift of about 0.7 mm at 1676 mm gauge) make r, gamma and p step between two rows and
H kink; a branch of periodic orbits cannot be continued through a step (Newton's method
needs a differentiable flow). `smoothed` regularises the channels over a stated width w:
each is convolved in Y with the raised-cosine kernel (1 + cos(pi Y / w)) / (2 w) on
|Y| < w (compact: the channels farther than w from a jump keep their shape, so the
steady state's slopes at Y = 0 are untouched while w is less than the jump's shift), the
values and the slopes alike (the convolution commutes with d/dY, so the exact relations
dH/dY = s T, dR/dY, ... keep holding). This stands in for the elastic
contact, whose patch of a few millimetres spreads the load over both points of a
two-point contact and turns the jump into a continuous transition (J. Piotrowski &
H. Chollet, Vehicle System Dynamics 43 (2005) 455-483, sec. 3; smoothed contact
functions for continuation: C. Kaas-Petersen & H. True, Proc. 9th IAVSD Symposium,
Linkoeping 1985, Swets & Zeitlinger 1986, 208-221). The result must not depend on w:
tests/hunting/test_bifurcation.py checks two widths against each other.

Without profiles, `knife_edge` builds the same channels in closed form for the linear
model's cone on a knife-edge rail, from each contact's conicity, rolling radius and
contact half-distance.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.interpolate import PchipInterpolator

from ..errors import ParameterError

CHANNELS = ("H", "A1", "A2", "B2", "R", "R1", "P", "P1", "T")
#: Largest 1/kappa used [m]: where the relative curvature kappa of wheel and rail falls
#: towards 0 (near a contact-point jump) the contact would move without bound under a
#: small roll; it is capped at the least kappa of S1002 on 60E1 (about 0.6 1/m) less
#: margin. A second-order expansion does not describe a jump; the table's jump is in H.
MAX_COMPLIANCE_M = 2.0
#: Extent [m] and spacing of the knife-edge channels (the cone has no flange: beyond
#: this a run is reported as leaving the contact geometry).
KNIFE_EDGE_EXTENT_M = 0.02
KNIFE_EDGE_STEP_M = 0.0005
#: Quadrature points of the smoothing convolution per grid interval.
SMOOTHING_SAMPLES = 8
#: Least number of grid intervals across the smoothing kernel's half-width.
SMOOTHED_NODES = 4
#: Largest smoothing width [m]: beyond a few millimetres (the contact patch's size) it
#: would wash out the profiles' shape itself.
MAX_SMOOTHING_M = 0.005


@dataclass(frozen=True)
class WheelGeometry:
    """Channels of every contact: values and node slopes (contacts, nodes, channels) on
    the grids start + step * k (per contact), with the contact angle's flange limit."""

    start: np.ndarray
    step: np.ndarray
    values: np.ndarray
    slopes: np.ndarray
    source: str

    @property
    def nodes(self) -> int:
        return self.values.shape[1]

    @property
    def range_m(self):
        """(low, high) shift [m] of each contact's grid, shape (contacts, 2)."""
        end = self.start + self.step * (self.nodes - 1)
        return np.stack([self.start, end], axis=-1)

    def evaluate(self, shift):
        """(value, d/dY, d2/dY2) of every channel at the contacts' shifts `shift` [m]
        (shape (..., contacts), real or complex), each (..., contacts, channels)."""
        u = (shift - self.start) / self.step
        k = np.clip(np.floor(np.real(u)).astype(int), 0, self.nodes - 2)
        t = (u - k)[..., None]
        contact = np.arange(self.values.shape[0])
        y0, y1 = self.values[contact, k], self.values[contact, k + 1]
        d0, d1 = (
            self.slopes[contact, k] * self.step[:, None],
            self.slopes[contact, k + 1] * self.step[:, None],
        )
        a = 2 * (y0 - y1) + d0 + d1  # p(t) = y0 + d0 t + b t^2 + a t^3
        b = 3 * (y1 - y0) - 2 * d0 - d1
        h = self.step[:, None]
        value = y0 + t * (d0 + t * (b + t * a))
        first = (d0 + t * (2 * b + 3 * t * a)) / h
        second = (2 * b + 6 * t * a) / (h * h)
        return value, first, second

    def outside(self, shift):
        """Where a shift [m] (..., contacts) lies beyond its contact's grid."""
        low, high = self.range_m[:, 0], self.range_m[:, 1]
        return (shift < low) | (shift > high)


def smoothed(wheels: WheelGeometry, width_m: float) -> WheelGeometry:
    """The channels convolved in the shift with the raised-cosine kernel of half-width
    `width_m` [m] (module docstring). The convolution is of the interpolant itself, by
    quadrature on SMOOTHING_SAMPLES points per grid interval (a jump's rise lies between
    two rows, where the node slopes do not see it), values and slopes alike; beyond its
    ends the grid is extended along each channel's tangent, and it is refined to at least
    SMOOTHED_NODES intervals per `width_m`. 0, or a width below the quadrature's step
    (its kernel one point: the identity), returns `wheels`."""
    if not 0.0 <= width_m <= MAX_SMOOTHING_M:
        raise ParameterError(
            f"contact smoothing {width_m * 1e3:g} mm: must be between 0 and "
            f"{MAX_SMOOTHING_M * 1e3:g} mm"
        )
    fine = float(wheels.step[0]) / SMOOTHING_SAMPLES
    if width_m < fine:  # a kernel narrower than the quadrature's step is the identity
        return wheels
    every = SMOOTHING_SAMPLES // _refinement(float(wheels.step[0]), width_m)
    reach = int(np.ceil(width_m / fine))
    offsets = np.arange(-reach, reach + 1) * fine
    kernel = 1.0 + np.cos(np.pi * np.clip(offsets / width_m, -1.0, 1.0))
    kernel /= kernel.sum()
    count = (wheels.nodes - 1) * SMOOTHING_SAMPLES + 1
    shift = wheels.start[None, :] + fine * np.arange(-reach, count + reach)[:, None]
    low, high = wheels.range_m[:, 0], wheels.range_m[:, 1]
    inside = np.clip(shift, low, high)
    value, first, _ = wheels.evaluate(inside)  # (samples, contacts, channels)
    value = value + first * (shift - inside)[..., None]  # the tangent beyond the ends

    def convolve(a):
        return np.apply_along_axis(np.convolve, 0, a, kernel, mode="valid")

    out = WheelGeometry(
        start=wheels.start,
        step=wheels.step * every / SMOOTHING_SAMPLES,
        values=np.moveaxis(convolve(value)[::every], 0, 1),
        slopes=np.moveaxis(convolve(first)[::every], 0, 1),
        source=f"{wheels.source}, smoothed over {width_m * 1e3:g} mm (raised cosine)",
    )
    return _at_rest_as(out, wheels)


#: Channels whose value at Y = 0 fixes the steady state: the axle height (the wheel
#: loads) and the rolling radius (the creepage: V - Omega R with Omega = V / r0).
REST_CHANNELS = (CHANNELS.index("H"), CHANNELS.index("R"))


def _at_rest_as(smooth, wheels):
    """`smooth` with H and R at Y = 0 shifted back to their values in `wheels`, so that
    rest stays an exact equilibrium: the kernel's average of a curved channel moves them
    (icf37 on S1002/60E1 at 0.1 mm: R by 3.5e-8 m, a static longitudinal creepage of
    8e-8 that Polach's law, whose creep coefficient follows the creepage's direction,
    turns from Kalker's f22 into f11 for the lateral creepage). A constant shift keeps
    every slope, and so every relation between the channels."""
    rest = np.zeros(wheels.values.shape[0])
    before, after = wheels.evaluate(rest)[0], smooth.evaluate(rest)[0]
    values = smooth.values.copy()
    for k in REST_CHANNELS:
        values[:, :, k] += (before[:, k] - after[:, k])[:, None]
    return replace(smooth, values=values)


def _refinement(step_m, width_m):
    """Nodes per grid interval of a smoothed channel: at least SMOOTHED_NODES across the
    kernel's half-width (a power of 2 up to SMOOTHING_SAMPLES), so that the cubic Hermite
    interpolant follows the smoothed transition rather than cutting it at 0.05 mm."""
    wanted = SMOOTHED_NODES * step_m / width_m
    return int(min(SMOOTHING_SAMPLES, 2 ** max(0, int(np.ceil(np.log2(wanted) - 1e-9)))))


def knife_edge(constants, sides) -> WheelGeometry:
    """The linear model's geometry: a cone of slope lambda on a knife-edge rail at the
    contact half-distance l0, radius r0 at Y = 0 (module docstring), per contact from its
    constants (rolling radius, contact half-distance, conicity) and side."""
    y = np.arange(
        -KNIFE_EDGE_EXTENT_M, KNIFE_EDGE_EXTENT_M + KNIFE_EDGE_STEP_M / 2, KNIFE_EDGE_STEP_M
    )
    values, slopes = [], []
    for (r0, l0, lam), s in zip(constants, sides, strict=True):
        r = r0 + s * lam * y
        p = l0 - s * y
        one = np.ones_like(y)
        a1 = p - r * lam
        channel = {
            "H": (s * lam * y, s * lam * one),
            "A1": (a1, -s * one - lam * lam * s * one),
            "A2": (lam * p - r * (1 + 2 * lam**2), -s * lam * one - (1 + 2 * lam**2) * s * lam),
            "B2": (lam * a1, lam * (-s - lam * lam * s) * one),
            "R": (r, s * lam * one),
            "R1": (lam * r, s * lam * lam * one),
            "P": (p, -s * one),
            "P1": (-r, -s * lam * one),
            "T": (lam * one, 0 * one),
        }
        values.append(np.stack([channel[c][0] for c in CHANNELS], axis=-1))
        slopes.append(np.stack([channel[c][1] for c in CHANNELS], axis=-1))
    count = len(sides)
    return WheelGeometry(
        start=np.full(count, y[0]),
        step=np.full(count, KNIFE_EDGE_STEP_M),
        values=np.array(values),
        slopes=np.array(slopes),
        source="the linear model's cone on a knife-edge rail (conicity, rolling radius and "
        "contact half-distance of each contact)",
    )


def two_point(table, sides, static_load):
    """(WheelGeometry, Hertz stiffness (contacts, 2) [N/m]) of two points per wheel: the
    channels of the tread points of every contact and then of their flange points
    (railsym.contact.geometry.two_point_tables: each the lowest point of its region of
    the wheel), both heights H from the tread's at Y = 0, so that a point's gap over its
    rail says how far it is from touching when the other carries the wheel (the rigid
    contact is the higher H); each point's linearised Hertz stiffness along its normal,
    1.5 N0 / delta0 at the static wheel load N0 (railsym.contact.hertz), the tread's at
    the centred contact, the flange's where it first touches its rail."""
    from ..contact.geometry import two_point_tables

    tread, flange = two_point_tables(table)
    hertz = np.array(
        [
            [_hertz(t, s, load) for t in (tread, flange)]
            for s, load in zip(sides, static_load, strict=True)
        ]
    )
    first = from_table(tread, sides)
    centre = int(np.argmin(np.abs(tread.shift_mm)))
    reference = {
        side: (tread[f"contact_z_{side}_mm"] + tread[f"rolling_radius_{side}_mm"])[centre] * 1e-3
        for side in ("left", "right")
    }
    second = from_table(flange, sides, reference=reference)
    both = replace(
        first,
        start=np.r_[first.start, second.start],
        step=np.r_[first.step, second.step],
        values=np.concatenate([first.values, second.values]),
        slopes=np.concatenate([first.slopes, second.slopes]),
        source=f"{first.source}, two points per wheel (tread and flange regions)",
    )
    return both, hertz


def _hertz(region, s, load):
    """The linearised Hertz stiffness [N/m] of one point of a region's table: at the row
    nearest the centre where the region has its own contact (a tangency), towards the
    side's flange."""
    from ..contact.hertz import hertz_contact
    from .forces import POISSON_RATIO, YOUNGS_MODULUS

    side = "left" if s > 0 else "right"
    y = region.shift_mm
    rows = np.flatnonzero(region[f"valid_{side}"] & ((y >= 0) if s > 0 else (y <= 0)))
    if not rows.size:
        raise ParameterError(f"two-point contact: the {side} wheel's region never touches its rail")
    row = rows[np.argmin(np.abs(y[rows]))]
    hertz = hertz_contact(
        float(load),
        youngs_modulus=YOUNGS_MODULUS,
        poisson_ratio=POISSON_RATIO,
        rolling_radius=region[f"rolling_radius_{side}_mm"][row] * 1e-3,
        rail_transverse_curvature=region[f"rail_curvature_{side}_per_mm"][row] * 1e3,
        wheel_transverse_curvature=region[f"wheel_curvature_{side}_per_mm"][row] * 1e3,
        contact_angle=region[f"contact_angle_{side}_rad"][row],
    )
    return 1.5 * float(load) / float(hertz.approach)


def from_table(table, sides, *, reference=None) -> WheelGeometry:
    """The channels of a level-wheelset contact table (roll=False) for contacts on the
    given sides (+1 left, -1 right); every contact reads the same pair of profiles.
    `reference` {side: axle height [m]} H is measured from (default: its own at Y = 0)."""
    if table.setup.get("roll", False):
        raise ParameterError(
            "the nonlinear contact reads a level-wheelset table (roll=False): the wheelset's "
            "roll is one of its own coordinates"
        )
    y = table.shift_mm
    step = np.diff(y)
    if np.ptp(step) > 1e-9 * step.mean():
        raise ParameterError("the contact table's shift grid must be uniform")
    per_side = {}
    for s in (1, -1):
        side = "left" if s > 0 else "right"
        per_side[s] = _side_channels(table, side, s, None if reference is None else reference[side])
    values = np.array([per_side[s][0] for s in sides])
    slopes = np.array([per_side[s][1] for s in sides])
    count = len(sides)
    return WheelGeometry(
        start=np.full(count, y[0] * 1e-3),
        step=np.full(count, step.mean() * 1e-3),
        values=values,
        slopes=slopes,
        source=f"contact table of {', '.join(table.setup['wheels'])} on "
        f"{', '.join(table.setup['rails'])} (level wheelset)",
    )


def _limited(table, key):
    """(value, slope) at the rows in SI: the table's own interpolant's node slopes (the
    exact ones, shape-preserving next to jumps). Lengths mm -> m, angles stay rad."""
    y = table.shift_mm
    spline = table.interpolant(key)
    scale = 1e-3 if key.endswith("_mm") else 1.0
    return table[key] * scale, spline.derivative()(y) * scale * 1e3


def _side_channels(table, side, s, reference=None):
    """(values, slopes), each (rows, channels), of one side (module docstring); H from
    `reference` [m] (None: its own value at Y = 0)."""
    y = table.shift_mm * 1e-3
    z, dz = _limited(table, f"contact_z_{side}_mm")
    r, dr = _limited(table, f"rolling_radius_{side}_mm")
    gamma, dgamma = _limited(table, f"contact_angle_{side}_rad")
    lateral, dlateral = _limited(table, f"contact_y_{side}_mm")
    t, dt = np.tan(gamma), dgamma / np.cos(gamma) ** 2
    p, dp = s * (lateral - y), s * (dlateral - 1.0)
    centre = int(np.argmin(np.abs(y)))
    stretch = (1 + t * t) ** 1.5
    w = table[f"wheel_curvature_{side}_per_mm"] * 1e3 * stretch
    kappa = table[f"wheel_curvature_{side}_per_mm"] + table[f"rail_curvature_{side}_per_mm"]
    c = np.minimum(1.0 / np.maximum(kappa * 1e3 * stretch, 1e-12), MAX_COMPLIANCE_M)
    moved = r + (1 + t * t - w * r) * c
    a1, da1 = p - r * t, dp - dr * t - r * dt
    exact = {
        "H": (z + r - ((z + r)[centre] if reference is None else reference), dz + dr),
        "A1": (a1, da1),
        "B2": (t * a1, dt * a1 + t * da1),
        "R": (r, dr),
        "P": (p, dp),
        "T": (t, dt),
    }
    curved = {
        "A2": t * p - r * (1 + 2 * t * t) + w * r * r - (1 + t * t - w * r) ** 2 * c,
        "R1": t * moved,
        "P1": -moved,
    }
    for key, value in curved.items():
        exact[key] = (value, PchipInterpolator(y, value).derivative()(y))
    values = np.stack([exact[k][0] for k in CHANNELS], axis=-1)
    slopes = np.stack([exact[k][1] for k in CHANNELS], axis=-1)
    return values, slopes
