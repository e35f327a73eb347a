"""The fitted parameter set as a file of its own: every fitted value with where it came
from (the calibration, its bounds, the reconstructed value, what identified it)."""

from __future__ import annotations

from dataclasses import replace


def calibrated_set(result, base):
    """The fitted parameter set as a file of its own: each fitted value says it was fitted
    (or, with wide bounds, inferred from published outputs), within which bounds and from
    what; the calibration record travels with it. `result`: a calibration.CalibrationResult."""
    cal = result.calibration
    met = sum(t.met for t in result.targets)
    free = {f.parameter: f for f in cal.free}
    values = dict(result.params.values)
    found = result.identifiability
    for n, fit in result.fitted.items():
        identity = "" if found is None else _identity_note(found.value(n), free[n])
        values[n] = replace(
            values[n],
            source=_fitted_source(cal, free[n], fit) + identity,
            basis="inferred" if cal.inferred else "fitted",
            confidence="",
        )
    return _written_set(result, base, values, met)


def _identity_note(identity, free):
    """What the written set says of a fitted value's identification: a value on a bound
    carries that bound's source, for the bound is what set it."""
    note = f"; {identity.reason}"
    if identity.bound:
        note += f"; the {identity.bound} bound: {free.bound_source(identity.bound)}"
    return note


def _fitted_source(cal, free, fit):
    """Where a fitted value came from, in the words the written set carries."""
    initial, fitted, lo, hi = fit
    if not cal.inferred:
        return (
            f"fitted by railsym calibrate ({cal.name}) within [{lo:g}, {hi:g}]; the "
            f"reconstructed value was {initial:g}"
        )
    physical = (
        ""
        if free.physical(fitted)
        else f"; OUTSIDE the physical range [{free.physical_low:g}, {free.physical_high:g}]"
    )
    head = (
        f"inferred from published outputs by railsym calibrate ({cal.name}) within wide "
        f"bounds [{lo:g}, {hi:g}], not data; "
    )
    if initial:
        return (
            head
            + f"the physical reconstruction has {initial:g} ({fitted / initial:.3g} x){physical}"
        )
    return head + f"the reconstruction has 0{physical}"


def _identified_text(result):
    """The description's words on identification: which values ended on a bound (set by
    it, not by the targets) and which others the targets do not identify."""
    found = result.identifiability
    if found is None:
        return ""
    text = ""
    if found.on_bounds:
        text += (
            f"; {len(found.on_bounds)} of them end on a bound, which sets them rather than "
            f"the targets ({', '.join(found.on_bounds)})"
        )
    loose = [n for n in found.not_identified if n not in found.on_bounds]
    if loose:
        text += f"; not identified by the targets: {', '.join(loose)}"
    return text


def _written_set(result, base, values, met):
    cal = result.calibration
    bounds = "wide bounds (an inference from outputs)" if cal.inferred else "physical bounds"
    description = (
        f"{' '.join(cal.description.split())} Written by 'railsym calibrate' from "
        f"'{cal.base}': {len(result.fitted)} parameters fitted within {bounds} "
        f"({', '.join(result.fitted)}){_identified_text(result)}; {met} of "
        f"{len(result.targets)} targets met within {100 * cal.tolerance:g} %, the others "
        f"reported with their residuals in [calibration] below, not forced. Base set: "
        f"{base.description}"
    )
    out = replace(
        result.params,
        name=cal.output,
        path="",
        values=values,
        description=description,
        title=f"{base.title}, calibrated ({cal.name})",
    )
    record = {
        "calibration": {
            "name": cal.name,
            "base": cal.base,
            "all_met": result.all_met,
            "target": [
                {k: v for k, v in t.as_dict().items() if v is not None} for t in result.targets
            ],
        }
    }
    return out, record
