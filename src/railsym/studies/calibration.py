"""Calibration: fit a declared set of uncertain parameters to target figures within stated
bounds, and report for every target what was reached and which figures conflict.

Targets (railsym.targets measures them) are damped frequencies of named modes, linear
critical speeds (also of primary or secondary hunting, also with one parameter scaled),
ratios of critical speeds under a scaled parameter, and one-sided 'stable up to' speeds.
The fit is a least-squares search in the logarithms of the free parameters, from several
starts, with the exact Jacobian. Published figures that are counts or statements (complex
pairs, no primary hunting, the onset mode, stability under parameter tolerances) are
checked, not fitted. Figures that cannot be met together stay unmet: the residuals say
so, and `conflicts` finds the smallest subsets that fail together.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import least_squares

from ..errors import ParameterError
from ..vehicle.vehicle import Vehicle
from .calibrated_set import calibrated_set
from .calibration_file import (
    DEFAULT_CALIBRATION,
    MAX_EXTENDS,
    MET_TOLERANCE,
    Calibration,
    Free,
    Published,
    Target,
    Tradeoff,
    bundled,
    find,
    for_model,
    load,
)
from .identifiability import AT_BOUND_LOG, Identifiability
from .identifiability import identify as identify_values
from .published_checks import ROBUST_CORNERS_MAX, Check, check, checks
from .targets import Probe, measure, one_sided

__all__ = [
    "Calibration",
    "CalibrationResult",
    "Check",
    "DEFAULT_CALIBRATION",
    "Free",
    "HOLD_WEIGHT",
    "MAX_CONFLICT_SIZE",
    "MAX_EXTENDS",
    "MET_TOLERANCE",
    "Objective",
    "ParameterError",
    "Published",
    "ROBUST_CORNERS_MAX",
    "Target",
    "TargetResult",
    "Tradeoff",
    "bundled",
    "calibrate",
    "calibrated_set",
    "check",
    "checks",
    "conflicts",
    "evaluate",
    "find",
    "for_model",
    "identifiability_of",
    "load",
    "tradeoff",
]


@dataclass
class TargetResult:
    target: Target
    reached: float | None
    residual: float | None  # relative
    tolerance: float = MET_TOLERANCE

    @property
    def met(self):
        if one_sided(self.target):
            return self.reached is None or self.reached >= self.target.value * (1 - self.tolerance)
        return bool(self.residual is not None and abs(self.residual) <= self.tolerance)

    def as_dict(self):
        t = self.target
        return {
            "label": t.name,
            "kind": t.kind,
            "parameter": t.parameter or None,
            "change": str(t.step) if t.change else None,
            "target": t.value,
            "unit": t.unit,
            "speed_km_h": t.speed_km_h or None,
            "reached": self.reached,
            "relative_residual": self.residual,
            "met": self.met,
            "source": t.source,
        }


def evaluate(vehicle, targets, *, tolerance=MET_TOLERANCE, probe=None):
    """What each target figure is for `vehicle` (frequencies in Hz, speeds in km/h)."""
    probe = probe or Probe(vehicle)
    results = []
    for t in targets:
        reached, _, _ = measure(probe, t)
        reached = None if reached is None else float(reached)
        residual = None if reached is None else (reached - t.value) / abs(t.value)
        if one_sided(t) and reached is None:
            residual = 0.0
        results.append(TargetResult(t, reached, residual, tolerance))
    return results


def _residual(target, value):
    """The weighted relative residual the fit sees (0 for a met one-sided target)."""
    if one_sided(target) and value >= target.value:
        return 0.0
    return target.weight * (value - target.value) / abs(target.value)


class Objective:
    """Weighted relative residuals of the targets and their exact Jacobian in log p,
    sharing one Probe per point."""

    def __init__(self, vehicle, targets, names):
        self.vehicle, self.targets, self.names = vehicle, targets, names
        index = {n: k for k, n in enumerate(vehicle.model.parameter_names)}
        self.columns = [index[n] for n in names]
        self._last = (None, None)

    def at(self, x):
        values = dict(zip(self.names, np.exp(x), strict=True))
        return Vehicle(self.vehicle.model, self.vehicle.params.with_values(values, "", "fitted"))

    def probe(self, x):
        key = np.asarray(x).tobytes()
        if self._last[0] != key:
            self._last = (key, Probe(self.at(x)))
        return self._last[1]

    def residuals(self, x):
        probe = self.probe(x)
        return np.array([_residual(t, measure(probe, t)[1]) for t in self.targets])

    def sensitivities(self, x):
        """(d(relative residual)/d(log p) of each target, unweighted, targets x free
        values; whether each target acts on the fit at x: a met one-sided one does not)."""
        probe = self.probe(x)
        rows, acting = [], []
        for t in self.targets:
            _, value, slope = measure(probe, t, gradient=True)
            rows.append(slope[self.columns] / abs(t.value))
            acting.append(not (one_sided(t) and value >= t.value))
        return np.array(rows).reshape(len(self.targets), len(self.names)), np.array(acting)

    def jacobian(self, x):
        rows, acting = self.sensitivities(x)
        weights = np.array([t.weight for t in self.targets], dtype=float) * acting
        return weights[:, None] * rows


def calibrate(
    vehicle,
    calibration: Calibration,
    *,
    samples=12,
    starts=2,
    seed=0,
    progress=None,
    also_from=(),
    identify=True,
) -> CalibrationResult:
    """Least-squares fit of the free parameters (log scale, within bounds) to the targets,
    from `vehicle` (at the published conditions): `samples` random points of the box are
    ranked, and local fits (exact Jacobian) start from the base values, from each of
    `also_from` (dicts of free values) and from the best `starts - 1` samples. With
    `identify`, the result says which fitted values the targets determine
    (railsym.studies.identifiability)."""
    vehicle, _ = calibration.at_conditions(vehicle)
    names, x0, lower, upper = _box(vehicle, calibration)
    objective = Objective(vehicle, calibration.targets, names)
    # The least stable mode can change between parameter regions, so a local fit from
    # the reconstructed values alone may chase the wrong mode: start also from the best
    # of a few reproducible random points in the (log) box.
    rng = np.random.default_rng(seed)
    candidates = [lower + (upper - lower) * rng.random(len(names)) for _ in range(samples)]
    costs = [float(np.sum(objective.residuals(x) ** 2)) for x in candidates]
    extra = [np.log([v[n] for n in names]) for v in also_from]
    begin = [x0, *extra] + [candidates[i] for i in np.argsort(costs)][: starts - 1]
    fit = _best_fit(objective, begin, (lower, upper), progress)
    probe = objective.probe(fit.x)  # the fitted point, measured once for the result
    identified = (
        identify_values(objective, fit.x, lower, upper, tolerance=calibration.tolerance)
        if identify
        else None
    )
    fitted = {
        n: (vehicle[n], float(v), f.low, f.high)
        for n, v, f in zip(names, np.exp(fit.x), calibration.free, strict=True)
    }
    return CalibrationResult(
        calibration,
        probe.vehicle.params,
        fitted,
        evaluate(probe.vehicle, calibration.targets, tolerance=calibration.tolerance, probe=probe),
        bool(fit.success),
        fit.message,
        probe=probe,
        identifiability=identified,
    )


def identifiability_of(vehicle, calibration: Calibration) -> Identifiability:
    """What the targets identify at `vehicle`'s own values of the free parameters (a
    fitted set read back, at the published conditions), without fitting again."""
    vehicle, _ = calibration.at_conditions(vehicle)
    names, _, lower, upper = _box(vehicle, calibration)
    x = np.log([vehicle[n] for n in names])
    objective = Objective(vehicle, calibration.targets, names)
    return identify_values(objective, x, lower, upper, tolerance=calibration.tolerance)


def _best_fit(objective, begin, bounds, progress):
    """The least-cost local fit (exact Jacobian, within `bounds` in log p) over the starts."""
    fit = None
    for x in begin:
        trial = least_squares(
            objective.residuals,
            x,
            jac=objective.jacobian,
            bounds=bounds,
            x_scale=1.0,
            max_nfev=100,
        )
        if fit is None or trial.cost < fit.cost:
            fit = trial
        if progress is not None:
            progress(1)
    return fit


def _box(vehicle, calibration):
    """Free names, the start and the bounds, in log p."""
    specs = {p.name: p for p in vehicle.model.parameter_specs}
    start = []
    for f in calibration.free:
        if f.parameter not in specs:
            raise ParameterError(f"calibration frees unknown parameter '{f.parameter}'")
        value = f.start or vehicle[f.parameter]
        if not 0 < f.low <= value <= f.high:
            raise ParameterError(
                f"calibration bounds of '{f.parameter}' [{f.low:g}, {f.high:g}] must "
                f"contain its value {value:g} (or give a start inside them)"
            )
        start.append(value)
    names = [f.parameter for f in calibration.free]
    lower = np.log([f.low for f in calibration.free])
    upper = np.log([f.high for f in calibration.free])
    return names, np.log(start), lower, upper


@dataclass
class CalibrationResult:
    calibration: Calibration
    params: object  # the fitted ParameterSet
    fitted: dict  # name -> (initial, fitted, low, high)
    targets: list  # TargetResult
    success: bool
    message: str
    probe: Probe | None = field(default=None, repr=False)  # the fitted point's measurements
    identifiability: Identifiability | None = field(default=None, repr=False)

    @property
    def at_bounds(self):
        """Fitted values within 0.1 % (in log p) of a bound."""
        return [
            n
            for n, (_, v, lo, hi) in self.fitted.items()
            if min(math.log(v / lo), math.log(hi / v)) < AT_BOUND_LOG
        ]

    @property
    def all_met(self):
        return all(t.met for t in self.targets)

    def unphysical(self):
        """Fitted values outside the physical range stated with wide bounds."""
        free = {f.parameter: f for f in self.calibration.free}
        return [n for n, (_, v, _, _) in self.fitted.items() if not free[n].physical(v)]

    def as_dict(self):
        free = {f.parameter: f for f in self.calibration.free}
        found = self.identifiability
        record = {
            "calibration": self.calibration.name,
            "model": self.calibration.model,
            "base": self.calibration.base,
            "output": self.calibration.output,
            "tolerance": self.calibration.tolerance,
            "fitted": {
                n: {
                    "initial": a,
                    "fitted": b,
                    "low": lo,
                    "high": hi,
                    "low_source": free[n].bound_source("low"),
                    "high_source": free[n].bound_source("high"),
                    "at_bound": n in self.at_bounds,
                    "physical": free[n].physical(b),
                    "identified": None if found is None else found.value(n).identified,
                }
                for n, (a, b, lo, hi) in self.fitted.items()
            },
            "targets": [t.as_dict() for t in self.targets],
            "all_met": self.all_met,
            "optimizer": self.message,
        }
        if found is not None:
            record["identifiability"] = found.as_dict()
        return record


MAX_CONFLICT_SIZE = 4  # subsets beyond this many targets: C(n, k) fits, too many to search


def conflicts(vehicle, calibration, result, *, samples=6, starts=2, largest=2, progress=None):
    """The smallest subsets of targets, of up to `largest` members, that no point of the
    box was found to meet together: each target the full fit left unmet, alone; then,
    among the targets met alone, subsets of two, three, ... members that hold a target
    the full fit left unmet and no smaller subset already found. Each fit starts from the
    base, the full fit, the fits of its members alone and random samples; a subset that
    fails is searched again with twice the effort before it is reported. A subset
    reported is a failed search (evidence, not a proof); one not reported was met."""
    if not 1 <= largest <= MAX_CONFLICT_SIZE:
        raise ParameterError(f"conflict subsets of 1 to {MAX_CONFLICT_SIZE} targets, not {largest}")
    best = {n: v for n, (_, v, _, _) in result.fitted.items()}

    def fit(targets, effort=1, also=()):
        part = replace(calibration, targets=list(targets))
        found = calibrate(
            vehicle,
            part,
            samples=samples * effort,
            starts=starts * effort,
            also_from=[best, *also],
            identify=False,
        )
        if progress is not None:
            progress(1)
        return found

    fitted = [t for t in calibration.targets if t.weight]
    alone = {t: fit([t]) for t in fitted}
    found = [([t], alone[t]) for t in fitted if not alone[t].all_met and not _met(result, t)]
    met_alone = [t for t in fitted if alone[t].all_met]
    for size in range(2, largest + 1):
        for subset in itertools.combinations(met_alone, size):
            if all(_met(result, t) for t in subset):
                continue
            if any(set(smaller) <= set(subset) for smaller, _ in found):
                continue
            starts_from = [_free_values(alone[t]) for t in subset]
            tried = fit(subset, 1, starts_from)
            if not tried.all_met:
                tried = fit(subset, 2, starts_from)
            if not tried.all_met:
                found.append((list(subset), tried))
    return found


def _free_values(fit_result):
    return {n: v for n, (_, v, _, _) in fit_result.fitted.items()}


def _met(result, target):
    return next(r.met for r in result.targets if r.target is target)


HOLD_WEIGHT = 10.0  # weight of the imposed target in a trade-off fit


def tradeoff(vehicle, calibration, result, *, samples=4, starts=2, progress=None):
    """Rows (imposed x, reached x, reached y) of the trade-off front: fits of the two
    targets with x imposed at each value (weighted to hold), from the full fit and the
    base. The published pair lies on or inside the front if the two can hold together."""
    spec = calibration.tradeoff
    x, y = calibration.target(spec.x), calibration.target(spec.y)
    best = {n: v for n, (_, v, _, _) in result.fitted.items()}
    rows = []
    for value in spec.values:
        held = replace(x, value=float(value), weight=HOLD_WEIGHT)
        part = replace(calibration, targets=[held, y])
        fit = calibrate(
            vehicle, part, samples=samples, starts=starts, also_from=[best], identify=False
        )
        rows.append((float(value), fit.targets[0].reached, fit.targets[1].reached))
        if progress is not None:
            progress(1)
    return rows
