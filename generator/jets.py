"""Second-order jets: the value, gradient and Hessian at rest of a smooth expression in
a few variables, computed by evaluating its expression tree in truncated arithmetic.

An element energy such as k (d - xi)^2 / 2, with d itself a second-order polynomial of the
body kinematics, would expand to thousands of terms of which only the quadratic ones
matter; here every product is truncated as it is formed, so the cost grows with the size
of the tree, not of its expansion.
"""

from __future__ import annotations

import sympy as sp

ZERO = sp.Integer(0)


class Jet:
    """c + g.v + 1/2 v'Hv: `grad` {i: expr}, `hess` {(i, j): expr} with i <= j."""

    __slots__ = ("value", "grad", "hess")

    def __init__(self, value=ZERO, grad=None, hess=None):
        self.value, self.grad, self.hess = value, grad or {}, hess or {}

    def __add__(self, other):
        grad, hess = dict(self.grad), dict(self.hess)
        for i, g in other.grad.items():
            grad[i] = grad.get(i, ZERO) + g
        for ij, h in other.hess.items():
            hess[ij] = hess.get(ij, ZERO) + h
        return Jet(self.value + other.value, grad, hess)

    def __mul__(self, other):
        a, b = self, other
        grad = {}
        for i, g in a.grad.items():
            grad[i] = grad.get(i, ZERO) + g * b.value
        for i, g in b.grad.items():
            grad[i] = grad.get(i, ZERO) + g * a.value
        hess = {}
        for ij, h in a.hess.items():
            hess[ij] = hess.get(ij, ZERO) + h * b.value
        for ij, h in b.hess.items():
            hess[ij] = hess.get(ij, ZERO) + h * a.value
        for i, gi in a.grad.items():
            for j, gj in b.grad.items():
                key = (i, j) if i <= j else (j, i)
                factor = 2 if i == j else 1  # v'Hv/2 holds H_ii/2 and H_ij (i < j) once
                hess[key] = hess.get(key, ZERO) + factor * gi * gj
        return Jet(a.value * b.value, grad, hess)


def jet(expr, variables) -> Jet:
    """The second-order jet at 0 of `expr`, a smooth function of `variables` (a list)."""
    position = {v: k for k, v in enumerate(variables)}
    memo = {}
    depends = _depends(position)

    def walk(e):
        if e in memo:
            return memo[e]
        if e in position:
            out = Jet(ZERO, {position[e]: sp.Integer(1)})
        elif not depends(e):
            out = Jet(e)
        elif e.is_Add:
            out = Jet()
            for arg in e.args:
                out = out + walk(arg)
        elif e.is_Mul:
            out = _monomial(e, position, depends) or _product(e.args, walk)
        elif e.is_Pow and e.exp.is_Integer and e.exp >= 0:
            base, out = walk(e.base), Jet(sp.Integer(1))
            for _ in range(int(e.exp)):
                out = out * base
        elif (e.is_Pow and not depends(e.exp)) or (isinstance(e, sp.Function) and len(e.args) == 1):
            out = _compose(e, e.base if e.is_Pow else e.args[0], walk)
        else:
            raise ValueError(f"not a smooth function of the coordinates: {e}")
        memo[e] = out
        return out

    return walk(sp.sympify(expr))


def _depends(position):
    """Whether an expression has a variable of `position` among its free symbols, answered
    once per subexpression (SymPy recomputes free_symbols of a whole tree on every call)."""
    found = {}

    def depends(e):
        answer = found.get(e)
        if answer is None:
            if e.is_Atom or not (e.is_Add or e.is_Mul or e.is_Pow or isinstance(e, sp.Function)):
                answer = bool(e.free_symbols & position.keys())
            else:
                answer = any(depends(arg) for arg in e.args)
            found[e] = answer
        return answer

    return depends


def _product(factors, walk):
    out = Jet(sp.Integer(1))
    for factor in factors:
        out = out * walk(factor)
    return out


def _monomial(e, position, depends):
    """The jet of a product of a coefficient and powers of the variables (a term of the
    polynomials the kinematics build), read off its degree instead of multiplied out; None
    for any other product."""
    coefficient, found = [], []
    for arg in e.args:
        base, exp = arg.as_base_exp() if arg.is_Pow else (arg, sp.Integer(1))
        if base in position and exp.is_Integer and exp > 0:
            found += [position[base]] * int(exp)
        elif depends(arg):
            return None
        else:
            coefficient.append(arg)
    c = sp.Mul(*coefficient)
    if not found:
        return None
    if len(found) == 1:
        return Jet(ZERO, {found[0]: c})
    if len(found) == 2:
        i, j = sorted(found)
        return Jet(ZERO, {}, {(i, j): 2 * c if i == j else c})
    return Jet()  # third order and above: nothing at second order


def hessian(expr, variables):
    """Dense Hessian at 0 (list of lists) of a polynomial in `variables`."""
    found = jet(expr, variables)
    n = len(variables)
    hess = [[ZERO] * n for _ in range(n)]
    for (i, j), h in found.hess.items():
        h = sp.expand(h)
        hess[i][j] = h
        hess[j][i] = h
    return hess


def _compose(e, inner, walk):
    """Jet of f(u) from the jet of u (chain rule)."""
    t = sp.Dummy("t")
    f = e.xreplace({inner: t})
    u = walk(inner)
    at = {t: u.value}
    d1, d2 = (sp.diff(f, t, k).xreplace(at) for k in (1, 2))
    return chain(u, f.xreplace(at), d1, d2)


def chain(u, value, d1, d2):
    """Jet of f(u) from the jet of u and f(u0), f'(u0), f''(u0): f(u0), f'(u0) g,
    f'(u0) H + f''(u0) g g'."""
    outer = Jet(ZERO, dict(u.grad))
    square = outer * outer  # g g' in the jet's Hessian storage
    hess = {ij: d1 * h for ij, h in u.hess.items()}
    for ij, h in square.hess.items():
        hess[ij] = hess.get(ij, ZERO) + d2 * h / 2
    return Jet(value, {i: d1 * g for i, g in u.grad.items()}, hess)
