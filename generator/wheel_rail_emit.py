"""Emission of the wheel-rail forces (generator.wheel_rail) and the creep laws
(generator.creep_laws) as generated/wheel_rail.py and generated/wheel_rail.c, through the
templates wheel_rail.py.j2 and wheel_rail.c.j2: per law, a contact's outputs with and
without their Jacobian (and, NumPy only, with their derivatives by the pose, the
contact's quantities and the law's parameters), and the law on its own with its
Jacobian; the laws' declarations (names, parameters, presets, sources) as data the
runtime lists.

The code is model-independent (every contact's constants are inputs): one file of each,
whose source hash covers the generator and the templates (not the models).
"""

from __future__ import annotations

import sympy as sp

from . import wheel_rail as wr
from .emit import GENERATOR_COMMAND, CPrinter, Memoised, template_environment, wrap
from .nonlinear_emit import ArrayPrinter
from .tape import symbol_name

NAME = "wheel_rail"
SUFFIXES = (".py", ".c")
SETTINGS = {"allow_unknown_functions": True}


class _WheelRailNumPy(ArrayPrinter):
    def _print_Pow(self, expr, rational=False):
        if expr.exp == sp.Rational(1, 3):
            return f"np.cbrt({self._print(expr.base)})"
        return super()._print_Pow(expr, rational)


def python_string(text, indent=8):
    """A long string as adjacent literals in parentheses, each line within LINE_LENGTH."""
    import json
    import textwrap

    if len(text) <= 60:
        return json.dumps(text)
    pad = " " * (indent + 4)
    pieces = textwrap.wrap(text, 70, drop_whitespace=False)
    body = "\n".join(f"{pad}{json.dumps(piece)}" for piece in pieces)
    return f"(\n{body}\n{' ' * indent})"


def identifier(law_name):
    """'shen-hedrick-elkins' -> 'shen_hedrick_elkins'."""
    return law_name.replace("-", "_")


def _sources(python, *, two_point=False):
    """{symbol name: where the function reads it} for every input a contact function has
    (a two-point contact's flange channels after the tread's in value, first, second)."""
    at = (lambda array, k: f"{array}[..., {k}]") if python else (lambda a, k: f"{a}[{k}]")
    constant = (lambda k: f"constants[:, {k}]") if python else (lambda k: f"constants[{k}]")
    s = wr.Symbols.make(two_point=two_point)
    flange = s.flange or ([], [], [])
    out = {}
    for array, symbols in (("pose", s.pose), ("rate", s.rate), ("rail", s.rail),
                           ("value", s.value + flange[0]), ("first", s.first + flange[1]),
                           ("second", s.second + flange[2])):  # fmt: skip
        out |= {str(x): at(array, k) for k, x in enumerate(symbols)}
    out |= {str(x): constant(k) for k, x in enumerate(s.constant.values())}
    out[str(s.speed)] = "speed"
    return out


def _reads(steps, results, sources, law):
    """(name, source) of the inputs `steps` and `results` read, in the sources' order, then
    the law's parameters."""
    used = set()
    for _, e in steps:
        used |= {symbol_name(x) for x in e.free_symbols}
    for e in results:
        used |= {symbol_name(x) for x in sp.sympify(e).free_symbols}
    reads = [(n, src) for n, src in sources.items() if n in used]
    reads += [(f"law_{p.name}", f"parameters[{k}]") for k, p in enumerate(law.parameters)
              if f"law_{p.name}" in used]  # fmt: skip
    return reads


def _statements(steps, printer, python, indent):
    declare = "" if python else "const double "
    tail = "" if python else ";"
    return [
        wrap(f"{declare}{sym} = ", printer.doprint(expr), tail, indent, python)
        for sym, expr in steps
    ]


def _contact_parts(law, *, two_point=False):
    """The symbolic parts of one law's contact functions (of a wheel on two points with
    `two_point`), built once for both backends: the steps for the outputs alone, the
    further steps for the Jacobian, the steps of the right-hand side, and the results."""
    s = wr.Symbols.make(two_point=two_point)
    tape, outputs = (wr.two_point_contact if two_point else wr.contact)(law, s)
    jacobian = wr.contact_jacobian(tape, outputs, s)
    values = [outputs[k] for k in (wr.TWO_POINT_OUTPUTS if two_point else wr.OUTPUTS)]
    value_steps = tape.needed(values)
    both = tape.needed(values + [e for *_, e in jacobian])
    computed = {sym for sym, _ in value_steps}
    # what the right-hand side needs of a contact: its generalised forces and the normal
    # force the lift check reads (the rest is for histories and tests)
    rhs = [outputs[k] for k in (*wr.OUTPUTS[: len(wr.POSE)], "normal_unclipped")]
    return dict(
        law=law,
        two_point=two_point,
        values=values,
        jacobian=jacobian,
        value_steps=value_steps,
        both=both,
        more=[(sym, e) for sym, e in both if sym not in computed],
        rhs=rhs,
        rhs_steps=tape.needed(rhs),
        sensitivity=None if two_point else _sensitivity_parts(law),
    )


def _contact(parts, printer, python):
    """The printed parts of one law's contact functions (_contact_parts)."""
    law, two_point, values = parts["law"], parts["two_point"], parts["values"]
    jacobian = parts["jacobian"]
    indent = 8 if python else 4
    sources = _sources(python, two_point=two_point)
    out = _sensitivity(parts["sensitivity"], printer, sources) if python and not two_point else {}
    return out | dict(
        name=("two_point_" if two_point else "") + identifier(law.name),
        law=law,
        two_point=two_point,
        reads=_reads(parts["value_steps"], values, sources, law),
        jacobian_reads=_reads(parts["both"], values + [e for *_, e in jacobian], sources, law),
        value_steps=_statements(parts["value_steps"], printer, python, indent),
        rhs_reads=_reads(parts["rhs_steps"], parts["rhs"], sources, law),
        rhs_steps=_statements(parts["rhs_steps"], printer, python, indent),
        rhs=[printer.doprint(v) for v in parts["rhs"]],
        derivative_steps=_statements(parts["more"], printer, python, indent),
        outputs=[printer.doprint(v) for v in values],
        jacobian=[(i, j, printer.doprint(e)) for i, j, e in jacobian],
    )


def _sensitivity_parts(law):
    """The symbolic parts of one law's contact sensitivity (NumPy only: a steady state's
    parameter sensitivity evaluates it once, railsym.curving.derivatives)."""
    s = wr.Symbols.make()
    tape, outputs, entries = wr.contact_sensitivity(law, s)
    values = [outputs[k] for k in wr.OUTPUTS]
    return dict(
        law=law,
        values=values,
        entries=entries,
        steps=tape.needed(values + [e for *_, e in entries]),
        columns=len(wr.sensitivity_inputs(law, s)),
    )


def _sensitivity(parts, printer, sources):
    """The printed parts of one law's contact sensitivity (_sensitivity_parts)."""
    values, entries, steps = parts["values"], parts["entries"], parts["steps"]
    return dict(
        sensitivity_reads=_reads(steps, values + [e for *_, e in entries], sources, parts["law"]),
        sensitivity_steps=_statements(steps, printer, True, 8),
        sensitivity_outputs=[printer.doprint(v) for v in values],
        sensitivity=[(i, j, printer.doprint(e)) for i, j, e in entries],
        sensitivity_columns=parts["columns"],
    )


def _creep_parts(law):
    """The symbolic parts of one law on its own (its forces and their Jacobian), built
    once for both backends."""
    tape, variables, _, _, forces = wr.creep_law(law)
    jacobian = [
        (i, j, tape.derivative(f, v)) for i, f in enumerate(forces) for j, v in enumerate(variables)
    ]
    jacobian = [(i, j, e) for i, j, e in jacobian if e != 0]
    results = [*forces, *(e for *_, e in jacobian)]
    return dict(
        law=law,
        variables=variables,
        forces=forces,
        jacobian=jacobian,
        results=results,
        steps=tape.needed(results),
    )


def _creep(parts, printer, python):
    """The printed parts of one law on its own (_creep_parts)."""
    law, variables, steps = parts["law"], parts["variables"], parts["steps"]
    sources = {str(v): f"creepage[{k}]" for k, v in enumerate(variables[:3])}  # both backends
    sources[str(variables[3])] = "load"
    sources |= {f"patch_{n}": f"patch[{k}]" for k, n in enumerate(wr.PATCH)}
    sources["V"] = "speed"
    return dict(
        name=identifier(law.name),
        law=law,
        reads=_reads(steps, parts["results"], sources, law),
        steps=_statements(steps, printer, python, 8 if python else 4),
        forces=[printer.doprint(f) for f in parts["forces"]],
        jacobian=[(i, j, printer.doprint(e)) for i, j, e in parts["jacobian"]],
    )


def _patch_at_load(printer, python):
    """Statements of the six values at the load, as at_0 ... at_5."""
    _, _, values = wr.patch_at_load()
    steps = [(sp.Symbol(f"at_{k}"), v) for k, v in enumerate(values)]
    return _statements(steps, printer, python, 8 if python else 4)


def render(digest: str, inputs, laws=None) -> dict:
    """{suffix: text} of generated/wheel_rail.py and .c, for the declared laws (or
    `laws`: a test's own declarations)."""
    laws = wr.laws() if laws is None else tuple(laws)
    common = dict(
        digest=digest,
        command=GENERATOR_COMMAND,
        source_files=inputs,
        sympy_version=sp.__version__,
        pose=wr.POSE,
        rail=wr.RAIL,
        channels=wr.CHANNELS,
        constants=wr.CONSTANTS,
        quantities=wr.QUANTITIES,
        outputs=wr.OUTPUTS,
        two_point_constants=wr.TWO_POINT_CONSTANTS,
        two_point_outputs=wr.TWO_POINT_OUTPUTS,
        creep_inputs=wr.CREEP_INPUTS,
        patch=wr.PATCH,
        laws=laws,
        n_inputs=len(wr.POSE) * 2 + len(wr.RAIL),
    )
    env = template_environment()
    env.filters["pystring"] = python_string
    contacts = [_contact_parts(law) for law in laws]
    contacts += [_contact_parts(law, two_point=True) for law in laws]
    creeps = [_creep_parts(law) for law in laws]
    out = {}
    for suffix, printer, python in (
        (".py", Memoised(_WheelRailNumPy(SETTINGS)), True),
        (".c", Memoised(CPrinter(SETTINGS)), False),
    ):
        template = env.get_template(f"wheel_rail{suffix}.j2")
        out[suffix] = template.render(
            **common,
            contacts=[_contact(parts, printer, python) for parts in contacts],
            creeps=[_creep(parts, printer, python) for parts in creeps],
            at_load=_patch_at_load(printer, python),
        )
    return out
