"""Emission of what the nonlinear vehicle needs (generator.nonlinear_contact) as a NumPy
module and a C source, `<model>_nonlinear.py` and `<model>_nonlinear.c`, through the
templates nonlinear_module.py.j2 and nonlinear_module.c.j2: the suspension terms (NumPy
only: the runtime assembles them once per parameter set), the contact constants and the
contact flags, and the axle poses with their derivatives (both: the compiled right-hand
side evaluates them at every step); NumPy only, the exact parameter derivatives of the
stiffness terms and of the contacts' constants, and the parameters the poses read.
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.numpy import NumPyPrinter

from . import nonlinear_contact as nc
from .emit import (
    GENERATOR_COMMAND,
    MATRIX_CODES,
    CPrinter,
    Memoised,
    derivative_context,
    index_tables,
    print_integer_power,
    template_environment,
    term_blocks,
    used_quantities,
    wrap,
)

SUFFIXES = ("_nonlinear.py", "_nonlinear.c")


class ArrayPrinter(NumPyPrinter):
    """NumPy functions as np.*, small integer powers as products: the pose is evaluated on
    arrays of states, and with a complex step (railsym.nonlinear differentiates through
    it); the wheel-rail module prints with it too."""

    def _module_format(self, fqn, register=True):
        return super()._module_format(fqn.replace("numpy.", "np.", 1), register)

    def _print_Pow(self, expr, rational=False):
        return print_integer_power(self, expr) or super()._print_Pow(expr, rational)


def _coordinate_symbols(derivation):
    return [(c.q, c.index) for c in derivation.coordinates]


def _context(derivation, printer, python, parts):
    """What one template prints: statements for every block of expressions."""
    model = derivation.model
    suspension, blocks, kinematics, (constants, flags) = parts
    code = printer.doprint

    def statement(target, expr, indent=4):
        declare = "" if python or "[" in target else "const double "
        return wrap(f"{declare}{target} = ", code(expr), "" if python else ";", indent, python)

    term_exprs = [e for b in blocks for _, e in b.temporaries] + [
        e for b in blocks for *_, e, _ in b.entries
    ]
    used, derived = used_quantities(model, term_exprs)
    c_used, c_derived = used_quantities(model, [e for *_, e in constants])
    more = _derivatives(derivation, (suspension, blocks), constants, printer) if python else {}
    terms = dict(
        used=used,
        derived=[statement(d.name, d.expr) for d in derived],
        printed=[
            (
                b,
                [statement(str(t), e) for t, e in b.temporaries],
                [
                    (label, statement(f"terms[{b.offset + k}]", e))
                    for k, (_, _, e, label) in enumerate(b.entries)
                ],
            )
            for b in blocks
        ],
        nnz=sum(len(b.entries) for b in blocks),
        tables=index_tables(blocks, [], len(derivation.coordinates), 0),
        constants_used=c_used,
        constants_derived=[statement(d.name, d.expr) for d in c_derived],
        constants=[
            (
                f"{model.contacts[k].name}.{nc.CONSTANTS[a]}",
                statement(f"out[{k}, {a}]" if python else f"out[{k * len(nc.CONSTANTS) + a}]", e),
            )
            for k, a, e in constants
            if e != 0
        ],  # fmt: skip
        flags=flags,
    )
    return more | terms | _pose_context(derivation, kinematics, statement, python)


def _pose_context(derivation, kinematics, statement, python):
    """What a template prints of the axle poses, their Jacobian and Hessian entries and
    the parameters and coordinates they read."""
    model = derivation.model
    pose_exprs = [e for *_, e in kinematics.pose + kinematics.jacobian + kinematics.hessian]
    pose_used, pose_derived = used_quantities(model, pose_exprs)
    free = set().union(*(sp.sympify(e).free_symbols for e in pose_exprs)) if pose_exprs else set()
    coordinates = [(str(q), k) for q, k in _coordinate_symbols(derivation) if q in free]
    n_pose = len(nc.POSE)
    index = "..., " if python else ""
    return dict(
        pose_parameters=[k for k, _ in pose_used],
        pose_used=pose_used,
        pose_derived=[statement(d.name, d.expr) for d in pose_derived],
        pose_coordinates=coordinates,
        pose=[
            (
                f"{model.contacts[k].name}.{nc.POSE[a]}",
                statement(f"pose[{index}{k}, {a}]" if python else f"pose[{k * n_pose + a}]", e),
            )
            for k, a, e in kinematics.pose
            if e != 0
        ],  # fmt: skip
        jacobian=[
            statement(f"jacobian[{index}{m}]" if python else f"jacobian[{m}]", e)
            for m, (*_, e) in enumerate(kinematics.jacobian)
        ],
        hessian=[
            statement(f"hessian[{index}{m}]" if python else f"hessian[{m}]", e)
            for m, (*_, e) in enumerate(kinematics.hessian)
        ],
        jacobian_tables={
            "jacobian_contact": [k for k, *_ in kinematics.jacobian],
            "jacobian_pose": [a for _, a, *_ in kinematics.jacobian],
            "jacobian_coordinate": [i for _, _, i, _ in kinematics.jacobian],
            "hessian_contact": [k for k, *_ in kinematics.hessian],
            "hessian_pose": [a for _, a, *_ in kinematics.hessian],
            "hessian_row": [i for _, _, i, _, _ in kinematics.hessian],
            "hessian_col": [j for _, _, _, j, _ in kinematics.hessian],
        },
    )


def _derivatives(derivation, suspension, constants, printer):
    """What the NumPy module prints of the exact parameter derivatives of the stiffness
    terms' entries and of the contacts' constants (flattened contact by contact): a
    steady state's sensitivity, railsym.curving.derivatives (the mass and damping do not
    act at rest). `suspension`: the suspension terms and their blocks."""
    terms, blocks = suspension
    stiffness = [
        (b.offset + k, terms[b.index].entries[(i, j)], label)
        for b in blocks
        if b.matrix == "K"
        for k, (i, j, _, label) in enumerate(b.entries)
    ]
    model, width = derivation.model, len(nc.CONSTANTS)
    by_constant = [
        (k * width + a, e, f"{model.contacts[k].name}.{nc.CONSTANTS[a]}") for k, a, e in constants
    ]
    return {
        "stiffness_derivatives": derivative_context(derivation, stiffness, printer),
        "constant_derivatives": derivative_context(derivation, by_constant, printer),
    }


def render(derivation, digest: str, inputs) -> dict:
    """{suffix: text} of the two nonlinear files of one model."""
    model = derivation.model
    terms = nc.suspension_terms(derivation)
    coords = [c.name for c in derivation.coordinates]
    parts = (
        terms,
        term_blocks(terms, coords, coords),
        nc.contact_kinematics(model),
        nc.contact_constants(model),
    )
    common = dict(
        model=model,
        digest=digest,
        command=GENERATOR_COMMAND,
        n=len(coords),
        parameters=list(model.parameters.values()),
        source_files=inputs,
        contacts=[c.name for c in model.contacts],
        pose_names=nc.POSE,
        constant_names=nc.CONSTANTS,
        matrix_codes=MATRIX_CODES,
        sympy_version=sp.__version__,
    )
    env = template_environment()
    python = _context(derivation, Memoised(ArrayPrinter()), True, parts)
    c = _context(derivation, Memoised(CPrinter()), False, parts)
    return {
        "_nonlinear.py": env.get_template("nonlinear_module.py.j2").render(**common, **python),
        "_nonlinear.c": env.get_template("nonlinear_module.c.j2").render(**common, **c),
    }
