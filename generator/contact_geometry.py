"""Contact geometry of a wheel on a rail, to second order, for the linear model.

For an axle centre displaced by (y, z) and rotated by roll phi and yaw psi (R = Rz Rx),
find the point of the wheel tread that lies lowest above the rail line (lateral position
side * l0, along x). Its height `h` is how far the rail head must move up to keep contact:
with flexible track it is the track deflection, with rigid rails h = 0 is the contact
constraint. The second-order part of h, weighted by the wheel load, is the gravitational
stiffness; its first-order part couples lateral motion to roll and bounce through the
contact angle. Derived once by a perturbation expansion of the exact geometry of a conical
tread on a knife-edge rail, the cone's slope being t, the tangent of the contact angle.

Wheel and rail profiles (railsym.contact) add two curvatures. Expanding the vertical gap
between a tread of revolution (slope t; c_w the second derivative of its radius along the
axle) and a rail head (k = -z'' of its height profile z; rho = 1/k), minimised
over the tread, to second order (the same perturbation; the identity is checked
symbolically in tests/test_contact_linear.py) gives, to within the term below,

    h = h_cone(t) - kappa u^2 / 2,    u = y + (r0 + d) phi,    kappa = c_w k / (k - c_w),

with d = rho (1 + t^2) the depth of the rail head's centre of curvature below the contact
point (its radius of curvature times the cosine of the contact angle), u the wheel's
lateral displacement at that depth, and kappa half the slope of the difference of the
tangents of the two contact angles (left minus right) against the lateral shift of the
level wheelset: the tables' contact-angle slope (EN 15302 set-up). Both vanish for a cone
on a knife-edge rail (kappa = 0, d = 0). Left out is -rho (1 + t^2)^2 phi^2 / 2, the
wheelset rolling over the rail crown: a gravitational roll stiffness W rho_r / cos(delta0),
3.5e4 N m/rad for the 118 kN axle of icf37 on the 300 mm crown of 60E1 against 1.2e8
N m/rad from the track's vertical stiffness under its wheelset (2 k l0^2).

The rolling radius at the contact changes by side * lambda * u, the linear conicity
(t k / (k - c_w), half the slope of delta_r at y = 0) times the same u: the exact
expansion (tests/test_contact_linear.py). Rolled by phi, the wheel's profile turns at the
contact, and the contact moves over the rail crown to where the rail's slope has turned
with it: on a cone by about rho phi over the rail and (r0 + d) phi over the tread, where
a knife edge holds it and the tread moves by r0 phi only (the contact's movement over
curved profiles: A. H. Wickens, Fundamentals of Rail Vehicle Dynamics, Swets & Zeitlinger
2003, ch. 2). On S1002/60E1 (d = 300 mm, r0 = 457 mm) d(r_L - r_R)/d(phi) is 1.66 times
the knife edge's, and so is the yaw moment the longitudinal creep forces put on a rolled
wheelset; the exact rolled contact agrees (tests/test_yaw_roll.py). The
quasi-linearisation (railsym.contact.quasilinear) replaces lambda by the equivalent
conicity at an amplitude.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

# Local symbols of the expansion; results are expressed in these and substituted later.
Y, Z, PHI, PSI = sp.symbols("y_a z_a phi_a psi_a", real=True)
CONICITY, HALF_DISTANCE, RADIUS = sp.symbols("lambda_c l_c r_c", positive=True)
TANGENT = sp.Symbol("t_c", real=True)  # tangent of the contact angle
ANGLE_SLOPE = sp.Symbol("kappa_c", real=True)  # contact-angle slope kappa
DEPTH = sp.Symbol("d_c", real=True)  # depth of the rail head's centre of curvature
LOCAL = (Y, Z, PHI, PSI)


@dataclass(frozen=True)
class ContactSolution:
    """For one side: tread point (angle around the axle, lateral position on the wheel)
    to first order, and the rail-head height h to second order, in LOCAL symbols."""

    angle: sp.Expr
    lateral: sp.Expr
    height: sp.Expr
    radius: sp.Expr  # rolling radius at the contact point, first order

    def tread_point(self):
        """Contact point on the wheel in axle coordinates (first order)."""
        r = self.radius
        return sp.Matrix([r * self.angle, self.lateral, -r])


def tread_radius(side, lateral):
    """Radius at lateral position `lateral` on the axle of the cone of slope t."""
    return RADIUS - side * TANGENT * (lateral - side * HALF_DISTANCE)


def lateral_at_depth():
    """u: the wheel's lateral displacement at the depth of the rail's centre of curvature."""
    return Y + (RADIUS + DEPTH) * PHI


@cache
def solve_contact(side: int) -> ContactSolution:
    cone = _cone_on_knife_edge(side)
    u = lateral_at_depth()
    return ContactSolution(
        angle=cone.angle,
        lateral=cone.lateral,
        height=cone.height - ANGLE_SLOPE * u**2 / 2,  # u kept whole for the LaTeX
        radius=sp.expand(RADIUS + side * CONICITY * u),
    )


@cache
def _cone_on_knife_edge(side: int) -> ContactSolution:
    eps = sp.Symbol("epsilon")
    a1, a2, e1, e2 = sp.symbols("a1 a2 e1 e2")
    angle = eps * a1 + eps**2 * a2
    lateral = side * HALF_DISTANCE + eps * e1 + eps**2 * e2
    r = tread_radius(side, lateral)
    # every angle is O(epsilon): sin and cos by their Taylor polynomials to second order
    # make the geometry a polynomial in epsilon, exact to the order kept, whose series is
    # its terms up to epsilon^2 (sp.series of the trigonometric form: four times slower)
    sin, cos = (lambda a: a), (lambda a: 1 - a**2 / 2)
    tread = sp.Matrix([r * sin(angle), lateral, -r * cos(angle)])
    y, z, phi, psi = (eps * v for v in LOCAL)
    rz = sp.Matrix([[cos(psi), -sin(psi), 0], [sin(psi), cos(psi), 0], [0, 0, 1]])
    rx = sp.Matrix([[1, 0, 0], [0, cos(phi), -sin(phi)], [0, sin(phi), cos(phi)]])
    point = sp.Matrix([0, y, RADIUS + z]) + rz * rx * tread

    def series(expr):
        expanded = sp.expand(expr)
        return sp.expand(sp.Add(*(expanded.coeff(eps, k) * eps**k for k in range(3))))

    on_rail = series(point[1] - side * HALF_DISTANCE)
    height = series(point[2])
    first = sp.solve(on_rail.coeff(eps, 1), e1)[0]
    second = sp.solve(on_rail.coeff(eps, 2).subs(e1, first), e2)[0]
    height = sp.expand(height.subs(e2, second).subs(e1, first))
    quadratic = height.coeff(eps, 2)
    # The lowest tread point over the rail line: stationary in the angle around the axle.
    best_angle = sp.solve(sp.diff(quadratic, a1), a1)[0]
    h = sp.expand(height.coeff(eps, 1) + quadratic.subs(a1, best_angle))
    return ContactSolution(
        angle=sp.expand(best_angle),
        lateral=side * HALF_DISTANCE + first,
        height=h,
        radius=sp.expand(tread_radius(side, side * HALF_DISTANCE + first)),
    )


def first_order(expr):
    """Drop second-order terms of an expression in the LOCAL symbols."""
    eps = sp.Symbol("epsilon")
    scaled = sp.expand(expr.subs({v: eps * v for v in LOCAL}, simultaneous=True))
    return sp.expand(scaled.coeff(eps, 0) + scaled.coeff(eps, 1))
