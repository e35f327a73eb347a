"""Emission: one intermediate form (CSE'd assignments per coefficient matrix), printed as
NumPy, C and LaTeX through the Jinja2 templates in templates/, plus JSON metadata.

Output is deterministic: canonical CSE order, sorted entries, no timestamps; every file
carries the source hash so that `make generate` can skip unchanged models and the
runtime can notice stale code. Generated Python is wrapped to the project's line length
here, so that generated/ passes the same lint gate as hand-written code.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import jinja2
import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.pycode import PythonCodePrinter

from railsym import contract
from railsym.contract import FORMAT_VERSION, generator_inputs, source_hash

from . import derivatives, latex
from .derive import Derivation, Term

ROOT = Path(__file__).resolve().parent.parent
TEMPLATES = ROOT / "templates"
GENERATOR_COMMAND = "python -m generator (make generate)"
LINE_LENGTH = 100
MATRIX_CODES = {"M": 0, "C": 1, "K": 2}  # as the C tables number the matrices


def print_integer_power(printer, expr):
    """Integer powers as products: faster to compile and to run than pow(), or None."""
    base, exp = expr.as_base_exp()
    if exp.is_Integer and 0 < abs(int(exp)) <= 4:
        product = "*".join([printer.parenthesize(base, 100)] * abs(int(exp)))
        if exp == 1:
            return product
        if exp > 0:  # parenthesised: as a factor of a denominator "a/(x*x)", not "a/x*x"
            return f"({product})"
        return f"1.0/{product}" if exp == -1 else f"1.0/({product})"
    return None


class CPrinter(C99CodePrinter):
    """C99 with small integer powers as products (print_integer_power); the printer of every
    generated C file."""

    def _print_Pow(self, expr):
        return print_integer_power(self, expr) or super()._print_Pow(expr)


class PyPrinter(PythonCodePrinter):
    """Python with small integer powers as products; the printer of the linear modules."""

    def _print_Pow(self, expr, rational=False):
        return print_integer_power(self, expr) or super()._print_Pow(expr, rational)


class Memoised:
    """A printer that prints each expression once: a render prints many expressions more
    than once (a contact's right-hand-side steps are among its value steps), and SymPy's
    code printers reset their state on every call, so the text depends on the expression
    alone (SymPy's == tells apart 0.5 and 1/2, and symbols of other assumptions)."""

    def __init__(self, printer):
        self.printer = printer
        self._printed = {}

    def doprint(self, expr):
        text = self._printed.get(expr)
        if text is None:
            text = self._printed[expr] = self.printer.doprint(expr)
        return text


# Where a long expression may be broken: after a space, after a lone '*' (not inside
# '**') and after '/'. Inside brackets (Python) or anywhere (C) a newline there is legal.
_BREAK = re.compile(r"(?<= )|(?<=[^*]\*)(?=[^*])|(?<=/)")


def wrap(head: str, code: str, tail: str = "", indent: int = 4, python: bool = True) -> str:
    """`head code tail` as one line, or broken at operators into lines of LINE_LENGTH
    (Python: inside parentheses)."""
    pad = " " * indent
    line = f"{pad}{head}{code}{tail}"
    if len(line) <= LINE_LENGTH:
        return line
    lines, current = [], ""
    inner = pad + "    "
    first = f"{pad}{head}(" if python else f"{pad}{head}"
    for chunk in _BREAK.split(code):
        if current and len(inner) + len(current) + len(chunk.rstrip()) > LINE_LENGTH:
            lines.append(inner + current.rstrip())
            current = ""
        current += chunk
    lines.append(inner + current.rstrip())
    closing = f"{pad}){tail}" if python else None
    if closing is None:
        lines[-1] += tail
        return "\n".join([first.rstrip()] + lines)
    return "\n".join([first] + lines + [closing])


def wrap_numbers(values, indent: int = 4) -> str:
    """Integers as comma-separated lines of at most LINE_LENGTH characters."""
    pad = " " * indent
    lines, current = [], ""
    for v in values:
        item = f"{v}, "
        if current and len(pad) + len(current) + len(item.rstrip()) > LINE_LENGTH:
            lines.append(pad + current.rstrip())
            current = ""
        current += item
    if current:
        lines.append(pad + current.rstrip())
    return "\n".join(lines)


@dataclass
class Block:
    """Assignments and entries of one matrix term, ready for a printer."""

    title: str
    matrix: str
    power: int
    index: int
    temporaries: list  # (name, expr)
    entries: list  # (i, j, expr, label)
    offset: int = 0  # position of the first entry in the flat list of all nonzero entries


def term_blocks(terms, row_names, column_names):
    """One Block per coefficient term (derive.Term), its entries reduced by common
    subexpressions and labelled `matrix[row, column]` by the names given, numbered into one
    flat list of nonzero entries (Block.offset)."""
    blocks = []
    offset = 0
    for k, term in enumerate(terms):
        keys = sorted(term.entries)
        exprs = [term.entries[key] for key in keys]
        symbols = sp.numbered_symbols(f"t{k}_")
        temporaries, reduced = sp.cse(exprs, symbols=symbols, order="canonical")
        title = f"{term.matrix} [V^{term.power}] ({term.source})"
        entries = [
            (i, j, e, f"{term.matrix}[{row_names[i]}, {column_names[j]}]")
            for (i, j), e in zip(keys, reduced, strict=True)
        ]
        blocks.append(Block(title, term.matrix, term.power, k, temporaries, entries, offset))
        offset += len(keys)
    return blocks


def used_quantities(model, exprs):
    """The parameters and derived quantities that `exprs` need, in declaration order; a
    derived quantity brings in what it is defined from."""
    free = set()
    for e in exprs:
        free |= sp.sympify(e).free_symbols
    derived = []
    for d in reversed(list(model.derived.values())):
        if d.sym in free:
            derived.append(d)
            free |= d.expr.free_symbols
    parameters = [(k, p) for k, p in enumerate(model.parameters.values()) if p.sym in free]
    return parameters, derived[::-1]


def _expressions(blocks):
    for b in blocks:
        yield from (e for _, e in b.temporaries)
        yield from (e for _, _, e, _ in b.entries)


def template_environment():
    """The Jinja environment of templates/: unknown names are errors (StrictUndefined),
    and the filter `numbers` wraps lists of numbers (wrap_numbers)."""
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
    )
    env.filters["numbers"] = wrap_numbers
    return env


def metadata(derivation: Derivation, digest: str, inputs) -> contract.ModelMeta:
    """The typed metadata the runtime reads (railsym.contract)."""
    model = derivation.model
    elements = {e.name: e for e in model.elements}
    return contract.ModelMeta(
        model=model.name,
        title=model.title,
        description=model.description,
        default_parameter_set=model.default_parameter_set,
        bodies=tuple(
            contract.Body(b.name, b.label, contract.Group(b.group), tuple(b.dofs), b.outline or ())
            for b in model.bodies
        ),
        coordinates=tuple(
            contract.Coordinate(
                c.name, c.body.name, c.dof, f"{c.body.label} {contract.DOF_LABELS[c.dof]}"
            )
            for c in derivation.coordinates
        ),
        parameters=tuple(
            contract.ParameterSpec(p.name, p.unit, p.description, p.kind, p.symbol)
            for p in model.parameters.values()
        ),
        derived=tuple(
            contract.DerivedSpec(d.name, d.unit, d.description, d.symbol, str(d.expr))
            for d in model.derived.values()
        ),
        terms=tuple(
            contract.Term(contract.Matrix(t.matrix), t.power, t.source) for t in derivation.terms
        ),
        input_terms=tuple(
            contract.Term(contract.Matrix(t.matrix), t.power, t.source)
            for t in all_input_terms(derivation)
        ),
        inputs=tuple(contract.Input(n, d) for n, d in derivation.inputs),
        contacts=tuple(c.name for c in model.contacts),
        curve_inputs=tuple(
            contract.CurveInput(n, d, *n.rsplit(".", 1)) for n, d in derivation.curve_inputs
        ),
        preloads=tuple(
            contract.Preload(n, str(f), elements[n].load_convention())
            for n, f in derivation.preloads
        ),
        blocks=tuple(contract.Block(c, s) for c, s in derivatives.blocks(derivation)),
        source_hash=digest,
        source_files=tuple(inputs),
        sympy_version=sp.__version__,
        generated_by=GENERATOR_COMMAND,
    )


def all_input_terms(derivation):
    """The track input terms, then the curve input terms with their columns moved past the
    track inputs': the generated input map has both, in that order."""
    shift = len(derivation.inputs)
    curve = [
        Term(t.matrix, t.power, t.source, {(i, j + shift): e for (i, j), e in t.entries.items()})
        for t in derivation.curve_terms
    ]
    return list(derivation.input_terms) + curve


def all_inputs(derivation):
    """Names of the generated input map's columns: track inputs, then curve inputs."""
    return [name for name, _ in derivation.inputs + derivation.curve_inputs]


def _backend_blocks(derivation):
    """(term blocks, input blocks, derivative blocks): what both backends print, built
    once (CSE and the derivative of every entry by every parameter are the slow steps)."""
    coords = [c.name for c in derivation.coordinates]
    blocks = term_blocks(derivation.terms, coords, coords)
    flat = [(b.index, (i, j)) for b in blocks for i, j, *_ in b.entries]
    derivative_blocks = derivatives.entry_derivatives(
        derivation, [(t, ij, derivation_entry(derivation, t, ij)) for t, ij in flat]
    )
    reduced = [_reduced_derivatives(db) for db in derivative_blocks]
    return (
        blocks,
        term_blocks(all_input_terms(derivation), coords, all_inputs(derivation)),
        list(zip(derivative_blocks, reduced, strict=True)),
    )


def _reduced_derivatives(db):
    """(temporaries, reduced entries) of one parameter's derivative block, CSE'd once for
    both backends."""
    exprs = [e for _, e in db.entries]
    return sp.cse(exprs, symbols=sp.numbered_symbols(f"d{db.index}_"), order="canonical")


def _code_context(derivation, printer, python, shared):
    """What the NumPy and C templates print: blocks with printed, wrapped statements."""
    model = derivation.model
    blocks, input_blocks, reduced_derivatives = shared
    derivative_blocks = [db for db, _ in reduced_derivatives]
    preloads = [f for _, f in derivation.preloads]
    exprs = list(_expressions(blocks)) + list(_expressions(input_blocks)) + preloads
    used, derived = used_quantities(model, exprs)
    code = printer.doprint

    def statement(target, expr, indent=4):
        declare = "" if python or "[" in target else "const double "
        return wrap(f"{declare}{target} = ", code(expr), "" if python else ";", indent, python)

    inner = 4 if python else 8  # C: inside a { } block per term
    printed = partial(_printed, statement=partial(statement, indent=inner))
    d_exprs = [e for db in derivative_blocks for _, e in db.entries]
    d_used, d_derived = used_quantities(model, d_exprs)
    positions = _positions(derivation)
    g_used, g_derived = used_quantities(model, [e for *_, e in positions])
    return dict(
        geometry_used=g_used,
        geometry_derived=[statement(d.name, d.expr) for d in g_derived],
        geometry=[(label, statement(target, e)) for label, target, e in positions],
        bodies=[b.name for b in model.bodies],
        coordinates=[c.name for c in derivation.coordinates],
        used=used,
        derived=[statement(d.name, d.expr) for d in derived],
        derivative_used=d_used,
        derivative_derived=[statement(d.name, d.expr) for d in d_derived],
        printed_derivatives=_printed_derivatives(
            reduced_derivatives, statement, inner, [lab for b in blocks for *_, lab in b.entries]
        ),
        derivative_nnz=len(d_exprs),
        blocks=blocks,
        input_blocks=input_blocks,
        printed=printed(blocks, "terms"),
        printed_inputs=printed(input_blocks, "inputs"),
        preloads=[
            (name, statement(f"preloads[{k}]", f))
            for k, (name, f) in enumerate(derivation.preloads)
        ],
        nnz=sum(len(b.entries) for b in blocks),
        input_nnz=sum(len(b.entries) for b in input_blocks),
        tables=index_tables(
            blocks, input_blocks, len(derivation.coordinates), len(all_inputs(derivation))
        )
        | {
            "derivative_entry": [k for db in derivative_blocks for k, _ in db.entries],
            "derivative_parameter": [db.index for db in derivative_blocks for _ in db.entries],
        },
    )


def _printed(blocks, array, *, statement):
    """[(block, temporaries, [(label, statement)])]: `array[k] = entry k`."""
    out = []
    for b in blocks:
        temps = [statement(str(t), e) for t, e in b.temporaries]
        entries = [
            (label, statement(f"{array}[{b.offset + k}]", e))
            for k, (_, _, e, label) in enumerate(b.entries)
        ]
        out.append((b, temps, entries))
    return out


def _positions(derivation):
    """(label, target, expression) of every body's c.g. and every input's rail point."""
    model = derivation.model
    return [
        (f"{b.name}.{axis}", f"bodies[..., {k}, {a}]", sp.sympify(b.position[a]))
        for k, b in enumerate(model.bodies)
        for a, axis in enumerate("xyz")
    ] + [
        (f"{name}.{axis}", f"inputs[..., {k}, {a}]", point[a])
        for k, ((name, _), point) in enumerate(
            zip(
                derivation.inputs + derivation.curve_inputs,
                derivation.input_points + derivation.curve_points,
                strict=True,
            )
        )
        for a, axis in enumerate("xyz")
        if sp.sympify(point[a]) != 0
    ]


def drawing_context(model):
    """What the NumPy module's drawing section prints (`attachments(p)`, for railsym view):
    each suspension element's end points on its two bodies and each contact's wheel (its
    centre on the wheelset and its contact point on the rail), at rest. Entries that are
    zero are left to np.zeros."""
    printer = PyPrinter()
    bodies = {b.name for b in model.bodies}

    def body(b):
        return b.name if b.name in bodies else None  # the ground

    elements = [(e, e.end_points()) for e in model.elements]
    groups = [
        (f"{e.name} ({d.kind})", "elements", k, ends)
        for k, (e, d) in enumerate(elements)
        for ends in [(d.on_a, d.on_b)]
    ] + [
        (f"{c.name} (wheel centre, contact point)", "wheels", k, _wheel(c))
        for k, c in enumerate(model.contacts)
    ]
    exprs = [sp.sympify(v) for *_, ends in groups for point in ends for v in point]
    used, derived = used_quantities(model, exprs)

    def statements(array, k, ends):
        return [
            wrap(f"{array}[..., {k}, {end}, {a}] = ", printer.doprint(sp.sympify(point[a])))
            for end, point in enumerate(ends)
            for a in range(3)
            if sp.sympify(point[a]) != 0
        ]

    return dict(
        drawing_used=used,
        drawing_derived=[wrap(f"{d.name} = ", printer.doprint(d.expr)) for d in derived],
        drawing=[(label, statements(*rest)) for label, *rest in groups],
        elements=[
            (
                json.dumps(e.name),
                json.dumps(d.kind),
                json.dumps(e.stage),
                f"({json.dumps(body(e.body_a))}, {json.dumps(body(e.body_b))})".replace(
                    "null", "None"
                ),
                d.axis,
            )
            for e, d in elements
        ],
        contacts=[(json.dumps(c.name), json.dumps(c.body.name)) for c in model.contacts],
    )


def _wheel(contact):
    """(centre, contact point on the rail) of a contact's wheel, nominal."""
    y = contact.side * contact.contact_half_distance
    return (contact.axle_x, y, contact.rolling_radius), contact.rail_point


def derivation_entry(derivation, term_index, key):
    """The uncompressed expression of one entry (the derivatives need it before CSE)."""
    return derivation.terms[term_index].entries[key]


def _printed_derivatives(reduced_derivatives, statement, inner, labels):
    """[(title, temporaries, [(label, statement)])], one CSE'd block per parameter."""
    out, offset = [], 0
    for db, (temporaries, reduced) in reduced_derivatives:
        exprs = [e for _, e in db.entries]
        temps = [statement(str(t), e, inner) for t, e in temporaries]
        lines = [
            (labels[k], statement(f"derivatives[{offset + m}]", e, inner))
            for m, ((k, _), e) in enumerate(zip(db.entries, reduced, strict=True))
        ]
        out.append((f"d(entry)/d({db.parameter})", temps, lines))
        offset += len(exprs)
    return out


def python_statement(printer):
    """statement(target, expr, indent): `target = expr` as wrapped Python."""

    def statement(target, expr, indent=4):
        return wrap(f"{target} = ", printer.doprint(expr), "", indent, True)

    return statement


def derivative_context(derivation, flat, printer):
    """What a template prints (derivatives.py.j2) of d(expr)/d(parameter) of each
    (position, expr, label) of `flat` (NumPy only: the steady curving's sensitivity reads
    them once, railsym.curving.derivatives): the parameters and derived quantities used,
    one CSE'd block per parameter into `derivatives[k]`, and the tables placing value k
    (the position of its expression, the parameter)."""
    statement = python_statement(printer)
    blocks = derivatives.entry_derivatives(derivation, [(None, None, e) for _, e, _ in flat])
    reduced = [(db, _reduced_derivatives(db)) for db in blocks]
    used, derived = used_quantities(derivation.model, [e for db in blocks for _, e in db.entries])
    return dict(
        used=used,
        derived=[statement(d.name, d.expr) for d in derived],
        printed=_printed_derivatives(reduced, statement, 4, [label for *_, label in flat]),
        nnz=sum(len(db.entries) for db in blocks),
        entry=[flat[k][0] for db in blocks for k, _ in db.entries],
        parameter=[db.index for db in blocks for _ in db.entries],
    )


def curve_derivatives(derivation, input_blocks, printer):
    """derivative_context of the curve inputs' entries (those in the columns after the
    track inputs', placed by their position in evaluate(p)[1]) and of each curve input's
    station x (where railsym.curving lays the circle's inputs)."""
    terms = all_input_terms(derivation)
    shift = len(derivation.inputs)
    flat = [
        (b.offset + k, terms[b.index].entries[(i, j)], label)
        for b in input_blocks
        for k, (i, j, _, label) in enumerate(b.entries)
        if j >= shift
    ]
    stations = [
        (k, sp.sympify(point[0]), name)
        for k, ((name, _), point) in enumerate(
            zip(derivation.curve_inputs, derivation.curve_points, strict=True)
        )
    ]
    return {
        "curve_derivatives": derivative_context(derivation, flat, printer),
        "station_derivatives": derivative_context(derivation, stations, printer),
    }


def index_tables(blocks, input_blocks, n, n_inputs):
    """The index tables the runtime assembles matrices with: each term's matrix and power of
    V, and where each entry goes (term, row, column, row-major position), for the matrix
    terms (`n` columns) and the input maps (`n_inputs` columns)."""
    out = {
        "term_matrix": [MATRIX_CODES[b.matrix] for b in blocks],
        "term_power": [b.power for b in blocks],
    }
    for prefix, blocks_, width in (("entry", blocks, n), ("input_entry", input_blocks, n_inputs)):
        rows = [(b.index, i, j) for b in blocks_ for i, j, _, _ in b.entries]
        out[f"{prefix}_term"] = [t for t, _, _ in rows]
        out[f"{prefix}_row"] = [i for _, i, _ in rows]
        out[f"{prefix}_col"] = [j for _, _, j in rows]
        out[f"{prefix}_position"] = [i * width + j for _, i, j in rows]
    return out


def _common(derivation: Derivation, digest: str, inputs) -> dict:
    """What every template of one model is rendered with."""
    model = derivation.model
    return dict(
        model=model,
        digest=digest,
        command=GENERATOR_COMMAND,
        n=len(derivation.coordinates),
        parameters=list(model.parameters.values()),
        n_inputs=len(all_inputs(derivation)),
        n_track_inputs=len(derivation.inputs),
        source_files=inputs,
        format_version=FORMAT_VERSION,
        sympy_version=sp.__version__,
    )


def render_tex(derivation: Derivation, digest: str, inputs) -> str:
    """The text of generated/<model>.tex (a step of its own: the generator may run it in
    a process beside the code's)."""
    return latex.render(template_environment(), derivation, _common(derivation, digest, inputs))


def render(derivation: Derivation, digest: str, inputs) -> dict:
    """{suffix: text} of the generated files of one model but its .tex (render_tex)."""
    common = _common(derivation, digest, inputs)
    env = template_environment()
    shared = _backend_blocks(derivation)
    python = Memoised(PyPrinter())
    files = {
        ".py": env.get_template("numpy_module.py.j2").render(
            **common,
            **_code_context(derivation, python, True, shared),
            **curve_derivatives(derivation, shared[1], python),
            **drawing_context(derivation.model),
        ),
        ".c": env.get_template("c_module.c.j2").render(
            **common, **_code_context(derivation, Memoised(CPrinter()), False, shared)
        ),
        ".json": metadata(derivation, digest, inputs).to_json(),
    }
    return files


def existing_hash(out_dir: Path, name: str):
    try:
        return json.loads((out_dir / f"{name}.json").read_text())["source_hash"]
    except (OSError, ValueError, KeyError):
        return None


def model_hash(name: str):
    inputs = generator_inputs(ROOT, name)
    return source_hash(ROOT, inputs), inputs
