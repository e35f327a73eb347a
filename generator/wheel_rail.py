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
#: A two-point contact's constants: a contact's, then each point's linearised Hertz
#: stiffness [N/m] along its normal (railsym.nonlinear.forces).
TWO_POINT_CONSTANTS = (*CONSTANTS, "hertz_stiffness_tread", "hertz_stiffness_flange")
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
#: Each point's outputs in a two-point contact (after the wheel's summed loads and its
#: unclipped normal force, the largest of its points': the wheel lifts when both do).
POINT_OUTPUTS = (*OUTPUTS[len(POSE) :], "vertical")
#: What a two-point contact's evaluation gives: the wheel's loads, its unclipped normal
#: force, then the tread point's outputs and the flange point's.
TWO_POINT_OUTPUTS = (
    *OUTPUTS[: len(POSE) + 1],
    *(f"tread_{n}" for n in POINT_OUTPUTS),
    *(f"flange_{n}" for n in POINT_OUTPUTS),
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
    flange: tuple = ()  # a two-point contact's flange channels: (value, first, second)

    @classmethod
    def make(cls, *, two_point=False):
        names = TWO_POINT_CONSTANTS if two_point else CONSTANTS
        flange = ()
        if two_point:
            flange = tuple(_symbols(CHANNELS, p) for p in ("f_", "f_d1_", "f_d2_"))
        return cls(
            pose=_symbols(POSE),
            rate=_symbols(POSE, "d"),
            rail=_symbols(RAIL, "rail_"),
            value=_symbols(CHANNELS),
            first=_symbols(CHANNELS, "d1_"),
            second=_symbols(CHANNELS, "d2_"),
            constant=dict(zip(names, _symbols(names, "c_"), strict=True)),
            speed=sp.Symbol("V", positive=True),
            flange=flange,
        )

    @property
    def channel_sets(self):
        """(value, first, second) of each point: the tread's, then the flange's if any."""
        return ((self.value, self.first, self.second), *((self.flange,) if self.flange else ()))

    def along_shift(self, expr):
        """d expr / dy of an expression of the channels' values (y the shift on the rail)."""
        return sum(
            (
                sp.diff(expr, v) * d1
                for value, first, _ in self.channel_sets
                for v, d1 in zip(value, first, strict=True)
            ),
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
        for v, d1, d2 in (x for c in self.channel_sets for x in zip(*c, strict=True)):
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
    c = s.constant
    point = _gap(s, s.value, let)
    normal = let("normal", sp.Piecewise((point.unclipped, point.unclipped > 0), (0, True)))
    work = let("work", normal - (1 - c["gravitational"]) * c["static_load"])
    loads, values = _resolved(law, s, s.value, point, normal, work, let=let)
    values = (*loads, *values[:-1])  # a single point's vertical force is its normal one
    return tape, dict(zip(OUTPUTS, values, strict=True))


def two_point_contact(law, s: Symbols):
    """(tape, {output: symbol}) of a wheel on two points, its tread (in the track plane,
    as `contact`) and its flange (in its contact plane), the load shared by the
    penetration of each into its Hertz spring over the rail layers they share
    (railsym.nonlinear.forces states it in words)."""
    tape = s.tape()
    let = tape.let
    c = s.constant
    tread = _gap(s, s.value, _tagged(let, "t_"))
    flange = _gap(s, s.flange[0], _tagged(let, "f_"))
    normals = _shared(s, tread, flange, let)
    loads, values = [], []
    for points, (tag, channels, point, normal) in enumerate(
        (("t_", s.value, tread, normals[0]), ("f_", s.flange[0], flange, normals[1]))
    ):
        named = _tagged(let, tag)
        static = (1 - c["gravitational"]) * c["static_load"] if points == 0 else 0
        work = named("work", normal - static)
        point_loads, point_values = _resolved(
            law, s, channels, point, normal, work, let=named, plane=points == 1
        )
        loads.append(point_loads)
        values.append(point_values)
    total = [let(f"load_{p}", a + b) for p, a, b in zip(POSE, *loads, strict=True)]
    lifted = let(
        "normal_unclipped",
        sp.Piecewise(
            (tread.unclipped, tread.unclipped > flange.unclipped), (flange.unclipped, True)
        ),
    )
    out = (*total, lifted, *values[0], *values[1])
    return tape, dict(zip(TWO_POINT_OUTPUTS, out, strict=True))


def _tagged(let, tag):
    """`let` with every name prefixed by `tag` (a second point's steps)."""
    return (lambda name, expr: let(f"{tag}{name}", expr)) if tag else let


@dataclass
class _Point:
    gap: sp.Symbol
    grad_y: sp.Symbol
    grad_roll: sp.Symbol
    grad_yaw: sp.Symbol
    unclipped: sp.Symbol


def _gap(s: Symbols, channels, let) -> _Point:
    """One point's gap over its rail, its gradient and the track spring's force on it."""
    x, y, z, roll, yaw = s.pose
    rate, c, side = s.rate, s.constant, s.constant["side"]
    h, a1, a2, b2 = channels[:4]
    zv, zv_rate, _, yl_rate, _ = s.rail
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
    return _Point(gap, grad_y, grad_roll, grad_yaw, unclipped)


def _shared(s: Symbols, tread: _Point, flange: _Point, let):
    """The vertical forces (N_t, N_f) of two points over one rail. Each point's approach
    u = N_unclipped / k_v (the single point's law N = k_v u, k_v the track's springs in
    series, the Hertz spring among them); below the Hertz springs the rail layers
    deflect w = (N_t + N_f) / k_r together, 1 / k_r = 1 / k_v - 1 / k_t (k_t the tread's
    Hertz stiffness), and a loaded point carries N_i = k_i (u_i - w): k_t, and for the
    flange its Hertz stiffness along its normal seen vertically, k_f cos^2(gamma). Both
    loaded: w = (k_t u_t + k_f u_f) / (k_r + k_t + k_f); one alone: the single point's
    law (the tread's exactly N_unclipped). Clipped at 0 (no tension)."""
    c = s.constant
    k_v = c["track_stiffness"]
    k_t = c["hertz_stiffness_tread"]
    k_f = let("f_hertz_vertical", c["hertz_stiffness_flange"] / (1 + s.flange[0][8] ** 2))
    rest = let("rail_layers_stiffness", 1 / (1 / k_v - 1 / k_t))
    u_t, u_f = let("t_approach", tread.unclipped / k_v), let("f_approach", flange.unclipped / k_v)
    w = let("rail_deflection", (k_t * u_t + k_f * u_f) / (rest + k_t + k_f))
    both_t, both_f = let("t_shared", k_t * (u_t - w)), let("f_shared", k_f * (u_f - w))
    alone_f = let("f_alone", u_f / (1 / rest + 1 / k_f))
    raw_t = let("t_raw", sp.Piecewise((both_t, both_f > 0), (tread.unclipped, True)))
    raw_f = let("f_raw", sp.Piecewise((both_f, both_t > 0), (alone_f, True)))
    return (
        let("t_normal", sp.Piecewise((raw_t, raw_t > 0), (0, True))),
        let("f_normal", sp.Piecewise((raw_f, raw_f > 0), (0, True))),
    )


def _resolved(law, s: Symbols, channels, point: _Point, normal, work, *, let, plane=False):
    """(loads, the point's outputs POINT_OUTPUTS after the loads) of one point carrying the
    vertical force `normal` (its work `work`): creepages, creep forces and generalised
    forces. `plane`: in its contact plane (module docstring), else in the track's."""
    x, y = s.pose[:2]
    rate, t = s.rate, channels[8]
    c, side, speed = s.constant, s.constant["side"], s.speed
    turn = s.rail[4]
    load = normal
    if plane:  # the plane's lateral unit vector (cos g, s sin g) in track (y, z)
        cos_g = let("cos_contact", 1 / sp.sqrt(1 + t**2))
        sin_g = let("sin_contact", t / sp.sqrt(1 + t**2))
        load = let("normal_load", normal / cos_g)  # along the normal
    cr, cy, sy, arm, w = _rolling(s, channels, let)
    # the frame's turn carries the axle centre too: Omega e_z x (X, Y, Z)
    slip_x = speed + rate[0] - turn * y + w[1] * arm[2] - w[2] * arm[1]
    slip_y = rate[1] + turn * x + w[2] * arm[0] - w[0] * arm[2]
    spin_rate = (rate[4] + turn) * cr
    if plane:  # along the plane, and the angular velocity along its normal
        slip_y = slip_y * cos_g + side * sin_g * (rate[2] + w[0] * arm[1] - w[1] * arm[0])
        spin_rate = spin_rate * cos_g - side * sin_g * w[1]
    creepage = (
        let("creepage_longitudinal", slip_x / speed),
        let("creepage_lateral", slip_y / speed),
        let("creepage_spin", c["spin_creep"] * spin_rate / speed),
    )
    patch = [
        let(f"at_load_{k}", e)
        for k, e in enumerate(
            patch_at(load, c, unit_when_unloaded=not law.differentiable_at_zero, let=let)
        )
    ]
    forces = law.forces(creepage, load, patch, speed, law_symbols(law), let)
    fx, fy, mz = (let(n, f) for n, f in zip(("fx", "fy", "mz"), forces, strict=True))
    fy_track, fz, mz_yaw = fy, 0, mz * cr
    if plane:
        fy_track, fz = let("fy_track", fy * cos_g), let("fz", side * sin_g * fy)
        mz_yaw = mz_yaw * cos_g
    lateral = let("lateral", fy_track + work * point.grad_y)
    loads = (
        fx,
        lateral,
        work + fz,
        fx * sy * arm[2]
        - fy_track * cy * arm[2]
        + fz * (cy * arm[1] - sy * arm[0])
        + work * point.grad_roll,
        -fx * arm[1] + fy_track * arm[0] + mz_yaw + work * point.grad_yaw,
    )
    loads = [let(f"load_{p}", e) for p, e in zip(POSE, loads, strict=True)]
    values = (point.unclipped, normal, lateral, *creepage, fx, fy, mz, sp.atan(t))
    values += (point.gap, point.grad_y, point.grad_roll, point.grad_yaw, normal + fz)
    return loads, values


def _rolling(s: Symbols, channels, let):
    """(cos roll, cos yaw, sin yaw, the contact point's arm from the axle centre in track
    axes, the wheel's angular velocity with the frame's turn) of one point."""
    roll, yaw = s.pose[3], s.pose[4]
    rate, c, side, speed, turn = s.rate, s.constant, s.constant["side"], s.speed, s.rail[4]
    r_, r1, p_, p1, t = channels[4:]
    radius = let("radius", r_ + side * roll * r1)
    lateral_position = let("lateral_position", p_ + side * roll * p1)
    theta = let("lead", sp.atan(side * t * sp.sin(yaw)))
    cr, sr = let("cos_roll", sp.cos(roll)), let("sin_roll", sp.sin(roll))
    cy, sy = let("cos_yaw", sp.cos(yaw)), let("sin_yaw", sp.sin(yaw))
    at = (
        let("point_x", radius * sp.sin(theta)),
        side * lateral_position,
        let("point_z", -radius * sp.cos(theta)),
    )
    rolled_y = let("rolled_y", at[1] * cr - at[2] * sr)
    arm = (
        let("arm_x", at[0] * cy - rolled_y * sy),
        let("arm_y", at[0] * sy + rolled_y * cy),
        let("arm_z", at[1] * sr + at[2] * cr),
    )
    spin = speed / c["rolling_radius"]
    w = (
        let("omega_x", rate[3] * cy - spin * sy * cr),
        let("omega_y", rate[3] * sy + spin * cy * cr),
        let("omega_z", rate[4] + turn + spin * sr),
    )
    return cr, cy, sy, arm, w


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
