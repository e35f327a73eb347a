"""Forward-mode differentiation of an assignment list, symbolically: each intermediate of a
formula gets a symbol, and its derivatives with respect to the inputs get symbols of their
own, from the chain rule over the intermediates it reads (its partial derivatives are small
expressions). The emitted code is then the assignments and their derivatives, each short,
instead of one expression differentiated whole, which SymPy expands past use (the contact
forces of a saturating law: minutes against a second).

Inputs are seeded with their derivatives: a unit one for a differentiated input, or
others for symbols that depend on the inputs (a channel of the contact geometry depends
on the lateral shift through its first derivative, which depends on it through the second).
"""

from __future__ import annotations

import sympy as sp


def symbol_name(symbol) -> str:
    """str(symbol), read off a plain Symbol's name: str() runs SymPy's printer, and the
    tapes sort and look up thousands of symbols by name."""
    return symbol.name if type(symbol) is sp.Symbol else str(symbol)


class Tape:
    """Assignments (symbol, expression) in order, with each one's nonzero derivatives by
    the inputs, themselves assignments."""

    def __init__(self, inputs, seeds=None):
        self.inputs = list(inputs)
        self.steps = []  # (symbol, expression), values and derivatives in order
        self.gradient = {x: {j: sp.Integer(1)} for j, x in enumerate(self.inputs)}
        for symbol, derivatives in (seeds or {}).items():
            index = {self.inputs.index(x): d for x, d in derivatives.items()}
            self.gradient[symbol] = {j: d for j, d in index.items() if d != 0}

    def let(self, name, expr):
        """A symbol for `expr` (its derivatives recorded as symbols `d_<name>_<j>`)."""
        expr = sp.sympify(expr)
        symbol = sp.Symbol(name, real=True)
        self.steps.append((symbol, expr))
        total = {}
        for a in sorted(expr.free_symbols, key=symbol_name):
            ga = self.gradient.get(a)
            if not ga:
                continue
            partial = sp.diff(expr, a)
            if partial == 0:
                continue
            for j, d in ga.items():
                total[j] = total.get(j, 0) + partial * d
        self.gradient[symbol] = {}
        for j, d in sorted(total.items()):
            if d == 0:
                continue
            derivative = sp.Symbol(f"d_{name}_{j}", real=True)
            self.steps.append((derivative, d))
            self.gradient[symbol][j] = derivative
        return symbol

    def derivative(self, symbol, variable):
        """d symbol / d input `variable` (a symbol or 0). The derivative symbols have no
        derivatives of their own: differentiate an expression, not this, where a second
        derivative is wanted."""
        return self.gradient.get(symbol, {}).get(self.inputs.index(variable), sp.Integer(0))

    def needed(self, results):
        """The steps that `results` (expressions) read, in order: the rest is dead."""
        wanted = set().union(*(sp.sympify(r).free_symbols for r in results)) if results else set()
        keep = []
        for symbol, expr in reversed(self.steps):
            if symbol in wanted:
                keep.append((symbol, expr))
                wanted |= expr.free_symbols
        return keep[::-1]
