"""Elasticities of the curving objectives (railsym issue 33, item 2): d ln(objective) /
d ln(p) of the trade-off's objectives (studies.tradeoff.OBJECTIVES: the largest angle of
attack, T gamma, |Y/Q| and |sum Y| over the axles and wheels) to every parameter, exact,
from one steady solve and one factorisation (railsym.curving.derivatives: the
implicit-function theorem on the exact Jacobian with the generated parameter
derivatives), by the chain rule through each axle's attack angle and each wheel's forces
and creepages.

Where an objective is not a differentiable function of the parameters its elasticities
are not given, with the reason: two axles or wheels tie for the largest (the max has a
kink there), the quantity is zero under its absolute value, or the steady state itself
is not smooth (a wheel on a contact-point jump of an unsmoothed table, a lifted wheel,
Polach's law at zero creepage). A runner-up close to the largest is said in the note:
the gradient holds while the same axle or wheel stays the largest.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..curving.derivatives import steady_derivatives
from ..curving.results import curving_result
from ..curving.steady import CurvingProblem, steady_curving
from ..errors import AnalysisError, ParameterError
from ..nonlinear.results import axles
from .tradeoff import OBJECTIVES, curve_objectives, curve_words

#: Candidates for the largest closer than this (relative) tie (the solve's tolerance).
TIE = 1e-7
#: Tied candidates' elasticities agreeing to this (relative, and absolute below 1) give
#: the largest's derivative.
AGREE = 1e-6
#: A runner-up within this fraction of the largest is named in the note.
NEAR = 0.02
METHOD = (
    "exact: the implicit-function theorem on the steady state's exact Jacobian, the "
    "residual's parameter derivatives generated (symbolic), the objectives by the chain rule"
)


@dataclass(frozen=True)
class CurvingElasticity:
    parameter: str
    value: float
    unit: str
    elasticity: float | None  # d ln objective / d ln p
    gradient: float | None  # d objective / d p [objective unit / parameter unit]
    note: str = ""

    def as_dict(self):
        return {
            "parameter": self.parameter,
            "value": self.value,
            "unit": self.unit,
            "elasticity": self.elasticity,
            "gradient": self.gradient,
            "note": self.note,
        }


@dataclass(frozen=True)
class ObjectiveSensitivity:
    """One objective's value, the axle or wheel that sets it (`at`), its elasticities
    ranked by size (none where `why` says it is not differentiable) and a `note`."""

    objective: str
    value: float | None
    at: str
    rows: tuple
    why: str = ""
    note: str = ""

    @property
    def words(self):
        return OBJECTIVES[self.objective][1]

    def answered(self):
        """Itself; an AnalysisError where the objective has no value or no derivative
        (no number is given for it)."""
        if self.why:
            what = "has no value" if self.value is None else "is not differentiable here"
            raise AnalysisError(f"the {self.words} {what}: {self.why}")
        return self

    @property
    def unit(self):
        return OBJECTIVES[self.objective][2]

    def as_dict(self):
        return {
            "objective": self.objective,
            "words": self.words,
            "unit": self.unit,
            "value": self.value,
            "at": self.at or None,
            "differentiable": not self.why,
            "not_differentiable": self.why or None,
            "note": self.note or None,
            "elasticities": [r.as_dict() for r in self.rows],
        }


@dataclass(frozen=True)
class CurvingSensitivity:
    model: str
    parameter_set: str
    curve: object  # SteadyCurve
    method: str
    objectives: dict  # name -> ObjectiveSensitivity
    seconds: float  # the sensitivity after the solve

    def text(self, objective, *, contact_words) -> str:
        """One objective's value and its ranked elasticities (the contact in words)."""
        from ..linear.sensitivity import elasticity_table

        found = self.objectives[objective]
        lines = [f"{curve_words(self.curve)}; {contact_words}",
                 f"{found.words} {found.value:.4g} {found.unit} at {found.at}"]  # fmt: skip
        if found.note:
            lines.append(f"note: {found.note}")
        lines.append(f"elasticity d ln({found.objective})/d ln(p), {self.method}; "
                     f"{self.seconds * 1e3:.0f} ms after the solve:")  # fmt: skip
        return "\n".join(lines + elasticity_table(found.rows))

    def as_dict(self, objective=None):
        chosen = [objective] if objective else list(self.objectives)
        return {
            "model": self.model,
            "parameter_set": self.parameter_set,
            "curve": curve_words(self.curve),
            "method": self.method,
            "seconds": self.seconds,
            "objectives": [self.objectives[name].as_dict() for name in chosen],
        }


def check(nonlinear, curve):
    """Refuse, before any solve, a vehicle whose steady curving is not differentiated: one
    whose axles are not each on its own body (the linear curving is not differentiated)."""
    try:
        CurvingProblem(nonlinear, curve, compiled=False)
    except ParameterError as exc:
        raise ParameterError(str(exc).partition("; use the linear curving")[0]) from None


def curving_sensitivity(
    nonlinear, curve, *, parameters=None, objectives=None, solution=None
) -> CurvingSensitivity:
    """Exact elasticities of the curving objectives on a curve to the parameters of the
    model and of the creep law, at the vehicle's steady state there: what moves wear and
    attack, in milliseconds after one solve.

    Parameters
    ----------
    nonlinear : NonlinearVehicle
        The vehicle.
    curve : SteadyCurve
        The curve.
    parameters : list of str, optional
        Parameter names (default all).
    objectives : list of str, optional
        Of 'attack', 'T_gamma', 'Y_over_Q', 'sum_Y' (default all).
    solution : Solution, optional
        A converged solution on this curve (else `steady_curving`'s).

    Returns
    -------
    CurvingSensitivity
        ``.objectives[name].rows``, one elasticity a parameter; ``.as_dict()``.

    Raises
    ------
    railsym.AnalysisError
        No steady state on the curve.

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.NonlinearVehicle(railsym.load("wheelset_restrained"))  # the cone
    >>> curve = railsym.SteadyCurve(radius_m=600.0, cant_mm=0.0, speed=20.0)
    >>> found = railsym.curving_sensitivity(wheelset, curve, objectives=["attack"],
    ...                                     parameters=["restraint_yaw_stiffness"])
    >>> round(found.objectives["attack"].rows[0].elasticity, 4)
    -0.1406
    """
    objectives = list(objectives or OBJECTIVES)
    unknown = [o for o in objectives if o not in OBJECTIVES]
    if unknown:
        raise ParameterError(f"unknown curving objective {unknown[0]!r} ({', '.join(OBJECTIVES)})")
    solution = solution or steady_curving(nonlinear, curve)
    if solution.curve != curve:
        raise ParameterError("the solution given is of another curve than `curve`")
    if solution.method != "nonlinear":
        raise ParameterError("curving elasticities are of the nonlinear steady state")
    if not solution.converged:
        raise AnalysisError(f"no steady state to differentiate: {solution.reason}")
    start = time.perf_counter()
    vehicle = solution.vehicle
    derivatives = steady_derivatives(CurvingProblem(vehicle, curve), solution.q)
    chosen = _parameters(derivatives, parameters)
    summary = curve_objectives(curving_result(solution))
    out = {}
    for name in objectives:
        value = summary.value(name)
        if value is None:
            out[name] = ObjectiveSensitivity(name, None, "", (), summary.reason or "no value")
            continue
        out[name] = _objective(name, _candidates(name, vehicle, curve, derivatives),
                               derivatives, chosen)  # fmt: skip
    method = METHOD + (f"; {derivatives.differenced}" if derivatives.differenced else "")
    return CurvingSensitivity(
        vehicle.name, nonlinear.linear.parameter_set, curve, method, out,
        time.perf_counter() - start,
    )  # fmt: skip


def _parameters(derivatives, parameters):
    """Indices of the asked parameters among derivatives.names, checked."""
    names = list(derivatives.names)
    if parameters is None:
        return list(range(len(names)))
    for name in parameters:
        if name not in names:
            raise ParameterError(f"unknown parameter {name!r} (the model's or the creep law's)")
    return [names.index(n) for n in dict.fromkeys(parameters)]


@dataclass(frozen=True)
class _Candidates:
    """What the objective is the largest of: labels, values (the signed quantity under
    the absolute value where there is one), gradients (k, P) and whether |.| is taken."""

    labels: list
    values: np.ndarray
    gradients: np.ndarray
    absolute: bool


def _candidates(name, nonlinear, curve, derivatives) -> _Candidates:
    """The objective's candidates, as railsym.curving.results and studies.tradeoff
    .curve_objectives define them (a test holds the values equal)."""
    sign = curve.sign
    pairs = axles(nonlinear)
    if name == "attack":  # -sign * mean(yaw) [mrad]: each axle on its own body (offset 0)
        yaw, d_yaw = derivatives.pose[:, 4], derivatives.pose_gradient(4)
        ends = list(pairs.values())
        values = np.array([-sign * 0.5e3 * (yaw[a] + yaw[b]) for a, b in ends])
        gradients = np.array([-sign * 0.5e3 * (d_yaw[a] + d_yaw[b]) for a, b in ends])
        return _Candidates(list(pairs), values, gradients, True)
    side = nonlinear.contacts.side
    lateral, d_lateral = derivatives.output("lateral")
    y, dy = -side * lateral * 1e-3, -side[:, None] * d_lateral * 1e-3  # [kN], field side
    wheels = [k for pair in pairs.values() for k in pair]
    labels = [_wheel(nonlinear, k, sign) for k in wheels]
    if name == "sum_Y":
        outer = [a if side[a] == -sign else b for a, b in pairs.values()]
        inner = [b if side[a] == -sign else a for a, b in pairs.values()]
        return _Candidates(list(pairs), y[outer] - y[inner], dy[outer] - dy[inner], True)
    if name == "Y_over_Q":
        q, dq = (v * 1e-3 for v in derivatives.output("normal"))
        values = y / q
        gradients = (dy * q[:, None] - y[:, None] * dq) / q[:, None] ** 2
        return _Candidates(labels, values[wheels], gradients[wheels], True)
    values, gradients = _wear(derivatives)
    return _Candidates(labels, values[wheels], gradients[wheels], False)


def _wear(derivatives):
    """T gamma = |Fx xi_x| + |Fy xi_y| [N] per wheel and its gradient (a product at 0
    under |.| has none: NaN)."""
    total, gradient = 0.0, 0.0
    for force, creepage in (
        ("creep_longitudinal", "creepage_longitudinal"),
        ("creep_lateral", "creepage_lateral"),
    ):
        (f, df), (x, dx) = derivatives.output(force), derivatives.output(creepage)
        product = f * x
        slope = np.where(product == 0, np.nan, np.sign(product))[:, None]
        total = total + np.abs(product)
        gradient = gradient + slope * (df * x[:, None] + f[:, None] * dx)
    return total, gradient


def _wheel(nonlinear, k, sign):
    axle = nonlinear.parts.contacts[k].rpartition(".")[0]
    return f"{axle} {'outer' if nonlinear.contacts.side[k] == -sign else 'inner'} wheel"


def _objective(name, candidates, derivatives, chosen) -> ObjectiveSensitivity:
    """The largest candidate's value and elasticities, or why there are none. Candidates
    that tie with it (a fore-aft symmetric vehicle's two bogies, exactly) leave the
    largest differentiable in a parameter where their gradients agree, one-sided where
    they do not."""
    signed = np.sign(candidates.values) if candidates.absolute else np.ones(len(candidates.values))
    size = candidates.values * signed
    gradients = candidates.gradients * signed[:, None]
    top = int(np.argmax(size))
    value, at = float(size[top]), candidates.labels[top]
    tied = np.flatnonzero(value - size <= TIE * abs(value))
    why = "; ".join(derivatives.kinks)
    if not why and candidates.absolute and candidates.values[top] == 0:
        why = f"{at}: the quantity is 0 under its absolute value"
    if not why and value == 0:
        why = "the objective is 0: no elasticity"
    rows = [_row(derivatives, j, None if why else gradients[tied, j], value) for j in chosen]
    rows.sort(key=lambda r: -abs(r.elasticity) if r.elasticity is not None else 1.0)
    return ObjectiveSensitivity(name, value, at, tuple(rows), why,
                                _runner_up(candidates.labels, size, tied, top))  # fmt: skip


def _runner_up(labels, size, tied, top):
    """A note on the candidates that tie with the largest or come close to it, or ''."""
    others = [labels[k] for k in tied if k != top]
    if others:
        return (
            f"{', '.join(others)} ties with {labels[top]}: an elasticity is given where "
            "their gradients agree (where they differ the largest has a kink)"
        )
    rest = np.delete(size, top)
    if rest.size and size[top] - rest.max() <= NEAR * abs(size[top]):
        runner = labels[int(np.flatnonzero(size == rest.max())[0])]
        gap = 100 * (size[top] - rest.max()) / abs(size[top])
        return (
            f"{runner} is {gap:.2g} % below: the gradient holds while {labels[top]} "
            "stays the largest"
        )
    return ""


def _row(derivatives, j, gradients, value) -> CurvingElasticity:
    """Parameter j's row; `gradients` those of the tied largest candidates (None: the
    objective has no derivative)."""
    name, p = derivatives.names[j], float(derivatives.values[j])
    unit = derivatives.units[j]
    if name in derivatives.refused:
        return CurvingElasticity(name, p, unit, None, None, derivatives.refused[name])
    if gradients is None or not np.all(np.isfinite(gradients)):
        return CurvingElasticity(name, p, unit, None, None, "")
    low, high = (float(g * p / value) for g in (gradients.min(), gradients.max()))
    if high - low > AGREE * (1.0 + max(abs(low), abs(high))):
        note = f"kink: the tied candidates' elasticities differ, {low:+.4g} to {high:+.4g}"
        return CurvingElasticity(name, p, unit, None, None, note)
    gradient = float(gradients.mean())
    return CurvingElasticity(name, p, unit, gradient * p / value, gradient)
