"""Derivation: energies of every element, Lagrange's equations, linear matrices.

For small motions about the static equilibrium, Lagrange's equations applied to the
second-order parts of the energies give the linear equations directly:

    L2 = 1/2 qd' M qd + qd' N q + 1/2 q' T_qq q - 1/2 q' K q,   D2 = 1/2 qd' C qd
    =>  M qdd + (C + N - N') qd + (K - T_qq) q = Q(q, qd) + F_k xi + F_c xi_dot

so each element contributes the Hessian of its energy at q = 0, computed on its own few
coordinates and stamped into the global matrices (no symbolic d/dt of long expressions,
no symbolic linear solves). Speed V is kept explicit: every matrix is split into
coefficient matrices of powers of V.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from . import frames, statics
from .blocks import SPEED, ElementEnergy, EnergyKind
from .jets import hessian
from .kinematics import JET, BodyKinematics, make_coordinates


@dataclass
class Term:
    """One coefficient matrix: `matrix` = sum over terms of V**power * entries."""

    matrix: str
    power: int
    source: str
    entries: dict  # (i, j) -> expression


@dataclass
class Energy:
    """Second-order part of one element's energy, for people to read (kept in the
    element's compact form, e.g. k/2 (d - xi)^2; generator.latex prints it)."""

    element: str
    kind: EnergyKind
    expr: sp.Expr
    source: str = ""  # the coefficient term it goes into ('preload': T0 times d to 2nd order)


@dataclass
class Derivation:
    model: object
    coordinates: list
    terms: list
    inputs: list  # (name, description)
    input_terms: list  # Term objects with matrix 'F_displacement' / 'F_velocity'
    energies: list
    creep_forces: list  # (contact name, generalised-force vector in q, qd)
    preloads: list  # (element name, its force at rest, tension positive)
    input_points: list = field(default_factory=list)  # nominal rail point of each input
    #: the curve inputs (generator.frames), (name, description), and their maps: Terms of
    #: 'F_displacement' / 'F_velocity' whose columns number them
    curve_inputs: list = field(default_factory=list)
    curve_terms: list = field(default_factory=list)
    curve_points: list = field(default_factory=list)  # nominal (x, 0, 0) of each station


def quadratic_part(expr, variables):
    """Gradient and Hessian at 0 of a polynomial-in-`variables` expression."""
    poly = sp.Poly(sp.expand(expr), *variables)
    n = len(variables)
    grad = [sp.Integer(0)] * n
    hess = [[sp.Integer(0)] * n for _ in range(n)]
    for monom, coeff in poly.terms():
        degree = sum(monom)
        if degree == 1:
            grad[monom.index(1)] += coeff
        elif degree == 2:
            if 2 in monom:
                i = monom.index(2)
                hess[i][i] += 2 * coeff
            else:
                i, j = [k for k, m in enumerate(monom) if m == 1]
                hess[i][j] += coeff
                hess[j][i] += coeff
    return grad, hess


def split_powers(expr, symbol=SPEED):
    """{power: coefficient} of an expression that is a Laurent polynomial in `symbol`."""
    expr = sp.expand(expr)
    if expr == 0:
        return {}
    out = {}
    for term in sp.Add.make_args(expr):
        coeff, power = term.as_coeff_exponent(symbol)
        if coeff.has(symbol):
            raise ValueError(f"speed enters non-polynomially: {term}")
        out[int(power)] = out.get(int(power), 0) + coeff
    return {p: c for p, c in out.items() if c != 0}


class Assembler:
    """The global matrices (or input maps) being stamped, one block of entries per matrix
    and source ('M', 'inertia'; 'K', 'creep'; ...); `terms` splits them into coefficient
    Terms of the powers of V."""

    def __init__(self, n):
        self.n = n
        self.blocks = {}  # (matrix, source) -> {(i, j): expr}

    def add(self, matrix, source, i, j, value):
        if value == 0:
            return
        block = self.blocks.setdefault((matrix, source), {})
        block[(i, j)] = block.get((i, j), 0) + value

    def terms(self, order):
        terms = []
        for matrix, source in order:
            entries_by_power = {}
            for (i, j), expr in sorted(self.blocks.get((matrix, source), {}).items()):
                for power, coeff in split_powers(expr).items():
                    entries_by_power.setdefault(power, {})[(i, j)] = coeff
            for power in sorted(entries_by_power):
                terms.append(Term(matrix, power, source, entries_by_power[power]))
        return terms


TERM_ORDER = [
    ("M", "inertia"),
    ("C", "dampers"),
    ("C", "creep"),
    ("C", "gyroscopic"),
    ("K", "elastic"),
    ("K", "gravitational"),
    ("K", "preload"),
    ("K", "creep"),
    ("K", "spin"),
    ("F_displacement", "track"),
    ("F_velocity", "track"),
]
#: The curve input map's terms (generator.frames): centrifugal force and precession
#: ('inertia'), the weight's component across the canted track ('weight'), the suspension
#: deflected by the frames ('elastic', 'preload', 'dampers') and the curving creepages
#: ('creep').
CURVE_ORDER = [
    ("F_displacement", "inertia"),
    ("F_displacement", "weight"),
    ("F_displacement", "elastic"),
    ("F_displacement", "preload"),
    ("F_displacement", "gravitational"),
    ("F_displacement", "creep"),
    ("F_velocity", "inertia"),
    ("F_velocity", "dampers"),
    ("F_velocity", "creep"),
]


def derive(model) -> Derivation:
    """Derive the linear equations of motion of `model`: each body's kinetic energy, each
    element's energies and each contact's creep force, through lagrange_linear."""
    coords = make_coordinates(model)
    stations = frames.stations(model)
    kin = BodyKinematics(coords, JET, stations)
    index = {c.q: c.index for c in coords} | {c.qd: c.index for c in coords}
    n = len(coords)
    asm, input_asm, curve_asm = Assembler(n), Assembler(n), Assembler(n)
    curve = Inputs(curve_asm, {})
    curve_inputs = [i for s in stations.values() for i in s.inputs]
    for k, i in enumerate(curve_inputs):
        curve.columns[i.displacement] = curve.columns[i.rate] = k
    preloads = assign_preloads(model, BodyKinematics(coords, JET), coords)
    T2 = [(body, kin.kinetic_energy(body)) for body in model.bodies]
    weights = {}
    V2, D2 = [], []
    if model.gravity is not None:
        for body in model.bodies:
            weights[body.name] = weight = body.mass * model.gravity * kin.centre(body)[2]
            lean = ElementEnergy(body.name, EnergyKind.POTENTIAL, "weight", weight, weight)
            V2.append((lean, [curve]))
    inputs, input_points, element_energies = [], [], []
    for element in model.elements + model.contacts:
        track = Inputs(input_asm, {}, "track")
        for excitation in getattr(element, "inputs", list)():
            track.columns[excitation.displacement] = track.columns[excitation.rate] = len(inputs)
            inputs.append(excitation)
            input_points.append(tuple(sp.sympify(v) for v in element.rail_point))
        for energy in element.energies(kin):
            (D2 if energy.kind == EnergyKind.DISSIPATION else V2).append((energy, [track, curve]))
            element_energies.append(
                Energy(energy.element, energy.kind, energy.printable, energy.source)
            )
    Q = [(contact.name, *contact.creep_force(kin)) for contact in model.contacts]
    kinetic = lagrange_linear(T2, V2, D2, Q=Q, into=Linearisation(asm, curve, kin, index))
    energies = []
    for body in model.bodies:
        energies.append(Energy(body.name, EnergyKind.KINETIC, kinetic[body.name]))
        if body.name in weights:
            energies.append(Energy(body.name, EnergyKind.GRAVITATIONAL, weights[body.name]))
    return Derivation(
        model,
        coords,
        asm.terms(TERM_ORDER),
        [(i.name, i.description) for i in inputs],
        input_asm.terms(TERM_ORDER),
        energies + element_energies,
        [(name, [index[c.q] for c in local], force) for name, local, force in Q],
        preloads,
        input_points,
        [(i.name, i.description) for i in curve_inputs],
        curve_asm.terms(CURVE_ORDER),
        [(s.x, sp.Integer(0), sp.Integer(0)) for s in stations.values() for _ in s.inputs],
    )


@dataclass
class Linearisation:
    """Where lagrange_linear stamps: the matrices, the curve input map, the kinematics the
    energies are written in and {q or qd symbol: coordinate index}."""

    asm: Assembler
    curve: Inputs
    kin: BodyKinematics
    index: dict


def lagrange_linear(T2, V2, D2, *, Q, into: Linearisation) -> dict:
    """Lagrange's equations for small motions about rest, from the energies' second-order
    parts (the module docstring's equation):

        M = d2T/dqd2,   C = d2D/dqd2 + (N - N'),   K = d2V/dq2 - d2T/dq2,
        N = d2T/dqd dq (gyroscopic),   Q(q, qd) linear: K -= dQ/dq, C -= dQ/dqd,

    d2T/dq2 being the spin stiffness of a spinning wheelset. Each Hessian is taken on its
    body's or element's own few coordinates and stamped into `into` (with its cross terms
    with the track and curve inputs: the input maps).

    T2: [(body, its kinetic energy)]; V2, D2: [(ElementEnergy, the Inputs it may depend
    on)] of the potential energies and the dissipation functions; Q: [(contact name, its
    coordinates, its creep force on them)]. Returns {body name: the second-order part of
    its kinetic energy}, for people to read."""
    kinetic = {
        body.name: _stamp_kinetic(into.asm, into.curve, into.kin, body, energy, into.index)
        for body, energy in T2
    }
    for energy, groups in V2 + D2:
        stamp_energy(into.asm, groups, into.kin, into.index, energy)
    for _, local, force in Q:
        _stamp_creep(into.asm, into.curve, into.index, local, force)
    return kinetic


@dataclass
class Inputs:
    """An input map being assembled: its assembler and {input symbol: column} (an input's
    displacement and rate share a column)."""

    asm: Assembler
    columns: dict
    #: the source its terms are filed under ('track'), or None: the energy's own source
    source: str | None = None


def assign_preloads(model, kin, coords):
    """Each load-carrying element's force at rest ([(element name, force)]), after checking
    that with them and the declared wheel loads every body is in equilibrium."""
    if model.gravity is None:
        return []
    force = statics.solve_preloads(model, kin)
    residual = statics.residuals(model, kin, force)
    derived = {d.sym: d.expr for d in model.derived.values()}
    for c, r in zip(coords, residual, strict=True):
        if sp.simplify(sp.expand(r.subs(derived))) != 0:
            raise ValueError(
                f"model {model.name}: not in static equilibrium at rest on "
                f"{c.name}: {r} (check the wheel loads and load paths)"
            )
    for element in model.elements:
        if element.name in force:
            element.preload = force[element.name]
    return list(force.items())


def _stamp_kinetic(asm, curve, kin, body, energy, index):
    """Mass, gyroscopic and spin-stiffness terms from the second-order part of the body's
    kinetic energy, and its terms with the curve inputs (generator.frames): the centrifugal
    force and the precession of a spinning wheelset (-dT/dq), and d/dt dT/dqd of the
    frame's turn. Returns that second-order part."""
    local = kin.body_coordinates(body)
    qs, qds = [c.q for c in local], [c.qd for c in local]
    outside = [s for s in kin.frame_symbols(energy) if s in curve.columns]
    variables = qds + qs + outside
    _, hess = quadratic_part(energy, variables)
    n = len(local)
    quad = 0
    for a in range(2 * n):
        for b in range(len(variables)):
            h = hess[a][b]
            if h == 0:
                continue
            if b >= 2 * n:  # with a curve input: a force on the coordinate, not a matrix
                column = curve.columns[variables[b]]
                if a < n:  # d/dt (h k) = h k'
                    curve.asm.add("F_velocity", "inertia", index[variables[a]], column, -h)
                else:
                    curve.asm.add("F_displacement", "inertia", index[variables[a]], column, h)
                quad += h * variables[a] * variables[b]
                continue
            quad += h * variables[a] * variables[b] / 2
            ia, ib = index[variables[a]], index[variables[b]]
            if a < n and b < n:
                asm.add("M", "inertia", ia, ib, h)
            elif a < n <= b:  # N_ab = d2T / dqd_a dq_b: gyroscopic N - N'
                asm.add("C", "gyroscopic", ia, ib, h)
                asm.add("C", "gyroscopic", ib, ia, -h)
            elif a >= n and b >= n:
                asm.add("K", "spin", ia, ib, -h)
    return sp.expand(quad)


def stamp_energy(asm, groups, kin, index, energy):
    """The Hessian of one element energy (ElementEnergy) at rest, stamped into `asm`:
    potential energies into K (and the displacement-input maps), dissipation functions into
    C (and the rate-input maps). `groups`: the Inputs the energy may depend on (its own
    track inputs, the curve); the nonlinear part stamps its suspension terms with it too."""
    coords = kin.coordinates_in(energy.expr)
    free = energy.expr.free_symbols
    excitations = [(g, s) for g in groups for s in g.columns if s in free]
    rates = energy.kind == EnergyKind.DISSIPATION
    own = [c.qd if rates else c.q for c in coords]
    variables = own + [c.q if rates else c.qd for c in coords] + [s for _, s in excitations]
    hess = hessian(energy.expr, variables)
    matrix, inputs = ("C", "F_velocity") if rates else ("K", "F_displacement")
    n = len(own)
    for a, va in enumerate(own):
        for b, vb in enumerate(own):
            asm.add(matrix, energy.source, index[va], index[vb], hess[a][b])
        for j, (group, x) in enumerate(excitations):
            source = group.source or energy.source
            column = group.columns[x]
            group.asm.add(inputs, source, index[va], column, -hess[a][2 * n + j])


def _stamp_creep(asm, curve, index, local, force):
    """Creep forces Q(q, qd, curve) are linear: K -= dQ/dq, C -= dQ/dqd, and the curve
    input maps take dQ/d(input) (a force on the right-hand side)."""
    for k, ck in enumerate(local):
        for cm in local:
            asm.add("K", "creep", ck.index, cm.index, -sp.diff(force[k], cm.q))
            asm.add("C", "creep", ck.index, cm.index, -sp.diff(force[k], cm.qd))
        for s in force[k].free_symbols:
            if s in curve.columns:
                matrix = "F_displacement" if s.name.startswith("xi_") else "F_velocity"
                curve.asm.add(matrix, "creep", ck.index, curve.columns[s], sp.diff(force[k], s))
