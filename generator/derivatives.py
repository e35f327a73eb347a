"""Exact structure and exact derivatives of the coefficient terms, found by the generator.

- Blocks: coordinates that no coefficient term couples form separate blocks (the connected
  components of the union of all terms' sparsity patterns). A vehicle symmetric left to
  right on straight track splits into a lateral block (y, roll, yaw) and a vertical one (z,
  pitch), and the vertical one does not depend on speed. Nothing here knows a model: an
  asymmetric vehicle is one block.
- Derivatives: d(entry)/d(parameter) of every nonzero entry of every term, through the
  derived quantities by the chain rule; emitted like the entries, so that eigenvalue
  derivatives (and with them the sensitivity of the critical speed) are exact.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import sympy as sp


def blocks(derivation):
    """[(coordinate indices, depends on speed)] of the decoupled blocks, in order."""
    n = len(derivation.coordinates)
    parent = list(range(n))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    speed = set()
    for term in derivation.terms:
        for i, j in term.entries:
            parent[find(i)] = find(j)
            if term.power != 0:
                speed.add((i, j))
    groups = {}
    for i in range(n):
        groups.setdefault(find(i), []).append(i)
    out = []
    for members in sorted(groups.values()):
        inside = set(members)
        out.append((tuple(members), any(i in inside for i, _ in speed)))
    return out


@dataclass
class DerivativeBlock:
    """d(entries)/d(one parameter): [(flat entry index, expr)]."""

    parameter: str
    index: int  # position of the parameter in the parameter vector
    entries: list


def entry_derivatives(derivation, flat_entries):
    """One DerivativeBlock per parameter that some entry depends on. `flat_entries` are
    the (term index, (i, j), expr) of every entry in emission order."""
    model = derivation.model
    params = list(model.parameters.values())
    totals = _derived_totals(model, params)
    free = [expr.free_symbols for _, _, expr in flat_entries]
    out = []
    for k, p in enumerate(params):
        through = {d for d, by_parameter in totals.items() if by_parameter[p.sym] != 0}
        entries = []
        for position, (_, _, expr) in enumerate(flat_entries):
            if p.sym not in free[position] and not through & free[position]:
                continue  # depends on p neither directly nor through a derived quantity
            d = _total_derivative(expr, p.sym, totals, free[position])
            if d != 0:
                entries.append((position, d))
        if entries:
            out.append(DerivativeBlock(p.name, k, entries))
    return out


def _derived_totals(model, params):
    """{derived symbol: {parameter symbol: d(derived)/d(parameter)}} in declaration order."""
    totals = {}
    for d in model.derived.values():
        totals[d.sym] = {p.sym: _total_derivative(d.expr, p.sym, totals) for p in params}
    return totals


def _total_derivative(expr, symbol, totals, free=None):
    free = expr.free_symbols if free is None else free
    out = _diff(expr, symbol)
    for derived, by_parameter in totals.items():
        if derived in free and by_parameter[symbol] != 0:
            out += _diff(expr, derived) * by_parameter[symbol]
    return out if out != 0 else sp.Integer(0)


@cache
def _diff(expr, symbol):
    """d expr / d symbol, remembered: an entry is differentiated by a derived quantity once
    for every parameter that quantity depends on, and the same entries come again in the
    NumPy module's curve derivatives and the nonlinear module's stiffness derivatives."""
    return sp.diff(expr, symbol)
