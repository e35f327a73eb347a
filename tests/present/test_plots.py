"""Figures say what they mean: marked critical speed, one legend entry per curve, axes that
fit what is drawn, stable sweep points drawn."""

import numpy as np
import pytest
from conftest import legends_over_axes, load

import railsym
from railsym.linear.locus import root_locus
from railsym.linear.sensitivity import sweep
from railsym.linear.stability import critical_speed
from railsym.present import plots
from railsym.units import KMH


@pytest.fixture(scope="module")
def coach():
    model = load("icf37")
    p = model.default_parameters()
    speeds = np.linspace(200, 500, 40) * KMH  # the default set hunts from 439.5 km/h
    coach = railsym.Vehicle(model, p)
    return root_locus(coach, speeds), critical_speed(coach, speed_range=(200 * KMH, 500 * KMH))


def test_damping_plot_marks_the_critical_speed(coach):
    locus, crit = coach
    fig = plots.damping_figure(locus, threshold=0.05, critical=crit)
    top = fig.axes[0]
    vertical = [
        line for line in top.lines if len(line.get_xdata()) == 2 and np.ptp(line.get_xdata()) == 0
    ]
    assert any(line.get_xdata()[0] == pytest.approx(crit.critical_speed / KMH) for line in vertical)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert len(labels) == len(set(labels))
    assert any("linear critical speed" in label for label in labels)


def test_locus_axes_hold_the_curves_and_the_crossing_marker(coach):
    locus, crit = coach
    fig = plots.locus_figure(locus, crit)
    ax = fig.axes[0]
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    for line in ax.lines:
        x, y = np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)
        if line.get_marker() == "*":
            assert x0 <= x[0] <= x1 and y0 <= y[0] <= y1
        elif line.get_label().startswith("least stable"):
            assert x.min() >= x0 and x.max() <= x1 and y.max() <= y1


@pytest.fixture(scope="module")
def whole_range():
    model = load("icf37")
    p = model.default_parameters()
    coach = railsym.Vehicle(model, p)
    speeds = np.linspace(5, 500, 80) * KMH
    return root_locus(coach, speeds), critical_speed(coach, speed_range=(5 * KMH, 500 * KMH))


def test_locus_zooms_to_the_lightly_damped_modes(whole_range):
    """Creep-damped roots at low speed reach -12,000 1/s; the view is the lightly damped
    region (the far roots noted), and the speed labels sit off the crossing star."""
    locus, crit = whole_range
    ax = plots.locus_figure(locus, crit).axes[0]
    assert -100 < ax.get_xlim()[0] < 0  # not the -12,000 1/s of the far roots
    assert any("leave the view" in t.get_text() for t in ax.texts)
    star = next(line for line in ax.lines if line.get_marker() == "*")
    to_pixels = ax.transData.transform
    sx, sy = to_pixels((star.get_xdata()[0], star.get_ydata()[0]))
    for note in ax.texts:
        if note.get_text().endswith("km/h"):
            box = note.get_window_extent(ax.figure.canvas.get_renderer())
            assert not box.contains(sx, sy), note.get_text()


def test_damping_legend_is_below_the_axes_and_every_entry_is_visible(whole_range):
    """The legend covers no curve and leaves the axes the figure's width (beside them it
    took half of it), coincident branches share one entry (none hidden under another),
    and no named curve is clipped by the damping axis."""
    locus, crit = whole_range
    fig = plots.damping_figure(locus, threshold=0.05, critical=crit)
    top, bottom = fig.axes
    assert legends_over_axes(fig) == []
    legend = fig.legends[0].get_window_extent()
    assert legend.y1 <= bottom.get_window_extent().y0
    assert top.get_window_extent().width >= 0.8 * fig.bbox.width
    named = [line for line in top.lines if not line.get_label().startswith("_")]
    curves = [line for line in named if len(line.get_ydata()) == len(locus.speeds)]
    for a in curves:
        assert max(a.get_ydata()) <= top.get_ylim()[1]
        for b in curves:
            if a is not b:
                assert not np.allclose(a.get_ydata(), b.get_ydata(), atol=5e-3)


def test_ride_psd_shows_the_meaningful_range():
    model = load("icf37")
    result = railsym.ride(railsym.Vehicle(model), 80 * KMH, "fra-4")
    low, high = plots.ride_psd_figure(result).axes[0].get_ylim()
    assert high / low <= 1e7 and high >= result.psd.max()


def test_sweep_plot_shows_stable_points():
    model = load("wheelset_restrained")
    result = sweep(railsym.Vehicle(model), "conicity", [0.05, 0.15, 0.35])
    stable = [r for r in result.rows if r["linear_critical_speed_km_h"] is None]
    assert stable  # the low conicity is stable to 400 km/h
    fig = plots.sweep_figure(result, 400 * KMH)
    triangles = [line for line in fig.axes[0].lines if line.get_marker() == "^"]
    assert len(triangles) == 1 and len(triangles[0].get_xdata()) == len(stable)
    assert list(triangles[0].get_ydata()) == [400.0] * len(stable)


@pytest.fixture(scope="module")
def kicked_coach():
    """icf37 on its cone at 300 km/h after a 5 mm kick: the front bogie's wheelsets move,
    the rear bogie's stay near rest, on top of each other."""
    from conftest import vehicle

    from railsym.nonlinear.results import histories
    from railsym.nonlinear.simulate import simulate
    from railsym.nonlinear.system import NonlinearVehicle

    coach = NonlinearVehicle(vehicle("icf37"), creep="shen-hedrick-elkins", friction=0.4)
    sim = simulate(coach, speed=300 * KMH, duration=1.0, kick=5e-3)
    return sim, histories(sim)


def test_simulation_legends_cover_no_trace_and_coinciding_traces_stay_visible(kicked_coach):
    """The legends stand clear of every panel's data area; of two traces drawn on top of
    each other (the rear wheelsets) the one drawn first is the wider, so it shows around
    the other; the rear bogie's dashed."""
    from railsym.present import simulation

    sim, columns = kicked_coach
    rear = columns["rear_leading_wheelset.lateral_mm"], columns["rear_trailing_wheelset.lateral_mm"]
    assert np.allclose(*rear, atol=0.05)  # the case the styles are for
    for make in (simulation.displacement_figure, simulation.forces_figure):
        fig = make(sim, columns)
        assert legends_over_axes(fig) == [], make.__name__
        for ax in fig.axes:
            traces = [line for line in ax.lines if len(line.get_xdata()) == len(columns["time_s"])]
            for k, early in enumerate(traces):
                for late in traces[k + 1 :]:
                    y0, y1 = (np.asarray(t.get_ydata(), float) for t in (early, late))
                    if np.nanmax(np.abs(y0 - y1)) < 0.02 * np.nanmax(np.abs(y0)) + 0.05:
                        assert early.get_linewidth() > late.get_linewidth(), ax.get_ylabel()
    top = simulation.displacement_figure(sim, columns).axes[0]
    styles = {line.get_label(): line.get_linestyle() for line in top.lines}
    assert styles["front leading wheelset"] == "-" and styles["rear trailing wheelset"] == "--"


def _stored_branch():
    """The ICF coach's branch at mu 0.4 as railsym wrote it (tests/data/README.md): a
    Branch of orbits with the CSV's speed, amplitude and stability, and its summary."""
    import json

    from conftest import DATA

    from railsym.hunting.continuation import Branch, Hopf
    from railsym.hunting.periodic import Orbit

    folder = DATA / "branch-icf37-s1002-mu0.4"
    summary = json.loads((folder / "bifurcation.json").read_text())
    rows = np.loadtxt(folder / "branch.csv", delimiter=",", skiprows=1)
    orbits = [
        Orbit(np.zeros(2), period, v * KMH, np.array([0.5 if stable else 2.0]), size * 1e-3)
        for v, size, period, stable, _ in rows
    ]
    return Branch(Hopf(summary["hopf_speed_km_h"] * KMH, 1.0, np.zeros(2)), orbits), summary


def _pixels_along(ax, lines, step=1.0):
    """The lines' points in pixels, every `step` pixels along them."""
    out = []
    for line in lines:
        xy = ax.transData.transform(np.asarray(line.get_xydata(), float))
        for a, b in zip(xy[:-1], xy[1:], strict=True):
            n = max(int(np.hypot(*(b - a)) / step), 1)
            out.append(a + np.linspace(0, 1, n + 1)[:, None] * (b - a))
    return np.concatenate(out)


def test_the_diagrams_event_labels_cover_no_label_point_or_curve_and_the_title_fits():
    """icf37 at mu 0.4: events crowd at 336-348 km/h, 5-6 mm and at 482-494 km/h, 6.5 mm
    (their labels piled on each other and on the curve). Each label now lies inside the
    axes, on no other label, no event's point and no part of the branch; the legend covers
    no data; the title's lines fit the axes and none is a stray word."""
    from railsym.present.bifurcation import diagram

    branch, summary = _stored_branch()
    fig = diagram(branch, summary, flange_clearance=6.35e-3)
    assert legends_over_axes(fig) == []
    ax = fig.axes[0]
    renderer = fig.canvas.get_renderer()
    frame = ax.get_window_extent(renderer)
    labels = [t for t in ax.texts if t.get_text()]
    # 16 events; two at 553.5-553.6 km/h as one, the fold and torus at 482.8 as one, the
    # four branch points at 492.9-493.5 as one
    assert len(labels) == 11
    boxes = [t.get_window_extent(renderer) for t in labels]
    points = ax.transData.transform([t.xy for t in labels])
    curve = _pixels_along(ax, [ln for ln in ax.lines if ln.get_label().endswith("cycles")])
    for k, (label, box) in enumerate(zip(labels, boxes, strict=True)):
        assert frame.x0 <= box.x0 and box.x1 <= frame.x1, label.get_text()
        assert frame.y0 <= box.y0 and box.y1 <= frame.y1, label.get_text()
        assert not any(box.overlaps(other) for other in boxes[k + 1 :]), label.get_text()
        assert not any(box.contains(*p) for p in points), label.get_text()
        assert not any(box.contains(*p) for p in curve), label.get_text()
    title = ax.title
    assert title.get_window_extent(renderer).width <= frame.width
    lines = title.get_text().splitlines()
    assert len(lines) <= 3 and all(len(line.split()) > 3 for line in lines)  # no word alone


def test_balanced_wrapping_leaves_no_word_alone():
    from railsym.present.layout import balanced

    text = "doubts above the nonlinear critical speed: the stability flickers; 170 orbits"
    plain = __import__("textwrap").wrap(text, 70)
    assert plain[-1] == "orbits"  # what plain wrapping does
    lines = balanced(text, 70).splitlines()
    assert len(lines) == 2 and max(map(len, lines)) <= 70
    assert min(map(len, lines)) >= 0.8 * max(map(len, lines))
    assert balanced("short", 70) == "short"
