"""Comparison with published figures: a calibration's targets, railsym's value for each
and the difference, and its checked statements, computed at the published conditions."""

from __future__ import annotations

from ..studies import calibration
from ..studies.targets import SEARCH_LIMIT_KMH, Probe


def published_calibration(model_name, name=None):
    """Published figures for a model: those of the calibration `name`, or of its first
    bundled calibration (if any)."""
    if name:
        return calibration.load(calibration.find(name, model_name))
    folder = calibration.bundled("x").parent
    for path in sorted(folder.glob(f"{model_name}_*.toml")):
        return calibration.load(path)
    return None


def published_section(vehicle, published):
    """The report's section comparing the vehicle with the published figures (none
    without a calibration for the model)."""
    cal = published_calibration(vehicle.name, published)
    if cal is None:
        return []
    lines = [
        "## Comparison with the published figures",
        "",
        f"Published figures: those of the calibration `{cal.name}` "
        f"(`{cal.path.split('/')[-1]}`), with their sources there. A figure the "
        "vehicle cannot reach is shown with its difference, not fitted by force.",
        "",
    ]
    return lines + comparison_table(vehicle, cal) + [""]


def published_comparison(vehicle, *, published=None):
    """The comparison table of the report, on its own (the README shows it for icf37)."""
    cal = published_calibration(vehicle.name, published)
    return [] if cal is None else comparison_table(vehicle, cal)


def comparison_table(vehicle, cal):
    """Markdown rows: each published figure, railsym's value and the difference (fitted
    targets), or what railsym finds (checked statements), computed at the published
    conditions (a note says which values of `params` that changed). The README's
    comparison table is this table for the default coach (a test checks)."""
    vehicle, changed = cal.at_conditions(vehicle)
    probe = Probe(vehicle)
    lines = []
    if changed:
        own = ", ".join(f"{n} {mine:g}" for n, mine, _ in changed)
        lines += [
            f"Computed at the published conditions ({cal.conditions_text()}), not at this "
            f"set's {own}: a figure is only comparable where it was published.",
            "",
        ]
    head = f"figure (at {cal.conditions_text()})" if cal.conditions else "figure"
    lines += [f"| {head} | published | railsym | difference |", "|---|---|---|---|"]
    for r in calibration.evaluate(vehicle, cal.targets, tolerance=cal.tolerance, probe=probe):
        t = r.target
        label = f"{t.name}, {t.speed_km_h:g} km/h" if t.kind == "frequency" else t.name
        reached = value_text(r.reached, t)
        lines.append(f"| {label} | {target_text(t)} | {reached} | {difference_text(r)} |")
    for c in calibration.checks(vehicle, cal.published, probe=probe):
        published = c.figure.text or f"{c.figure.value:g}"
        lines.append(
            f"| {c.figure.label} | {published} | {c.found} | {'' if c.met else 'differs'} |"
        )
    return lines


def target_text(target):
    """A target's published value with its unit."""
    return f"{target.value:g} {target.unit}".rstrip()


def value_text(value, target):
    """What railsym reached for a target, in its unit (a crossing may be missing)."""
    if value is None:
        return f"none up to {SEARCH_LIMIT_KMH:g} km/h"
    digits = {"Hz": 2, "km/h": 1, "%": 1}.get(target.unit, 3)
    return f"{value:.{digits}f} {target.unit}".rstrip()


def difference_text(result):
    """The difference from the published figure in %, or why there is none."""
    if result.reached is None:
        return "" if result.met else "no crossing in range"
    if result.target.kind == "stable_up_to":
        return "" if result.met else f"{100 * result.residual:+.0f} %"
    return f"{100 * result.residual:+.0f} %"
