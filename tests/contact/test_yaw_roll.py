"""A wheelset's yaw moment against its own roll on real profiles, against an independent
exact contact computation.

At y = 0 and zero yaw a roll phi of the wheelset puts a yaw moment on it only through the
longitudinal creep forces: M = -f11 l0 / r0 * d(r_L - r_R)/d(phi) * phi. The contact
points stay in the plane through the axle (no lead), so neither the normal forces nor the
lateral creep forces have an arm about z, and a roll makes no lateral creepage at rest.
What the profiles decide is d(r_L - r_R)/d(phi): a knife edge holds the contact while the
tread moves over it by r0 phi; a crowned rail lets it move over the crown to where the
rail's slope has turned with the wheel's, the tread by (r0 + d) phi for a cone
(generator/contact_geometry.py, Wickens 2003 ch. 2). Here that slope comes from the
profiles themselves: each wheel profile turned by +-phi about its axle centre, its contact
the least vertical gap to the placed rail, found by this file's own search (not
railsym.contact.wheelrail), and the slope by Richardson's extrapolation of central
differences (error O(h^4)). Both models must give the yaw moment it implies: the linear
model (its rolling radius r0 + s lambda (y + (r0 + d) phi)) and the nonlinear contact's
geometry (its roll channel R1)."""

import numpy as np
import pytest
from conftest import vehicle
from scipy.optimize import brentq

from railsym.contact import contact_table, track_setup
from railsym.contact.quasilinear import linear_contact, with_contact
from railsym.nonlinear import geometry
from railsym.nonlinear.system import NonlinearVehicle

#: Steps of the central differences: the contact moves 2.3 mm over the S1002 tread per
#: mrad of roll, so 0.1 mrad keeps it clear of the tread's contact jumps (0.7 mm of shift
#: away at 1676 mm gauge); the shift step is the table's 0.05 mm.
ROLL_STEP_RAD = 1e-4
SHIFT_STEP_MM = 0.05
#: Wheel samples of the global search for the least gap (the tangency is solved after).
SEARCH_STEP_MM = 0.1
#: Wheel points within this of either end of the rail's profile are not searched.
RAIL_MARGIN_MM = 5.0
SETUPS = {
    "1676 mm": dict(gauge="indian-broad", flange_back_mm=1600),
    "1435 mm": dict(gauge="standard", flange_back_mm=1360),
}
_TABLES = {}


def s1002_on_60e1(name):
    """S1002 on 60E1 at 1:40, rolling radius 457.5 mm (tests/nonlinear/test_nonlinear.py's pair)."""
    if name not in _TABLES:
        options = dict(SETUPS[name])
        setup = track_setup(
            options.pop("gauge"), inclination="1:40", rolling_radius_mm=457.5, **options
        )
        _TABLES[name] = contact_table("S1002", "60E1", setup)
    return _TABLES[name]


def contact_radius(table, k, shift_mm, roll):
    """Rolling radius [mm] of wheel k (0 left, 1 right) with the axle shifted by shift_mm
    (left positive) and rolled by `roll` (positive raising the left wheel): the wheel's
    profile point (p, q) = (offset + s, z(s) - radius) in its side frame (u towards the
    field side, v up) turned about the axle centre, the contact where the vertical gap
    to the placed rail is least, i.e. where the turned wheel's slope is the rail's."""
    wheel, rail = table.setup["profiles"][0][k], table.setup["placed_rails"][k]
    track = table.setup["track"]
    offset, radius = 0.5 * track.flange_back_mm - wheel.back_face_mm, track.radius(k)
    side = 1.0 if k == 0 else -1.0
    y_a, c, sn = side * shift_mm, np.cos(side * roll), np.sin(side * roll)

    def point(s):
        p, q = offset + s, wheel.height(s) - radius
        return y_a + c * p - sn * q, sn * p + c * q

    def gap_slope(s):
        dq = wheel.spline(s, 1)
        return sn + c * dq - rail.height(point(s)[0], 1) * (c - sn * dq)

    s = np.arange(*wheel.extent, SEARCH_STEP_MM)
    u, v = point(s)
    low, high = rail.u_range
    inside = (u > low + RAIL_MARGIN_MM) & (u < high - RAIL_MARGIN_MM)
    gap = np.where(inside, v - rail.height(np.clip(u, low, high)), np.inf)
    i = int(np.argmin(gap))
    contact = brentq(gap_slope, s[i - 1], s[i + 1], xtol=1e-13)
    return radius - float(wheel.height(contact))


def radius_difference(table, shift_mm, roll):
    return contact_radius(table, 0, shift_mm, roll) - contact_radius(table, 1, shift_mm, roll)


def extrapolated_slope(f, h):
    """df/dx at 0 by central differences of steps h and h/2, Richardson-extrapolated."""

    def central(step):
        return (f(step) - f(-step)) / (2 * step)

    return (4 * central(h / 2) - central(h)) / 3


def exact_slopes(table):
    """(d(r_L - r_R)/dy [1], d(r_L - r_R)/d(phi) [m/rad]) of the exact contact at y = 0."""
    per_shift = extrapolated_slope(lambda y: radius_difference(table, y, 0.0), SHIFT_STEP_MM)
    per_roll = extrapolated_slope(lambda phi: radius_difference(table, 0.0, phi), ROLL_STEP_RAD)
    return per_shift, per_roll * 1e-3


@pytest.mark.parametrize("setup", SETUPS)
def test_rolling_radius_difference_under_roll_is_the_exact_contacts(setup):
    """d(r_L - r_R)/d(phi) at y = 0 is 2 lambda (r0 + d) (S1002/60E1: 1.66 times the
    knife edge's 2 lambda r0 at 1676 mm), in the linear model's parameters and in the
    nonlinear contact's roll channel R1; d(r_L - r_R)/dy, 2 lambda, checks the search."""
    table = s1002_on_60e1(setup)
    per_shift, per_roll = exact_slopes(table)
    contact = linear_contact(table, amplitude_mm=0.0)
    lam, r0 = contact.conicity, contact.rolling_radius_m
    depth = contact.rail_curvature_depth_m
    assert per_shift == pytest.approx(2 * lam, rel=1e-5)
    assert per_roll == pytest.approx(2 * lam * (r0 + depth), rel=1e-4)
    assert not per_roll == pytest.approx(2 * lam * r0, rel=0.1)  # the knife edge's
    channels, _, _ = geometry.from_table(table, (1, -1)).evaluate(np.zeros(2))
    roll_channel = channels[:, geometry.CHANNELS.index("R1")]
    assert roll_channel[0] + roll_channel[1] == pytest.approx(per_roll, rel=1e-4)


def _stiffness(model, knife_edge, table):
    """The generalised stiffness at rest [N/m, N m/rad, ...]: the linear model's K, or
    -M times the nonlinear Jacobian's displacement block."""
    if model == "linear":
        _, _, K = with_contact(knife_edge, linear_contact(table, amplitude_mm=0.0)).matrices(30.0)
        return K
    nonlinear = NonlinearVehicle(knife_edge, table=table)
    n = nonlinear.n
    J = nonlinear.jacobian(np.zeros(2 * n), 30.0)
    M, _, _ = nonlinear.linear.matrices(30.0)
    return -M @ J[n:, :n]


@pytest.mark.parametrize("model", ["linear", "nonlinear"])
@pytest.mark.parametrize("setup", SETUPS)
def test_yaw_moment_against_roll_is_the_exact_contacts(setup, model):
    """The knife-edge wheelset (y, z, roll, yaw) on S1002/60E1: its yaw moment against its
    own roll, and against its lateral shift, are f11 l0 / r0 times the exact contact's
    d(r_L - r_R)/d(phi) and d(r_L - r_R)/dy, in the linear model at amplitude 0 and in
    the nonlinear vehicle's Jacobian at rest alike (the linear model's knife-edge r0 phi
    gave 0.60 of it at 1676 mm)."""
    table = s1002_on_60e1(setup)
    knife_edge = vehicle("wheelset_knife_edge")
    K = _stiffness(model, knife_edge, table)
    per_shift, per_roll = exact_slopes(table)
    contact = linear_contact(table, amplitude_mm=0.0)
    arm = knife_edge["creep_longitudinal"] * contact.contact_half_distance_m
    creep = arm / contact.rolling_radius_m
    index = {c.split(".")[1]: i for i, c in enumerate(knife_edge.coordinates)}
    assert K[index["yaw"], index["y"]] == pytest.approx(creep * per_shift, rel=1e-4)
    assert K[index["yaw"], index["roll"]] == pytest.approx(creep * per_roll, rel=1e-4)
