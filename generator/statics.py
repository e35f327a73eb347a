"""Static equilibrium: the force every load-carrying element carries at rest.

Weight passes down the vehicle from each element's `body_a` (the upper body) to its
`body_b`: car body to bolsters, bolsters to frames, frames to wheelsets, wheelsets to the
rails. Body by body from the top, the load a body receives from above plus its own weight
is shared by the elements that carry it onward in proportion to their stiffness: the
static deflection u of the body's vertical coordinates (z, roll, pitch), with the bodies
below held, solves (sum k g g') u = -load, and each element's force is k g.u, g the
gradient of its deflection. For the symmetric layouts of rail vehicles this is the
statically determinate split (a quarter of the car body on each side bearer, ...). The
wheel loads a model declares must then balance what arrives at each wheelset, and every
body must be in equilibrium: derive() checks both.
"""

from __future__ import annotations

import sympy as sp

from .blocks import CoilSpring, SpringDamper
from .jets import jet

VERTICAL = ("z", "roll", "pitch")


def _gradient(expr, variables):
    """Gradient at rest (every coordinate zero) with respect to `variables`."""
    rest = {
        s: 0 for s in expr.free_symbols if s.name.startswith(("q_", "qd_")) and s not in variables
    }
    grad = jet(expr.xreplace(rest), variables).grad
    return sp.Matrix([sp.expand(grad.get(i, 0)) for i in range(len(variables))])


def carriers(model):
    """Elements that can carry static load: stiff spring-dampers and coil springs (those
    that deflect with their upper body's vertical motion do)."""
    return [
        e
        for e in model.elements
        if isinstance(e, SpringDamper | CoilSpring) and e.stiffness is not None
    ]


def _order(model, elements):
    """Bodies from the top of the load path down (each after every body above it)."""
    above = {b.name: {e.body_a.name for e in elements if e.body_b is b} for b in model.bodies}
    done, order = set(), []
    while len(order) < len(model.bodies):
        ready = [b for b in model.bodies if b.name not in done and above[b.name] <= done]
        if not ready:
            raise ValueError(f"model {model.name}: the load path has a loop")
        order += ready
        done |= {b.name for b in ready}
    return order


def solve_preloads(model, kin):
    """{element name: force at rest (tension positive)} for every load-carrying element."""
    elements = carriers(model)
    force = {}
    for body in _order(model, elements):
        coords = [c.q for c in kin.body_coordinates(body) if c.dof in VERTICAL]
        if not coords or kin.value(body, "z") == 0:
            continue
        load = _gradient(body.mass * model.gravity * kin.centre(body)[2], coords)
        for e in elements:
            if e.body_b is body and e.name in force:
                load += force[e.name] * _gradient(e.first_order_deflection(kin), coords)
        below = [
            (e, _gradient(e.first_order_deflection(kin), coords))
            for e in elements
            if e.body_a is body
        ]
        below = [(e, g) for e, g in below if g[0] != 0]  # vertical: it carries weight
        if not below:
            continue  # carried by the wheel-rail contacts (checked in derive)
        stiffness = sum((e.stiffness * g * g.T for e, g in below), sp.zeros(len(coords)))
        keep = [
            i for i in range(len(coords)) if any(stiffness[i, j] != 0 for j in range(len(coords)))
        ]
        u = sp.zeros(len(coords), 1)
        solved = stiffness.extract(keep, keep).LUsolve(-load.extract(keep, [0]))
        for k, i in enumerate(keep):
            u[i] = solved[k]
        for e, g in below:
            force[e.name] = sp.factor(sp.cancel(e.stiffness * (g.T * u)[0]))
    return force


def residuals(model, kin, force):
    """Generalised force at rest on every coordinate (zero in static equilibrium): weight,
    element forces and the wheel loads on the rails."""
    coords = [c.q for by in model.bodies for c in kin.body_coordinates(by)]
    total = sum((b.mass * model.gravity * kin.centre(b)[2] for b in model.bodies), sp.Integer(0))
    elements = {e.name: e for e in model.elements}
    total += sum(
        (f * elements[n].first_order_deflection(kin) for n, f in force.items()), sp.Integer(0)
    )
    total -= sum(
        (c.wheel_load * c.height(kin) for c in model.contacts if c.wheel_load is not None),
        sp.Integer(0),
    )
    return list(_gradient(total, coords))
