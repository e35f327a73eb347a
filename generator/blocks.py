"""Building blocks of a vehicle model description, each with its own physics.

A model file creates a :class:`Model`, declares its parameters, and adds bodies and
elements. Each element says what it contributes, as energies of the body kinematics it is
given (`energies(kin)`): a spring-damper its elastic energy and Rayleigh function, a contact
its rail preload, its track and (`creep_force`) its creep. :mod:`generator.derive` turns
energies into matrices for any element alike, and the finite-difference oracle of the
tests evaluates the same methods with exact kinematics; a new element type is one class.

Conventions (pinned by tests): x forward (direction of travel), y to the left, z up;
positions are nominal positions at static equilibrium, heights above rail top. Rotations
are roll about x, pitch about y, yaw about z, composed as R = Rz(yaw) Ry(pitch) Rx(roll).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

import sympy as sp

#: Degrees of freedom a rigid body may have, in the order they are numbered.
DOF_NAMES = ("y", "z", "roll", "pitch", "yaw")
AXES = {"x": 0, "y": 1, "z": 2}

#: Symbol of the forward speed. Speed enters only through creep (1/V) and wheel spin (V).
SPEED = sp.Symbol("V", positive=True)
#: Symbol of the model parameter `preload_geometry`: 1 keeps the stiffness that static
#: loads create in the suspension, 0 leaves it out (for comparison with models without it).
PRELOAD_GEOMETRY = sp.Symbol("preload_geometry", real=True)


@dataclass(frozen=True)
class Parameter:
    """A named model parameter. `symbol` is the paper's or textbook's symbol (metadata)."""

    name: str
    unit: str
    description: str
    kind: str
    symbol: str = ""

    @property
    def sym(self) -> sp.Symbol:
        return sp.Symbol(self.name, real=True)


@dataclass(frozen=True)
class Derived:
    """A quantity defined by an expression of parameters (kept named for readable LaTeX)."""

    name: str
    expr: sp.Expr
    unit: str
    description: str
    symbol: str = ""

    @property
    def sym(self) -> sp.Symbol:
        return sp.Symbol(self.name, real=True)


@dataclass
class RigidBody:
    """A rigid body with its reference point at its centre of gravity.

    `spin_radius` marks a wheelset: it spins about its own y axis at V / spin_radius, and
    its spin inertia enters the kinetic energy (gyroscopic coupling).
    """

    name: str
    label: str
    group: str
    mass: sp.Expr
    inertia: tuple  # (Ixx, Iyy, Izz) about the c.g., body axes
    position: tuple  # nominal (x, y, z) of the c.g.
    dofs: tuple
    spin_radius: sp.Expr | None = None
    #: the body's outline for the runtime's checks and drawings (railsym.contract.Outline);
    #: it enters no equation
    outline: object = None

    def __post_init__(self):
        unknown = [d for d in self.dofs if d not in DOF_NAMES]
        if unknown:
            raise ValueError(f"body {self.name}: unknown DoF {unknown}; choose from {DOF_NAMES}")
        self.dofs = tuple(d for d in DOF_NAMES if d in self.dofs)


class _Ground:
    name = "ground"
    label = "ground"
    dofs = ()
    position = (0, 0, 0)

    def __repr__(self):
        return "GROUND"


GROUND = _Ground()


class EnergyKind(StrEnum):
    """What an energy is, one vocabulary for the linear derivation, the nonlinear part and
    the LaTeX; the values are the paper's symbols (Sharma 2013: T, Vg, EP, ED)."""

    KINETIC = "T"
    GRAVITATIONAL = "Vg"  # the bodies' weight
    POTENTIAL = "EP"  # of the displacements and track inputs
    DISSIPATION = "ED"  # a Rayleigh dissipation function, of the rates


@dataclass(frozen=True)
class ElementEnergy:
    """One energy of one element (POTENTIAL or DISSIPATION); `source` names the
    coefficient term it goes into, `printable` is the same energy to second order in a
    compact form for the LaTeX."""

    element: str
    kind: EnergyKind
    source: str  # 'elastic', 'gravitational' or 'dampers'
    expr: sp.Expr
    printable: sp.Expr


@dataclass(frozen=True)
class TrackInput:
    """One track irregularity an element transmits: its displacement and rate symbols."""

    name: str
    description: str
    displacement: sp.Symbol
    rate: sp.Symbol

    @classmethod
    def named(cls, name, description):
        stem = name.replace(".", "__")
        return cls(
            name,
            description,
            sp.Symbol(f"xi_{stem}", real=True),
            sp.Symbol(f"xid_{stem}", real=True),
        )


@dataclass(frozen=True)
class EndPoints:
    """Where an element is drawn (railsym view): its end on `body_a` and its end on
    `body_b`, nominal positions at rest. `kind` says how to read them: 'point' (both ends
    are one material point, the element acts along body_a's `axis` there), 'line' (it acts
    along the line between its two ends) or 'rotation' (it acts on the rotation about
    `axis`, between the bodies' c.g.s: it has no attachment point). Axes 0, 1, 2 are x,
    y, z; -1 for a line."""

    kind: str
    on_a: tuple
    on_b: tuple
    axis: int


def spring_damper_energies(name, kin, deflection, bodies, stiffness, damping, *, excitation=None):
    """1/2 k (d - xi)^2 and 1/2 c (d' - xi')^2 of a linear spring and damper acting on the
    deflection d (an expression of the kinematics), optionally against a track input."""
    out = []
    xi, xid = (excitation.displacement, excitation.rate) if excitation else (0, 0)
    if stiffness is not None:
        out.append(
            ElementEnergy(
                name,
                EnergyKind.POTENTIAL,
                "elastic",
                stiffness * (deflection - xi) ** 2 / 2,
                stiffness * (kin.first_order(deflection) - xi) ** 2 / 2,
            )
        )
    if damping is not None:
        rate = kin.rate(deflection, bodies)
        out.append(
            ElementEnergy(
                name,
                EnergyKind.DISSIPATION,
                "dampers",
                damping * (rate - xid) ** 2 / 2,
                damping * (kin.first_order(rate) - xid) ** 2 / 2,
            )
        )
    return out


def preload_energy(name, kin, deflection, force):
    """T0 d: the work of the static force T0 (tension positive) along the deflection d taken
    to second order. Its Hessian is the stiffness the static load creates (e.g. -W h in
    roll); `PRELOAD_GEOMETRY` (0 or 1) switches that term off or on."""
    if force is None or force == 0:
        return []
    energy = PRELOAD_GEOMETRY * force * deflection
    return [
        ElementEnergy(
            name,
            EnergyKind.POTENTIAL,
            "preload",
            energy,
            PRELOAD_GEOMETRY * force * (deflection - kin.first_order(deflection)),
        )
    ]


@dataclass
class SpringDamper:
    """A linear spring and/or viscous damper acting along one axis at point `at`.

    `at` is the nominal position of the attachment point, the same point on both bodies.
    The deflection is the relative displacement of the two material points projected on
    the axis, so roll, pitch and yaw of either body enter through the point's offset from
    that body's c.g. Line of action: `line_of_action="body"` turns the axis with `body_a`;
    "ground" keeps it fixed in space (a dead load: a vertical element carrying weight whose
    force stays vertical). A vertical element carries the static load of `body_a` (the
    upper body) onto `body_b`; `preload` is that force at rest, tension positive, filled
    in by generator.statics.
    """

    name: str
    body_a: RigidBody
    body_b: object  # RigidBody or GROUND
    at: tuple
    direction: str  # 'x', 'y' or 'z' of body_a
    stiffness: sp.Expr | None = None
    damping: sp.Expr | None = None
    stage: str = ""  # e.g. 'primary', 'secondary', 'track' (for reports)
    line_of_action: str = "body"  # or 'ground'
    preload: sp.Expr | None = None
    through: SwingLink | None = None  # the link its load passes through (set by the link)

    def __post_init__(self):
        if self.direction not in AXES:
            raise ValueError(f"element {self.name}: direction must be x, y or z")
        if self.line_of_action not in ("body", "ground"):
            raise ValueError(f"element {self.name}: line_of_action must be 'body' or 'ground'")

    def deflection(self, kin):
        relative = kin.point(self.body_a, self.at) - kin.point(
            self.body_b, self.at, frame_of=self.body_a
        )
        if self.line_of_action == "ground":
            return relative[AXES[self.direction]]
        return (kin.rotation(self.body_a)[:, AXES[self.direction]].T * relative)[0]

    def first_order_deflection(self, kin):
        """The deflection to first order (all the statics needs): here the whole of it."""
        return self.deflection(kin)

    def load_deflection(self, kin):
        """The deflection the static load works along: measured on `body_b` where the load
        enters it, the upper pin of the swing link it passes through (same vertical line,
        so it differs from `deflection` only at second order)."""
        if self.through is None:
            return self.deflection(kin)
        pin = self.through.upper
        relative = kin.point(self.body_a, self.at) - kin.point(
            self.body_b, pin, frame_of=self.body_a
        )
        return (relative - (sp.Matrix(self.at) - sp.Matrix(pin)))[AXES["z"]]

    def pass_load_through(self, link):
        """Declare that this dead load reaches `body_b` through `link`, a pendulum hanging
        from `body_b` at its upper pin (the ICF bolster springs stand on a beam hung from
        the frame: the frame feels their load only at the links' upper pins)."""
        where = f"element {self.name} (in series with swing link {link.name})"
        if self.line_of_action != "ground" or self.direction != "z":
            raise ValueError(f"{where}: a load through a swing link must be a vertical dead load")
        if link.body_a is not self.body_b:
            raise ValueError(f"{where}: the link must hang from the spring's body_b")
        offset = sp.Matrix(link.upper[:2]) - sp.Matrix(self.at[:2])
        if any(sp.simplify(v) != 0 for v in offset):
            raise ValueError(f"{where}: the upper pin must lie on the spring's vertical line")
        if self.through is not None:
            raise ValueError(f"{where}: its load already passes through {self.through.name}")
        self.through = link

    def load_convention(self):
        """How its static load acts (metadata and the report's preload section)."""
        if self.line_of_action == "body":
            return "along the element's axis, turning with its upper body"
        if self.through is not None:
            return (
                "dead load through a swing link, entering the body the link hangs from at "
                "its upper pin, with the link's pendulum W/L"
            )
        return "dead load, vertical and fixed in space"

    def energies(self, kin):
        d = self.deflection(kin)
        return spring_damper_energies(
            self.name, kin, d, (self.body_a, self.body_b), self.stiffness, self.damping
        ) + preload_energy(f"{self.name}.preload", kin, self.load_deflection(kin), self.preload)

    def end_points(self):
        return EndPoints("point", self.at, self.at, AXES[self.direction])


@dataclass
class CoilSpring:
    """A coil spring (and a damper along it) between a point `top` of `body_a` and a point
    `bottom` of `body_b`, given at rest. Line of action: through its two end points; the
    deflection is the change of their distance, so a spring that tilts or shears changes
    length only to second order, and under its static load (`preload`, compression
    negative) that second-order part gives the load's stiffness (-W/L across it).

    `under_load`: directions across the spring ('x', 'y') in which the model's stiffness
    for the relative motion of its ends is a value under load (installed, or measured on
    the loaded vehicle), which already contains the load's -W/L: the preload term leaves
    those components of the end-to-end vector out, so the load is not counted twice."""

    name: str
    body_a: RigidBody
    body_b: object
    top: tuple
    bottom: tuple
    stiffness: sp.Expr | None = None
    damping: sp.Expr | None = None
    stage: str = ""
    preload: sp.Expr | None = None
    under_load: tuple = ()

    def __post_init__(self):
        rest = sp.Matrix(self.top) - sp.Matrix(self.bottom)
        for d in self.under_load:
            if d not in AXES:
                raise ValueError(f"element {self.name}: under_load direction {d!r} not x, y, z")
            if sp.simplify(rest[AXES[d]]) != 0:
                raise ValueError(
                    f"element {self.name}: under_load {d!r} must be across the spring, "
                    f"but its axis has a {d} component"
                )

    def deflection(self, kin):
        return kin.cached(("deflection", self.name), lambda: self._length_change(kin, ()))

    def first_order_deflection(self, kin):
        """The deflection to first order, rest . axis / L (all the statics needs), without
        the second-order length change."""
        axis = kin.point(self.body_a, self.top) - kin.point(
            self.body_b, self.bottom, frame_of=self.body_a
        )
        rest = sp.Matrix(self.top) - sp.Matrix(self.bottom)
        length = sp.sqrt(sp.expand((rest.T * rest)[0])).replace(sp.Abs, lambda a: a)
        return kin.first_order((rest.T * axis)[0]) / length

    def load_deflection(self, kin):
        """The deflection the static load works along: the length change without the
        end-to-end components declared `under_load` (equal to first order)."""
        if not self.under_load:
            return self.deflection(kin)
        return kin.cached(
            ("load_deflection", self.name), lambda: self._length_change(kin, self.under_load)
        )

    def _length_change(self, kin, left_out):
        axis = kin.point(self.body_a, self.top) - kin.point(
            self.body_b, self.bottom, frame_of=self.body_a
        )
        for d in left_out:
            axis[AXES[d]] = 0  # across the spring: zero at rest (checked)
        rest = sp.Matrix(self.top) - sp.Matrix(self.bottom)
        length = sp.sqrt(sp.expand((rest.T * rest)[0])).replace(sp.Abs, lambda a: a)
        # |axis| - L0 from the jet of |axis|^2 with JET kinematics: the stretch vanishes at
        # rest, so its higher orders never reach the second-order deflection, and expanding
        # them to fourth order was most of the derivation's time
        return kin.root_change((axis.T * axis)[0], length)

    def load_convention(self):
        """How its static load acts (metadata and the report's preload section)."""
        text = "coil spring through its end points, -W/L across it under load"
        if self.under_load:
            text += (
                f", but its stiffness is stated under load in {', '.join(self.under_load)}: "
                "no preload term there"
            )
        return text

    def energies(self, kin):
        d = self.deflection(kin)
        return spring_damper_energies(
            self.name, kin, d, (self.body_a, self.body_b), self.stiffness, self.damping
        ) + preload_energy(f"{self.name}.preload", kin, self.load_deflection(kin), self.preload)

    def end_points(self):
        return EndPoints("line", self.top, self.bottom, -1)


@dataclass
class SwingLink:
    """A pendulum hanger of length `length` from an upper pin on `body_a` (at `upper`) to a
    lower pin on `body_b` directly below it. It hangs in series with `in_series_with` (a
    vertical dead-load spring from `body_b` onto `body_a`), so its tension at rest is that
    spring's load, and that load reaches `body_a` through the link: at the upper pin (the
    spring's `load_deflection` is measured there). It is rigid along itself (the spring
    gives the vertical compliance) and swinging sideways by u lifts the lower pin by
    L - sqrt(L^2 - u^2): the tension times that lift is its energy, a lateral stiffness
    W / L."""

    name: str
    body_a: RigidBody  # carries the upper pin (the bogie frame)
    body_b: RigidBody  # hangs from the lower pin (the bolster)
    upper: tuple
    length: sp.Expr
    in_series_with: object
    stage: str = ""
    stiffness = None  # rigid along itself; not a load-path element of generator.statics

    def __post_init__(self):
        if not isinstance(self.in_series_with, SpringDamper):
            raise ValueError(f"swing link {self.name}: in_series_with must be a spring-damper")
        self.in_series_with.pass_load_through(self)

    @property
    def preload(self):
        """Tension at rest: the load of the spring in series (compression there)."""
        spring = self.in_series_with.preload
        return None if spring is None else -spring

    def lift(self, kin):
        lower = tuple(sp.sympify(v) for v in self.upper[:2]) + (self.upper[2] - self.length,)
        sway = kin.point(self.body_b, lower)[1] - kin.point(self.body_a, self.upper)[1]
        return kin.second_order(self.length * (1 - sp.sqrt(1 - (sway / self.length) ** 2)))

    def energies(self, kin):
        return preload_energy(f"{self.name}.preload", kin, self.lift(kin), self.preload)

    def end_points(self):
        """Upper pin on the frame, lower pin on the bolster, `length` below it."""
        lower = tuple(self.upper[:2]) + (self.upper[2] - self.length,)
        return EndPoints("line", self.upper, lower, -1)


@dataclass
class Torsion:
    """A rotational spring/damper between the same rotational DoF of two bodies."""

    name: str
    body_a: RigidBody
    body_b: object
    dof: str  # 'roll', 'pitch' or 'yaw'
    stiffness: sp.Expr | None = None
    damping: sp.Expr | None = None
    stage: str = ""

    def deflection(self, kin):
        return kin.angle(self.body_a, self.dof) - kin.angle(
            self.body_b, self.dof, frame_of=self.body_a
        )

    def energies(self, kin):
        return spring_damper_energies(
            self.name,
            kin,
            self.deflection(kin),
            (self.body_a, self.body_b),
            self.stiffness,
            self.damping,
        )

    def end_points(self):
        """The two c.g.s (the ground: under body_a's): a torsion acts at no point."""
        other = self.body_a if self.body_b is GROUND else self.body_b
        axis = ("roll", "pitch", "yaw").index(self.dof)
        return EndPoints("rotation", self.body_a.position, other.position, axis)


@dataclass
class TrackSupport:
    """Track under one wheel: layers in series per direction, reduced as the paper does.

    Each argument is a sequence of layer stiffnesses (or dampings); the equivalent is
    1 / sum(1 / k_i). Sharma (2013) combines dampers the same way.
    """

    vertical_stiffness: Sequence[sp.Expr] = ()
    vertical_damping: Sequence[sp.Expr] = ()
    lateral_stiffness: Sequence[sp.Expr] = ()
    lateral_damping: Sequence[sp.Expr] = ()

    @staticmethod
    def in_series(layers: Sequence[sp.Expr]):
        if not layers:
            return None
        return 1 / sp.Add(*[1 / k for k in layers])

    def direction(self, direction):
        """(equivalent stiffness, equivalent damping) of 'vertical' or 'lateral'."""
        return (
            self.in_series(getattr(self, f"{direction}_stiffness")),
            self.in_series(getattr(self, f"{direction}_damping")),
        )


@dataclass(frozen=True)
class CreepCoefficients:
    """Kalker's linear creep coefficients of one contact, named for what they couple.

    Kalker's f11, f22, f23, f33; Garg & Dukkipati and Sharma (2013) call the same values
    f33, f11, f12, f22 respectively.
    """

    longitudinal: sp.Expr  # Kalker f11 [N]
    lateral: sp.Expr  # Kalker f22 [N]
    lateral_spin: sp.Expr  # Kalker f23 [N m]
    spin: sp.Expr  # Kalker f33 [N m^2]
