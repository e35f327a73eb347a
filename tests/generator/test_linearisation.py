"""The symbolic linearisation equals a finite-difference linearisation of the nonlinear
Lagrange equations built from exact-trigonometry energies (creep excluded: it is checked
against closed forms). The second derivatives are taken numerically from the energies
themselves, so the check shares no symbolic differentiation with the generator.

Coil springs are the exception that keeps the coach's check affordable: their exact energy
(a square root of the end points' distance, and its time derivative) is four fifths of the
icf37 run. Of each coil-spring position (the element's name without its wheelset: left or
right, fore or aft) one, on a wheelset drawn at random (seeded), is exact; the others give
their second-order energies (the generator's own kinematics), so the matrices stay whole
and their stamping is still checked. Every body and every other element is exact."""

from collections import defaultdict

import numpy as np
import pytest
import sympy as sp
from conftest import load, random_parameters


def second_order_coil_springs(model, seed):
    """All but one coil spring of each position (chosen with `seed`) give their energies
    from second-order kinematics; their names."""
    from generator.blocks import CoilSpring
    from generator.kinematics import JET, BodyKinematics, make_coordinates

    by_position = defaultdict(list)
    for element in model.elements:
        if isinstance(element, CoilSpring):
            by_position[element.name.rsplit(".", 1)[-1]].append(element)
    rng = np.random.default_rng(seed)
    jet = BodyKinematics(make_coordinates(model), JET)
    approximated = []
    for springs in by_position.values():
        exact = rng.integers(len(springs))
        for k, spring in enumerate(springs):
            if k != exact:
                spring.energies = lambda kin, spring=spring: type(spring).energies(spring, jet)
                approximated.append(spring.name)
    return approximated


def numeric_matrices(name, p, h=2e-3):
    """M, C, K of the linearised Lagrange equations, from second derivatives of the exact
    energies taken by central differences at rest (no symbolic differentiation).

    With E = d/dt dT/dqd - dT/dq + dV/dq + dD/dqd and A = d2T/dqd dq:
    M = d2T/dqd2, C = A - A^T + d2V/dq dqd + d2D/dqd2, K = -d2T/dq2 + d2V/dq2 + d2D/dqd dq."""
    from generator import models
    from generator.blocks import SPEED, EnergyKind
    from generator.nonlinear import element_energies

    model = models.build(name)
    second_order_coil_springs(model, seed=3)
    coords, energies = element_energies(model)
    n = len(coords)
    q = [c.q for c in coords]
    qd = [c.qd for c in coords]
    values = {par.sym: v for par, v in zip(model.parameters.values(), p, strict=True)}
    derived = {d.sym: d.expr.xreplace(values) for d in model.derived.values()}
    speed = 25.0
    M, C, K = (np.zeros((n, n)) for _ in range(3))
    for kind, expr in energies:
        expr = expr.xreplace(derived).xreplace(values).xreplace({SPEED: speed})
        free = expr.free_symbols
        idx = [i for i in range(n) if q[i] in free or qd[i] in free]
        if not idx:
            continue
        H = _hessian(
            sp.lambdify([[q[i] for i in idx] + [qd[i] for i in idx]], expr), 2 * len(idx), h
        )
        m = len(idx)
        qq, qqd, qdq, qdqd = H[:m, :m], H[:m, m:], H[m:, :m], H[m:, m:]
        at = np.ix_(idx, idx)
        if kind == EnergyKind.KINETIC:
            M[at] += qdqd
            C[at] += qdq - qdq.T
            K[at] -= qq
        elif kind == EnergyKind.POTENTIAL:
            C[at] += qqd
            K[at] += qq
        else:
            C[at] += qdqd
            K[at] += qdq
    return M, C, K, speed


def _hessian(f, n, h):
    """Central-difference Hessian of the scalar f(x) at x = 0, every point in one call,
    Richardson-extrapolated from steps h and h/2. The step is not small: the energies carry
    large constants (the kinetic energy of running at speed), whose rounding a small step
    would divide by h^2; the extrapolation takes out the h^2 truncation instead."""
    return (4 * _central_hessian(f, n, h / 2) - _central_hessian(f, n, h)) / 3


def _central_hessian(f, n, h):
    steps = np.array([(1, 1), (1, -1), (-1, 1), (-1, -1)])
    points = np.zeros((4, n, n, n))  # (sign pair, a, b, component)
    a, b = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    for s, (sa, sb) in enumerate(steps):
        points[s, a, b, a] += sa * h
        points[s, a, b, b] += sb * h
    values = np.broadcast_to(f(np.moveaxis(points, -1, 0)), (4, n, n))
    return (values[0] - values[1] - values[2] + values[3]) / (4 * h * h)


@pytest.mark.parametrize(
    "name",
    [pytest.param("icf37", marks=pytest.mark.slow), "wheelset_knife_edge", "wheelset_restrained"],
)
def test_symbolic_equals_finite_difference(name):
    model = load(name)
    p = random_parameters(model, 7)
    got_M, got_C, got_K, speed = numeric_matrices(name, p)
    terms = model.matrices_by_source(p)
    M = terms[("M", 0, "inertia")]
    C = sum(v * speed**pw for (m, pw, s), v in terms.items() if m == "C" and s != "creep")
    K = sum(v * speed**pw for (m, pw, s), v in terms.items() if m == "K" and s != "creep")
    for got, want in ((got_M, M), (got_C, C), (got_K, K)):
        scale = np.abs(want).max()
        assert np.abs(got - want).max() <= 2e-7 * scale  # reached: 3e-8 or better
