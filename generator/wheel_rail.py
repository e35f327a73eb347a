"""The wheel-rail forces of one contact, derived once in SymPy (railsym.nonlinear evaluates
the generated code; generated/wheel_rail.{py,c} through generator.wheel_rail_emit).

Per contact, from the axle pose zeta = (X, Y, Z, roll, yaw) and its rates, the speed V,
the wheel's rail irregularity (vertical, its rate, lateral, its rate), the turn rate of
the track frame the pose is measured in (a curve: railsym.curving) and the contact
geometry's channels at the shift y = Y - xi_l on that rail (railsym.nonlinear.geometry:
H, A1, A2, B2, R, R1, P, P1, T with their first and second derivatives in y, read from
the table by the hand-written lookup):

- the gap g = Z - H + s roll A1 + roll^2 A2 / 2 + yaw^2 B2 / 2 over the rail and its
  gradient; the normal force N = N0 - k_v (g - xi_v) - c_v (g' - xi_v'), clipped at 0
  (no tension), its work along the gap (the flange force);
- the velocity of the wheel's material point at the contact and the creepages from it,
  exact (v / V along the track's x and y, the frame's turn Omega added to the wheel's
  angular velocity and carrying the axle centre, Omega x (X, Y, Z): the inner wheel's
  shorter rail, l0 / R of the longitudinal creepage; spin yaw' cos(roll) / V where the contact has
  spin creep);
- the creep forces of the law (generator.creep_laws) with Kalker's coefficients at the
  static load following Hertz at other loads (f11, f22 ~ N^(2/3), f23 ~ N, f33 ~ N^(4/3),
  a, b ~ N^(1/3)) where the model declares a wheel load;
- the generalised forces conjugate to the pose by virtual work (Kane's method), and their
  exact derivatives with respect to pose, rates and rail by symbolic differentiation: the
  channels' dependence on Y (and on xi_l) by the chain rule through their first and second
  derivatives.

railsym.nonlinear.forces states the physics in words; the formulas are only here.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .creep_laws import LAWS
from .tape import Tape

POSE = ("X", "Y", "Z", "roll", "yaw")
#: The wheel's rail: its irregularity (vertical, its rate, lateral, its rate) and the
#: turn rate [rad/s] of the track frame the pose is measured in (V k cos(cant) on a
#: curve of curvature k; 0 on straight track).
RAIL = ("vertical", "vertical_rate", "lateral", "lateral_rate", "turn_rate")
#: The geometry's channels (railsym.nonlinear.geometry), in the table's column order.
CHANNELS = ("H", "A1", "A2", "B2", "R", "R1", "P", "P1", "T")
#: Per contact constants, in the order the runtime stacks them (railsym.nonlinear.forces).
CONSTANTS = (
    "side",
    "gravitational",
    "spin_creep",
    "rolling_radius",
    "static_load",
    "track_stiffness",
    "track_damping",
    "f11",
    "f22",
    "f23",
    "f33",
    "semi_a",
    "semi_b",
    "hertz",
)
#: What a contact's evaluation gives, in order.
OUTPUTS = (
    *(f"load_{p}" for p in POSE),
    "normal_unclipped",
    "normal",
    "lateral",
    "creepage_longitudinal",
    "creepage_lateral",
    "creepage_spin",
    "creep_longitudinal",
    "creep_lateral",
    "creep_spin",
    "contact_angle",
    "gap",
    "gap_y",
    "gap_roll",
    "gap_yaw",
)
#: What the creep law alone takes and gives (railsym.contact.creep_laws).
CREEP_INPUTS = ("longitudinal", "lateral", "spin", "normal_force")
PATCH = ("f11", "f22", "f23", "f33", "semi_a", "semi_b", "reference_load", "hertz")
#: The constants a contact's outputs are differentiated by for the parameter sensitivity
#: of a steady state (railsym.curving.derivatives): its quantities, not its flags.
QUANTITIES = (
    "rolling_radius",
    "static_load",
    "track_stiffness",
    "track_damping",
    "f11",
    "f22",
    "f23",
    "f33",
    "semi_a",
    "semi_b",
)


def _symbols(names, prefix=""):
    return [sp.Symbol(f"{prefix}{n}", real=True) for n in names]


@dataclass
class Symbols:
    """Every input of a contact's evaluation as a SymPy symbol."""

    pose: list
    rate: list
    rail: list
    value: list
    first: list
    second: list
    constant: dict
    speed: sp.Symbol

    @classmethod
    def make(cls):
        return cls(
            pose=_symbols(POSE),
            rate=_symbols(POSE, "d"),
            rail=_symbols(RAIL, "rail_"),
            value=_symbols(CHANNELS),
            first=_symbols(CHANNELS, "d1_"),
            second=_symbols(CHANNELS, "d2_"),
            constant=dict(zip(CONSTANTS, _symbols(CONSTANTS, "c_"), strict=True)),
            speed=sp.Symbol("V", positive=True),
        )

    def along_shift(self, expr):
        """d expr / dy of an expression of the channels' values (y the shift on the rail)."""
        return sum(
            (sp.diff(expr, v) * d1 for v, d1 in zip(self.value, self.first, strict=True)),
            sp.Integer(0),
        )

    @property
    def inputs(self):
        """The inputs the Jacobian differentiates by: pose, rates, rail."""
        return [*self.pose, *self.rate, *self.rail]

    def tape(self, extra=()):
        """A Tape over the inputs (and `extra` symbols after them), the channels seeded as
        functions of the shift on the rail y = Y - xi_l: d value / dY = first, d first /
        dY = second, and minus those by xi_l."""
        shift, rail = self.pose[1], self.rail[2]
        seeds = {}
        for v, d1, d2 in zip(self.value, self.first, self.second, strict=True):
            seeds[v] = {shift: d1, rail: -d1}
            seeds[d1] = {shift: d2, rail: -d2}
        return Tape([*self.inputs, *extra], seeds)


def patch_at(load, c, *, unit_when_unloaded, let=None):
    """(f11, f22, f23, f33, a, b) at the normal force `load` (module docstring); an
    unloaded contact reads them at a unit load where the law asks for it (Polach: its
    ellipse's a/b must stay finite). With `let`, the load's cube root is one step (the
    six values its powers)."""
    at = sp.Piecewise((load, load > 0), (1, True)) if unit_when_unloaded else load
    third = sp.Piecewise(  # 0 without a load, and so its derivative, not N^(-1/3) there
        (1, c["hertz"] <= 0), (sp.cbrt(at / c["static_load"]), at > 0), (0, True)
    )
    if let is not None:
        third = let("load_third", third)
    powers = (2, 2, 3, 4, 1, 1)
    names = ("f11", "f22", "f23", "f33", "semi_a", "semi_b")
    return tuple(c[n] * third**k for n, k in zip(names, powers, strict=True))


def law_symbols(law):
    """{name: symbol} of the law's parameters, as the contact's formulas read them."""
    return {p.name: sp.Symbol(f"law_{p.name}", real=True) for p in law.parameters}


def contact(law, s: Symbols, *, extra=()):
    """(tape, {output: symbol}) of one contact under `law` (module docstring); `extra`
    symbols differentiated by besides the pose, rates and rail (contact_sensitivity)."""
    tape = s.tape(extra)
    let = tape.let
    x, y, z, roll, yaw = s.pose
    rate = s.rate
    h, a1, a2, b2, r_, r1, p_, p1, t = s.value
    c, side, speed = s.constant, s.constant["side"], s.speed
    zv, zv_rate, _, yl_rate, turn = s.rail
    height = z - h + side * roll * a1 + roll**2 * a2 / 2 + yaw**2 * b2 / 2
    gap = let("gap", height)
    # its gradient as expressions (the tape then differentiates them once more, through
    # the channels' second derivatives, for the Jacobian)
    grad_y = let("gap_y", s.along_shift(height))
    grad_roll = let("gap_roll", sp.diff(height, roll))
    grad_yaw = let("gap_yaw", sp.diff(height, yaw))
    gap_rate = grad_y * (rate[1] - yl_rate) + rate[2] + grad_roll * rate[3] + grad_yaw * rate[4]
    unclipped = let(
        "normal_unclipped",
        c["static_load"]
        - c["track_stiffness"] * (gap - zv)
        - c["track_damping"] * (gap_rate - zv_rate),
    )
    normal = let("normal", sp.Piecewise((unclipped, unclipped > 0), (0, True)))
    work = let("work", normal - (1 - c["gravitational"]) * c["static_load"])
    radius = let("radius", r_ + side * roll * r1)
    lateral_position = let("lateral_position", p_ + side * roll * p1)
    theta = let("lead", sp.atan(side * t * sp.sin(yaw)))
    cr, sr = let("cos_roll", sp.cos(roll)), let("sin_roll", sp.sin(roll))
    cy, sy = let("cos_yaw", sp.cos(yaw)), let("sin_yaw", sp.sin(yaw))
    point = (
        let("point_x", radius * sp.sin(theta)),
        side * lateral_position,
        let("point_z", -radius * sp.cos(theta)),
    )
    rolled_y = let("rolled_y", point[1] * cr - point[2] * sr)
    arm = (
        let("arm_x", point[0] * cy - rolled_y * sy),
        let("arm_y", point[0] * sy + rolled_y * cy),
        let("arm_z", point[1] * sr + point[2] * cr),
    )
    spin = speed / c["rolling_radius"]
    w = (
        let("omega_x", rate[3] * cy - spin * sy * cr),
        let("omega_y", rate[3] * sy + spin * cy * cr),
        let("omega_z", rate[4] + turn + spin * sr),
    )
    # the frame's turn carries the axle centre too: Omega e_z x (X, Y, Z)
    creepage = (
        let(
            "creepage_longitudinal",
            (speed + rate[0] - turn * y + w[1] * arm[2] - w[2] * arm[1]) / speed,
        ),
        let("creepage_lateral", (rate[1] + turn * x + w[2] * arm[0] - w[0] * arm[2]) / speed),
        let("creepage_spin", c["spin_creep"] * (rate[4] + turn) * cr / speed),
    )
    patch = [
        let(f"at_load_{k}", e)
        for k, e in enumerate(
            patch_at(normal, c, unit_when_unloaded=not law.differentiable_at_zero, let=let)
        )
    ]
    forces = law.forces(creepage, normal, patch, speed, law_symbols(law), let)
    fx, fy, mz = (let(n, f) for n, f in zip(("fx", "fy", "mz"), forces, strict=True))
    lateral = let("lateral", fy + work * grad_y)
    loads = (
        fx,
        lateral,
        work,
        fx * sy * arm[2] - fy * cy * arm[2] + work * grad_roll,
        -fx * arm[1] + fy * arm[0] + mz * cr + work * grad_yaw,
    )
    loads = [let(f"load_{p}", e) for p, e in zip(POSE, loads, strict=True)]
    values = (*loads, unclipped, normal, lateral, *creepage, fx, fy, mz, sp.atan(t), gap)
    values += (grad_y, grad_roll, grad_yaw)
    return tape, dict(zip(OUTPUTS, values, strict=True))


def contact_jacobian(tape, outputs, s: Symbols):
    """[(output index, input index, symbol)] of d load / d (pose, rates, rail), the
    nonzero entries of the five generalised forces."""
    out = []
    for i, name in enumerate(OUTPUTS[: len(POSE)]):
        for j, variable in enumerate(s.inputs):
            d = tape.derivative(outputs[name], variable)
            if d != 0:
                out.append((i, j, d))
    return out


def sensitivity_inputs(law, s: Symbols):
    """What a steady state's parameter sensitivity differentiates a contact's outputs by:
    its pose, its QUANTITIES and the law's parameters (the rates are zero there and the
    rail fixed)."""
    return [*s.pose, *(s.constant[n] for n in QUANTITIES), *law_symbols(law).values()]


def contact_sensitivity(law, s: Symbols):
    """(tape, {output: symbol}, [(output index, column, symbol)]): the nonzero entries of
    d OUTPUTS / d sensitivity_inputs, every output (the curving objectives read the
    lateral, normal and creep forces and the creepages, not only the loads)."""
    columns = sensitivity_inputs(law, s)
    tape, outputs = contact(law, s, extra=columns[len(s.pose) :])
    for name, value in outputs.items():
        if value not in tape.gradient:  # an expression (the contact angle): a step of its own
            outputs[name] = tape.let(f"output_{name}", value)
    out = []
    for i, name in enumerate(OUTPUTS):
        for j, variable in enumerate(columns):
            d = tape.derivative(outputs[name], variable)
            if d != 0:
                out.append((i, j, d))
    return tape, outputs, out


def creep_law(law):
    """(tape, inputs (xi_x, xi_y, spin, N), patch and parameter symbols, the speed, (Fx,
    Fy, Mz) as symbols) of one law on its own (railsym.contact.creep_laws): the tape's
    derivatives by the four inputs are the law's Jacobian."""
    xi = _symbols(CREEP_INPUTS[:3], "xi_")
    load = sp.Symbol("N", real=True)
    patch_symbols = dict(zip(PATCH, _symbols(PATCH, "patch_"), strict=True))
    constants = {n: patch_symbols[n] for n in ("f11", "f22", "f23", "f33", "semi_a", "semi_b")}
    constants |= {"static_load": patch_symbols["reference_load"], "hertz": patch_symbols["hertz"]}
    tape = Tape([*xi, load])
    patch = [
        tape.let(f"at_load_{k}", e)
        for k, e in enumerate(
            patch_at(
                load, constants, unit_when_unloaded=not law.differentiable_at_zero, let=tape.let
            )
        )
    ]
    speed = sp.Symbol("V", positive=True)
    forces = law.forces(xi, load, patch, speed, law_symbols(law), tape.let)
    forces = [tape.let(n, f) for n, f in zip(("fx", "fy", "mz"), forces, strict=True)]
    return tape, (*xi, load), patch_symbols, speed, forces


def patch_at_load():
    """(patch symbols, the load, the six values at that load): Hertz's scaling on its own
    (railsym.contact.creep_laws.ContactPatch.at_load)."""
    load = sp.Symbol("N", real=True)
    patch_symbols = dict(zip(PATCH, _symbols(PATCH, "patch_"), strict=True))
    constants = {n: patch_symbols[n] for n in ("f11", "f22", "f23", "f33", "semi_a", "semi_b")}
    constants |= {"static_load": patch_symbols["reference_load"], "hertz": patch_symbols["hertz"]}
    return patch_symbols, load, patch_at(load, constants, unit_when_unloaded=False)


def laws():
    """The declared creep laws (generator.creep_laws)."""
    return LAWS
