"""The stability-curving trade-off drawn and tabled (railsym.studies.tradeoff): each
design a point, its critical speed (linear or nonlinear, as the axis says) across and
the curving objective up, the front
joined and labelled with its parameter values, the dominated designs faded, the current
set marked; a design without both values is counted in the note, not drawn."""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass

import numpy as np

from .figures import pyplot


def value_text(row, units):
    """The design's parameter values, short: 'primary_longitudinal_stiffness 3e+06 N/m'."""
    return row.values_text(units)


def figure(found, *, units, title):
    """The designs in the (critical speed, objective) plane (module docstring); `units`
    {parameter: unit} for the labels."""
    from ..studies.tradeoff import OBJECTIVES, curve_words

    _, words, unit = OBJECTIVES[found.objective]
    fig, ax = pyplot().subplots(figsize=(9, 6.5), layout="constrained")
    drawn = [r for r in found.rows if not r.missing]
    faded = [r for r in drawn if r.dominated]
    ax.plot([r.critical_speed_km_h for r in faded], [r.objective for r in faded], "o",
            color="0.6", alpha=0.35, ms=5, label="dominated design")  # fmt: skip
    front = found.front
    ax.plot([r.critical_speed_km_h for r in front], [r.objective for r in front], "o-",
            color="C0", ms=6, label="front (non-dominated)")  # fmt: skip
    names = list(found.vary)
    for r in _labelled(front):
        label = ", ".join(f"{r.values[n]:.3g}" for n in names)
        ax.annotate(label, (r.critical_speed_km_h, r.objective), fontsize=8, xytext=(6, -10),
                    textcoords="offset points", color="C0")  # fmt: skip
    current = found.current
    if not current.missing:
        ax.plot(current.critical_speed_km_h, current.objective, "*", color="C3", ms=16,
                label="current set" + ("" if current.dominated else " (on the front)"))  # fmt: skip
    ax.set_xlabel(f"{found.critical_words} [km/h] (higher is better)")
    ax.set_ylabel(f"{words} [{unit}], worst over the curves (lower is better)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    curves = "; ".join(curve_words(c) for c in found.curves)
    labels = ", ".join(f"{n} [{units.get(n, '')}]" for n in names)
    note = f"{found.method} curving on {curves}\nfront points labelled with {labels}"
    if found.fold is not None:
        note += f"\nnonlinear critical speed on {found.fold['contact_words']}"
    left = len(found.rows) - len(drawn)
    if left:
        note += f"\n{left} of {len(found.rows)} designs lack a value and are not drawn"
    fig.suptitle(f"{title}\n{note}", fontsize=10)
    return fig


def _labelled(front, most=8):
    """At most `most` front points labelled, spread evenly along the front as drawn (by
    its length in the plane, each axis scaled to its span: a refined front crowds its
    points where it bends, and labels spread by count would pile up there)."""
    if len(front) <= most:
        return front
    xy = np.array([[r.critical_speed_km_h, r.objective] for r in front], dtype=float)
    span = np.ptp(xy, axis=0)
    xy = xy / np.where(span > 0, span, 1.0)
    along = np.r_[0.0, np.cumsum(np.hypot(*np.diff(xy, axis=0).T))]
    marks = np.linspace(0.0, along[-1], most)
    picked = sorted({int(np.argmin(np.abs(along - m))) for m in marks})
    return [front[k] for k in picked]


#: With the nonlinear critical speed, the fold's columns (studies.nonlinear.FoldRows)
#: after the curves': its linear model's, the Hopf point, the search's verdict.
FOLD_COLUMNS = ("linear_critical_speed_zero_amplitude_km_h", "hopf_speed_km_h", "status")


def table_csv(found) -> str:
    """One row per design: its factors and values, both objectives (the critical speed
    named linear or nonlinear), each curve's, whether it is dominated, and with the
    nonlinear critical speed the fold's columns (empty where a value is missing, with
    the reason)."""
    names = list(found.vary)
    curve_columns = ["attack_mrad", "T_gamma_N", "Y_over_Q", "sum_Y_kN", "flange_contact"]
    fold = FOLD_COLUMNS if found.fold is not None else ()
    header = [f"{n}_factor" for n in names] + names
    header += [f"{found.critical}_critical_speed_km_h", f"{found.objective}_worst", "current",
               "dominated"]  # fmt: skip
    header += [f"curve{k + 1}_{c}" for k in range(len(found.curves)) for c in curve_columns]
    header += [f"fold_{c}" for c in fold]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([*header, "missing"])
    for r in found.rows:
        cells = [r.factors[n] for n in names] + [r.values[n] for n in names]
        cells += [r.critical_speed_km_h, r.objective, r.current, r.dominated]
        cells += [x for c in r.curves for x in _curve_cells(c, curve_columns)]
        cells += [r.fold[c] for c in fold]
        writer.writerow([_cell(x) for x in cells] + [r.missing])
    return out.getvalue()


def _curve_cells(curve, columns):
    d = curve.as_dict()
    return [d[k] for k in columns]


def _cell(x):
    if x is None:
        return ""
    return f"{x:.6g}" if isinstance(x, float) else str(x)


# -- the report's section ---------------------------------------------------------------

#: The most front points the report's table lists (spread along the front as drawn).
REPORT_FRONT_ROWS = 12


@dataclass(frozen=True, kw_only=True)
class TradeoffOptions:
    """The report's trade-off section (railsym.studies.tradeoff.tradeoff): the factor
    ranges of the varied parameters ({name: (low, high)}), the curves (SteadyCurve), the
    curving objective, the designs and the curves' contact (railsym.nonlinear.system.Contact)."""

    vary: dict
    curves: tuple
    contact: object
    objective: str = "T_gamma"
    points: int = 9

    @classmethod
    def checked(cls, vehicle, *, vary, curves, profiles):
        """The section's options on the report's curving contact (railsym curving's
        defaults, present.curving.CurvingOptions) of `profiles`, every input checked
        before the report starts."""
        from ..nonlinear.system import Contact
        from ..studies.tradeoff import check_curving, check_inputs
        from .curving import CurvingOptions

        curving = CurvingOptions()
        contact = Contact(profiles=profiles, creep=curving.creep, friction=curving.friction,
                          surface=None, smoothing=curving.smoothing)  # fmt: skip
        options = cls(vary=vary, curves=tuple(curves), contact=contact)
        check_inputs(vehicle, vary=vary, points=options.points, curves=options.curves,
                     objective=options.objective, contact=contact)  # fmt: skip
        check_curving(vehicle, options.curves, contact=contact)
        return options


def tradeoff_section(vehicle, options, figures, *, speed_range):
    """Markdown lines of the section (its figure into `figures`); [] without it. The
    critical speed is the report's (its vehicle over its `speed_range` [m/s])."""
    if options is None:
        return []
    from ..studies.tradeoff import OBJECTIVES, curve_words, tradeoff

    found = tradeoff(vehicle, vary=options.vary, curves=list(options.curves),
                     contact=options.contact, objective=options.objective,
                     points=options.points, speed_range=tuple(speed_range))  # fmt: skip
    units = {n: vehicle.model.spec(n).unit for n in found.vary}
    figures["tradeoff.png"] = figure(found, units=units, title=f"{vehicle.name}: stability "
                                     f"against curving\n{options.contact.words()}")  # fmt: skip
    _, words, unit = OBJECTIVES[found.objective]
    curves = "; ".join(curve_words(c) for c in found.curves)
    ranges = ", ".join(f"{n} {low:g} to {high:g} times" for n, (low, high) in found.vary.items())
    lines = [
        "## Stability against curving",
        "",
        f"The report's {found.critical_words} on straight track (higher is better) against "
        f"the {words} in the curves {curves} (the worst over the curves, lower is better; "
        f"{found.method} curving on "
        f"{options.contact.words()}), over {len(found.rows)} designs scaling {ranges} "
        "(`railsym tradeoff`; docs/stability-curving.md). The Pareto front: the designs no "
        f"other design beats in both; {len(found.front)} of {len(found.rows)} designs.",
        "",
        _where_current(found, units, unit),
        "",
    ]
    lines += _front_table(found, units, unit)
    for note in found.notes:
        lines += [f"Note: {note}.", ""]
    return lines + ["![stability against curving](tradeoff.png)", ""]


def _where_current(found, units, unit):
    """Where the current set lies: on the front, dominated (by how many, the fastest and
    the lowest of them), or without a value (why)."""
    current = found.current
    if current.missing:
        return f"The current set has no place in the plane: {current.missing}."
    here = f"The current set ({current.critical_speed_km_h:.1f} km/h, {current.objective:.3g}"
    here += f" {unit})"
    if not current.dominated:
        front = found.front
        k = front.index(current)
        said = [f"{here} is on the front: no design run is as fast and as low and better in one"]
        if k > 0:
            said.append(f"the next slower front point: {_point(front[k - 1], units, unit)}")
        if k + 1 < len(front):
            said.append(f"the next faster: {_point(front[k + 1], units, unit)}")
        return "; ".join(said) + "."
    better = found.dominating(current)
    fastest = max(better, key=lambda r: r.critical_speed_km_h)
    lowest = min(better, key=lambda r: r.objective)
    said = [f"{here} is dominated by {len(better)} of {len(found.rows)} designs; the fastest "
            f"of them: {_point(fastest, units, unit)}"]  # fmt: skip
    if lowest is not fastest:
        said.append(f"the lowest: {_point(lowest, units, unit)}")
    return "; ".join(said) + "."


def _point(row, units, unit):
    return (f"{value_text(row, units)} ({row.critical_speed_km_h:.1f} km/h, "
            f"{row.objective:.3g} {unit})")  # fmt: skip


def _front_table(found, units, unit):
    """The front, by critical speed (at most REPORT_FRONT_ROWS points spread along it)."""
    from ..studies.tradeoff import OBJECTIVES

    words = OBJECTIVES[found.objective][1]
    front = found.front
    shown = _labelled(front, most=REPORT_FRONT_ROWS)
    names = list(found.vary)
    head = " | ".join(f"{n} [{units.get(n, '')}]" for n in names)
    lines = [f"| {head} | {found.critical} critical speed [km/h] | {words} [{unit}] | "
             "largest attack [mrad] | flange contact | design |",
             "|" + "---|" * (len(names) + 5)]  # fmt: skip
    for r in shown:
        cells = [f"{r.values[n]:.3g}" for n in names]
        attack = max(c.attack_mrad for c in r.curves)
        flange = "yes" if any(c.flange_contact for c in r.curves) else "no"
        cells += [f"{r.critical_speed_km_h:.1f}", f"{r.objective:.3g}", f"{attack:.2f}", flange,
                  "current set" if r.current else ""]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    if len(shown) < len(front):
        lines.append(f"\n{len(shown)} of the {len(front)} front points, spread along it "
                     "(every design: `railsym tradeoff`'s tradeoff.csv).")  # fmt: skip
    return lines + [""]
