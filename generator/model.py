"""A vehicle model as its author declares it: parameters, bodies, suspension elements,
wheel-rail contacts and the track, assembled from the building blocks (generator.blocks,
generator.contact). Each file in generator/models/ builds one Model."""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from railsym.contract import KINDS

from .blocks import (
    CoilSpring,
    Derived,
    Parameter,
    RigidBody,
    SpringDamper,
    SwingLink,
    Torsion,
)
from .contact import WheelRailContact


@dataclass
class Model:
    """A vehicle model: parameters, bodies and elements, in declaration order."""

    name: str
    title: str
    description: str
    default_parameter_set: str
    parameters: dict = field(default_factory=dict)
    derived: dict = field(default_factory=dict)
    bodies: list = field(default_factory=list)
    elements: list = field(default_factory=list)
    contacts: list = field(default_factory=list)
    gravity: sp.Expr | None = None  # symbol of g, for the gravitational potential

    # -- declarations --------------------------------------------------------------
    def parameter(self, name, unit, description, kind, symbol="") -> sp.Symbol:
        if name in self.parameters or name in self.derived:
            raise ValueError(f"model {self.name}: parameter {name} declared twice")
        if kind not in KINDS:
            raise ValueError(f"parameter {name}: unknown kind {kind}")
        p = Parameter(name, unit, description, kind, symbol)
        self.parameters[name] = p
        return p.sym

    def derived_quantity(self, name, expr, unit, description, symbol="") -> sp.Symbol:
        """Declare a named quantity computed from parameters (e.g. the axle load)."""
        if name in self.parameters or name in self.derived:
            raise ValueError(f"model {self.name}: quantity {name} declared twice")
        d = Derived(name, sp.sympify(expr), unit, description, symbol)
        self.derived[name] = d
        return d.sym

    def body(
        self,
        name,
        label,
        group,
        *,
        mass,
        inertia,
        position,
        dofs,
        spin_radius=None,
        outline=None,
    ):
        b = RigidBody(
            name,
            label,
            group,
            mass,
            tuple(inertia),
            tuple(position),
            tuple(dofs),
            spin_radius,
            outline,
        )
        if any(o.name == name for o in self.bodies):
            raise ValueError(f"model {self.name}: body {name} declared twice")
        self.bodies.append(b)
        return b

    # An element's name and the two bodies it joins are positional; the rest by keyword.
    def spring_damper(
        self,
        name,
        body_a,
        body_b,
        *,
        at,
        direction,
        stiffness=None,
        damping=None,
        stage="",
        line_of_action="body",
    ):
        return self._add(
            SpringDamper(
                name,
                body_a,
                body_b,
                tuple(at),
                direction,
                stiffness,
                damping,
                stage,
                line_of_action,
            )
        )

    def torsion(self, name, body_a, body_b, *, dof, stiffness=None, damping=None, stage=""):
        return self._add(Torsion(name, body_a, body_b, dof, stiffness, damping, stage))

    def coil_spring(
        self,
        name,
        body_a,
        body_b,
        *,
        top,
        bottom,
        stiffness=None,
        damping=None,
        stage="",
        under_load=(),
    ):
        return self._add(
            CoilSpring(
                name,
                body_a,
                body_b,
                tuple(top),
                tuple(bottom),
                stiffness,
                damping,
                stage,
                under_load=tuple(under_load),
            )
        )

    def swing_link(self, name, body_a, body_b, *, upper, length, in_series_with, stage=""):
        return self._add(
            SwingLink(name, body_a, body_b, tuple(upper), length, in_series_with, stage)
        )

    def wheel_rail_contact(self, name, body, side, **kwargs):
        c = WheelRailContact(name, body, side, **kwargs)
        if any(o.name == name for o in self.contacts):
            raise ValueError(f"model {self.name}: contact {name} declared twice")
        self.contacts.append(c)
        return c

    def _add(self, element):
        if any(o.name == element.name for o in self.elements):
            raise ValueError(f"model {self.name}: element {element.name} declared twice")
        self.elements.append(element)
        return element
