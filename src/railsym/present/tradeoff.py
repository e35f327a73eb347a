"""The stability-curving trade-off drawn and tabled (railsym.studies.tradeoff): each
design a point, its critical speed (linear or nonlinear, as the axis says) across and
the curving objective up, the front
joined and labelled with its parameter values, the dominated designs faded, the current
set marked; a design without both values is counted in the note, not drawn."""

from __future__ import annotations

import csv
import io

import numpy as np

from .figures import pyplot


def value_text(row, units):
    """The design's parameter values, short: 'primary_longitudinal_stiffness 3e+06 N/m'."""
    return ", ".join(f"{n} {v:.3g} {units.get(n, '')}".rstrip() for n, v in row.values.items())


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
