"""Rigid-body kinematics of model bodies, in exact or second-order form.

Linear matrices only need the 2-jet of every energy at equilibrium, so the derivation
replaces sin and cos by their second-order Taylor polynomials (`JET`): the Hessian at
q = 0 is then exact and the expressions stay polynomial and small. `EXACT` keeps the
trigonometric functions, for the nonlinear equations the tests linearise numerically.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp

from .blocks import GROUND, SPEED
from .frames import Station


@dataclass(frozen=True)
class Trig:
    sin: object
    cos: object


EXACT = Trig(sp.sin, sp.cos)
JET = Trig(lambda a: a, lambda a: 1 - a**2 / 2)


@dataclass(frozen=True)
class Coordinate:
    """One generalised coordinate: a DoF of a body, with its symbols."""

    index: int
    body: object
    dof: str
    q: sp.Symbol
    qd: sp.Symbol

    @property
    def name(self) -> str:
        return f"{self.body.name}.{self.dof}"


DOF_LATEX = {"y": "y", "z": "z", "roll": r"\phi", "pitch": r"\theta", "yaw": r"\psi"}


def make_coordinates(model):
    """Coordinates of a model, numbered bodies-first in declaration order."""
    coords = []
    for body in model.bodies:
        for dof in body.dofs:
            stem = f"{body.name}__{dof}"
            q = sp.Symbol(f"q_{stem}", real=True)
            qd = sp.Symbol(f"qd_{stem}", real=True)
            coords.append(Coordinate(len(coords), body, dof, q, qd))
    return coords


def latex_names(model, coords):
    """LaTeX names for coordinate symbols: the paper's style, y_1, \\phi_6, ..."""
    numbers = {b.name: i for i, b in enumerate(model.bodies, start=1)}
    names = {}
    for c in coords:
        base = f"{DOF_LATEX[c.dof]}_{{{numbers[c.body.name]}}}"
        names[c.q] = base
        names[c.qd] = rf"\dot{{{DOF_LATEX[c.dof]}}}_{{{numbers[c.body.name]}}}"
    return names


def truncate(expr, variables, order=2):
    """Drop the terms of a polynomial in `variables` above total degree `order`."""
    if not variables:
        return expr
    return _truncate(expr, tuple(variables), order)


@cache
def _truncate(expr, variables, order):
    """truncate, remembered: the kinematics truncate the same components again and again
    (a body's centre for every point of it)."""
    poly = sp.Poly(sp.expand(expr), *variables)
    return sum(
        (
            coeff * sp.Mul(*[v**k for v, k in zip(variables, monom, strict=True)])
            for monom, coeff in poly.terms()
            if sum(monom) <= order
        ),
        sp.Integer(0),
    )


class BodyKinematics:
    """Pose and velocities of the bodies, as functions of the coordinate symbols.

    With `JET`, every kinematic quantity is truncated to second order as it is built, so
    that the energies stay small polynomials whose Hessian at 0 is exact.
    """

    def __init__(self, coords, trig: Trig, stations: dict[str, Station] | None = None):
        self.trig = trig
        self._cache = {}
        self._by_body = {}
        for c in coords:
            self._by_body.setdefault(c.body.name, {})[c.dof] = c
        #: {owner: Station} (generator.frames); none: straight track, every station frame
        #: the common frame
        self.stations = stations or {}
        self._frame_rate_symbols = {
            i.displacement: i.rate for s in self.stations.values() for i in s.inputs
        }

    def body_coordinates(self, body):
        """The Coordinate objects of `body` (empty for ground)."""
        if body is GROUND:
            return []
        return list(self._by_body.get(body.name, {}).values())

    def value(self, body, dof, attr="q"):
        """The symbol of a body's DoF (0 for a DoF the body does not have)."""
        c = self._by_body.get(body.name, {}).get(dof)
        return getattr(c, attr) if c is not None else sp.Integer(0)

    def angles(self, body):
        return tuple(self.value(body, d) for d in ("roll", "pitch", "yaw"))

    def _truncated(self, matrix, variables):
        if self.trig is EXACT:
            return matrix
        return matrix.applyfunc(lambda e: truncate(e, variables))

    def cached(self, key, build):
        """`build()` once per key (an element's deflection is asked for several times)."""
        return self._cached(key, build)

    def _cached(self, key, build):
        if key not in self._cache:
            self._cache[key] = build()
        return self._cache[key]

    # -- frames ------------------------------------------------------------------------
    def station(self, owner):
        """The Station of a body or contact name (None on straight track)."""
        return self.stations.get(getattr(owner, "name", owner))

    def frame_symbols(self, expr):
        """The curve inputs (displacements and rates) that `expr` depends on, in order."""
        free = expr.free_symbols
        return [s for pair in self._frame_rate_symbols.items() for s in pair if s in free]

    def small(self, expr):
        """Every small variable of `expr`: coordinates, rates and curve inputs."""
        coords = self.coordinates_in(expr)
        return [c.q for c in coords] + [c.qd for c in coords] + self.frame_symbols(expr)

    def _small_truncated(self, matrix):
        if self.trig is EXACT:
            return matrix
        return matrix.applyfunc(lambda e: truncate(e, self.small(e)))

    def frame_rotation(self, station) -> sp.Matrix:
        """Rz(chi) Rx(theta): the station frame's axes in the common frame."""
        if station is None:
            return sp.eye(3)
        _, chi, theta, _ = station.symbols()
        return self._truncated(_rz(self.trig, chi) * _rx(self.trig, theta), [chi, theta])

    def to_common(self, station, local):
        """A point given in `station`'s frame, in the common frame (module generator.frames)."""
        if station is None:
            return local
        u = station.symbols()[0]
        x = sp.Matrix([station.x, 0, 0])
        moved = sp.Matrix([station.x, u, 0]) + self.frame_rotation(station) * (local - x)
        return self._small_truncated(moved)

    def frame_rate(self, station) -> sp.Matrix:
        """The station frame's angular velocity V k (vertical) in its own axes."""
        if station is None:
            return sp.zeros(3, 1)
        _, _, theta, k = station.symbols()
        return SPEED * k * sp.Matrix([0, self.trig.sin(theta), self.trig.cos(theta)])

    # -- poses --------------------------------------------------------------------------
    def rotation(self, body) -> sp.Matrix:
        """The body's axes in the common frame."""
        if body is GROUND:
            return sp.eye(3)
        return self._cached(
            ("R", body.name),
            lambda: self._small_truncated(
                self.frame_rotation(self.station(body)) * self.local_rotation(body)
            ),
        )

    def local_rotation(self, body) -> sp.Matrix:
        """The body's axes in its own station frame."""
        if body is GROUND:
            return sp.eye(3)
        return self._cached(("Rl", body.name), lambda: self._rotation(body))

    def _rotation(self, body):
        roll, pitch, yaw = self.angles(body)
        s, c = self.trig.sin, self.trig.cos
        ry = sp.Matrix([[c(pitch), 0, s(pitch)], [0, 1, 0], [-s(pitch), 0, c(pitch)]])
        angles = [c.q for c in self.body_coordinates(body) if c.dof in ("roll", "pitch", "yaw")]
        return self._truncated(_rz(self.trig, yaw) * ry * _rx(self.trig, roll), angles)

    def local_centre(self, body) -> sp.Matrix:
        """Position of the c.g. in its station frame (nominal position plus lateral and
        vertical displacement)."""
        if body is GROUND:
            return sp.zeros(3, 1)
        x0, y0, z0 = (sp.sympify(v) for v in body.position)
        return sp.Matrix([x0, y0 + self.value(body, "y"), z0 + self.value(body, "z")])

    def centre(self, body) -> sp.Matrix:
        """Position of the c.g. in the common frame."""
        if body is GROUND:
            return sp.zeros(3, 1)
        return self._cached(
            ("centre", body.name),
            lambda: self.to_common(self.station(body), self.local_centre(body)),
        )

    def point(self, body, at, *, frame_of=None) -> sp.Matrix:
        """Common-frame position of the material point of `body` whose nominal position is
        `at`; a ground point lies in the station frame of `frame_of` (the element's other
        body: springs to the ground attach to the track under them)."""
        at = sp.Matrix([sp.sympify(v) for v in at])
        if body is GROUND:
            return self.to_common(None if frame_of is None else self.station(frame_of), at)
        offset = at - sp.Matrix([sp.sympify(v) for v in body.position])
        return self.centre(body) + self.rotation(body) * offset

    def local_point(self, body, at) -> sp.Matrix:
        """The same point in the body's own station frame."""
        at = sp.Matrix([sp.sympify(v) for v in at])
        offset = at - sp.Matrix([sp.sympify(v) for v in body.position])
        return self.local_centre(body) + self.local_rotation(body) * offset

    def _from_common(self, station, vector, point=True):
        """A common-frame point (or direction) in `station`'s frame."""
        back = self.frame_rotation(station).T
        if not point:
            return self._small_truncated(back * vector)
        u = station.symbols()[0]
        x = sp.Matrix([station.x, 0, 0])
        return self._small_truncated(x + back * (vector - sp.Matrix([station.x, u, 0])))

    def in_station(self, owner, body, at):
        """(point, axes) of the material point `at` of `body` in the frame of the station
        of `owner` (a contact's rail): the body's own frame unless the owner has its own."""
        station = self.station(owner)
        if station is None or station is self.station(body):
            return self.local_point(body, at), self.local_rotation(body)
        return (
            self._from_common(station, self.point(body, at)),
            self._from_common(station, self.rotation(body), point=False),
        )

    def angles_in_station(self, owner, body):
        """(roll, pitch, yaw) of `body` relative to the station frame of `owner`, to first
        order in the frames' difference."""
        roll, pitch, yaw = self.angles(body)
        station, own = self.station(owner), self.station(body)
        if station is None or station is own:
            return roll, pitch, yaw
        _, chi, theta, _ = station.symbols()
        _, chi_b, theta_b, _ = own.symbols()
        return roll + theta_b - theta, pitch, yaw + chi_b - chi

    def angle(self, body, dof, *, frame_of=None):
        """A rotation of `body` in the common frame, to first order: its own angle plus its
        station frame's (a ground's: the frame of `frame_of`)."""
        own = sp.Integer(0) if body is GROUND else self.value(body, dof)
        station = self.station(frame_of if body is GROUND else body)
        if station is None or dof == "pitch":
            return own
        _, chi, theta, _ = station.symbols()
        return own + (theta if dof == "roll" else chi)

    # -- rates and energies ---------------------------------------------------------------
    def rate(self, expr, bodies):
        """d/dt of an expression of the coordinates of several bodies and of the curve
        inputs."""
        if self.trig is not EXACT and not hasattr(expr, "shape"):
            return self._jet_rate(expr, bodies)
        zero = sp.zeros(*expr.shape) if hasattr(expr, "shape") else sp.Integer(0)
        out = sum((self.time_derivative(expr, b) for b in bodies if b.dofs), zero)
        for s in self.frame_symbols(expr):
            if s in self._frame_rate_symbols:
                out += sp.diff(expr, s) * self._frame_rate_symbols[s]
        return out

    def _jet_rate(self, expr, bodies):
        """d/dt of a scalar from its second-order jet, instead of differentiating each of its
        terms: exact for the second-order polynomials JET kinematics build, and all that a
        second-order energy of the rate needs (the rate vanishes at rest)."""
        from .jets import jet

        variables = self.small(expr)
        rates = {c.q: c.qd for b in bodies if b.dofs for c in self.body_coordinates(b)}
        rates |= {s: r for s, r in self._frame_rate_symbols.items() if s in variables}
        found = jet(expr, variables)
        slope = {i: [g] for i, g in found.grad.items()}  # d expr / d variable i, to 1st order
        for (i, j), h in found.hess.items():
            slope.setdefault(i, []).append((2 * h if i == j else h) * variables[j])
            if i != j:
                slope.setdefault(j, []).append(h * variables[i])
        moving = [(i, parts) for i, parts in slope.items() if variables[i] in rates]
        return sp.Add(*(sp.Add(*parts) * rates[variables[i]] for i, parts in moving))

    def coordinates_in(self, expr):
        """The coordinates whose displacement or rate `expr` depends on, in global order."""
        free = expr.free_symbols
        return [
            c
            for by_dof in self._by_body.values()
            for c in by_dof.values()
            if c.q in free or c.qd in free
        ]

    def first_order(self, expr):
        """The linear part of `expr` in the coordinates and curve inputs (its value at rest
        is zero)."""
        from .jets import jet

        variables = self.small(expr)
        grad = jet(expr, variables).grad
        return sp.expand(sum((g * variables[i] for i, g in grad.items()), sp.Integer(0)))

    def second_order(self, expr):
        """With JET kinematics, `expr` replaced by its second-order Taylor polynomial in the
        coordinates and curve inputs (all the linear model needs, and far smaller than a
        square root of polynomials); with EXACT kinematics, `expr` itself."""
        if self.trig is EXACT:
            return expr
        from .jets import jet

        variables = self.small(expr)
        return _polynomial(jet(expr, variables), variables)

    def root_change(self, squared, root):
        """sqrt(squared) - root, `squared` being root^2 at rest (a spring's length change
        from its squared length): written root (sqrt(1 + e) - 1), e = squared / root^2 - 1,
        so that the rest value stays root (a length is positive: sqrt(root^2) is root, not
        |root|). With JET kinematics, its second-order Taylor polynomial: the chain rule on
        the jet of `squared` (sqrt's derivatives at root^2), without building the square
        root of a polynomial and the jet of that (most of a coil spring's time)."""
        if self.trig is EXACT:
            return root * (sp.sqrt(1 + (sp.expand(squared) / root**2 - 1)) - 1)
        from .jets import ZERO, chain, jet

        variables = self.small(squared)
        found = jet(squared, variables)
        if sp.expand(found.value - root**2) != 0:  # not root^2 at rest: the general way
            stretch = sp.expand(_polynomial(found, variables)) / root**2 - 1
            return self.second_order(root * (sp.sqrt(1 + stretch) - 1))
        return _polynomial(chain(found, ZERO, 1 / (2 * root), -1 / (4 * root**3)), variables)

    def time_derivative(self, expr, body):
        """d/dt of an expression of `body`'s coordinates (chain rule over its DoFs)."""
        return sum(
            (sp.diff(expr, c.q) * c.qd for c in self.body_coordinates(body)),
            sp.zeros(*expr.shape) if hasattr(expr, "shape") else sp.Integer(0),
        )

    def angular_velocity(self, body) -> sp.Matrix:
        """Angular velocity relative to its station frame, in the station's axes, from
        skew(w) = dR/dt R^T."""
        if body is GROUND:
            return sp.zeros(3, 1)
        return self._cached(("w", body.name), lambda: self._angular_velocity(body))

    def _angular_velocity(self, body):
        r = self.local_rotation(body)
        w = self.time_derivative(r, body) * r.T
        return self._truncated(sp.Matrix([w[2, 1], w[0, 2], w[1, 0]]), self.state(body))

    def state(self, body):
        """Coordinates and rates of a body, the variables its kinematics depend on."""
        local = self.body_coordinates(body)
        return [c.q for c in local] + [c.qd for c in local]

    def spin_rate(self, body):
        return SPEED / body.spin_radius if body.spin_radius is not None else sp.Integer(0)

    def kinetic_energy(self, body):
        """T of a body moving forward at V, in its station frame turning at Omega
        (generator.frames). A spinning wheelset's inertia is taken as axisymmetric about
        its axle, so T is independent of the spin angle."""
        station = self.station(body)
        turn = self.frame_rate(station)
        centre = self.local_centre(body)
        arm = centre - sp.Matrix([centre[0], 0, 0])
        v = self.time_derivative(centre, body) + sp.Matrix([SPEED, 0, 0]) + turn.cross(arm)
        rotation = self.local_rotation(body)
        w_body = self._small_truncated(rotation.T * (self.angular_velocity(body) + turn))
        w_body += sp.Matrix([0, self.spin_rate(body), 0])
        ixx, iyy, izz = body.inertia
        return (
            body.mass * (v.T * v)[0]
            + ixx * w_body[0] ** 2
            + iyy * w_body[1] ** 2
            + izz * w_body[2] ** 2
        ) / 2


def _polynomial(found, variables):
    """The second-order Taylor polynomial of a jet (generator.jets) of `variables`."""
    terms = [found.value] + [g * variables[i] for i, g in found.grad.items()]
    terms += [
        (h / 2 if i == j else h) * variables[i] * variables[j] for (i, j), h in found.hess.items()
    ]
    return sp.expand(sp.Add(*terms))  # one sum (adding term by term re-sorts every time)


def _rx(trig, a):
    s, c = trig.sin, trig.cos
    return sp.Matrix([[1, 0, 0], [0, c(a), -s(a)], [0, s(a), c(a)]])


def _rz(trig, a):
    s, c = trig.sin, trig.cos
    return sp.Matrix([[c(a), -s(a), 0], [s(a), c(a), 0], [0, 0, 1]])
