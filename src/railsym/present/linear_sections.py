"""The report's linear sections: stability over the speed range, the eigenvalue table,
the sensitivity of the critical speed and the ride at one speed."""

from __future__ import annotations

from ..units import KMH


def number_text(v, digits=3):
    """A number with `digits` decimals, or a dash where there is none."""
    return "—" if v is None else f"{v:.{digits}f}"


def stability_section(crit, threshold):
    """The linear stability section: the verdict per speed interval, the quantities of the
    onset, the root locus and damping figures."""
    low, high = (v / KMH for v in crit.speed_range)
    lines = [
        "## Linear stability",
        "",
        f"Speed range {low:g}–{high:g} km/h: **{crit.status}**.",
        "",
        "| speeds | verdict | unstable modes |",
        "|---|---|---|",
    ]
    for i in crit.intervals:
        names = (
            ", ".join(f"{m.name} ({m.instability}, {m.frequency_hz:.2f} Hz)" for m in i.modes)
            or "—"
        )
        lines.append(
            f"| {i.low / KMH:.1f}–{i.high / KMH:.1f} km/h | "
            f"{'stable' if i.stable else 'unstable'} | {names} |"
        )
    lines += _stability_quantities(crit, threshold)
    if crit.undamped:
        lines += [
            "Undamped modes are neutrally stable: no damping acts on them. Add damping, "
            "or they are not a stability result.",
            "",
        ]
    return lines


def _stability_quantities(crit, threshold):
    low = crit.speed_range[0] / KMH
    mode = crit.mode
    if crit.unstable_at_start:
        critical = f"none: unstable already at {low:g} km/h (the lowest speed examined)"
    else:
        critical = f"{number_text(crit.critical_speed and crit.critical_speed / KMH, 1)} km/h"
    what = (
        "—"
        if mode is None
        else (
            f"hunting, a Hopf point ({mode.hunting_kind})"
            if mode.oscillatory
            else "divergence, a static instability"
        )
    )
    spans = (
        "; ".join(
            f"{i.low / KMH:.1f}–{i.high / KMH:.1f} km/h"
            + (f" ({i.modes[0].name})" if i.modes else "")
            for i in crit.threshold_intervals
        )
        or "nowhere in range"
    )
    undamped = ", ".join(f"{m.name} ({m.frequency_hz:.2f} Hz)" for m in crit.undamped)
    return [
        "",
        "| quantity | value |",
        "|---|---|",
        f"| linear critical speed | {critical} |",
        f"| mode losing stability first | {mode.name if mode else '—'} |",
        f"| instability | {what} |",
        f"| frequency at onset | {number_text(mode and mode.frequency_hz, 2)} Hz |",
        f"| primary hunting (car body) | {crit.kind_text('primary')} |",
        f"| secondary hunting (bogie/wheelset) | {crit.kind_text('secondary')} |",
        f"| least damping ratio below {threshold:g} (lateral modes < 20 Hz) | {spans} |",
        f"| undamped modes | {undamped or 'none'} |",
        "",
        "![root locus](locus.png)",
        "",
        "![damping](damping.png)",
        "",
    ]


def sensitivity_section(sens, options):
    """The critical speed's elasticities, largest first (or why there are none)."""
    lines = ["## Sensitivity of the linear critical speed", ""]
    if sens is None:
        why = (
            "left out (--no-sensitivity)"
            if not options.with_sensitivity
            else "not computed: there is no critical speed inside the range"
        )
        return lines + [why[0].upper() + why[1:] + ".", ""]
    lines += [
        f"Elasticity (ΔVc/Vc)/(Δp/p), {sens.method_text()}, "
        "largest first; a note marks a value that is not a derivative.",
        "",
        "| parameter | value | unit | elasticity | note |",
        "|---|---|---|---|---|",
    ]
    for r in sens.rows[:20]:
        lines.append(
            f"| {r.parameter} | {r.value:.4g} | {r.unit} | "
            f"{number_text(r.elasticity, 3)} | {r.note} |"
        )
    return lines + ["", "![sensitivity](sensitivity.png)", ""]


def ride_section(result):
    """The ride section: floor accelerations and their ISO 2631-1 and Sperling values."""
    lines = [
        f"## Ride at {result.speed / KMH:g} km/h on {result.track}",
        "",
        "Floor accelerations from the frequency response to the track irregularity "
        f"spectrum at points {result.points[0].z:g} m above rail "
        f"({result.f_hz[0]:g}–{result.f_hz[-1]:g} Hz; vertical profile, cross-level "
        "and alignment uncorrelated; wheelsets delayed by their spacing). ISO 2631-1 "
        "weighted rms (Wk vertical, Wd lateral) and Sperling's Wz; no limits are applied. "
        "Linear model on straight track: no flange contact or other non-linearity.",
        "",
        "| point | direction | rms [m/s²] | ISO 2631-1 aw [m/s²] | Sperling Wz |",
        "|---|---|---|---|---|",
    ]
    for p, direction, rms, iso, wz in result.rows():
        lines.append(f"| {p.name} | {direction} | {rms:.4f} | {iso:.4f} | {wz:.2f} |")
    return lines + ["", "![ride PSD](ride_psd.png)", ""]


def mode_table(modal, speed_kmh):
    """Every eigenvalue at one speed, a mode a row, with its name and verdict."""
    pairs = modal.pairs
    lines = [
        f"## Eigenvalues at {speed_kmh:g} km/h",
        "",
        f"{len(modal.modes)} eigenvalues: {len(pairs)} modes, {modal.complex_pairs} of "
        "them oscillatory (a complex conjugate pair, listed once with Im ≥ 0); "
        f"{len(modal.unstable)} unstable, {len(modal.undamped)} undamped. Names from "
        "each mode's kinetic-energy share.",
        "",
        "| # | Re [1/s] | Im [rad/s] | f_d [Hz] | ζ [-] | car body % | mode | verdict |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for k, m in enumerate(pairs, start=1):
        lines.append(
            f"| {k} | {m.eigenvalue.real:.4f} | {m.eigenvalue.imag:.4f} | "
            f"{m.frequency_hz:.3f} | {m.damping_ratio:.4f} | "
            f"{100 * m.car_body_share:.1f} | {m.described} | {m.verdict()} |"
        )
    return lines + [""]
