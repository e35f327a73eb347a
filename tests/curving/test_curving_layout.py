"""Track geometry (railsym.curving.layout): clothoids, circles and straights integrated
exactly, the model's sign conventions (curvature positive to the left, cant angle left
rail up positive), the stations' inputs against the closed form on a circle, the file
formats, and each kind of bad input refused in one line."""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import fresnel

from railsym.curving import layout as track
from railsym.curving.layout import TrackLayout, read_layout, uniform_curve_inputs
from railsym.errors import ParameterError

BROAD = track.BROAD_GAUGE_CANT_BASE_MM


def _curve(direction="left", **options):
    values = dict(radius_m=600.0, cant_mm=100.0, cant_base_mm=BROAD, direction=direction)
    values.update(options)
    return TrackLayout.curve(**values)


def test_a_clothoid_has_linear_curvature_quadratic_heading_and_fresnel_positions():
    layout = _curve(transition_m=80.0, straight_m=50.0)
    kappa = 1 / 600.0
    t = np.linspace(0.0, 80.0, 17)
    point = layout.at(50.0 + t)
    np.testing.assert_allclose(point.curvature, kappa * t / 80.0, rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(point.heading, kappa * t**2 / 160.0, rtol=1e-12, atol=1e-18)
    # X + iY = int_0^t exp(i a tau^2) dtau = sqrt(pi/2a) (C(z) + i S(z)), z = t sqrt(2a/pi)
    a = kappa / 160.0
    sine, cosine = fresnel(t * math.sqrt(2 * a / math.pi))
    scale = math.sqrt(math.pi / (2 * a))
    np.testing.assert_allclose(point.x - 50.0, scale * cosine, rtol=0, atol=1e-9)
    np.testing.assert_allclose(point.y, scale * sine, rtol=0, atol=1e-9)
    # the cant ramps linearly over the transition too
    cant_mm = -np.sin(point.cant) * BROAD
    np.testing.assert_allclose(cant_mm, 100.0 * t / 80.0, rtol=1e-12, atol=1e-12)


def test_a_long_clothoid_between_points_matches_fresnel():
    """A clothoid turning 30 rad (cut into quadrature pieces) from a straight start."""
    layout = TrackLayout.from_points(
        [0.0, 9000.0], [0.0, 1 / 150.0], [0.0, 0.0], cant_base_mm=BROAD
    )
    t = np.linspace(0.0, 9000.0, 41)
    point = layout.at(t)
    a = (1 / 150.0) / (2 * 9000.0)
    sine, cosine = fresnel(t * math.sqrt(2 * a / math.pi))
    scale = math.sqrt(math.pi / (2 * a))
    assert point.heading[-1] == pytest.approx(30.0, rel=1e-12)
    np.testing.assert_allclose(point.x + 1j * point.y, scale * (cosine + 1j * sine), atol=1e-8)


def test_positions_heading_and_curvature_are_continuous_at_segment_ends():
    """Across each end the track moves 2 eps along its tangent and turns kappa 2 eps."""
    layout = _curve(transition_m=60.0, straight_m=40.0, curve_m=150.0)
    ends, eps = np.array([40.0, 100.0, 250.0, 310.0]), 1e-6
    before, at, after = layout.at(ends - eps), layout.at(ends), layout.at(ends + eps)
    step = (after.x - before.x) + 1j * (after.y - before.y)
    np.testing.assert_allclose(step, 2 * eps * np.exp(1j * at.heading), rtol=0, atol=1e-14)
    np.testing.assert_allclose(after.heading - before.heading, 2 * eps * at.curvature, atol=1e-15)
    for name in ("curvature", "cant"):
        assert np.all(np.abs(getattr(after, name) - getattr(before, name)) < 1e-9), name


def test_the_centreline_is_the_integral_of_the_heading():
    """Independent check: X, Y from adaptive quadrature of cos, sin of the heading."""
    layout = _curve(transition_m=60.0, straight_m=40.0, curve_m=150.0)
    knots = list(layout.distance_m[1:-1])
    for end in (70.0, 100.0, 180.0, 280.0, 350.0):
        x = quad(lambda s: np.cos(layout.at(s).heading), 0, end, points=knots, epsabs=1e-12)
        y = quad(lambda s: np.sin(layout.at(s).heading), 0, end, points=knots, epsabs=1e-12)
        point = layout.at(end)
        assert (float(point.x), float(point.y)) == pytest.approx((x[0], y[0]), abs=1e-9)


def test_the_circle_and_the_final_straight_follow_in_closed_form():
    """Heading after the curve = the turn of two transitions and the circle; the final
    straight runs along it."""
    layout = _curve(transition_m=60.0, straight_m=40.0, curve_m=150.0)
    kappa = 1 / 600.0
    turn = kappa * (60.0 / 2 + 150.0 + 60.0 / 2)
    end = layout.at([310.0, 350.0])
    assert end.heading == pytest.approx([turn, turn], rel=1e-12)
    travel = (end.x[1] - end.x[0]) + 1j * (end.y[1] - end.y[0])
    assert travel == pytest.approx(40.0 * np.exp(1j * turn), abs=1e-10)
    mid = layout.at([100.0, 175.0, 250.0])
    chord = (mid.x[2] - mid.x[0]) + 1j * (mid.y[2] - mid.y[0])
    assert abs(chord) == pytest.approx(2 * math.sin(kappa * 150 / 2) / kappa, rel=1e-12)
    assert mid.heading[1] - mid.heading[0] == pytest.approx(kappa * 75.0, rel=1e-12)


def test_a_left_curve_raises_the_right_rail_so_its_cant_angle_is_negative():
    mid = _curve("left").at(210.0)
    assert mid.curvature > 0
    assert float(mid.cant) == pytest.approx(-math.asin(100.0 / BROAD), rel=1e-12)


def test_a_right_curve_is_the_left_one_mirrored():
    left, right = _curve("left"), _curve("right")
    s = np.linspace(0.0, left.length_m, 97)
    a, b = left.at(s), right.at(s)
    for name in ("curvature", "cant", "heading", "y"):
        np.testing.assert_allclose(getattr(b, name), -getattr(a, name), atol=1e-15)
    np.testing.assert_allclose(b.x, a.x, rtol=1e-15)
    offsets = [-9.5, -2.0, 0.0, 2.0, 9.5]
    for s0 in (60.0, 120.0, 210.0):
        left_inputs = left.station_inputs(s0, offsets)
        right_inputs = right.station_inputs(s0, offsets)
        assert left_inputs.keys() == {"track_lateral", "track_yaw", "cant", "curvature"}
        for name, values in left_inputs.items():
            np.testing.assert_allclose(right_inputs[name], -values, atol=1e-15)
        assert np.all(left_inputs["track_lateral"][[0, 1, 3, 4]] > 0)


def test_a_reverse_curve_through_a_point_of_zero_curvature_changes_sides():
    layout = TrackLayout.from_points(
        [0.0, 60.0, 120.0], [1 / 600.0, 0.0, -1 / 600.0], [100.0, 0.0, 100.0], cant_base_mm=BROAD
    )
    point = layout.at([0.0, 30.0, 60.0, 90.0, 120.0])
    assert point.cant[1] < 0 and point.cant[2] == 0 and point.cant[3] > 0
    assert point.cant[3] == -point.cant[1] == pytest.approx(math.asin(50.0 / BROAD))
    assert point.heading[4] == pytest.approx(0.0, abs=1e-15)
    assert point.heading[2] == pytest.approx(60.0 / 1200.0, rel=1e-12)


def test_straight_track_gives_zeros(tmp_path):
    layout = read_layout(_write_toml(STRAIGHT_TOML, tmp_path))
    point = layout.at(np.linspace(0.0, 120.0, 7))
    for name in ("curvature", "cant", "heading", "y", "gauge_widening_mm"):
        assert np.all(getattr(point, name) == 0.0), name
    np.testing.assert_allclose(point.x, np.linspace(0.0, 120.0, 7), rtol=1e-15)
    inputs = layout.station_inputs(60.0, [-10.0, 0.0, 10.0])
    for name, values in inputs.items():
        assert np.all(values == 0.0), name
    inputs = uniform_curve_inputs([-10.0, 10.0], curvature=0.0, cant_angle=0.0)
    assert all(np.all(values == 0.0) for values in inputs.values())


@pytest.mark.parametrize("radius_m", [150.0, 600.0, 4000.0])
def test_station_inputs_on_a_circle_are_the_closed_form(radius_m):
    kappa = 1 / radius_m
    layout = _curve(radius_m=radius_m, cant_mm=90.0, curve_m=400.0)
    x = np.linspace(-10.0, 10.0, 21)
    inputs = layout.station_inputs(310.0, x)  # mid-circle: 50 + 60 + 200
    np.testing.assert_allclose(inputs["track_lateral"], (1 - np.cos(kappa * x)) / kappa, atol=1e-11)
    np.testing.assert_allclose(inputs["track_yaw"], kappa * x, atol=1e-14)
    np.testing.assert_allclose(inputs["curvature"], kappa, rtol=1e-12)
    np.testing.assert_allclose(inputs["cant"], -math.asin(90.0 / BROAD), rtol=1e-12)
    steady = uniform_curve_inputs(x, curvature=kappa, cant_angle=-math.asin(90.0 / BROAD))
    for name, values in steady.items():
        np.testing.assert_allclose(values, inputs[name], rtol=1e-9, atol=1e-11)


def test_the_small_angle_lateral_position_errs_by_the_next_term():
    """u = kappa x^2/2 - kappa^3 x^4/24 + ...: the model's kappa x^2/2 is within
    kappa^3 x^4/24 (0.12 mm at 10 m on 150 m) for |x| <= 10 m, R >= 150 m."""
    x = np.array([-10.0, -6.0, 3.0, 10.0])
    for radius in (150.0, 300.0, 1000.0):
        kappa = 1 / radius
        exact = uniform_curve_inputs(x, curvature=kappa, cant_angle=0.0)["track_lateral"]
        gap = exact - kappa * x**2 / 2
        np.testing.assert_allclose(gap / (kappa**3 * x**4 / 24), -1.0, rtol=2e-3)
        assert np.max(np.abs(gap)) < 1.3e-4


def test_a_csv_layout_reads_back_what_was_written(tmp_path):
    layout = _curve("right", gauge_widening_mm=5.0)
    path = tmp_path / "layout.csv"
    track.write_layout_csv(layout, path)
    again = read_layout(path, cant_base_mm=BROAD)
    for name in ("distance_m", "curvature_1_m", "cant_mm", "gauge_widening_mm"):
        np.testing.assert_array_equal(getattr(again, name), getattr(layout, name))
    assert again.at(210.0).gauge_widening_mm == 5.0
    assert float(again.at(80.0).gauge_widening_mm) == pytest.approx(2.5)


def test_a_csv_with_signed_radii_is_the_curve(tmp_path):
    path = tmp_path / "radii.csv"
    rows = ["# a left curve", "distance_m, radius_m, cant_mm", "0,inf,0", "50,inf,0"]
    rows += ["110,600,100", "", "310,600,100", "370,-inf,0", "420,inf,0"]
    path.write_text("\n".join(rows) + "\n")
    layout, expected = read_layout(path, cant_base_mm=BROAD), _curve()
    np.testing.assert_array_equal(layout.distance_m, expected.distance_m)
    np.testing.assert_allclose(layout.curvature_1_m, expected.curvature_1_m, rtol=1e-15)


CURVE_TOML = """
cant_base_mm = 1750
[[segment]]
kind = "straight"
length_m = 50
[[segment]]
kind = "transition"
length_m = 60
[[segment]]
kind = "curve"
length_m = 200
radius_m = 600
direction = "left"
cant_mm = 100
[[segment]]
kind = "transition"
length_m = 60
[[segment]]
kind = "straight"
length_m = 50
"""

STRAIGHT_TOML = """
cant_base_mm = 1500
[[segment]]
kind = "straight"
length_m = 120
"""


def _write_toml(text, folder):
    path = folder / "layout.toml"
    path.write_text(text)
    return path


def test_a_toml_layout_is_the_curve_it_describes(tmp_path):
    layout, expected = read_layout(_write_toml(CURVE_TOML, tmp_path)), _curve()
    for name in ("distance_m", "curvature_1_m", "cant_mm", "gauge_widening_mm"):
        np.testing.assert_array_equal(getattr(layout, name), getattr(expected, name))
    assert layout.cant_base_mm == BROAD
    assert layout.length_m == 420.0


def test_consecutive_equal_segments_join_without_a_transition(tmp_path):
    text = STRAIGHT_TOML + '[[segment]]\nkind = "straight"\nlength_m = 30\n'
    layout = read_layout(_write_toml(text, tmp_path))
    np.testing.assert_array_equal(layout.distance_m, [0.0, 120.0, 150.0])


def _segment_text(**keys):
    lines = [f"{k} = {v!r}" if isinstance(v, str) else f"{k} = {v}" for k, v in keys.items()]
    return "[[segment]]\n" + "\n".join(lines).replace("'", '"') + "\n"


LEFT = dict(kind="curve", length_m=100, radius_m=600, direction="left", cant_mm=100)
BAD_TOML = {
    "needs a transition": "cant_base_mm = 1750\n"
    + _segment_text(kind="straight", length_m=50)
    + _segment_text(**LEFT),
    "a transition must lie between": "cant_base_mm = 1750\n"
    + _segment_text(kind="transition", length_m=50)
    + _segment_text(**LEFT),
    "transitions cannot overlap": "cant_base_mm = 1750\n"
    + _segment_text(kind="straight", length_m=50)
    + _segment_text(kind="transition", length_m=30)
    + _segment_text(kind="transition", length_m=30)
    + _segment_text(**LEFT),
    "from a left to a right curve": "cant_base_mm = 1750\n"
    + _segment_text(**LEFT)
    + _segment_text(kind="transition", length_m=30)
    + _segment_text(**{**LEFT, "direction": "right"}),
    r"\[\[segment\]\] 1: radius_m = 120 is sharper than the 150 m": "cant_base_mm = 1750\n"
    + _segment_text(**{**LEFT, "radius_m": 120}),
    r"\[\[segment\]\] 1: radius_m = -600, expected > 0 \(side: direction\)": "cant_base_mm = 1750\n"
    + _segment_text(**{**LEFT, "radius_m": -600}),
    r"\[\[segment\]\] 1: kind = \['curve'\]": "cant_base_mm = 1750\n"
    + "[[segment]]\nkind = ['curve']\nlength_m = 5\n",
    r"\[\[segment\]\] 1: cant_mm = 250 is outside 0 to 200 mm": "cant_base_mm = 1750\n"
    + _segment_text(**{**LEFT, "cant_mm": 250}),
    r"\[\[segment\]\] 1: cant_mm = -5 is outside": "cant_base_mm = 1750\n"
    + _segment_text(**{**LEFT, "cant_mm": -5}),
    r"\[\[segment\]\] 1: direction = 'up'": "cant_base_mm = 1750\n"
    + _segment_text(**{**LEFT, "direction": "up"}),
    r"\[\[segment\]\] 1 \(curve\): unknown key\(s\) speed_kmh": "cant_base_mm = 1750\n"
    + _segment_text(**{**LEFT, "speed_kmh": 80}),
    r"\[\[segment\]\] 1 \(curve\): missing cant_mm": "cant_base_mm = 1750\n"
    + _segment_text(**{k: v for k, v in LEFT.items() if k != "cant_mm"}),
    r"\[\[segment\]\] 1: length_m = 0, expected > 0": "cant_base_mm = 1750\n"
    + _segment_text(kind="straight", length_m=0),
    r"\[\[segment\]\] 1: length_m = '50 m' is not a number": "cant_base_mm = 1750\n"
    + _segment_text(kind="straight", length_m="50 m"),
    r"\[\[segment\]\] 1: length_m = nan is not finite": "cant_base_mm = 1750\n"
    + "[[segment]]\nkind = 'straight'\nlength_m = nan\n",
    r"\[\[segment\]\] 1: kind = 'spiral'": "cant_base_mm = 1750\n"
    + _segment_text(kind="spiral", length_m=50),
    r"unknown key\(s\) gauge_mm": "gauge_mm = 1676\n" + STRAIGHT_TOML,
    "cant_base_mm missing": _segment_text(kind="straight", length_m=50),
    "cant_base_mm = '1676 mm'": "cant_base_mm = '1676 mm'\n"
    + _segment_text(kind="straight", length_m=50),
    "cant_base_mm = 17500": "cant_base_mm = 17500\n" + _segment_text(kind="straight", length_m=5),
    "not valid TOML": "cant_base_mm = \n",
    "no \\[\\[segment\\]\\] tables": "cant_base_mm = 1750\n",
}


@pytest.mark.parametrize("match", BAD_TOML, ids=range(len(BAD_TOML)))
def test_a_bad_toml_layout_is_refused_in_one_line_naming_the_segment(tmp_path, match):
    path = _write_toml(BAD_TOML[match], tmp_path)
    with pytest.raises(ParameterError, match=match) as refused:
        read_layout(path)
    assert "\n" not in str(refused.value)
    assert str(path) in str(refused.value)


BAD_CSV = {
    r"line 4: distance_m = 50 does not increase \(before it 50\)": "0,0,0\n50,0,0\n50,0,0\n",
    r"line 3: curvature_1_m = nan": "0,0,0\n10,nan,0\n",
    r"line 3: cant_mm = inf": "0,0,0\n10,0,inf\n",
    r"line 3: curvature_1_m = 0.01 \(radius 100 m\) is sharper": "0,0.001,0\n10,0.01,0\n",
    r"line 2: cant_mm = 250 is outside 0 to 200": "0,0.001,250\n10,0.001,0\n",
    r"line 3: cant_mm = 20 on straight track": "0,0,0\n10,0,20\n",
    r"line 3: curvature_1_m = -0.001 after 0.001: a reverse": "0,0.001,10\n10,-0.001,10\n",
    r"line 3: 2 values, the header names 3": "0,0,0\n10,0\n",
    r"line 2: cant_mm = '5mm' is not a number": "0,0,5mm\n10,0,0\n",
    r"line 2: 1 points, expected 2": "0,0,0\n",
    r"line 3: distance_m = 2e\+06 makes 2e\+06 m of track": "0,0,0\n2e6,0,0\n",
}


@pytest.mark.parametrize("match", BAD_CSV, ids=range(len(BAD_CSV)))
def test_a_bad_csv_row_is_refused_in_one_line_naming_the_line(tmp_path, match):
    path = tmp_path / "bad.csv"
    path.write_text("distance_m,curvature_1_m,cant_mm\n" + BAD_CSV[match])
    with pytest.raises(ParameterError, match=match) as refused:
        read_layout(path, cant_base_mm=BROAD)
    assert "\n" not in str(refused.value) and str(path) in str(refused.value)


BAD_HEADER = {
    r"unknown column\(s\) speed_kmh": "distance_m,curvature_1_m,cant_mm,speed_kmh",
    r"unknown column\(s\) distance": "distance,curvature_1_m,cant_mm",
    "missing cant_mm": "distance_m,curvature_1_m",
    "expected one of curvature_1_m and radius_m": "distance_m,curvature_1_m,radius_m,cant_mm",
    r"column\(s\) cant_mm repeated": "distance_m,curvature_1_m,cant_mm,cant_mm",
}


@pytest.mark.parametrize("match", BAD_HEADER, ids=range(len(BAD_HEADER)))
def test_a_bad_csv_header_is_refused_naming_the_columns(tmp_path, match):
    path = tmp_path / "bad.csv"
    path.write_text(BAD_HEADER[match] + "\n0,0,0,0\n")
    with pytest.raises(ParameterError, match=match):
        read_layout(path, cant_base_mm=BROAD)


@pytest.mark.parametrize(
    ("radius", "match"),
    [
        ("0", "radius_m = 0 is no radius"),
        ("120", "radius_m = 120 is sharper"),
        ("nan", "radius_m = nan is no radius"),
    ],
)
def test_a_bad_radius_column_is_refused_naming_the_line(tmp_path, radius, match):
    path = tmp_path / "radii.csv"
    path.write_text(f"distance_m,radius_m,cant_mm\n0,inf,0\n10,{radius},0\n")
    with pytest.raises(ParameterError, match=f"line 3: {match}"):
        read_layout(path, cant_base_mm=BROAD)


def test_files_refused_as_a_whole(tmp_path, monkeypatch):
    csv_path = tmp_path / "a.csv"
    csv_path.write_text("distance_m,curvature_1_m,cant_mm\n0,0,0\n1,0,0\n2,0,0\n")
    with pytest.raises(ParameterError, match="a CSV carries no cant base"):
        read_layout(csv_path)
    with pytest.raises(ParameterError, match="expected a .csv or .toml"):
        read_layout(tmp_path / "a.txt")
    with pytest.raises(ParameterError, match="not found"):
        read_layout(tmp_path / "missing.csv", cant_base_mm=BROAD)
    with pytest.raises(ParameterError, match="is a folder"):
        (tmp_path / "folder.toml").mkdir()
        read_layout(tmp_path / "folder.toml")
    toml_path = _write_toml(STRAIGHT_TOML, tmp_path)
    with pytest.raises(ParameterError, match="cant_base_mm = 1500 in the file, 1750 given"):
        read_layout(toml_path, cant_base_mm=1750)
    (tmp_path / "empty.csv").write_text("# nothing\n")
    with pytest.raises(ParameterError, match="empty"):
        read_layout(tmp_path / "empty.csv", cant_base_mm=BROAD)
    monkeypatch.setattr(track, "MAX_POINTS", 2)
    with pytest.raises(ParameterError, match="more than 2 rows"):
        read_layout(csv_path, cant_base_mm=BROAD)
    monkeypatch.setattr(track, "MAX_FILE_BYTES", 10)
    with pytest.raises(ParameterError, match="larger than 1e-05 MB"):
        read_layout(csv_path, cant_base_mm=BROAD)


def test_bad_arguments_are_refused():
    with pytest.raises(ParameterError, match="point 2: distance_m = 0 does not increase"):
        TrackLayout.from_points([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], cant_base_mm=BROAD)
    with pytest.raises(ParameterError, match="point 1: the points are not numbers"):
        TrackLayout.from_points([0.0, "ten"], [0.0, 0.0], [0.0, 0.0], cant_base_mm=BROAD)
    with pytest.raises(ParameterError, match="the columns differ in length"):
        TrackLayout.from_points([0.0, 1.0], [0.0], [0.0, 0.0], cant_base_mm=BROAD)
    with pytest.raises(ParameterError, match="gauge_widening_mm = 40 is outside 0 to 30"):
        _curve(gauge_widening_mm=40.0)
    with pytest.raises(ParameterError, match="transition_m = 0.0, expected a length > 0 m"):
        _curve(transition_m=0.0)
    with pytest.raises(ParameterError, match="segment 3: radius_m = 100 is sharper"):
        _curve(radius_m=100)
    with pytest.raises(ParameterError, match="cant_base_mm = 1676000"):
        _curve(cant_base_mm=1676000)
    layout = _curve()
    with pytest.raises(ParameterError, match="distance 500 m is outside"):
        layout.at([10.0, 500.0])
    with pytest.raises(ParameterError, match="offset 12 m from the vehicle at 410 m lies at 422"):
        layout.station_inputs(410.0, [-12.0, 12.0])
    with pytest.raises(ParameterError, match="vehicle distance must be one number"):
        layout.station_inputs([1.0, 2.0], [0.0])
    with pytest.raises(ParameterError, match="station offsets must be 1 to"):
        layout.station_inputs(100.0, [0.0, math.nan])
    with pytest.raises(ParameterError, match="curvature 0.01 1/m"):
        uniform_curve_inputs([0.0], curvature=0.01, cant_angle=0.0)
    with pytest.raises(ParameterError, match="cant_angle 0.2 rad"):
        uniform_curve_inputs([0.0], curvature=0.001, cant_angle=0.2)


def test_the_layout_cannot_be_changed_after_its_checks():
    layout = _curve()
    with pytest.raises(ValueError, match="read-only"):
        layout.cant_mm[2] = 500.0
