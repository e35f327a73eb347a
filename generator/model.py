"""A vehicle model as its author declares it: parameters, bodies, suspension elements,
wheel-rail contacts and the track, assembled from the building blocks (generator.blocks,
generator.contact). Each file in generator/models/ builds one Model."""

from __future__ import annotations

import textwrap
from dataclasses import dataclass, field
from string import Template
from types import SimpleNamespace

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

TABLE_HEADINGS = ("name", "unit", "kind", "symbol")


def parameter_table(text, **fill) -> tuple[Parameter, ...]:
    """Parameters declared as a table, one row a parameter, read against its headings:

        name               unit  kind    symbol
        semi_wheelbase     m     length  l_W
            half the bogie wheelbase

    A row is the four columns (the last, `symbol`, the paper's or textbook's in LaTeX, may
    hold spaces; the others may not); the lines indented under it are its description,
    joined by single spaces. `$tag` placeholders are filled from `fill` (assemblies that
    several models share take each model's subscripts so). A parameter's value, and the
    source of that value or the reason for its estimate, belong to each parameter set
    (src/railsym/vehicle/parameter_sets/), not to the model."""
    lines = [line for line in textwrap.dedent(text).splitlines() if line.strip()]
    if not lines or tuple(lines[0].split()) != TABLE_HEADINGS:
        raise ValueError(f"a parameter table starts with the headings {' '.join(TABLE_HEADINGS)}")
    rows = []
    for line in lines[1:]:
        line = Template(line).substitute(fill)
        if line[0].isspace():
            if not rows:
                raise ValueError(f"parameter table: a description before any row: {line!r}")
            rows[-1][1].append(line.strip())
            continue
        columns = line.split(None, len(TABLE_HEADINGS) - 1)
        if len(columns) != len(TABLE_HEADINGS):
            raise ValueError(f"parameter table: a row has name, unit, kind, symbol: {line!r}")
        rows.append((columns, []))
    for (name, *_), description in rows:
        if not description:
            raise ValueError(f"parameter table: {name} has no description")
    return tuple(
        Parameter(name=name, unit=unit, description=" ".join(text), kind=kind, symbol=symbol)
        for (name, unit, kind, symbol), text in rows
    )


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

    def declare(self, table) -> SimpleNamespace:
        """Declare the parameters of a table (parameter_table), in its order; their symbols
        by name (`p.semi_wheelbase`)."""
        return SimpleNamespace(
            **{
                p.name: self.parameter(p.name, p.unit, p.description, p.kind, p.symbol)
                for p in table
            }
        )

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
