"""Nonlinear energies of a model with exact trigonometry, for checking the linearisation.

The tests evaluate Lagrange's equations from these energies numerically and linearise
them by finite differences (as GENSYS does, perturbing every DoF), then compare with the
generated matrices. The energies are the elements' own (`element.energies`), evaluated on
exact kinematics with the track inputs at rest; creep forces are checked separately
against closed forms.
"""

from __future__ import annotations

from .blocks import EnergyKind
from .derive import assign_preloads
from .kinematics import EXACT, JET, BodyKinematics, make_coordinates


def element_energies(model):
    """(coordinates, [(EnergyKind, expr)]): every body's and element's exact energy,
    kinetic, potential or dissipation (the elements carrying their static forces, as
    derive() gives them)."""
    coords = make_coordinates(model)
    assign_preloads(model, BodyKinematics(coords, JET), coords)
    kin = BodyKinematics(coords, EXACT)
    out = [(EnergyKind.KINETIC, kin.kinetic_energy(b)) for b in model.bodies]
    for element in model.elements + model.contacts:
        at_rest = {}
        for excitation in getattr(element, "inputs", list)():
            at_rest[excitation.displacement] = at_rest[excitation.rate] = 0
        for energy in element.energies(kin):
            out.append((energy.kind, energy.expr.xreplace(at_rest)))
    return coords, out
