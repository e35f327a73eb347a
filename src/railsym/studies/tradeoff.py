"""The stability-curving trade-off (railsym issue 33): the critical speed on straight
track (the linear one, or where asked the nonlinear one) against a curving objective,
over designs that scale named parameters.

A design is a set of factors on the varied parameters: with one parameter a geometric
sweep of `points` factors, with more a Latin hypercube of `points` designs, uniform in
the factors' logarithms (scipy.stats.qmc); the current set (every factor 1) is always
one of them. Per design: the critical speed (maximised), the linear one
(railsym.critical_speed) or with `nonlinear` the fold of the large stable cycles found
from a ramp's cycle, as `railsym study --nonlinear` states it (studies.nonlinear.FoldRows:
a design whose fold is not stated, or whose linear model has no Hopf point in the speed
range, has none), and, per named curve, the steady curving answer (railsym.curving: the nonlinear
equilibrium, or with `linear` K(V) q = F xi) summarised as the largest angle of attack,
T gamma, |Y/Q| and |sum Y| over axles and wheels and whether any wheel flanges; the
curving objective is the chosen one's worst over the curves (minimised). A value that
cannot be stated (a curve without a converged equilibrium, a vehicle stable or
unstable over the whole speed range, a fold not stated, a model without wheel loads for
Y/Q) is missing,
with the reason, never a number; such a design is on no front, and the front is said
to be among the designs that have both values.

The front is the non-dominated set (pareto_front): no other design is at least as good
in both objectives and better in one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..curving.curve import SteadyCurve
from ..curving.results import curving_result
from ..curving.steady import CurvingProblem, linear_curving, rigid_track_values, steady_curving
from ..errors import ParameterError
from ..hunting.fold import Search
from ..hunting.hopf import ContinuationError, require_jacobian
from ..linear.stability import check_range, critical_speed
from ..nonlinear.system import Contact, NonlinearVehicle
from ..units import KMH
from .nonlinear import FoldRows, refuse_table_parameters
from .study import _remote_row, executor

#: The curving objectives: the CurveObjectives field, the words and the unit.
OBJECTIVES = {
    "attack": ("attack_mrad", "largest angle of attack", "mrad"),
    "T_gamma": ("t_gamma_n", "largest wear number T gamma", "N"),
    "Y_over_Q": ("y_over_q", "largest |Y/Q|", "1"),
    "sum_Y": ("sum_y_kn", "largest |sum Y|", "kN"),
}
#: Each objective's sense: the critical speed is raised, the curving objective lowered.
SENSES = {"max": 1.0, "min": -1.0}
#: Which critical speed a trade-off raises, in words (its rows' key: <name>_critical_speed).
CRITICAL_SPEEDS = {
    "linear": "linear critical speed",
    "nonlinear": "nonlinear critical speed (fold from a ramp's cycle)",
}
#: Designs of one trade-off, and curves per design: each design is a critical-speed
#: search and a steady curving solve per curve (about 0.5 s for icf37 on profiles).
MAX_DESIGNS = 2000
MAX_CURVES = 10
MIN_POINTS = 2
#: The factors a parameter is scaled by, at most this far from 1 either way.
MAX_FACTOR = 1e3
#: The default speed range [m/s]: wider than the linear analyses' 400 km/h, below which
#: icf37's default set is stable throughout (its critical speed then no number).
SPEED_RANGE = (5 * KMH, 600 * KMH)


@dataclass(frozen=True)
class CurveObjectives:
    """One curve's steady curving answer in the objectives' terms; `reason` says why a
    value is None."""

    curve: SteadyCurve
    attack_mrad: float | None
    t_gamma_n: float | None
    y_over_q: float | None
    sum_y_kn: float | None
    flange_contact: bool | None
    reason: str = ""

    def value(self, objective):
        return getattr(self, OBJECTIVES[objective][0])

    def as_dict(self):
        c = self.curve
        return {
            "curve": curve_words(c),
            "attack_mrad": self.attack_mrad,
            "T_gamma_N": self.t_gamma_n,
            "Y_over_Q": self.y_over_q,
            "sum_Y_kN": self.sum_y_kn,
            "flange_contact": self.flange_contact,
            "missing": self.reason or None,
        }


def curve_words(c):
    return (
        f"R {c.radius_m:g} m, cant {c.cant_mm:.0f} mm, {c.speed / KMH:g} km/h "
        f"(deficiency {c.cant_deficiency_mm:.0f} mm)"
    )


def curve_short(c):
    return f"R {c.radius_m:g} m, cant {c.cant_mm:.0f} mm, {c.speed / KMH:g} km/h"


def curve_objectives(result) -> CurveObjectives:
    """The objectives of a Curving answer (railsym.curving.results.curving_result)."""
    curve = result.solution.curve
    if not result.converged:
        return CurveObjectives(curve, None, None, None, None, None, result.solution.reason)
    attack = max(abs(a.angle_of_attack_mrad) for a in result.axles)
    wheels = [w for a in result.axles for w in a.wheels.values()]
    if not wheels:
        why = "; ".join(result.notes) or "no wheel forces"
        return CurveObjectives(curve, attack, None, None, None, None, why)
    loaded = all(w.vertical_force_kn > 0 for w in wheels)
    return CurveObjectives(
        curve,
        attack,
        max(w.wear_number_n for w in wheels),
        max(abs(w.y_over_q) for w in wheels) if loaded else None,
        max(abs(a.sum_y_kn) for a in result.axles if a.sum_y_kn is not None),
        any(w.flange_contact for w in wheels),
        "" if loaded else "; ".join(result.notes) or "a wheel without load: no Y/Q",
    )


def curving_objectives(vehicle, curves, *, contact=None, linear=False, table=None) -> tuple:
    """CurveObjectives of `vehicle` on each of `curves`: steady_curving on the
    NonlinearVehicle of `contact` (railsym.nonlinear.system.Contact; None: the linear
    model's cone on a knife-edge rail), or with `linear` linear_curving. `table`: the
    contact's table where it is built already."""
    rigid = rigid_track_values(vehicle)  # set here, so that the curving builds it once
    if rigid:
        vehicle = vehicle.with_values(rigid, source="curving: laterally rigid track")
    nonlinear = NonlinearVehicle(vehicle) if contact is None else contact.on(vehicle, table=table)
    solve = linear_curving if linear else steady_curving
    return tuple(curve_objectives(curving_result(solve(nonlinear, c))) for c in curves)


def pareto_front(values, senses) -> np.ndarray:
    """Which rows no other row dominates, each column raised or lowered as its sense says:
    the designs worth choosing between.

    Parameters
    ----------
    values : array_like
        Designs x objectives.
    senses : sequence of {"max", "min"}
        One a column.

    Returns
    -------
    ndarray of bool
        True on the front; a row with a missing (NaN) value is on no front.

    Examples
    --------
    >>> import railsym
    >>> railsym.pareto_front([[1.0, 2.0], [2.0, 1.0], [0.5, 3.0]], ["max", "min"])
    array([False,  True, False])
    """
    a = np.asarray(values, dtype=float)
    if a.ndim != 2 or a.shape[1] != len(senses):
        raise ParameterError(f"pareto_front: {a.shape} values for {len(senses)} senses")
    unknown = [s for s in senses if s not in SENSES]
    if unknown:
        raise ParameterError(f"pareto_front: sense {unknown[0]!r}: choose max or min")
    better = a * np.array([SENSES[s] for s in senses])  # larger is better in every column
    known = np.all(np.isfinite(better), axis=1)
    candidates = better[known]
    front = known.copy()
    for i in np.nonzero(known)[0]:
        at_least = np.all(candidates >= better[i], axis=1)
        front[i] = not np.any(at_least & np.any(candidates > better[i], axis=1))
    return front


@dataclass(frozen=True)
class DesignRows:
    """What a design computes (picklable: a worker process runs it on the vehicle it
    rebuilds): the critical speed, the linear one over `speed_range` [m/s] or with
    `fold` (studies.nonlinear.FoldRows) the nonlinear one, and CurveObjectives on each
    curve, of the vehicle scaled by the row's factors."""

    curves: tuple
    contact: Contact | None = None
    table: object = None
    linear: bool = False
    speed_range: tuple = SPEED_RANGE
    fold: FoldRows | None = None

    def __call__(self, vehicle, factors) -> dict:
        design = vehicle.scaled(factors) if factors else vehicle
        curves = curving_objectives(
            design, self.curves, contact=self.contact, linear=self.linear, table=self.table
        )
        return {**self.stability(design), "curves": curves}

    def stability(self, design) -> dict:
        """The design's critical speed [m/s] (None where it cannot be stated), its
        status and the reason; with `fold` its row (FoldRows' columns) as well."""
        if self.fold is None:
            found = critical_speed(design, speed_range=self.speed_range, kinds=False)
            return {"critical_speed": found.critical_speed, "status": found.status,
                    "reason": "", "fold": None}  # fmt: skip
        said = self.fold(design, {})
        stated = said["status"] == "stated" and said["nonlinear_critical_speed_km_h"] is not None
        return {
            "critical_speed": said["nonlinear_critical_speed_km_h"] * KMH if stated else None,
            "status": said["status"],
            "reason": "" if stated else said["reason"],
            "fold": said,
        }


@dataclass(frozen=True)
class Design:
    """One design: its factors and parameter values, the critical speed [km/h] (the
    trade-off's: linear or nonlinear) or None with `status`, the curves' objectives, the
    curving objective (the worst over the curves) or None with `missing`, whether it is
    dominated (None: on no front for want of a value), and with the nonlinear critical
    speed the fold's row (studies.nonlinear.FoldRows: the Hopf point, the ramp, ...)."""

    factors: dict
    values: dict
    critical_speed_km_h: float | None
    status: str
    curves: tuple
    objective: float | None
    missing: str
    current: bool
    dominated: bool | None = None
    fold: dict | None = None

    def as_dict(self, critical="linear"):
        """The design's record; `critical` names its critical speed (CRITICAL_SPEEDS)."""
        out = {
            "factors": self.factors,
            "values": self.values,
            f"{critical}_critical_speed_km_h": self.critical_speed_km_h,
            "critical_speed_status": self.status,
            "objective": self.objective,
            "missing": self.missing or None,
            "current": self.current,
            "dominated": self.dominated,
            "curves": [c.as_dict() for c in self.curves],
        }
        return out if self.fold is None else out | {"fold": self.fold}

    def values_text(self, units):
        """The design's parameter values, short: 'primary_longitudinal_stiffness 3e+06 N/m'."""
        return ", ".join(f"{n} {v:.3g} {units.get(n, '')}".rstrip() for n, v in self.values.items())

    def worst_text(self):
        """Each curving measure's worst over the curves, where every curve states it."""
        measures = (("attack_mrad", "attack", ".2f", " mrad"),
                    ("t_gamma_n", "T gamma", ".0f", " N"), ("y_over_q", "|Y/Q|", ".2f", ""),
                    ("sum_y_kn", "|sum Y|", ".1f", " kN"))  # fmt: skip
        words = []
        for field_name, name, digits, unit in measures:
            values = [getattr(c, field_name) for c in self.curves]
            if all(v is not None for v in values):
                words.append(f"{name} {max(values):{digits}}{unit}")
        return ", ".join(words + ["flange contact"] * any(c.flange_contact for c in self.curves))


@dataclass(frozen=True)
class Tradeoff:
    """The designs of a trade-off (rows; the current set's `current`), which are on the
    front, and the notes that say what the front leaves out; `critical` which critical
    speed it raises (CRITICAL_SPEEDS), with the nonlinear one the fold's settings
    (FoldRows.describe)."""

    model: str
    parameter_set: str
    objective: str
    vary: dict
    curves: tuple
    method: str
    rows: tuple
    notes: tuple
    critical: str = "linear"
    fold: dict | None = None

    @property
    def critical_words(self):
        """'linear critical speed', or the nonlinear one's words with its method."""
        return CRITICAL_SPEEDS[self.critical]

    @property
    def front(self):
        """The designs on the front, by critical speed."""
        return sorted((r for r in self.rows if r.dominated is False), key=_speed_key)

    @property
    def current(self):
        return next(r for r in self.rows if r.current)

    def dominating(self, row):
        """The designs that dominate `row`: as fast and as low, and faster or lower."""
        if row.missing:
            return []
        speed, value = row.critical_speed_km_h, row.objective
        return [
            r
            for r in self.rows
            if not r.missing
            and r.critical_speed_km_h >= speed
            and r.objective <= value
            and (r.critical_speed_km_h > speed or r.objective < value)
        ]

    def text(self, units) -> str:
        """The front, the current set and where it lies (`units` {parameter: unit})."""
        _, words, unit = OBJECTIVES[self.objective]
        lines = [f"{self.method} curving; objective: {words} [{unit}] (lower), "
                 f"{self.critical_words} (higher); front: {len(self.front)} of {len(self.rows)} "
                 "designs"]  # fmt: skip
        if self.fold is not None:
            lines.append(f"nonlinear critical speed on {self.fold['contact_words']}")
        for r in self.front:
            mark = "  <- current set" if r.current else ""
            lines.append(f"  {r.values_text(units)}: {r.critical_speed_km_h:.1f} km/h, "
                         f"{r.objective:.3g} {unit} ({r.worst_text()}){mark}")  # fmt: skip
        current = self.current
        if current.missing:
            lines.append(f"current set: {current.missing}")
        elif current.dominated:
            lines.append(f"current set ({current.critical_speed_km_h:.1f} km/h, "
                         f"{current.objective:.3g} {unit}): dominated by "
                         f"{len(self.dominating(current))} designs")  # fmt: skip
        else:
            lines.append("current set: on the front")
        return "\n".join(lines + [f"note: {n}" for n in self.notes])

    def as_dict(self):
        field, words, unit = OBJECTIVES[self.objective]
        out = {
            "model": self.model,
            "parameter_set": self.parameter_set,
            "objectives": {
                f"{self.critical}_critical_speed_km_h": "max",
                "curving": {"name": self.objective, "what": words, "unit": unit, "sense": "min"},
            },
            "curving_method": self.method,
            "vary": {n: list(r) for n, r in self.vary.items()},
            "curves": [curve_words(c) for c in self.curves],
            "rows": [r.as_dict(self.critical) for r in self.rows],
            "front": [self.rows.index(r) for r in self.front],
            "notes": list(self.notes),
        }
        return out if self.fold is None else out | {"fold": self.fold}


def _speed_key(row):
    return row.critical_speed_km_h


def design_factors(vary, points, *, seed=0) -> list:
    """The designs' factors ({name: factor} each): one parameter a geometric sweep of
    `points` factors, more a Latin hypercube of `points` uniform in log-factor; the
    current set (all factors 1) added where it is not one of them (first, or in its
    place in a sweep)."""
    names = list(vary)
    low, high = (np.array([vary[n][k] for n in names], dtype=float) for k in (0, 1))
    if len(names) == 1:
        factors = np.geomspace(low[0], high[0], points)[:, None]
    else:
        from scipy.stats import qmc

        u = qmc.LatinHypercube(d=len(names), seed=seed).random(points)
        factors = low * (high / low) ** u
    factors[np.isclose(factors, 1.0, rtol=1e-12, atol=0.0)] = 1.0  # a sweep through 1
    rows = [dict(zip(names, map(float, f), strict=True)) for f in factors]
    if not any(all(v == 1.0 for v in r.values()) for r in rows):
        rows.insert(0, {n: 1.0 for n in names})
    if len(names) == 1:
        rows.sort(key=lambda r: r[names[0]])
    return rows


def check_inputs(vehicle, *, vary, points, curves, objective, contact=None, nonlinear=None):
    """Every input of a trade-off checked before any design runs (ParameterError, one
    line naming the value): the varied parameters and their factor ranges (the scaled
    ends in the parameters' domains), the count of designs, the curves, the objective,
    and the nonlinear critical speed's contact (check_fold)."""
    if not isinstance(vary, dict) or not vary:
        raise ParameterError("a trade-off varies at least one parameter: vary={name: (low, high)}")
    names = vehicle.model.parameter_names
    for name, ends in vary.items():
        if name not in names:
            raise ParameterError(f"vary {name!r}: model '{vehicle.name}' has no such parameter")
        _check_factors(name, ends)
        for factor in ends:
            vehicle.scaled({name: factor})  # the scaled ends inside the parameter's domain
    if contact is not None:
        refuse_table_parameters(contact, list(vary), "vary")
    if not (isinstance(points, int) and MIN_POINTS <= points <= MAX_DESIGNS):
        raise ParameterError(f"points must be a whole number from {MIN_POINTS} to "
                             f"{MAX_DESIGNS}, got {points!r}")  # fmt: skip
    if not isinstance(curves, list | tuple) or not 1 <= len(curves) <= MAX_CURVES:
        raise ParameterError(f"curves: give 1 to {MAX_CURVES} SteadyCurves, got {curves!r}")
    for curve in curves:
        if not isinstance(curve, SteadyCurve):
            raise ParameterError(f"curves: {curve!r} is not a SteadyCurve")
    if objective not in OBJECTIVES:
        raise ParameterError(f"objective {objective!r}: choose one of {', '.join(OBJECTIVES)}")
    if nonlinear is not None:
        check_fold(vehicle, nonlinear, vary)


def check_fold(vehicle, nonlinear, vary):
    """What no design's fold could run on, refused: a contact (`nonlinear`) without
    profiles (the fold is the flange-bounded cycles'), a varied value the profiles' table
    gives, a creep law with no Jacobian at rest (no Hopf point to start from)."""
    if not isinstance(nonlinear, Contact) or nonlinear.profiles is None:
        raise ParameterError(
            "nonlinear: the nonlinear critical speed needs a Contact on profiles (the fold "
            f"of the flange-bounded cycles), got {nonlinear!r}"
        )
    refuse_table_parameters(nonlinear, list(vary), "vary")
    try:
        require_jacobian(nonlinear.on(vehicle))
    except ContinuationError as exc:
        raise ParameterError(str(exc)) from None


def check_curving(vehicle, curves, *, contact=None, linear=False):
    """What the curving would refuse at its first design, refused now (a dry run's
    check): the contact on this model (a saturating law needs wheel loads), and for the
    nonlinear curving each axle on its own body (railsym.curving.steady)."""
    nonlinear = NonlinearVehicle(vehicle) if contact is None else contact.on(vehicle)
    if not linear:
        CurvingProblem(nonlinear, curves[0])


def _check_factors(name, ends):
    try:
        low, high = (float(x) for x in ends)
    except (TypeError, ValueError):
        raise ParameterError(f"vary {name}: give (low, high) factors, got {ends!r}") from None
    if not (math.isfinite(low) and math.isfinite(high) and 0 < low < high):
        raise ParameterError(f"vary {name}: factors {low:g}:{high:g} must be positive and "
                             "increasing (low < high)")  # fmt: skip
    if low < 1 / MAX_FACTOR or high > MAX_FACTOR:
        raise ParameterError(f"vary {name}: factors {low:g}:{high:g} reach beyond "
                             f"1/{MAX_FACTOR:g} .. {MAX_FACTOR:g}")  # fmt: skip


def tradeoff(
    vehicle,
    *,
    vary,
    curves,
    points=9,
    contact=None,
    objective="T_gamma",
    speed_range=SPEED_RANGE,
    seed=0,
    linear=False,
    workers=None,
    refine=None,
    nonlinear=None,
    search=None,
) -> Tradeoff:
    """The trade-off between the critical speed and a curving objective over designs that
    scale named parameters, with its Pareto front and where the current set lies.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle at its current set.
    vary : dict
        {name: (low_factor, high_factor)}, the designs' range.
    curves : sequence of SteadyCurve
        The curves the objective is taken in.
    points : int
        Designs per parameter.
    contact : Contact, optional
        The profiles and creep law the curves are run on (default the cone).
    objective : {"T_gamma", "attack", "Y_over_Q", "sum_Y"}
        The curving objective.
    speed_range : tuple of float
        Where the critical speed is sought [m/s].
    seed : int
        The sample's seed (two or more parameters).
    linear : bool
        Linear curving instead of the nonlinear equilibrium.
    workers : int, optional
        Local processes.
    refine : int, optional
        Rounds of designs added about the front.
    nonlinear : Contact, optional
        The critical speed is the nonlinear one on that contact (the fold).
    search : Search, optional
        How the fold is found.

    Returns
    -------
    Tradeoff
        ``.rows`` the designs, ``.front``, ``.current``, ``.as_dict()``.

    Raises
    ------
    railsym.InputError
        An unknown parameter, a range off its domain.

    Examples
    --------
    >>> import railsym
    >>> curve = railsym.SteadyCurve(radius_m=600.0, cant_mm=0.0, speed=20.0)
    >>> found = railsym.tradeoff(railsym.load("wheelset_restrained"), curves=[curve],
    ...                          vary={"restraint_yaw_stiffness": (0.5, 2.0)}, points=3,
    ...                          objective="attack", speed_range=(1, 200))
    >>> len(found.rows), found.current.dominated
    (3, False)
    """
    check_inputs(vehicle, vary=vary, points=points, curves=curves, objective=objective,
                 contact=contact, nonlinear=nonlinear)  # fmt: skip
    check_range(speed_range)
    evaluate = _design_rows(vehicle, vary, curves=curves, contact=contact, linear=linear,
                            speed_range=speed_range, nonlinear=nonlinear,
                            search=search)  # fmt: skip
    factors = design_factors(vary, points, seed=seed)
    results = _evaluate(vehicle, evaluate, factors, workers)
    rows = [_design(vehicle, f, r, objective) for f, r in zip(factors, results, strict=True)]
    for step in _refinement_steps(vary, points, refine):
        added = _around_front(vary, rows, _on_front(rows), step)
        if not added:
            break
        results = _evaluate(vehicle, evaluate, added, workers)
        rows += [_design(vehicle, f, r, objective) for f, r in zip(added, results, strict=True)]
    rows = [
        replace(r, dominated=None if r.missing else not on)
        for r, on in zip(rows, _on_front(rows), strict=True)
    ]
    return Tradeoff(
        vehicle.name,
        vehicle.parameter_set,
        objective,
        {n: tuple(float(x) for x in e) for n, e in vary.items()},
        tuple(curves),
        "linear" if linear else "nonlinear",
        tuple(rows),
        _notes(rows, sampled=len(vary) > 1),
        "linear" if evaluate.fold is None else "nonlinear",
        None if evaluate.fold is None else evaluate.fold.describe()["nonlinear"],
    )


def _design_rows(vehicle, vary, *, curves, contact, linear, speed_range, nonlinear, search):
    """The DesignRows of a trade-off: the profiles' table built once where no design
    changes it; with `nonlinear` the fold's FoldRows over `speed_range`."""
    table = None
    if contact is not None and contact.profiles is not None and "rolling_radius" not in vary:
        table = contact.profiles.table(vehicle)
    if search is not None and nonlinear is None:
        raise ParameterError("search: the fold's search needs nonlinear (its Contact)")
    fold = None
    if nonlinear is not None:
        fold = FoldRows(contact=nonlinear, speed_range=tuple(speed_range), how=search or Search())
    return DesignRows(tuple(curves), contact, table, linear, tuple(speed_range), fold)


#: Rounds of refinement about the front of a sampled design, each with half the step.
REFINE_ROUNDS = 3


def _refinement_steps(vary, points, refine):
    """The log-factor steps of the refinement rounds: the sample's spacing, halved each
    round."""
    rounds = (REFINE_ROUNDS if len(vary) > 1 else 0) if refine is None else int(refine)
    if not 0 <= rounds <= 10:
        raise ParameterError(f"refine must be 0 to 10 rounds, got {refine!r}")
    spacing = 1.0 / max(points, 2) ** (1.0 / len(vary))  # of the unit cube in log-factor
    return [spacing / 2**k for k in range(rounds)]


def _on_front(rows):
    return pareto_front(
        [[_number(r.critical_speed_km_h), _number(r.objective)] for r in rows], ("max", "min")
    )


def _around_front(vary, rows, front, step):
    """New designs about the front's (each parameter +-step of its log range, within the
    range) and between neighbours along it (their geometric mean); none already run."""
    names = list(vary)
    low = np.log([vary[n][0] for n in names])
    span = np.log([vary[n][1] for n in names]) - low
    ahead = sorted((r for r, on in zip(rows, front, strict=True) if on), key=_speed_key)
    points = [np.log([r.factors[n] for n in names]) for r in ahead]
    candidates = [(a + b) / 2 for a, b in zip(points[:-1], points[1:], strict=True)]
    for p in points:
        for k in range(len(names)):
            for sign in (-1.0, 1.0):
                q = p.copy()
                q[k] = np.clip(q[k] + sign * step * span[k], low[k], low[k] + span[k])
                candidates.append(q)
    seen = {tuple(np.round(np.log([r.factors[n] for n in names]), 9)) for r in rows}
    out = []
    for q in candidates:
        key = tuple(np.round(q, 9))
        if key not in seen:
            seen.add(key)
            out.append(dict(zip(names, map(float, np.exp(q)), strict=True)))
    return out[: max(0, MAX_DESIGNS - len(rows))]


def _evaluate(vehicle, evaluate, factors, workers):
    """Each design's DesignRows answer: the current set's first here where it is one (a
    model or contact no design could run is refused before the rest), then the others,
    on `workers`."""
    first = next((k for k, f in enumerate(factors) if all(v == 1.0 for v in f.values())), None)
    answers = {} if first is None else {first: evaluate(vehicle, factors[first])}
    rest = [k for k in range(len(factors)) if k != first]
    pool = executor(workers, None)
    try:
        if pool is None:
            got = [evaluate(vehicle, factors[k]) for k in rest]
        else:
            size = max(1, min(CHUNK, len(rest) // (4 * workers)))
            chunks = [[factors[k] for k in rest[i : i + size]] for i in range(0, len(rest), size)]
            n = len(chunks)
            parts = pool.map(_remote_row, [vehicle.name] * n, [vehicle.params] * n, chunks,
                             [_Chunk(evaluate)] * n)  # fmt: skip
            got = [answer for part in parts for answer in part]
    finally:
        if pool is not None:
            pool.close()
    answers.update(zip(rest, got, strict=True))
    return [answers[k] for k in range(len(factors))]


#: The most designs a worker takes at once: the contact table travels once per chunk.
CHUNK = 10


@dataclass(frozen=True)
class _Chunk:
    """DesignRows on each of a chunk of designs (picklable, as DesignRows)."""

    evaluate: DesignRows

    def __call__(self, vehicle, chunk):
        return [self.evaluate(vehicle, factors) for factors in chunk]


def _design(vehicle, factors, answer, objective) -> Design:
    speed = answer["critical_speed"]
    critical = "critical speed" if answer["fold"] is None else "nonlinear critical speed"
    status, reason = answer["status"], answer["reason"]
    why = reason if reason.startswith(status) else f"{status}: {reason}" if reason else status
    missing = [] if speed is not None else [f"{critical}: {why}"]
    values = [c.value(objective) for c in answer["curves"]]
    missing += [
        f"{objective} on {curve_words(c.curve)}: {c.reason or 'not given'}"
        for c, v in zip(answer["curves"], values, strict=True)
        if v is None
    ]
    worst = None if any(v is None for v in values) else float(max(values))
    return Design(
        factors=dict(factors),
        values={n: float(vehicle[n] * f) for n, f in factors.items()},
        critical_speed_km_h=None if speed is None else speed / KMH,
        status=answer["status"],
        curves=answer["curves"],
        objective=worst,
        missing="; ".join(missing),
        current=all(f == 1.0 for f in factors.values()),
        fold=answer["fold"],
    )


def _number(value):
    return np.nan if value is None else value


def _notes(rows, sampled):
    """What the front leaves out; `sampled`: a Latin hypercube's, not a searched front."""
    notes = []
    left = [r for r in rows if r.missing]
    if left:
        notes.append(
            f"{len(left)} of {len(rows)} designs lack a value and are on no front (the front "
            f"is among the designs that have both); the first: {left[0].missing}"
        )
    if sampled:
        notes.append(
            "the front of a sampled design refined about its front (designs added around "
            "and between its points, REFINE_ROUNDS rounds): no design run dominates its "
            "points, but one not run may"
        )
    return tuple(notes)
