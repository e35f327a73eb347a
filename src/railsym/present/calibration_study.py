"""A calibration's outcome as a reader needs it (railsym calibrate's text, page and JSON):
the targets reached or not, the checked statements, the fitted values against their
bounds, what the targets identify, and the conflicts and trade-off when asked."""

from __future__ import annotations

from dataclasses import dataclass

from .linear_sections import number_text
from .published import difference_text, target_text, value_text


@dataclass
class CalibrationStudy:
    """A calibration's outcome as a reader needs it: each target reached or not, the
    checked statements, the fitted values against their physical range, and (when asked)
    the conflicting subsets and a trade-off sweep."""

    result: object  # calibration.CalibrationResult
    checks: list
    conflicts: list | None = None
    tradeoff: list | None = None

    def _target_rows(self):
        for r in self.result.targets:
            t = r.target
            at = f" ({t.speed_km_h:g} km/h)" if t.kind == "frequency" else ""
            diff = difference_text(r) or ("met" if r.met else "")
            yield (
                f"{t.name}{at}",
                target_text(t),
                value_text(r.reached, t),
                diff,
                r.met,
            )

    def text_lines(self):
        lines = [f"{'target':<60} {'published':>12} {'reached':>16} {'difference':>11}  met"]
        for label, want, got, diff, met in self._target_rows():
            lines.append(f"{label[:60]:<60} {want:>12} {got:>16} {diff:>11}  {_yes(met)}")
        for c in self.checks:
            d = c.as_dict()
            lines.append(
                f"{d['label'][:60]:<60} {d['published'][:12]:>12} {d['railsym'][:16]:>16} "
                f"{'':>11}  {_yes(c.met)}"
            )
        lines.append("fitted:")
        unphysical = set(self.result.unphysical())
        for n, (a, b, lo, hi) in self.result.fitted.items():
            flag = "  (at bound)" if n in self.result.at_bounds else ""
            flag += "  (unphysical)" if n in unphysical else ""
            lines.append(f"  {n:<40} {a:>12.5g} -> {b:>12.5g}  [{lo:g}, {hi:g}]{flag}")
        found = self.result.identifiability
        if found is not None:
            lines.append(f"identifiability: {found.summary()}")
            lines += [f"  {v.parameter}: {v.reason}" for v in found.values]
        for subset, _ in self.conflicts or ():
            lines.append("conflict: " + " + ".join(t.name for t in subset))
        if not self.result.all_met:
            lines.append(
                "Not every target can be met within the bounds: the residuals above are "
                "the best compromise found, not forced."
            )
        return lines

    def markdown(self, set_file):
        cal = self.result.calibration
        lines = [
            f"# Calibration {cal.name} of {cal.model}",
            "",
            " ".join(cal.description.split()),
            "",
            f"Base set `{cal.base}`; fitted set `{set_file}`; a target is met within "
            f"{100 * cal.tolerance:g} %. Optimizer: {self.result.message}",
            "",
            "| target | published | reached | difference | met |",
            "|---|---|---|---|---|",
        ]
        for label, want, got, diff, met in self._target_rows():
            lines.append(f"| {label} | {want} | {got} | {diff} | {_yes(met)} |")
        lines += ["", "| checked (not fitted) | published | railsym | met |", "|---|---|---|---|"]
        for c in self.checks:
            d = c.as_dict()
            lines.append(f"| {d['label']} | {d['published']} | {d['railsym']} | {_yes(c.met)} |")
        lines += self._fitted_table()
        lines += identifiability_section(self.result)
        lines += self._bound_sources()
        if self.conflicts is not None:
            lines += ["", "## Conflicting targets", ""]
            if not self.conflicts:
                lines.append("No subset of one or two targets fails on its own.")
            for subset, fit in self.conflicts:
                reached = "; ".join(
                    f"{r.target.name}: {value_text(r.reached, r.target)}" for r in fit.targets
                )
                lines.append(f"- {' + '.join(t.name for t in subset)} (best: {reached})")
        if self.tradeoff:
            spec = cal.tradeoff
            lines += [
                "",
                f"## Trade-off: {spec.x} against {spec.y}",
                "",
                f"For each imposed {spec.x}, the best {spec.y} within the bounds (a fit of "
                "the two alone, the first held):",
                "",
                f"| imposed | reached {spec.x} | reached {spec.y} |",
                "|---|---|---|",
            ]
            lines += [
                f"| {v:g} | {number_text(x, 3)} | {number_text(y, 3)} |"
                for v, x, y in self.tradeoff
            ]
            lines += ["", "![trade-off](tradeoff.png)"]
        return "\n".join(lines) + "\n"

    def _fitted_table(self):
        free = {f.parameter: f for f in self.result.calibration.free}
        lines = [
            "",
            "| parameter | reconstruction | fitted | ratio | bounds | physical range | |",
            "|---|---|---|---|---|---|---|",
        ]
        for n, (a, b, lo, hi) in self.result.fitted.items():
            f = free[n]
            span = f"{f.physical_low:g} – {f.physical_high:g}" if f.physical_high else "—"
            ratio = f"{b / a:.3g}" if a else "—"
            flag = "at bound" if n in self.result.at_bounds else ""
            if not f.physical(b):
                flag = (flag + ", " if flag else "") + "unphysical"
            lines.append(
                f"| {n} | {a:.4g} | {b:.4g} | {ratio} | {lo:g} – {hi:g} | {span} | {flag} |"
            )
        return lines

    def _bound_sources(self):
        lines = ["", "Where each bound comes from:", ""]
        for f in self.result.calibration.free:
            lines.append(
                f"- **{f.parameter}** ({f.reason}): low {f.low:g}: {f.bound_source('low')}; "
                f"high {f.high:g}: {f.bound_source('high')}"
            )
        return lines

    def as_dict(self):
        out = dict(self.result.as_dict(), checks=[c.as_dict() for c in self.checks])
        if self.conflicts is not None:
            out["conflicts"] = [[t.name for t in subset] for subset, _ in self.conflicts]
        if self.tradeoff:
            spec = self.result.calibration.tradeoff
            out["tradeoff"] = [
                {"imposed": v, "x": x, "y": y, "x_label": spec.x, "y_label": spec.y}
                for v, x, y in self.tradeoff
            ]
        return out


def identifiability_section(result):
    """Markdown: which fitted values the targets identify (on a bound or not, by which
    targets), the rank of the targets' Jacobian, and the Jacobian itself."""
    found = result.identifiability
    if found is None:
        return []
    lines = [
        "",
        "## Which values the targets identify",
        "",
        "A value on a bound is set by the bound, not by the targets. For the others, the "
        "exact Jacobian of the targets at the fit (linearised across each value's bounds) "
        "says which targets move with each value and whether another value off its bounds "
        f"could do the same. The Jacobian has {found.summary()}.",
        "",
        "| parameter | fitted | bounds | on a bound | identified | why | fitted targets it "
        "moves by more than the tolerance across its bounds |",
        "|---|---|---|---|---|---|---|",
    ]
    for v in found.values:
        _, fitted, lo, hi = result.fitted[v.parameter]
        moved = "; ".join(f"{n} ({100 * c:+.0f} %)" for n, c in v.informed_by) or "none"
        lines.append(
            f"| {v.parameter} | {fitted:.4g} | {lo:g} – {hi:g} | {v.bound or 'no'} | "
            f"{_yes(v.identified)} | {v.reason} | {moved} |"
        )
    return lines + _sensitivity_rows(found)


def _sensitivity_rows(found):
    lines = [
        "",
        "The Jacobian: change of each target's relative residual per unit change of the "
        "logarithm of each value (about the % change of the target per % of the value); "
        "targets marked * do not act on the fit (weight 0, or a one-sided target met):",
        "",
        "| target | " + " | ".join(found.parameters) + " |",
        "|---|" + "---|" * len(found.parameters),
    ]
    for name, acting, row in zip(found.targets, found.fitted, found.sensitivity, strict=True):
        cells = " | ".join(f"{x:+.3f}" for x in row)
        lines.append(f"| {name}{'' if acting else ' *'} | {cells} |")
    return lines


def _yes(met):
    return "yes" if met else "NO"


def study_of(vehicle, cal, result, *, conflicts=None) -> CalibrationStudy:
    """The CalibrationStudy of `result`, a fit of `vehicle` to calibration `cal`: its
    checked statements, the smallest conflicting subsets up to size `conflicts` (where
    given and targets stay unmet), the trade-off where `cal` declares one."""
    from ..studies import calibration

    checks = calibration.checks(result.probe.vehicle, cal.published, probe=result.probe)
    found = CalibrationStudy(result, checks)
    if conflicts is not None and not result.all_met:
        found.conflicts = calibration.conflicts(vehicle, cal, result, largest=conflicts)
    if cal.tradeoff is not None:
        found.tradeoff = calibration.tradeoff(vehicle, cal, result)
    return found


def write_study(out, found, *, vehicle, cal) -> tuple:
    """Write the fitted set (cal.output.toml), calibration.md, calibration.json and the
    trade-off's figure into the output folder `out`: (the summary as JSON, as text)."""
    import json

    from ..studies.calibration import calibrated_set
    from ..vehicle.parameters import dumps
    from .plots import tradeoff_figure

    fitted, record = calibrated_set(found.result, vehicle.params)
    path = out.write_text(f"{cal.output}.toml", dumps(fitted, record))
    summary = out.write_text("calibration.md", found.markdown(path.name))
    if found.tradeoff:
        out.save_figure("tradeoff.png", tradeoff_figure(found.tradeoff, cal))
    out.write_text("calibration.json", json.dumps(found.as_dict(), indent=2) + "\n")
    text = "\n".join([f"calibration {cal.name} of {vehicle.name} from {cal.base} -> {path}",
                      *found.text_lines(), f"summary: {summary}"])  # fmt: skip
    return dict(found.as_dict(), file=str(path), summary=str(summary)), text
