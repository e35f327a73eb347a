"""LaTeX for people (DESIGN-NOTES, "LaTeX for people"): the energies per element, the
creep forces, each equation of motion and every coefficient-matrix entry, in named
parameters, broken into lines that fit the page.

pdflatex cannot break a display, so the lines are broken here: a sum is a list of terms,
each term's printed width is estimated (`width`, calibrated against pdflatex's own
measurements of the generated terms, 10 pt Computer Modern), and terms are packed into
lines of at most MAX_TERMS terms and `budget` points; a bracketed sum that fits a line is
kept on one. A coefficient too wide for a line is expanded into its monomials, its common
factor taken out. Text from the model (titles, descriptions, names, units) is escaped
(`escape`, `name`), so that a source such as "Garg & Dukkipati" prints as written.

Every printed sum is built from Pieces and Groups that keep their SymPy value, so that a
test can check that what is printed adds up to the energies and matrices derived.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import sympy as sp

from railsym.contract import DOF_LABELS

from .blocks import PRELOAD_GEOMETRY, SPEED, EnergyKind
from .kinematics import latex_names

# The page of templates/equations.tex.j2: A4 landscape, 18 mm margins, 10 pt type.
TEXT_WIDTH = (297 - 2 * 18) / 25.4 * 72.27  # pt
TT_CHAR = 5.25  # pt, the advance of every character of cmtt10
TABCOLSEP = 6.0  # pt, LaTeX's default, either side of a table column
MAX_TERMS = 6  # terms per printed line: more is hard to read even where it would fit
CONTINUATION_WIDTH = 20.0  # pt: the template indents a continued line by \qquad

_TEXT_SPECIALS = {
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
    "\\": r"\textbackslash{}",
}
_SPECIAL = re.compile("|".join(re.escape(c) for c in _TEXT_SPECIALS))


def escape(text: str) -> str:
    """Text as LaTeX prints it literally: the ten special characters escaped."""
    return _SPECIAL.sub(lambda m: _TEXT_SPECIALS[m.group()], str(text))


def name(identifier: str) -> str:
    r"""An identifier in typewriter type, searchable in the PDF: cmtt has a real
    underscore at position 95, where \_ would draw a rule that a search cannot find."""
    return r"\name{" + escape(identifier).replace(r"\_", r"\us ") + "}"


_UNIT_FACTOR = re.compile(r"([A-Za-z]+)(?:\^(-?\d+))?$")


def unit(text: str) -> str:
    """A unit such as 'N*m^2' or 'N*s/m' as upright text with superscript powers; one that
    is not a product of powers of unit symbols is printed as it is written."""
    out = []
    for part in re.split(r"([*/])", text):
        if part in ("*", "/"):
            out.append(r"\," if part == "*" else "/")
            continue
        match = _UNIT_FACTOR.match(part)
        if not match:
            return escape(text)
        symbol, power = match.groups()
        out.append(symbol + (f"$^{{{power}}}$" if power else ""))
    return "".join(out)


# -- width of a printed formula ---------------------------------------------------------
# Advance widths in pt of 10 pt Computer Modern: letters and Greek from cmmi10.tfm, digits
# and signs from cmr10.tfm (tftopl of TeX Live's fonts; D. E. Knuth, Computer Modern
# Typefaces, 1986). Spacing from the TeXbook, appendix G: a binary operator has a medium
# space, 4/18 em, either side, a relation a thick one, 5/18 em. SIZES scales display, text,
# script and script-script style (the 7 pt and 5 pt fonts are drawn wider than 10 pt
# scaled down: the ratios fit pdflatex's widths of the generated terms).
_LETTERS = dict(
    zip(
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz",
        (7.50, 7.59, 7.15, 8.28, 7.38, 6.43, 7.86, 8.31, 4.40, 5.55, 8.49, 6.81, 9.70)
        + (8.03, 7.63, 6.42, 7.91, 7.59, 6.13, 5.84, 6.83, 5.83, 9.44, 8.28, 5.81, 6.83)
        + (5.29, 4.29, 4.33, 5.20, 4.65, 4.89, 4.77, 5.76, 3.45, 4.12, 5.21, 2.98, 8.78)
        + (6.00, 4.85, 5.03, 4.46, 4.51, 4.69, 3.61, 5.72, 4.85, 7.16, 5.72, 4.90, 4.65),
        strict=True,
    )
)
_GREEK = {
    r"\alpha": 6.40, r"\beta": 5.66, r"\gamma": 5.18, r"\delta": 4.44, r"\epsilon": 4.06,
    r"\zeta": 4.38, r"\eta": 4.97, r"\theta": 4.69, r"\iota": 3.54, r"\kappa": 5.76,
    r"\lambda": 5.83, r"\mu": 6.03, r"\nu": 4.94, r"\xi": 4.38, r"\pi": 5.70, r"\rho": 5.17,
    r"\sigma": 5.71, r"\tau": 4.37, r"\upsilon": 5.40, r"\phi": 5.96, r"\chi": 6.26,
    r"\psi": 6.51, r"\omega": 6.22, r"\varepsilon": 4.66, r"\vartheta": 5.91,
    r"\varphi": 6.54,
}  # fmt: skip
_OTHER_COMMAND = 7.5  # pt: an upper-case Greek letter or another symbol
SIZES = (1.0, 1.0, 0.8, 0.62)
SCRIPT_SPACE = 0.5  # pt, plain TeX's \scriptspace after every sub- or superscript
NULL_DELIMITER_SPACE = 1.2  # pt, plain TeX's \nulldelimiterspace either side of a fraction
_GLYPH = {"+": 7.78, "-": 7.78, "=": 7.78, "(": 3.89, ")": 3.89, ",": 2.78, ".": 2.78}
_GLYPH |= {"/": 5.0, "[": 2.78, "]": 2.78}
_SPACE_AROUND = {"+": 2 * 2.22, "-": 2 * 2.22, "=": 2 * 2.78}
_DIGIT = 5.0
_WRAPPERS = {r"\dot", r"\ddot", r"\mathrm", r"\mathit", r"\mathcal", r"\text", r"\hat"}
_FIXED = {r"\,": 1.67, r"\;": 2.78, r"\quad": 10.0, r"\qquad": 20.0, r"\cdot": 7.2}
_FIXED |= {r"\_": 5.0}
_DELIMITER = {r"\left": 5.0, r"\right": 5.0, r"\bigl": 5.0, r"\bigr": 5.0}
_DELIMITER |= {r"\Bigl": 6.0, r"\Bigr": 6.0, r"\biggl": 6.5, r"\biggr": 6.5}


def width(tex: str) -> float:
    """Estimated width in pt of a formula as SymPy prints it, in display style."""
    value, _ = _width(tex, 0, 0)
    return value


def _group(tex, i):
    """(contents of the brace group at tex[i], index after it); a single token if none."""
    if tex[i] != "{":
        if tex[i] == "\\":
            j = i + 1
            while j < len(tex) and tex[j].isalpha():
                j += 1
            return tex[i : max(j, i + 2)], max(j, i + 2)
        return tex[i], i + 1
    depth = 0
    for j in range(i, len(tex)):
        depth += {"{": 1, "}": -1}.get(tex[j], 0)
        if depth == 0:
            return tex[i + 1 : j], j + 1
    raise ValueError(f"unbalanced braces in {tex!r}")


def _width(tex, style, start):
    """(width of tex[start:] up to an unmatched '}', end index): a small reader of the
    LaTeX that SymPy writes for products, powers, fractions and symbols; `style` 0 to 3
    is display, text, script and script-script style."""
    size = SIZES[style]
    total, i, last_was_operand = 0.0, start, False
    while i < len(tex):
        c = tex[i]
        if c == "}":
            return total, i + 1
        if c in "^_":
            scripts = []
            while i < len(tex) and tex[i] in "^_":
                body, i = _group(tex, i + 1)
                scripts.append(_width(body, 2 if style < 2 else 3, 0)[0])
            total += max(scripts) + SCRIPT_SPACE
            continue
        if c in "{\\":
            inner, i = _width(tex, style, i + 1) if c == "{" else _command(tex, i, style)
            total += inner
            last_was_operand = True
            continue
        i += 1
        if c == " ":
            continue
        if c in _GLYPH:
            binary = c in _SPACE_AROUND and (last_was_operand or c == "=") and style < 2
            total += (_GLYPH[c] + (_SPACE_AROUND[c] if binary else 0.0)) * size
            last_was_operand = c in ")"
            continue
        total += (_DIGIT if c.isdigit() else _LETTERS.get(c, _OTHER_COMMAND)) * size
        last_was_operand = True
    return total, i


def _command(tex, i, style):
    """(width, end index) of the control sequence at tex[i] and its arguments."""
    size = SIZES[style]
    command, i = _group(tex, i)
    if command == r"\frac":  # numerator and denominator one style smaller
        numerator, i = _group(tex, i)
        denominator, i = _group(tex, i)
        inner = min(style + 1, 3)
        parts = max(_width(numerator, inner, 0)[0], _width(denominator, inner, 0)[0])
        return parts + 2 * NULL_DELIMITER_SPACE * size, i
    if command in _WRAPPERS:
        body, i = _group(tex, i)
        return _width(body, style, 0)[0], i
    if command in _DELIMITER:
        return _DELIMITER[command] * size, i + 1  # and the delimiter character
    if command in _FIXED:
        return _FIXED[command] * size, i
    return _GREEK.get(command, _OTHER_COMMAND) * size, i


# -- terms, bracketed sums and lines ----------------------------------------------------
ONE = sp.Integer(1)


@dataclass(frozen=True)
class Piece:
    """One printed term: sign * coefficient * variable (a monomial of the coordinates,
    rates and track inputs, or 1)."""

    sign: int
    coefficient: sp.Expr
    variable: sp.Expr = ONE

    @property
    def value(self):
        return self.sign * self.coefficient * self.variable


@dataclass(frozen=True)
class Group:
    """sign * factor * (sum of items)**power * variable: a bracketed sum that may break
    across lines."""

    sign: int
    factor: sp.Expr
    items: tuple
    power: int = 1
    variable: sp.Expr = ONE

    @property
    def value(self):
        inner = sp.Add(*(item.value for item in self.items))
        return self.sign * self.factor * inner**self.power * self.variable


@dataclass(frozen=True)
class Equals:
    """The first item of a right-hand side, printed after "= "."""

    item: object


EQUALS_ZERO = Equals(None)  # "= 0", the right-hand side of an equation without inputs


def signed(expr):
    """(-1 or 1, the expression without a leading minus sign)."""
    expr = sp.sympify(expr)
    return (-1, -expr) if expr.could_extract_minus_sign() else (1, expr)


@dataclass(frozen=True)
class Token:
    """A piece of a printed line: `tex` begins with its sign unless it opens the sum; a
    line may break before it only where `breakable`; `span` and `terms` are the width and
    the number of terms of the whole bracketed sum that it opens (its own otherwise)."""

    tex: str
    width: float
    breakable: bool = True
    span: float = 0.0
    terms: int = 1


def token(tex, *, breakable=True) -> Token:
    """A token, its width measured as it sits in a line: a leading sign is a binary
    operator after the term before it (and after a continued line's empty group)."""
    size = width("{} " + tex if tex[:1] in "+-" else tex)
    return Token(tex, size, breakable, size)


T0 = sp.Symbol("T_0")  # an element's force at rest, in the energies' printed form


class Printer:
    """The model's symbols in LaTeX, and the readable forms of its sums: energies, creep
    forces and matrix entries as Pieces and Groups, printed as Tokens."""

    def __init__(self, derivation):
        model = derivation.model
        coords = derivation.coordinates
        names = latex_names(model, coords)
        for p in list(model.parameters.values()) + list(model.derived.values()):
            names[p.sym] = p.symbol or r"\mathrm{{{}}}".format(p.name.replace("_", r"\_"))
        names[SPEED] = "V"
        names[T0] = "T_0"
        self.accelerations = [sp.Symbol(f"qdd_{c.q.name}") for c in coords]
        for c, s in zip(coords, self.accelerations, strict=True):
            names[s] = names[c.qd].replace(r"\dot{", r"\ddot{", 1)
        self.inputs = derivation_input_symbols(derivation)
        for k, (displacement, rate) in enumerate(self.inputs, start=1):
            names[displacement] = rf"\xi_{{{k}}}"
            names[rate] = rf"\dot{{\xi}}_{{{k}}}"
        self.curve_inputs = derivation_input_symbols(derivation, derivation.curve_inputs)
        for (displacement, rate), tex in zip(
            self.curve_inputs, curve_input_names(derivation), strict=True
        ):
            names[displacement] = tex
            names[rate] = rf"\dot{{{tex}}}"
        self.names = names
        self.variables = (
            self.accelerations
            + [c.qd for c in coords]
            + [c.q for c in coords]
            + [s for pair in self.inputs + self.curve_inputs for s in pair]
        )
        self._factored, self._printed = {}, {}

    # remembered: symmetric elements (left and right, front and rear) repeat the same
    # coefficients, and factoring and printing them are the slow steps
    def tex(self, expr) -> str:
        if expr not in self._printed:
            self._printed[expr] = sp.latex(expr, symbol_names=self.names)
        return self._printed[expr]

    def factor(self, expr):
        if expr not in self._factored:
            self._factored[expr] = sp.factor(expr)
        return self._factored[expr]

    # the readable forms
    def polynomial(self, expr) -> list:
        """Pieces of `expr` collected on the monomials of the coordinates, rates and track
        inputs, in their order, each coefficient factored."""
        expr = sp.expand(expr)
        present = expr.free_symbols
        variables = [v for v in self.variables if v in present]
        if not variables:
            return [Piece(*signed(self.factor(expr)))]
        return [
            Piece(
                *signed(self.factor(coefficient)),
                sp.Mul(*(v**k for v, k in zip(variables, monomial, strict=True))),
            )
            for monomial, coefficient in sp.Poly(expr, *variables).terms()
        ]

    def energy(self, expr, force=None) -> list:
        """c (L)^2 of a spring or damper, its linear deflection L collected on the
        coordinates; otherwise the constant factor (T_0 where it is the element's force
        at rest `force`) times the collected polynomial."""
        constant, varying = expr.as_independent(*self.variables, as_Add=False)
        if constant == 1:
            return self.polynomial(varying)
        if force is not None and sp.expand(constant - PRELOAD_GEOMETRY * force) == 0:
            constant = PRELOAD_GEOMETRY * T0
        squared = varying.is_Pow and varying.exp == 2
        items = self.polynomial(varying.base if squared else varying)
        sign, factor = signed(constant)
        if len(items) == 1 and not squared:
            only = items[0]
            return [Piece(sign * only.sign, factor * only.coefficient, only.variable)]
        return [Group(sign, factor, tuple(items), 2 if squared else 1)]

    def entry(self, parts, variable=ONE, *, budget) -> list:
        """Items of a matrix entry, sum over `parts` (power of V, coefficient) of
        V**power * coefficient, times `variable`: each part factored, or expanded (its
        common factor taken out) where the factored part is wider than `budget` pt; a
        sum of several items in brackets."""
        items = []
        for power, coefficient in parts:
            sign, magnitude = signed(self.factor(coefficient) * SPEED**power)
            if width(self.tex(magnitude)) <= budget:
                items.append(Piece(sign, magnitude))
                continue
            expanded = sp.expand(coefficient * SPEED**power)
            factor, inner = sp.factor_terms(expanded).as_independent(sp.Add, as_Add=False)
            if factor == 1 or not inner.is_Add:
                items += [Piece(*signed(t)) for t in sp.Add.make_args(expanded)]
                continue
            monomials = tuple(Piece(*signed(t)) for t in sp.Add.make_args(sp.expand(inner)))
            items.append(Group(*signed(factor), monomials))
        if variable == 1:
            return items
        if len(items) == 1 and isinstance(items[0], Piece):
            only = items[0]
            return [Piece(only.sign, only.coefficient, variable)]
        return [Group(1, ONE, tuple(items), variable=variable)]

    # printing
    def tokens(self, items) -> list:
        """The tokens of a sum of Pieces and Groups (and an equation's Equals)."""
        out = []
        for k, item in enumerate(items):
            if item is EQUALS_ZERO:  # stays with the last term
                out[-1] = token(out[-1].tex + " = 0", breakable=out[-1].breakable)
                continue
            first, prefix = k == 0, ""
            if isinstance(item, Equals):
                item, first, prefix = item.item, True, "= "
            printed = (
                self._group(item, first) if isinstance(item, Group) else [self._term(item, first)]
            )
            if prefix:
                head, extra = printed[0], width(prefix + "x") - width("x")
                printed[0] = Token(
                    prefix + head.tex, head.width + extra, True, head.span + extra, head.terms
                )
            out += printed
        return out

    def _sign(self, sign, opens):
        return ("- " if sign < 0 else "") if opens else ("- " if sign < 0 else "+ ")

    def _term(self, piece, opens) -> Token:
        """`sign coefficient variable`, the coefficient first (parenthesised if a sum)."""
        parts = []
        if piece.coefficient != 1 or piece.variable == 1:
            text = self.tex(piece.coefficient)
            parts.append(rf"\left({text}\right)" if piece.coefficient.is_Add else text)
        if piece.variable != 1:
            parts.append(self.tex(piece.variable))
        return token(self._sign(piece.sign, opens) + " ".join(parts))

    def _group(self, group, opens) -> list:
        r"""`sign factor \biggl( items \biggr)^power variable`, the opening token
        spanning the whole."""
        inner = self.tokens(group.items)
        tall = any(r"\frac" in t.tex for t in inner)
        left, right = (r"\biggl(", r"\biggr)") if tall else (r"\bigl(", r"\bigr)")
        factor = ""
        if group.factor != 1:
            text = self.tex(group.factor)
            factor = rf"\left({text}\right)" if group.factor.is_Add else text
        closing = right + (f"^{{{group.power}}}" if group.power != 1 else "")
        if group.variable != 1:
            closing += " " + self.tex(group.variable)
        head = token(f"{self._sign(group.sign, opens)}{factor} {left} {inner[0].tex}")
        out = [head] + inner[1:]
        out[-1] = token(f"{out[-1].tex} {closing}", breakable=out[-1].breakable)
        span, terms = sum(t.width for t in out), sum(t.breakable for t in out)
        out[0] = Token(head.tex, head.width, head.breakable, span, terms)
        return out


#: How a curve input (generator.frames) is typeset, by quantity: the track's lateral
#: position, yaw and roll (cant) at a station, and its curvature.
CURVE_SYMBOLS = {
    "track_lateral": "u^{{t}}_{{{}}}",
    "track_yaw": r"\psi^{{t}}_{{{}}}",
    "cant": r"\phi^{{t}}_{{{}}}",
    "curvature": r"\kappa_{{{}}}",
}


def curve_input_names(derivation):
    """LaTeX of each curve input: its quantity's symbol with the number of its station's
    body (a wheel's own station: the body's number and the wheel's count on it)."""
    model = derivation.model
    numbers = {b.name: str(i) for i, b in enumerate(model.bodies, start=1)}
    counts = {}
    for c in model.contacts:
        if c.name not in numbers:
            k = counts[c.body.name] = counts.get(c.body.name, 0) + 1
            numbers[c.name] = f"{numbers[c.body.name]},{k}"
    out = []
    for input_name, _ in derivation.curve_inputs:
        station, quantity = input_name.rsplit(".", 1)
        out.append(CURVE_SYMBOLS[quantity].format(numbers.get(station, station)))
    return out


def derivation_input_symbols(derivation, inputs=None):
    """[(displacement symbol, rate symbol)] of the track inputs (or of `inputs`), in the
    order of the input columns (as blocks.TrackInput.named makes them)."""
    out = []
    for input_name, _ in derivation.inputs if inputs is None else inputs:
        stem = input_name.replace(".", "__")
        out.append((sp.Symbol(f"xi_{stem}", real=True), sp.Symbol(f"xid_{stem}", real=True)))
    return out


def lines(tokens, *, budget, indent=CONTINUATION_WIDTH, max_terms=MAX_TERMS) -> list:
    """Tokens packed greedily into lines of at most `budget` pt (a continued line starts
    `indent` pt in) and `max_terms` terms. A line breaks only before a breakable token,
    which keeps its sign (a binary operator after the continuation's empty group), and
    before a bracketed sum that does not fit the rest of the line but fits a line."""
    out, current, used, count = [], [], 0.0, 0
    for t in tokens:
        fits = used + t.width <= budget and count < max_terms
        whole_fits = used + t.span <= budget and count + t.terms <= max_terms
        fits_a_line = indent + t.span <= budget and t.terms <= max_terms
        if current and t.breakable and (not fits or (fits_a_line and not whole_fits)):
            out.append(" ".join(current))
            current, used, count = [], indent, 0
        current.append(t.tex)
        used += t.width
        count += t.breakable
    if current:
        out.append(" ".join(current))
    return out


# -- the document -----------------------------------------------------------------------
ENERGY_LABELS = {
    EnergyKind.KINETIC: "T",
    EnergyKind.GRAVITATIONAL: "V_g",
    EnergyKind.POTENTIAL: "E_P",
    EnergyKind.DISSIPATION: "E_D",
}
PRELOAD_LABEL = r"T_0\,d"
# Estimated widths are within 15 % of pdflatex's (icf37's terms: median +3 %, extremes
# -3 % and +14 %), hence the margin; an align* line less its label ("T_0 d &= ").
WIDTH_MARGIN = 1.15
DISPLAY_BUDGET = (TEXT_WIDTH - 45.0) / WIDTH_MARGIN
MATRIX_TITLES = {"M": "M", "C": "C(V)", "K": "K(V)"}


def render(env, derivation, common) -> str:
    """The text of generated/<model>.tex."""
    printer = Printer(derivation)
    model = derivation.model
    tex = printer.tex
    parameters = [
        (tex(p.sym), name(p.name), unit(p.unit), escape(p.description))
        for p in model.parameters.values()
    ]

    def display(items):
        return lines(printer.tokens(items), budget=DISPLAY_BUDGET)

    return env.get_template("equations.tex.j2").render(
        title=escape(model.title),
        description=escape(model.description),
        coordinates=[
            (tex(c.q), name(c.name), escape(f"{c.body.label}, {DOF_LABELS[c.dof]}"))
            for c in derivation.coordinates
        ],
        inputs=[
            (tex(d), name(n), escape(text))
            for (d, _), (n, text) in zip(printer.inputs, derivation.inputs, strict=True)
        ],
        curve_inputs=[
            (tex(d), name(n), escape(text))
            for (d, _), (n, text) in zip(printer.curve_inputs, derivation.curve_inputs, strict=True)
        ],
        parameter_rows=parameters,
        description_width=_description_width(printer, model.parameters.values()),
        derived=[(tex(d.sym), tex(d.expr), name(d.name)) for d in model.derived.values()],
        preloads=[(name(n), tex(f)) for n, f in derivation.preloads],
        energies=[
            (name(element), [(label, display(items)) for label, items in rows])
            for element, rows in energies(printer, derivation)
        ],
        creep=[
            (name(contact), [(label, display(items)) for label, items in rows])
            for contact, rows in creep_forces(printer, derivation)
        ],
        equations=[
            (name(c.name), tex(c.q), display(_equation(left, right)))
            for c, left, right in equations(printer, derivation)
        ],
        matrices=_matrix_tables(printer, derivation),
        **common,
    )


def _description_width(printer, parameters):
    """pt left for the description column of the parameter table (a unit's width as
    the formula it is typeset as)."""
    symbol = max(width(printer.tex(p.sym)) for p in parameters)
    label = TT_CHAR * max(len(p.name) for p in parameters)
    units = max(width(unit(p.unit).replace("$", "")) for p in parameters)
    return round(TEXT_WIDTH - symbol - label - units - 6 * TABCOLSEP - 10.0)


def energies(printer, derivation):
    """[(element, [(label, items)])]: the second-order part of each energy of each
    element; a preload's as T_0 times the second-order part of its deflection."""
    forces = dict(derivation.preloads)
    groups = {}
    for energy in derivation.energies:
        if energy.expr == 0:
            continue
        element = energy.element.removesuffix(".preload")
        force = forces.get(element) if energy.source == "preload" else None
        label = PRELOAD_LABEL if force is not None else ENERGY_LABELS[energy.kind]
        groups.setdefault(element, []).append((label, printer.energy(energy.expr, force)))
    return list(groups.items())


def creep_forces(printer, derivation):
    """[(contact, [(Q_q, items)])]: each contact's generalised creep forces."""
    coords = derivation.coordinates
    return [
        (
            contact,
            [
                (f"Q_{{{printer.tex(coords[i].q)}}}", printer.polynomial(f))
                for i, f in zip(indices, forces, strict=True)
                if f != 0
            ],
        )
        for contact, indices, forces in derivation.creep_forces
    ]


def entry_parts(terms):
    """{(matrix, i, j): [(power of V, coefficient)]} of a list of derive.Term, one part
    per term (source and power) in the order of the terms."""
    out = {}
    for term in terms:
        for (i, j), e in term.entries.items():
            out.setdefault((term.matrix, i, j), []).append((term.power, e))
    return out


def equations(printer, derivation, *, budget=0.8 * DISPLAY_BUDGET):
    """[(coordinate, left items, right items)]: row i of M qdd + C(V) qd + K(V) q and of
    F_k xi + F_c xi', each entry times what it multiplies."""
    coords = derivation.coordinates
    inputs = printer.inputs + printer.curve_inputs
    multiplied = {
        "M": printer.accelerations,
        "C": [c.qd for c in coords],
        "K": [c.q for c in coords],
        "F_displacement": [d for d, _ in inputs],
        "F_velocity": [r for _, r in inputs],
    }
    order = {m: k for k, m in enumerate(multiplied)}
    rows = {c.index: ([], []) for c in coords}
    shift = len(printer.inputs)
    curve = [_shifted(t, shift) for t in derivation.curve_terms]
    for side, terms in ((0, derivation.terms), (1, derivation.input_terms), (1, curve)):
        parts = entry_parts(terms)
        for m, i, j in sorted(parts, key=lambda key: (order[key[0]], key[2])):
            variable = multiplied[m][j]
            rows[i][side].extend(printer.entry(parts[m, i, j], variable, budget=budget))
    return [(c, *rows[c.index]) for c in coords]


def _shifted(term, shift):
    """A curve input term with its columns moved past the track inputs'."""
    entries = {(i, j + shift): e for (i, j), e in term.entries.items()}
    return type(term)(term.matrix, term.power, term.source, entries)


def _equation(left, right):
    """left = right as one sum of items, "= " opening the right-hand side."""
    if not right:
        return list(left) + [EQUALS_ZERO]
    return list(left) + [Equals(right[0])] + list(right[1:])


def _matrix_tables(printer, derivation):
    """[(title, value width, [(label, (row, column) symbols, lines, first of its row)])]
    per matrix: every nonzero entry, labelled as in the generated module, in named
    parameters."""
    coords = derivation.coordinates
    parts = entry_parts(derivation.terms)
    labels = {key: f"{key[0]}[{coords[key[1]].name}, {coords[key[2]].name}]" for key in parts}
    symbols = {
        key: f"({printer.tex(coords[key[1]].q)}, {printer.tex(coords[key[2]].q)})" for key in parts
    }
    label_width = TT_CHAR * max(len(x) for x in labels.values())
    symbol_width = max(width(x) for x in symbols.values())
    value_width = round(TEXT_WIDTH - label_width - symbol_width - 4 * TABCOLSEP - 10.0)
    budget = value_width / WIDTH_MARGIN
    out = []
    for matrix, title in MATRIX_TITLES.items():
        keys = sorted(k for k in parts if k[0] == matrix)
        rows = [
            (
                name(labels[key]),
                symbols[key],
                lines(
                    printer.tokens(printer.entry(parts[key], budget=budget)),
                    budget=budget,
                    indent=0.0,
                ),
                k == 0 or keys[k - 1][1] != key[1],
            )
            for k, key in enumerate(keys)
        ]
        out.append((title, value_width, rows))
    return out
