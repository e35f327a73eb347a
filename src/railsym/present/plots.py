"""Figures for people: root locus (the paper's Fig. 3), damping and frequency against
speed, sensitivity tornado, stability maps. Each returns a matplotlib Figure; saving is
the caller's (see output.OutputFolder)."""

from __future__ import annotations

import textwrap

import numpy as np

from ..linear.stability import critical_speed
from ..units import KMH
from .figures import pyplot

plt = pyplot()
from matplotlib.patches import Patch  # noqa: E402 (after the backend is chosen)


def _title(kind, locus_or_model, parameter_set, speeds=None):
    rng = ""
    if speeds is not None and len(speeds):
        rng = f", {speeds[0] / KMH:.0f}-{speeds[-1] / KMH:.0f} km/h"
    return f"{kind}: {locus_or_model}, parameter set {parameter_set}{rng}"


def locus_figures(vehicle, locus, *, critical=None, threshold=None) -> dict:
    """locus.png and damping.png of a root locus, the linear critical speed over the
    locus's speeds marked on both (`critical`: that verdict where the caller has it; else
    found here, from the spectra the locus left on the vehicle)."""
    if critical is None:
        critical = critical_speed(vehicle, speed_range=(locus.speeds[0], locus.speeds[-1]))
    return {
        "locus.png": locus_figure(locus, critical),
        "damping.png": damping_figure(locus, threshold=threshold, critical=critical),
    }


#: The root locus zooms to the lightly damped modes: points with a damping ratio above this
#: (creep-damped roots at low speed reach -10^4 1/s) are left out of the view, and noted.
LOCUS_ZOOM_DAMPING = 0.5


def locus_figure(locus, critical=None, *, max_frequency_hz=20.0):
    """Real against imaginary part of the tracked modes below max_frequency_hz, zoomed to
    the lightly damped ones (the far roots noted in the corner); the least stable branch
    in bold with speed marks along it, its imaginary-axis crossing starred."""
    fig, ax = plt.subplots(figsize=(8, 6))
    focus = locus.least_stable_mode()
    zeta = locus.damping_ratios
    kept, far = [], 0
    for j in locus.upper_modes():
        lam = locus.eigenvalues[:, j]
        if np.abs(lam.imag).min() / (2 * np.pi) > max_frequency_hz or j == focus:
            continue
        ax.plot(lam.real, lam.imag, color="0.75", lw=0.8)
        light = zeta[:, j] <= LOCUS_ZOOM_DAMPING
        kept.append(lam[light])
        far += bool((~light).any())
    lam = locus.eigenvalues[:, focus]
    if np.mean(lam.imag) < 0:
        lam = lam.conj()
    kept.append(lam)
    ax.plot(lam.real, lam.imag, color="C3", lw=2, label=f"least stable: {locus.label(focus)}")
    _speed_marks(ax, locus, lam)
    points = np.concatenate(kept)
    if critical is not None and critical.critical_speed is not None:
        mode = critical.mode
        marker = complex(0, abs(mode.eigenvalue.imag))
        points = np.append(points, marker)
        ax.plot(
            marker.real,
            marker.imag,
            "k*",
            ms=12,
            label=f"{mode.instability} at {critical.critical_speed / KMH:.1f} km/h "
            f"({mode.frequency_hz:.2f} Hz)",
        )
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    re_low, re_high = min(points.real.min(), 0.0), max(points.real.max(), 0.0)
    pad = 0.08 * (re_high - re_low or 1.0)
    ax.set_xlim(re_low - pad, re_high + pad)
    ax.set_ylim(0, 1.08 * max(points.imag.max(), 1.0))
    if far:
        deepest = min(locus.eigenvalues[:, j].real.min() for j in locus.upper_modes())
        ax.text(
            0.01,
            0.01,
            f"zoomed to damping ratios <= {LOCUS_ZOOM_DAMPING:g}: {far} branches leave the "
            f"view to the left\n(heavily damped, down to Re = {deepest:,.0f} 1/s)",
            transform=ax.transAxes,
            fontsize=7,
            color="0.35",
            va="bottom",
        )
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(_title("Root locus (linear)", locus.model, locus.parameter_set, locus.speeds))
    ax.grid(alpha=0.3)
    return fig


def _speed_marks(ax, locus, lam):
    """Dots along the highlighted branch at round speeds, labelled beside the line (away
    from the crossing star, which sits on the imaginary axis)."""
    speeds = locus.speeds / KMH
    step = 50.0 if speeds[-1] - speeds[0] <= 250 else 100.0
    marks = np.arange(np.ceil(speeds[0] / step) * step, speeds[-1] + 1e-9, step)
    marks = np.unique(np.concatenate([[speeds[0]], marks, [speeds[-1]]]))
    re = np.interp(marks, speeds, lam.real)
    im = np.interp(marks, speeds, lam.imag)
    ax.plot(re, im, "o", color="C3", ms=3.5)
    for v, x, y in zip(marks, re, im, strict=True):
        right = x >= 0
        ax.annotate(
            f"{v:.0f} km/h",
            (x, y),
            xytext=(6 if right else -6, -3),
            textcoords="offset points",
            ha="left" if right else "right",
            fontsize=7,
            color="C3",
        )


def _overlap(zeta, freq, j, k):
    """Fraction of the speeds at which two branches are drawn on top of each other
    (degenerate pairs: front/rear or in/anti-phase copies of one mode): damping within
    0.005 and frequency within 0.5 %."""
    close = (np.abs(zeta[:, j] - zeta[:, k]) <= 5e-3) & (
        np.abs(freq[:, j] - freq[:, k]) <= 5e-3 * np.maximum(freq[:, j], 1e-3)
    )
    return float(np.mean(close))


#: Legend entries of the damping figure wrap at this many characters (two columns).
LEGEND_WRAP = 75


def damping_figure(locus, *, critical=None, threshold=None, max_frequency_hz=20.0):
    """Damping ratio and damped frequency against speed for the tracked modes below
    max_frequency_hz, the eight least damped named (a branch by its name at the speed
    where it is least damped; coincident branches in one entry), the legend in two
    columns below the axes (beside them it took half the width), the critical speed
    marked."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(11, 10), sharex=True, layout="constrained")
    zeta, freq = locus.damping_ratios, locus.frequencies_hz
    shown = [j for j in locus.upper_modes() if freq[:, j].min() <= max_frequency_hz]
    ranked = _ranked_branches(zeta, freq, shown)
    _draw_branches(locus, (top, bottom), shown, ranked)
    top.axhline(0, color="k", lw=0.8)
    if threshold is not None:
        top.axhline(threshold, color="k", ls="--", lw=0.8, label=f"threshold {threshold:g}")
    if critical is not None and critical.critical_speed is not None:
        for ax in (top, bottom):
            ax.axvline(critical.critical_speed / KMH, color="C3", ls=":", lw=1.2)
        top.plot(
            [],
            [],
            color="C3",
            ls=":",
            label=f"linear critical speed {critical.critical_speed / KMH:.1f} km/h",
        )
    top.set_ylabel("damping ratio [-]")
    legend = [j for j, _ in ranked] + [locus.least_stable_mode()]
    low = min(-0.1, float(np.nanmin(zeta[:, shown])) * 1.1) if shown else -0.1
    high = max(0.5, float(np.nanmax(zeta[:, legend])) * 1.05) if shown else 0.5
    top.set_ylim(low, min(high, 1.02))
    handles, labels = top.get_legend_handles_labels()
    fig.legend(
        handles,
        [textwrap.fill(label, LEGEND_WRAP, break_on_hyphens=False) for label in labels],
        fontsize=7,
        ncol=2,
        loc="outside lower center",
        title="each branch named at the speed where it is least damped; "
        "'=' joins branches that coincide; dashed: runs on another for a while",
        title_fontsize=7,
    )
    bottom.set_ylabel("damped natural frequency [Hz]")
    bottom.set_xlabel("speed [km/h]")
    bottom.set_ylim(0, max_frequency_hz)
    top.set_title(
        _title("Damping and frequency (linear)", locus.model, locus.parameter_set, locus.speeds)
    )
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    return fig


def _ranked_branches(zeta, freq, shown, count=8):
    """[(branch, its coincident copies)] of the `count` least damped branches."""
    ranked = []
    for j in sorted(shown, key=lambda j: zeta[:, j].min()):
        twin = next((r for r in ranked if _overlap(zeta, freq, r[0], j) == 1.0), None)
        if twin is not None:
            twin[1].append(j)
        elif len(ranked) < count:
            ranked.append((j, []))
    return ranked


def _draw_branches(locus, axes, shown, ranked):
    """Grey branches first, then the named ones (dashed where they run on one drawn
    before, so that both stay visible), the least stable in bold."""
    top, bottom = axes
    speeds = locus.speeds / KMH
    zeta, freq = locus.damping_ratios, locus.frequencies_hz
    focus = locus.least_stable_mode()
    named = {j: copies for j, copies in ranked}
    hidden = {k for _, copies in ranked for k in copies}
    drawn = []
    for j in [j for j in shown if j not in named] + [j for j, _ in ranked]:
        if j in hidden:
            continue
        label = None
        style = dict(color="0.8", lw=0.6)
        if j in named:
            partly = any(_overlap(zeta, freq, j, k) > 0.2 for k in drawn)
            style = dict(lw=1.5, ls="--" if partly else "-", zorder=3)
            label = locus.label(j) + "".join(
                f" = {locus.point_names[locus.reference(j), k]}" for k in named[j]
            )
            drawn.append(j)
        if j == focus:
            style = dict(lw=2.5, color="k", ls=style.get("ls", "-"), zorder=2.5)
            label = f"least stable: {label or locus.label(j)}"
        top.plot(speeds, zeta[:, j], label=label, **style)
        bottom.plot(speeds, freq[:, j], **style)


def tornado_figure(
    rows, model, parameter_set, *, top_n=15, quantity="the linear critical speed (dVc/Vc)/(dp/p)"
):
    """Horizontal bars of the elasticity of `quantity` (the critical speed, or a curving
    objective), largest first."""
    rows = [r for r in rows if r.elasticity is not None][:top_n][::-1]
    fig, ax = plt.subplots(figsize=(8, 0.35 * len(rows) + 1.5))
    ax.barh(
        [r.parameter for r in rows],
        [r.elasticity for r in rows],
        color=["C3" if r.elasticity < 0 else "C0" for r in rows],
    )
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlabel(f"elasticity of {quantity} [-]")
    ax.set_title(_title("Sensitivity", model, parameter_set))
    ax.grid(alpha=0.3, axis="x")
    return fig


def sweep_figure(sweep, high):
    """Critical speed against the parameter; values stable over the whole range are drawn
    as triangles at its top (`high`, m/s), unstable-at-start ones at the bottom."""
    fig, ax = plt.subplots(figsize=(7, 4.5))
    values = np.array([r["value"] for r in sweep.rows])
    speeds = np.array(
        [
            np.nan if r["linear_critical_speed_km_h"] is None else r["linear_critical_speed_km_h"]
            for r in sweep.rows
        ]
    )
    ax.plot(values, speeds, "o-", label="linear critical speed")
    stable = np.array(
        [r["linear_critical_speed_km_h"] is None and not r["unstable_at_start"] for r in sweep.rows]
    )
    start = np.array([r["unstable_at_start"] for r in sweep.rows])
    windows = [(r["value"], w) for r in sweep.rows for w in r.get("stable_windows_km_h", [])]
    for k, (value, (a, b)) in enumerate(windows):
        label = "stable again (a window above the critical speed)" if k == 0 else None
        ax.plot([value, value], [a, b], color="C2", lw=4, alpha=0.7, label=label)
    if stable.any():
        ax.plot(
            values[stable],
            np.full(stable.sum(), high / KMH),
            "^",
            color="C2",
            label=f"stable up to {high / KMH:g} km/h (end of range)",
        )
    if start.any():
        ax.plot(
            values[start],
            np.zeros(start.sum()),
            "v",
            color="C3",
            label="unstable at the lowest speed",
        )
    ax.set_xlabel(f"{sweep.parameter} [{sweep.unit}]")
    ax.set_ylabel("linear critical speed [km/h]")
    ax.set_title(_title("Sweep", sweep.model, sweep.parameter_set))
    if sweep.rows and "equivalent_conicity" in sweep.rows[0]:
        _conicity_axis(ax, sweep)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def _conicity_axis(ax, sweep):
    """An amplitude sweep: the equivalent conicity at each amplitude on a second axis."""
    ax.set_xlabel("amplitude of the wheelset's lateral oscillation [mm]")
    ax.set_ylabel("quasi-linear critical speed [km/h]")
    twin = ax.twinx()
    values = [r["value"] for r in sweep.rows]
    twin.plot(values, [r["equivalent_conicity"] for r in sweep.rows], "s--", color="C1",
              ms=4, lw=1)  # fmt: skip
    twin.set_ylabel("equivalent conicity [-] (squares)", color="C1")
    twin.set_ylim(bottom=0)
    ax.set_title(f"{ax.get_title()}\n{sweep.note}", fontsize=8)


def map_figure(stability_map):
    fig, ax = plt.subplots(figsize=(8, 5.5))
    m = stability_map
    mesh = ax.pcolormesh(
        m.speeds / KMH,
        m.values,
        m.least_damping,
        shading="auto",
        cmap="RdYlGn",
        vmin=-0.1,
        vmax=0.1,
    )
    ax.contour(m.speeds / KMH, m.values, m.least_damping, levels=[0.0], colors="k")
    fig.colorbar(mesh, ax=ax, label="least damping ratio [-] (black: 0, linear stability limit)")
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel(f"{m.parameter} [{m.unit}]")
    ax.set_title(_title("Stability map", m.model, m.parameter_set, m.speeds))
    return fig


def tradeoff_figure(rows, calibration):
    """The trade-off front of two targets (railsym.calibration.tradeoff) and the published
    pair: how far the model's best compromise passes from the point the paper reports."""
    spec = calibration.tradeoff
    x_target, y_target = calibration.target(spec.x), calibration.target(spec.y)
    x = np.array([np.nan if r[1] is None else r[1] for r in rows])
    y = np.array([np.nan if r[2] is None else r[2] for r in rows])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(x, y, "o-", label="best within the bounds (front of fits)")
    ax.plot(x_target.value, y_target.value, "*", ms=16, color="C3", label="published")
    ax.set_xlabel(f"{spec.x} [{x_target.unit}]")
    ax.set_ylabel(f"{spec.y} [{y_target.unit}]")
    ax.set_title(f"Trade-off ({calibration.name})")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


RIDE_PSD_DECADES_SHOWN = 1e-6


def ride_psd_figure(result):
    """Acceleration PSD per point, vertical and lateral side by side, log axes."""
    from ..ride_quality.response import DIRECTIONS

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for d, (ax, direction) in enumerate(zip(axes, DIRECTIONS, strict=True)):
        for k, p in enumerate(result.points):
            ax.loglog(
                result.f_hz,
                result.psd[k, d],
                label=f"{p.name} (Wz {result.sperling[k, d]:.2f})",
            )
        ax.set_xlabel("frequency [Hz]")
        ax.set_title(f"{direction} acceleration")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    axes[0].set_ylabel("acceleration PSD [(m/s²)²/Hz]")
    # Six decades below the peak: the wheelbase-filter notches go to 1e-12 and say nothing.
    peak = float(np.nanmax(result.psd))
    axes[0].set_ylim(peak * RIDE_PSD_DECADES_SHOWN, peak * 3)
    speed = f"{result.speed / KMH:g} km/h"
    fig.suptitle(f"{result.model} ({result.parameter_set}), {speed}, track {result.track}")
    return fig


def ride_speed_figure(found):
    """Sperling's Wz and the ISO 2631-1 weighted rms against speed, per point; the speeds
    where the linear model is unstable (no response) shaded and labelled."""
    from ..ride_quality.response import DIRECTIONS, ISO_WEIGHTING

    results = found.results
    speeds = np.array([r.speed / KMH for r in results])
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    first = results[0]
    for k, p in enumerate(first.points):
        for d, direction in enumerate(DIRECTIONS):
            style = "-" if direction == "vertical" else "--"
            label = f"{p.name}, {direction}"
            axes[0].plot(speeds, [r.sperling[k, d] for r in results], style, label=label)
            axes[1].plot(speeds, [r.iso[k, d] for r in results], style, label=label)
    axes[0].set_ylabel("Sperling ride index Wz [-]")
    weightings = "/".join(ISO_WEIGHTING[d] for d in DIRECTIONS)
    axes[1].set_ylabel(f"ISO 2631-1 weighted rms ({weightings}) [m/s²]")
    refused = np.array(found.speeds_refused) / KMH
    for ax in axes:
        for low, high in _cells(refused, np.concatenate([speeds, refused])):
            ax.axvspan(low, high, color="tab:red", alpha=0.12, lw=0)
        handles = ax.get_legend_handles_labels()[0]
        if refused.size:
            unstable = "linear model unstable: no response"
            handles.append(Patch(color="tab:red", alpha=0.12, label=unstable))
        ax.set_xlabel("speed [km/h]")
        ax.grid(alpha=0.3)
        ax.legend(handles=handles, fontsize=7)
    fig.suptitle(f"{first.model} ({first.parameter_set}), track {first.track}")
    return fig


def _cells(marked, every):
    """(low, high) of each `marked` value among the sorted `every`: halfway to its
    neighbours (the first and last at their own value), so that adjacent cells abut."""
    every = np.unique(every)
    edges = np.concatenate([every[:1], (every[1:] + every[:-1]) / 2, every[-1:]])
    k = np.searchsorted(every, marked)
    return list(zip(edges[k], edges[k + 1], strict=True))
