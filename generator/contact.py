"""The wheel-rail contact element: a tread on a rail head described at its nominal contact
(conicity, contact angle, contact-angle slope, rail head radius; a cone on a knife edge
by default), with the track under it and linear Kalker creep.

Its physics, in three parts that derive.py treats like any other element's:
- preload: the rail head carries the static wheel load N, so the track energy about the
  static deflection has a term -N h, h the rail-head height under the wheel to second
  order; its Hessian is the gravitational stiffness (switch: gravitational_stiffness);
- track: springs and dampers in series under the wheel, vertically on h and laterally on
  the contact point, each against a track-irregularity input;
- creep: generalised forces of the linear creep forces at the contact point.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from . import contact_geometry as cg
from .blocks import (
    SPEED,
    CreepCoefficients,
    ElementEnergy,
    EnergyKind,
    RigidBody,
    TrackInput,
    TrackSupport,
    spring_damper_energies,
)
from .jets import jet


@dataclass
class WheelRailContact:
    """One wheel on one rail. The wheel turns about `body`'s y axis through the axle centre
    at nominal x = `axle_x`, height `rolling_radius`; `side` is +1 for the left wheel, -1
    for the right. `contact_angle_tangent` (the conicity when None: a cone),
    `contact_angle_slope` and `rail_curvature_depth` (0: a knife edge) are the profile
    terms of contact_geometry."""

    name: str
    body: RigidBody
    side: int
    axle_x: sp.Expr
    conicity: sp.Expr
    rolling_radius: sp.Expr
    contact_half_distance: sp.Expr
    wheel_load: sp.Expr | None
    creep: CreepCoefficients
    track: TrackSupport | None = None
    gravitational_stiffness: bool = True
    spin_creep: bool = True
    contact_angle_tangent: sp.Expr | None = None
    contact_angle_slope: sp.Expr = sp.Integer(0)
    rail_curvature_depth: sp.Expr = sp.Integer(0)

    def __post_init__(self):
        if self.side not in (1, -1):
            raise ValueError(f"contact {self.name}: side must be +1 (left) or -1 (right)")
        if self.gravitational_stiffness and self.wheel_load is None:
            raise ValueError(f"contact {self.name}: gravitational stiffness needs a wheel load")
        if "pitch" in self.body.dofs:
            raise ValueError(
                f"contact {self.name}: body {self.body.name} must not pitch "
                "(a wheel's axle has no pitch freedom)"
            )

    # -- geometry ----------------------------------------------------------------------
    def _solution(self, kin):
        """The side's contact solution and the map from its local symbols to the body's."""
        r0 = self.rolling_radius
        centre, _ = kin.in_station(self, self.body, (self.axle_x, 0, r0))
        roll, _, yaw = kin.angles_in_station(self, self.body)
        tangent = self.contact_angle_tangent
        if tangent is None:
            tangent = self.conicity
        to_body = {
            cg.Y: centre[1],
            cg.Z: centre[2] - r0,
            cg.PHI: roll,
            cg.PSI: yaw,
            cg.CONICITY: self.conicity,
            cg.HALF_DISTANCE: self.contact_half_distance,
            cg.RADIUS: r0,
            cg.TANGENT: tangent,
            cg.ANGLE_SLOPE: self.contact_angle_slope,
            cg.DEPTH: self.rail_curvature_depth,
        }
        return cg.solve_contact(self.side), to_body

    def height(self, kin):
        """Rail-head height h under the wheel: second order, or first order without
        gravitational stiffness (built once per kinematics: the statics, the energies and
        the track springs ask for it)."""
        return kin.cached(("height", self.name), lambda: self._height(kin))

    def _height(self, kin):
        solution, to_body = self._solution(kin)
        height = solution.height
        if not self.gravitational_stiffness:
            height = cg.first_order(height)
        return height.subs(to_body, simultaneous=True)

    @property
    def rail_point(self):
        """Nominal contact point on the rail (x, y, z): where its irregularity is read."""
        return (self.axle_x, self.side * self.contact_half_distance, sp.Integer(0))

    def lateral_deflection(self, kin):
        """Lateral displacement of the wheel's contact point, where the lateral track acts
        (in its rail's frame)."""
        at = (self.axle_x, self.side * self.contact_half_distance, 0)
        point, axes = kin.in_station(self, self.body, at)
        relative = point - sp.Matrix(at)
        return (axes[:, 1].T * relative)[0]

    # -- energies and inputs -------------------------------------------------------------
    def inputs(self):
        """The track irregularities this contact transmits (one per direction with track)."""
        if self.track is None:
            return []
        side = "left" if self.side > 0 else "right"
        return [
            TrackInput.named(
                f"{self.name}.{d}",
                f"{d} track irregularity under the {side} wheel of {self.body.label} [m]",
            )
            for d in ("vertical", "lateral")
            if any(self.track.direction(d))
        ]

    def energies(self, kin):
        out = []
        height = self.height(kin)
        if self.gravitational_stiffness:
            preload = -self.wheel_load * sp.expand(height)
            printable = -self.wheel_load * height
            out.append(
                ElementEnergy(self.name, EnergyKind.POTENTIAL, "gravitational", preload, printable)
            )
        excitations = {i.name.rsplit(".", 1)[1]: i for i in self.inputs()}
        for direction, deflection in (
            ("vertical", height),
            ("lateral", self.lateral_deflection(kin)),
        ):
            if direction not in excitations:
                continue
            k, c = self.track.direction(direction)
            out += spring_damper_energies(
                f"{self.name}.track_{direction}",
                kin,
                deflection,
                (self.body,),
                k,
                c,
                excitation=excitations[direction],
            )
        return out

    # -- creep -----------------------------------------------------------------------------
    def creep_force(self, kin):
        """(coordinates, generalised forces) of the linear creep forces on the wheel, linear
        in the coordinates, their rates and the curve inputs."""
        local = kin.body_coordinates(self.body)
        creepages, partials = self._creepages(kin)
        f = self.creep
        fx = -f.longitudinal * creepages[0]
        fy = -f.lateral * creepages[1]
        mz = f.lateral_spin * creepages[1]
        if self.spin_creep:
            fy -= f.lateral_spin * creepages[2]
            mz -= f.spin * creepages[2]
        force = [
            sp.expand(fx * partials[0][k] + fy * partials[1][k] + mz * partials[2][k])
            for k in range(len(local))
        ]
        return local, force

    def _creepages(self, kin):
        """First-order creepages (longitudinal, lateral, spin) and partial velocities. The
        rail's frame turns at Omega (generator.frames): the wheel's velocity over the rail
        is V e_x + Omega x r + r' + w x arm, its angular velocity w with Omega added."""
        body = self.body
        solution, to_body = self._solution(kin)
        local = kin.body_coordinates(body)
        centre, rotation = kin.in_station(self, body, (self.axle_x, 0, self.rolling_radius))
        arm = rotation * solution.tread_point().subs(to_body, simultaneous=True)
        turn = kin.frame_rate(kin.station(self) or kin.station(body))
        omega = kin.angular_velocity(body) + turn + SPEED / self.rolling_radius * rotation[:, 1]
        from_axis = centre - sp.Matrix([self.axle_x, 0, 0])
        velocity = (
            kin.rate(centre, [body]) + sp.Matrix([SPEED, 0, 0]) + turn.cross(from_axis)
        ) + omega.cross(arm)
        spin_rate = (omega.T * rotation[:, 2])[0]
        rates = [c.qd for c in local]
        creepages, partials = [], []
        for expr in (velocity[0], velocity[1], spin_rate):
            variables = [c.q for c in local] + rates + kin.frame_symbols(expr)
            # the value and gradient at rest from the expression's jet (differentiating
            # the whole expression by each variable and setting them to zero: 5x slower)
            found = jet(expr, variables)
            grad = [sp.expand(found.grad.get(i, 0)) for i in range(len(variables))]
            rest = sp.simplify(found.value)
            if rest != 0:
                raise AssertionError(f"contact {self.name}: slip at equilibrium {rest}")
            linear = sum(g * v for g, v in zip(grad, variables, strict=True))
            creepages.append(sp.expand(linear / SPEED))
            partials.append(grad[len(local) : 2 * len(local)])
        return creepages, partials
