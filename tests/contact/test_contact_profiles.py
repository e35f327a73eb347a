"""Profiles: the built-ins against their sources, the readers, resampling that does not
shift, and one clear line for each kind of bad input."""

import numpy as np
import pytest
from conftest import DATA

from railsym.contact import (
    ProfileError,
    builtin_names,
    cone,
    contact_table,
    equivalent_conicity,
    load_profile,
    make_profile,
    read_csv,
    read_simpack,
    s1002,
    track_setup,
)
from railsym.contact.builtin import _BOUNDS, s1002_radius_increase
from railsym.errors import RailsymError


def test_s1002_from_its_formulas_equals_the_benchmark_point_file():
    # the Manchester benchmark file (CONTACT examples, Apache-2.0) in SIMPACK form
    file = read_simpack(DATA / "MBench_S1002_v3.prw")
    assert file.kind == "wheel" and file.extent[0] < -69 and file.extent[1] == 60.0
    assert np.abs(-s1002_radius_increase(file.y) - file.z).max() < 1e-5
    assert np.abs(s1002().height(file.y) - file.z).max() < 1e-5  # the surface the geometry uses


def test_s1002_sections_join_and_the_profile_has_its_landmarks():
    # flange tip about 28 mm below the tape circle (flange height of S1002 per EN 13715)
    y = np.linspace(-70, 60, 130001)
    f = s1002_radius_increase(y)
    assert np.isfinite(f).all()
    assert 27.5 < f.max() < 28.5
    inner = np.array(_BOUNDS[1:-1])  # where two sections meet: the published coefficients
    jumps = s1002_radius_increase(inner + 1e-9) - s1002_radius_increase(inner - 1e-9)
    assert np.abs(jumps).max() < 2e-4  # leave jumps up to 1.2e-4 mm (at S = -35)


def test_every_builtin_loads_with_its_source():
    for name in builtin_names():
        profile = load_profile(name)
        assert profile.source and profile.kind in ("wheel", "rail")
        assert np.all(np.diff(profile.y) > 0)


def test_sixty_e1_is_the_canted_benchmark_rail_and_symmetric_when_set_upright():
    rail = load_profile("60E1")
    assert rail.inclination == pytest.approx(1 / 40)
    angle = -np.arctan(1 / 40)  # turn back to upright: the head must be symmetric
    y = np.linspace(*rail.extent, 20001)
    z = rail.height(y)
    u, v = np.cos(angle) * y - np.sin(angle) * z, np.sin(angle) * y + np.cos(angle) * z
    axis = u[np.argmax(v)]
    t = np.linspace(0, 25, 200)
    assert np.abs(np.interp(axis + t, u, v) - np.interp(axis - t, u, v)).max() < 0.01


def test_csv_with_header_and_options(tmp_path):
    profile = s1002()
    path = tmp_path / "wheel.csv"
    lines = ["# kind: wheel", "# lateral: centre", "# vertical: down", "# name: measured"]
    lines += ["y_mm,z_mm"] + [
        f"{-y:.6f},{-z:.6f}" for y, z in zip(profile.y, profile.z, strict=True)
    ]
    path.write_text("\n".join(lines))
    read = read_csv(path)
    assert read.name == "measured" and read.kind == "wheel" and read.back_face_mm == -70
    assert np.abs(read.height(profile.y[100:-100]) - profile.z[100:-100]).max() < 1e-5
    # keyword options win over the header
    assert read_csv(path, name="other").name == "other"


def test_two_column_file_in_the_en15302_orientation_works_as_it_is(tmp_path):
    profile = load_profile("EN15302-A")
    path = tmp_path / "A.dat"
    path.write_text(
        "\n".join(f"{y:.5f} {z:.5f}" for y, z in zip(profile.y, profile.z, strict=True))
    )
    read = read_csv(path, kind="wheel")
    assert np.allclose(read.y, profile.y) and np.allclose(read.z, profile.z, atol=1e-5)


def test_a_two_column_wheel_file_gives_the_builtins_conicity(tmp_path):
    """S1002's points in two columns (y, z in mm, EN 15302 orientation), no header: the
    same conicity as the built-in profile (the points written in full: the tread's contact
    is nearly conformal, and points rounded to 1e-6 mm move its conicity by 2e-4)."""
    wheel = s1002()
    path = tmp_path / "s1002.txt"
    path.write_text(
        "\n".join(f"{y!r} {z!r}" for y, z in zip(wheel.y.tolist(), wheel.z.tolist(), strict=True))
    )
    track = track_setup(1435)
    conicity = [
        equivalent_conicity(contact_table(w, "60E1", track), [3.0]).klingel for w in ("S1002", path)
    ]
    assert conicity[1] == pytest.approx(conicity[0], rel=1e-9)


def test_points_given_from_the_field_side_are_reordered_and_mirroring_undoes_itself():
    profile = cone(0.05)
    reversed_ = make_profile(profile.y[::-1], profile.z[::-1], kind="wheel", name="rev")
    assert np.array_equal(reversed_.y, profile.y)
    twice = profile.mirrored().mirrored()
    assert np.array_equal(twice.y, profile.y) and np.array_equal(twice.z, profile.z)
    assert np.allclose(profile.mirrored().height(-profile.y[5:-5]), profile.z[5:-5])


def test_resampling_a_clean_profile_leaves_it_unchanged():
    profile = s1002()
    y = np.linspace(-60, 55, 2001)
    # interpolating: within the 1e-4 mm the 0.1 mm arc-length grid gives at S1002's
    # curvature jumps
    resampled = profile.resampled(step_mm=0.1)
    assert np.abs(resampled.height(y) - profile.height(y)).max() < 1e-4
    # smoothing: only the stated shrink smooth^2 / (2 R), R = 12 mm the smallest radius
    # of S1002, measured vertically (up to 3 times that on the 70 degree flank)
    smooth = 0.2
    smoothed = profile.resampled(step_mm=0.1, smooth_mm=smooth)
    assert np.abs(smoothed.height(y) - profile.height(y)).max() < 3 * smooth**2 / (2 * 12.0)


def test_smoothing_a_noisy_uneven_profile_removes_noise_without_shifting_it():
    rng = np.random.default_rng(3)
    clean = s1002()
    y = np.sort(rng.uniform(-65, 58, 1500))  # unevenly spaced, like a measurement
    sigma = 0.01
    noisy = make_profile(
        y, clean.height(y) + rng.normal(0, sigma, y.size), kind="wheel", name="noisy"
    )
    smoothed = noisy.resampled(step_mm=0.1, smooth_mm=0.3)
    grid = np.linspace(-55, 50, 3001)
    error = smoothed.height(grid) - clean.height(grid)
    assert np.sqrt(np.mean(error**2)) < 0.5 * sigma  # noise removed
    assert abs(np.mean(error)) < 0.05 * sigma  # no vertical shift
    # no lateral shift either: the best lateral offset of the flange flank is nil
    flank = np.linspace(-42, -30, 601)
    offsets = np.linspace(-0.2, 0.2, 401)
    misfit = [np.mean((smoothed.height(flank) - clean.height(flank - d)) ** 2) for d in offsets]
    assert abs(offsets[int(np.argmin(misfit))]) < 0.01


def test_simpack_reader_applies_mirror_and_units(tmp_path):
    text = (DATA / "MBench_S1002_v3.prw").read_text()
    # the same points in metres with the unit factor saying so
    body = text.split("point.begin")[1].split("point.end")[0]
    rows = [r.split() for r in body.splitlines() if r.strip() and not r.strip().startswith("!")]
    metres = "\n".join(f"{float(a) / 1000:.10e} {float(b) / 1000:.10e}" for a, b in rows)
    header = text.split("point.begin")[0].replace("+1.000000000000000e+03", "+1.0e+00")
    (tmp_path / "m.prw").write_text(header + "point.begin\n" + metres + "\npoint.end\n")
    read = read_simpack(tmp_path / "m.prw")
    assert np.abs(read.height(read.y) + s1002_radius_increase(read.y)).max() < 1e-5


BAD = [
    ("metres", dict(y=np.linspace(-0.07, 0.06, 50), z=np.zeros(50)), "look like metres"),
    ("too wide", dict(y=np.linspace(-700, 600, 50), z=np.zeros(50)), "give millimetres"),
    ("NaN", dict(y=np.r_[np.linspace(-70, 60, 49), np.nan], z=np.zeros(50)), "not a finite"),
    ("few", dict(y=[0.0, 1, 2, 3, 4, 5], z=[0.0] * 6), "6 points"),
    ("many", dict(y=np.linspace(-70, 60, 200_001), z=np.zeros(200_001)), "200001 points"),
    ("repeated", dict(y=np.r_[0, 1, 1, np.arange(2, 20)], z=np.zeros(21)), "repeats point"),
    (
        "unsorted",
        dict(y=np.random.default_rng(0).permutation(np.arange(30.0)), z=np.zeros(30)),
        "unsorted",
    ),
    (
        "undercut",
        dict(y=np.r_[np.arange(20.0), 18.5, 18.0, 17.5], z=np.r_[np.zeros(20), -1, -2, -3]),
        "turns back",
    ),
]


@pytest.mark.parametrize("label, points, message", BAD, ids=[b[0] for b in BAD])
def test_bad_points_give_one_clear_line(label, points, message):
    with pytest.raises(ProfileError, match=message) as info:
        make_profile(points["y"], points["z"], kind="wheel", name=label)
    text = str(info.value)
    assert "\n" not in text and f"'{label}'" in text
    assert isinstance(info.value, RailsymError)


def test_a_loop_is_named_as_a_loop():
    t = np.linspace(-3 * np.pi, 3 * np.pi, 200)  # a prolate cycloid: it loops
    y, z = 3 * (t - 2 * np.sin(t)), 3 * (1 - np.cos(t))
    with pytest.raises(ProfileError, match="crosses itself"):
        make_profile(y, z, kind="rail", name="loop")


@pytest.mark.parametrize(
    "content, message",
    [
        ("# kind: wheel\n1,2\n3,4\nfive,6\n", "line 4"),
        ("# kind: wheel\n1,5;2,5\n", "decimal commas"),
        ("1 2\n3 4\n", "wheel or a rail"),
        ("", "no points"),
    ],
)
def test_bad_files_give_one_clear_line(tmp_path, content, message):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    with pytest.raises(ProfileError, match=message):
        read_csv(path)


def test_missing_file_and_unknown_builtin(tmp_path):
    with pytest.raises(ProfileError, match="not found"):
        load_profile(tmp_path / "none.csv")
    with pytest.raises(ProfileError, match="no built-in profile 'S1003'"):
        load_profile("S1003")


def s1002_file(tmp_path, header, *, encoding="utf-8", name="wheel.csv"):
    """S1002's points as a CSV file with `header` lines before them."""
    profile = s1002(step_mm=0.5)
    points = [f"{y!r}, {z!r}" for y, z in zip(profile.y.tolist(), profile.z.tolist(), strict=True)]
    path = tmp_path / name
    path.write_text("\n".join([*header, *points]) + "\n", encoding=encoding)
    return path


@pytest.mark.parametrize(
    "header, role, message",
    [
        ("# kind: rail", "wheel", "'# kind: rail'.* used as a wheel"),
        ("# kind: wheel", "rail", "'# kind: wheel'.* used as a rail"),
        ("# kind: bogie", "wheel", "'# kind: bogie' is not a kind of profile"),
        ("# kind: bogie", None, "'# kind: bogie' is not a kind of profile"),
    ],
)
def test_a_file_whose_kind_does_not_fit_its_role_is_refused(tmp_path, header, role, message):
    """The header's kind is what the file says it is: a rail file given as a wheel (the
    command line's --wheel passes kind='wheel') or an unknown kind is refused, in one
    line that names the file and the kind."""
    path = s1002_file(tmp_path, [header])
    with pytest.raises(ProfileError, match=message) as caught:
        load_profile(path, kind=role)
    assert str(path) in str(caught.value) and "\n" not in str(caught.value)


def test_a_builtin_or_simpack_profile_of_the_other_kind_is_refused(tmp_path):
    with pytest.raises(ProfileError, match="profile '60E1' is a rail profile, not a wheel"):
        load_profile("60E1", kind="wheel")
    with pytest.raises(ProfileError, match=r"MBench_S1002_v3.prw is a wheel profile, not a rail"):
        load_profile(DATA / "MBench_S1002_v3.prw", kind="rail")
    assert load_profile("S1002", kind="wheel").kind == "wheel"


def test_a_csv_saved_with_a_byte_order_mark_reads_as_without(tmp_path):
    """Spreadsheets save UTF-8 with a byte-order mark: the file reads as without it."""
    plain = read_csv(s1002_file(tmp_path, [], name="plain.csv"), kind="wheel")
    marked = read_csv(s1002_file(tmp_path, [], name="bom.csv", encoding="utf-8-sig"), kind="wheel")
    assert (tmp_path / "bom.csv").read_bytes()[:3] == b"\xef\xbb\xbf"
    assert np.array_equal(marked.y, plain.y) and np.array_equal(marked.z, plain.z)
    headed = s1002_file(tmp_path, ["# kind: wheel"], name="headed.csv", encoding="utf-8-sig")
    assert read_csv(headed).kind == "wheel"  # the header on the first line is still read


def rail_a_file(tmp_path, header):
    """EN 15302 rail A's points (canted 1:20) as a file, with `header` lines."""
    rail = load_profile("EN15302-rail-A")
    path = tmp_path / "rail_a.csv"
    points = [f"{y!r} {z!r}" for y, z in zip(rail.y.tolist(), rail.z.tolist(), strict=True)]
    path.write_text("\n".join(["# kind: rail", "# inclination: 1:20", *header, *points]) + "\n")
    return path


def test_a_rail_file_states_its_top_of_rail_level(tmp_path):
    """Rail A's points put its running surface at z = 0 (its gauge point lies 14 mm below,
    EN15302-rail-A's docstring); the canted head's highest point is 0.49 mm above. A file
    of the same points that says '# top-of-rail: 0 mm' gives the built-in's table; without
    it the gauge is measured 14 mm below the highest point, and the table differs."""
    from railsym.contact import contact_table, track_setup

    track = track_setup("standard", inclination="1:20")
    builtin = contact_table("EN15302-A", "EN15302-rail-A", track)
    stated = read_csv(rail_a_file(tmp_path, ["# top-of-rail: 0 mm"]))
    assert stated.top_mm == 0.0
    same = contact_table("EN15302-A", stated, track)
    assert np.array_equal(same.shift_mm, builtin.shift_mm)
    assert np.abs(same["delta_r_mm"] - builtin["delta_r_mm"]).max() < 1e-9
    bare = read_csv(rail_a_file(tmp_path, []))
    assert bare.top_mm is None and 0.48 < bare.z.max() < 0.50
    moved = contact_table("EN15302-A", bare, track).setup["placed_rails"][0]
    assert abs(moved.shift_v - builtin.setup["placed_rails"][0].shift_v) > 0.4
    for spelling in ("# top_of_rail_mm: 0", "# Top-Of-Rail: 0.0mm"):
        assert read_csv(rail_a_file(tmp_path, [spelling])).top_mm == 0.0


@pytest.mark.parametrize(
    "kind, header, message",
    [
        ("rail", "# top-of-rail: high", "'# top_of_rail_mm: high' is not a number"),
        ("rail", "# top-of-rail: -172", "-172' must lie within 5 mm of the profile's highest"),
        ("wheel", "# top-of-rail: 0", "'# top_of_rail_mm: 0' is a rail's setting"),
        ("rail", "# back_face_mm: -70", "'# back_face_mm: -70' is a wheel's setting"),
    ],
)
def test_a_top_of_rail_level_that_cannot_be_is_refused(tmp_path, kind, header, message):
    path = rail_a_file(tmp_path, [header])
    path.write_text(path.read_text().replace("# kind: rail", f"# kind: {kind}"))
    with pytest.raises(ProfileError, match=message):
        read_csv(path)
