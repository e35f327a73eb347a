"""The mode-shape page without a browser: the generated drawing geometry is the model's
own (element end points and wheels as the model file declares them), the scene's boxes,
poses and motion bound are what their docstrings say, the page's data are railsym's modes
at each speed with the locus's tracking, and the page is self-contained and small. The
browser tests are in test_viewer_browser.py."""

import json
import re
import time

import numpy as np
import pytest
import sympy as sp
from conftest import embedded_data
from scipy.spatial.transform import Rotation

import railsym
from generator import models
from railsym.present import scene as drawing
from railsym.present import viewer

KMH = railsym.KMH


@pytest.fixture(scope="module")
def coach():
    return railsym.load("icf37")


def _numeric(expr, values):
    return float(sp.sympify(expr).subs(values))


@pytest.mark.parametrize("name", ["icf37", "manchester1", "wheelset_restrained"])
def test_attachments_are_the_model_files_end_points(name):
    """Every element's ends and every wheel, evaluated from the generated module, equal the
    model description's own expressions at the same parameter values."""
    vehicle = railsym.load(name)
    model = models.build(name)
    values = {sp.Symbol(n, real=True): v.value for n, v in vehicle.params.values.items()}
    elements, wheels = vehicle.attachments()
    assert [e.name for e in elements] == [e.name for e in model.elements]
    for got, declared in zip(elements, model.elements, strict=True):
        ends = declared.end_points()
        assert (got.kind, got.axis, got.body_a) == (ends.kind, ends.axis, declared.body_a.name)
        assert got.body_b == (None if declared.body_b.name == "ground" else declared.body_b.name)
        for point, expected in ((got.on_a, ends.on_a), (got.on_b, ends.on_b)):
            assert point == pytest.approx([_numeric(v, values) for v in expected], abs=1e-12)
    assert [w.contact for w in wheels] == [c.name for c in model.contacts]
    for w, c in zip(wheels, model.contacts, strict=True):
        assert w.body == c.body.name
        assert w.rail_point == pytest.approx([_numeric(v, values) for v in c.rail_point])
        radius = np.linalg.norm(w.centre - w.rail_point)
        assert radius == pytest.approx(_numeric(c.rolling_radius, values))


def test_each_box_is_centred_on_its_cg_and_just_holds_the_ends_on_it(coach):
    """A box reaches the farthest end on its body in each direction, or, where no end
    spans a direction, has the one thin size all such directions get."""
    scene = drawing.scene(coach)
    elements, _ = coach.attachments()
    thin = []
    for body in scene.bodies:
        if body.half is None:
            assert any(w.body == body.name for w in scene.wheels), body.name  # a wheelset
            continue
        ends = [e.on_a for e in elements if e.body_a == body.name and e.kind != "rotation"]
        ends += [e.on_b for e in elements if e.body_b == body.name and e.kind != "rotation"]
        spanned = np.abs(np.array(ends) - body.cg).max(axis=0)
        assert np.all(spanned <= body.half + 1e-12), body.name
        thin += list(body.half[~np.isclose(spanned, body.half)])
    assert len(set(np.round(thin, 12))) <= 1, thin


def test_rails_run_under_the_contact_points(coach):
    scene = drawing.scene(coach)
    _, wheels = coach.attachments()
    sides = {round(float(w.rail_point[1]), 9) for w in wheels}
    assert {round(float(r[0, 1]), 9) for r in scene.rails} == sides
    x = [w.rail_point[0] for w in wheels]
    assert all(r[0, 0] < min(x) and r[1, 0] > max(x) for r in scene.rails)


def test_rotation_is_rz_ry_rx():
    rng = np.random.default_rng(3)
    for roll, pitch, yaw in rng.uniform(-1, 1, (20, 3)):
        expected = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()
        assert drawing.rotation(roll, pitch, yaw) == pytest.approx(expected, abs=1e-12)


def test_a_small_pose_moves_points_by_the_first_order_motion(coach):
    """moved() to first order is t + w x r, the motion peak_motion bounds."""
    scene = drawing.scene(coach)
    q = np.random.default_rng(4).normal(size=len(scene.coordinates))
    eps = 1e-6
    for body in scene.bodies:
        rest = drawing.outline(scene, body)
        k = body.dofs
        t = np.array([0, q[k["y"]] if "y" in k else 0, q[k["z"]] if "z" in k else 0])
        w = np.array([q[k[d]] if d in k else 0 for d in ("roll", "pitch", "yaw")])
        first_order = t + np.cross(w, rest - body.cg)
        got = (drawing.moved(body, rest, eps * q) - drawing.moved(body, rest, -eps * q)) / (2 * eps)
        assert got == pytest.approx(first_order, abs=1e-8)


def test_peak_motion_is_the_largest_motion_over_a_cycle(coach):
    scene = drawing.scene(coach)
    mode = railsym.modes(coach, 200 * KMH).pairs[14]
    thetas = np.linspace(0, 2 * np.pi, 721)
    eps = 1e-6
    brute = 0.0
    for theta in thetas:
        q = drawing.displacements(mode.shape, theta, eps)
        for body in scene.bodies:
            rest = drawing.outline(scene, body)
            moved = drawing.moved(body, rest, q)
            brute = max(brute, np.linalg.norm(moved - rest, axis=1).max() / eps)
    assert drawing.peak_motion(scene, mode.shape) == pytest.approx(brute, rel=1e-4)


SPEEDS = np.array([60.0, 160.0, 330.0]) * KMH


@pytest.fixture(scope="module")
def data(coach):
    return viewer.page_data(coach, SPEEDS, initial=160 * KMH)


def test_the_page_lists_the_modes_of_railsym_modes_at_each_speed(coach, data):
    assert [s["speed_km_h"] for s in data["speeds"]] == pytest.approx(SPEEDS / KMH)
    assert data["initial"] == 1
    for at, speed in zip(data["speeds"], SPEEDS, strict=True):
        pairs = railsym.modes(coach, speed).pairs
        assert [m["name"] for m in at["modes"]] == [m.name for m in pairs]
        assert [m["frequency_hz"] for m in at["modes"]] == [m.frequency_hz for m in pairs]
        assert [m["stability"] for m in at["modes"]] == [m.stability.value for m in pairs]
        rounding = 0.5 * 10.0**-viewer.SHAPE_DECIMALS + 1e-12
        for entry, mode in zip(at["modes"], pairs, strict=True):
            assert entry["shape_re"] == pytest.approx(mode.shape.real, abs=rounding)
            assert entry["shape_im"] == pytest.approx(mode.shape.imag, abs=rounding)


def test_a_mode_is_followed_along_the_locus_tracking(coach, data):
    """Each listed mode lies on its locus column, every column maps back to the mode it
    (or its conjugate) is at that speed, and following a column from speed to speed gives
    the eigenvalue the root locus tracks there."""
    grid = np.union1d(np.linspace(SPEEDS[0], SPEEDS[-1], viewer.TRACKING_POINTS), SPEEDS)
    locus = railsym.root_locus(coach, grid)
    rows = np.searchsorted(grid, SPEEDS)
    for at, row in zip(data["speeds"], rows, strict=True):
        tracked = locus.eigenvalues[row]
        for k, mode in enumerate(at["modes"]):
            value = complex(*mode["eigenvalue"])
            assert tracked[mode["branch"]] == pytest.approx(value)
            assert at["mode_of_branch"][mode["branch"]] == k
        for j, k in enumerate(at["mode_of_branch"]):
            value = complex(*at["modes"][k]["eigenvalue"])
            assert min(abs(tracked[j] - value), abs(tracked[j] - value.conjugate())) < 1e-9


def test_the_page_is_self_contained_and_carries_its_data(data):
    html = viewer.page_html(data)
    assert embedded_data(html) == json.loads(json.dumps(data))
    assert not re.search(r"https?://|\bsrc=|\bhref=|@import|url\(", html)
    assert "</" not in (viewer.PAGE / "viewer.js").read_text()  # it is inlined in <script>
    assert html.count("<script") == 2  # the data and the viewer, nothing loaded


def test_a_name_with_markup_cannot_end_the_data_block(data):
    marked = json.loads(json.dumps(data))
    marked["title"] = "</script><script>alert(1)</script>"
    html = viewer.page_html(marked)
    assert html.count("</script>") == 2
    assert embedded_data(html)["title"] == marked["title"]


def test_icf37_at_ten_speeds_is_well_under_two_megabytes(coach, tmp_path):
    from railsym.present.output import OutputFolder

    speeds = np.linspace(50, 400, 10) * KMH
    start = time.perf_counter()
    path = viewer.write_page(coach, OutputFolder(tmp_path), "modes.html", speeds=speeds).path
    seconds = time.perf_counter() - start
    assert path.stat().st_size < 2_000_000
    print(f"icf37, 10 speeds: {path.stat().st_size / 1e3:.0f} kB in {seconds:.2f} s")


def test_the_report_links_the_page_and_shows_a_still_of_the_critical_mode(coach, tmp_path):
    from railsym.present.output import OutputFolder
    from railsym.present.report import PAGE_SPEEDS, ReportOptions, build

    options = ReportOptions(  # the default set hunts from 439.5 km/h
        points=30, with_sensitivity=False, track=None, speed_range=(5 * KMH, 500 * KMH)
    )
    text = build(coach, OutputFolder(tmp_path), options=options).path.read_text()
    assert "[modes.html](modes.html)" in text and "![mode losing stability first]" in text
    assert (tmp_path / "critical_mode.png").stat().st_size > 10_000
    data = embedded_data((tmp_path / "modes.html").read_text())
    speeds = np.array([s["speed_km_h"] for s in data["speeds"]]) * KMH
    locus = np.linspace(*options.speed_range, options.points)
    assert len(speeds) == PAGE_SPEEDS + 1 and options.speed in speeds
    assert all(np.isclose(locus, v).any() for v in speeds if v != options.speed)
    assert data["speeds"][data["initial"]]["speed_km_h"] == pytest.approx(options.speed / KMH)
    crit = railsym.critical_speed(coach, speed_range=options.speed_range)
    assert f"{crit.mode.name}, at the onset ({crit.critical_speed / KMH:.1f} km/h)" in text
