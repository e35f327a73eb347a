"""What the nonlinear vehicle needs from the generator, from the same model and kinematics
as the linear matrices (railsym.nonlinear evaluates the wheel-rail forces itself):

- suspension terms: the linear M, C(V), K(V) without the wheel-rail contacts' linearised
  terms. Left out are the sources 'creep' (the linear creep forces) and 'gravitational'
  (the static wheel load on the second-order rail-head height), and subtracted, exactly
  and symbolically, are the stamps of each contact's vertical track spring and damper
  (they act on the rail-head height h, which the nonlinear contact evaluates from the
  profiles). What stays: inertia, gyroscopic and spin terms, the suspension with its
  preload geometry, and the contacts' lateral track springs and dampers (they act on the
  lateral displacement of the wheel's contact point, as in the linear model, against the
  lateral track inputs).
- per contact, the axle pose zeta = (X, Y, Z, roll, yaw): the displacement of the axle
  centre from its nominal position and the axle's roll and yaw, as exact (trigonometric)
  functions of the coordinates; its Jacobian d zeta / dq and second derivatives. The
  contact forces are applied as generalised forces Q_zeta conjugate to zeta, and
  Q = J' Q_zeta by virtual work (the axle is rigid, R = Rz(yaw) Rx(roll): a wheel's axle
  has no pitch freedom, WheelRailContact checks it).
- per contact, its constants as expressions of the parameters: side, axle x, nominal
  rolling radius, contact half-distance, conicity, static wheel load, vertical track
  stiffness and damping, Kalker's coefficients; and whether the linear model counts the
  static load's work (gravitational stiffness) and spin creep.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from .derive import TERM_ORDER, Assembler, Derivation, Inputs, stamp_energy
from .kinematics import EXACT, JET, BodyKinematics, make_coordinates

#: The contact's linear terms that the nonlinear contact replaces.
CONTACT_SOURCES = ("creep", "gravitational")
POSE = ("X", "Y", "Z", "roll", "yaw")
CONSTANTS = (
    "axle_x",
    "rolling_radius",
    "contact_half_distance",
    "conicity",
    "wheel_load",
    "vertical_track_stiffness",
    "vertical_track_damping",
    "creep_longitudinal",
    "creep_lateral",
    "creep_lateral_spin",
    "creep_spin",
)


@dataclass
class ContactKinematics:
    """Per contact: pose expressions, sparse first and second derivatives in q."""

    pose: list  # (contact, pose index, expr)
    jacobian: list  # (contact, pose index, coordinate, expr)
    hessian: list  # (contact, pose index, coordinate i, coordinate j, expr), i <= j


def suspension_terms(derivation: Derivation):
    """The derivation's terms without the contacts' linearised terms (module docstring)."""
    model = derivation.model
    coords = make_coordinates(model)
    kin = BodyKinematics(coords, JET)
    index = {c.q: c.index for c in coords} | {c.qd: c.index for c in coords}
    asm, ignored = Assembler(len(coords)), Assembler(len(coords))
    for term in derivation.terms:
        if term.source in CONTACT_SOURCES:
            continue
        weight = sp.Symbol("V", positive=True) ** term.power
        for (i, j), expr in term.entries.items():
            asm.add(term.matrix, term.source, i, j, expr * weight)
    track = Assembler(len(coords))
    for contact in model.contacts:
        columns = {}
        for k, excitation in enumerate(contact.inputs()):
            columns[excitation.displacement] = columns[excitation.rate] = k
        for energy in contact.energies(kin):
            if energy.element.endswith(".track_vertical"):
                stamp_energy(track, [Inputs(ignored, columns, "track")], kin, index, energy)
    for (matrix, source), entries in track.blocks.items():
        for (i, j), expr in entries.items():
            asm.add(matrix, source, i, j, -expr)
    return asm.terms([(m, s) for m, s in TERM_ORDER if s not in CONTACT_SOURCES])


def contact_kinematics(model) -> ContactKinematics:
    """The axle pose of every contact, exact, with its derivatives (module docstring)."""
    coords = make_coordinates(model)
    kin = BodyKinematics(coords, EXACT)
    out = ContactKinematics([], [], [])
    for k, contact in enumerate(model.contacts):
        body = contact.body
        nominal = (contact.axle_x, 0, contact.rolling_radius)
        centre = kin.point(body, nominal) - sp.Matrix([sp.sympify(v) for v in nominal])
        roll, _, yaw = kin.angles(body)
        local = kin.body_coordinates(body)
        for a, expr in enumerate((centre[0], centre[1], centre[2], roll, yaw)):
            expr = sp.simplify(expr)
            out.pose.append((k, a, expr))
            for i, ci in enumerate(local):
                d = sp.simplify(sp.diff(expr, ci.q))
                if d != 0:
                    out.jacobian.append((k, a, ci.index, d))
                for cj in local[i:]:
                    dd = sp.simplify(sp.diff(d, cj.q))
                    if dd != 0:
                        out.hessian.append((k, a, ci.index, cj.index, dd))
    return out


def contact_constants(model):
    """[(contact, constant index, expr)] of CONSTANTS, and the per-contact flags."""
    values, flags = [], []
    for k, c in enumerate(model.contacts):
        stiffness, damping = c.track.direction("vertical") if c.track else (None, None)
        exprs = (
            c.axle_x,
            c.rolling_radius,
            c.contact_half_distance,
            c.conicity,
            c.wheel_load,
            stiffness,
            damping,
            c.creep.longitudinal,
            c.creep.lateral,
            c.creep.lateral_spin,
            c.creep.spin,
        )
        values += [(k, a, sp.sympify(0 if e is None else e)) for a, e in enumerate(exprs)]
        flags.append(
            dict(
                side=c.side,
                gravitational=bool(c.gravitational_stiffness),
                spin_creep=bool(c.spin_creep),
                vertical_track=stiffness is not None,
                body=c.body.name,
            )
        )
    return values, flags
