"""Contact geometry: cones (closed forms), symmetry, an independent check that the contact
points lie on both profiles without overlap, events, and bad set-ups."""

import numpy as np
import pytest
from scipy.optimize import fsolve

from railsym.contact import (
    AmplitudeError,
    ProfileError,
    SetupError,
    Track,
    cone,
    contact_table,
    equivalent_conicity,
    load_profile,
    make_profile,
    track_setup,
)


def circle_rail(radius=300.0):
    y = np.linspace(-35, 35, 1401)
    return make_profile(y, np.sqrt(radius**2 - y**2) - radius, kind="rail", name="circle")


RAILS = [
    ("60E1", "1:40", 14.0),
    ("60E1", "none", 14.0),
    ("EN15302-rail-A", "1:20", 14.0),
    ("circle", "none", 1.0),  # a crown only: the gauge measured 1 mm below its top
]


@pytest.mark.parametrize("slope", [1 / 40, 1 / 20])
@pytest.mark.parametrize("rail, inclination, height", RAILS)
def test_a_cone_on_any_rail_gives_two_lambda_y_and_conicity_lambda(
    slope, rail, inclination, height
):
    rail = circle_rail() if rail == "circle" else rail
    track = track_setup(inclination=inclination, gauge_height_mm=height)
    table = contact_table(cone(slope), rail, track, max_shift_mm=8.0)
    y = table.shift_mm
    assert np.abs(table["delta_r_mm"] - 2 * slope * y).max() < 1e-12 * 8
    assert np.allclose(table["contact_angle_left_rad"], np.arctan(slope), atol=1e-12)
    assert table.nominal.conicity == pytest.approx(slope, rel=1e-12)
    curve = equivalent_conicity(table)  # every amplitude up to the table's end
    assert curve.amplitude_mm.max() > 7.9
    assert np.allclose(curve.klingel, slope, rtol=1e-8)
    assert np.allclose(curve.regression, slope, rtol=1e-10)
    # Klingel's wavelength 2 pi sqrt(e r0 / lambda), e and r0 in m
    e, r0 = table.nominal.contact_half_distance_mm / 1e3, table.nominal.rolling_radius_mm / 1e3
    assert np.allclose(curve.wavelength_m, 2 * np.pi * np.sqrt(e * r0 / slope), rtol=1e-8)


def test_unequal_wheel_radii_shift_delta_r_by_their_difference():
    track = track_setup(rolling_radius_mm=460.0, rolling_radius_right_mm=459.8)
    table = contact_table(cone(0.05), "60E1", track, max_shift_mm=8.0)
    assert np.abs(table["delta_r_mm"] - (0.2 + 0.1 * table.shift_mm)).max() < 1e-11
    curve = equivalent_conicity(table, [1.0, 3.0, 6.0])
    assert np.allclose(curve.klingel, 0.05, rtol=1e-8)
    assert np.allclose(curve.centre_mm, -2.0, atol=1e-9)  # delta_r = 0 at y = -2 mm
    with pytest.raises(AmplitudeError, match="beyond flange contact"):
        equivalent_conicity(table, [6.1])


def _exact_cone_on_circle(y, *, slope, radius, track):
    """Rigid wheelset with roll, cone on a circular crown, by plane geometry: each wheel's
    generator line lies `radius` above the crown's centre. Returns roll, delta_r, the left
    wheel's contact coordinate and contact angle."""
    r0, offset = track.rolling_radius_left_mm, track.flange_back_mm / 2 + 70.0
    centre = np.array([track.gauge_mm / 2 + np.sqrt(2 * radius - 1.0), -radius])

    def line(y_a, phi, z):
        c, s = np.cos(phi), np.sin(phi)
        origin = np.array([y_a + c * offset + s * r0, z + s * offset - c * r0])
        direction = np.array([c - s * slope, s + c * slope])
        normal = np.array([-direction[1], direction[0]]) / np.hypot(*direction)
        foot = centre + radius * normal
        along = (foot - origin) @ direction / (direction @ direction)
        return (origin - centre) @ normal, along, np.arctan2(direction[1], direction[0])

    def equations(x):
        phi, z = x
        y_a = y - r0 * np.sin(phi)
        return [line(y_a, phi, z)[0] - radius, line(-y_a, -phi, z)[0] - radius]

    phi, z = fsolve(equations, [0.0, r0], xtol=1e-13)
    y_a = y - r0 * np.sin(phi)
    _, s_left, angle = line(y_a, phi, z)
    _, s_right, _ = line(-y_a, -phi, z)
    return phi, slope * (s_right - s_left), s_left, angle


def test_rigid_wheelset_with_roll_matches_the_exact_cone_on_a_circular_crown():
    slope, radius = 0.05, 300.0
    track = track_setup(inclination="none", gauge_height_mm=1.0)
    table = contact_table(cone(slope), circle_rail(radius), track, roll=True, max_shift_mm=8)
    for y in (0.5, 2.0, 5.0, 7.5):
        phi, delta_r, s_left, angle = _exact_cone_on_circle(
            y, slope=slope, radius=radius, track=track
        )
        assert table("roll_angle_rad", y) == pytest.approx(phi, abs=1e-12)
        assert table("delta_r_mm", y) == pytest.approx(delta_r, abs=1e-9)
        assert table("contact_angle_left_rad", y) == pytest.approx(angle, abs=1e-12)
        assert table("wheel_contact_left_mm", y) == pytest.approx(s_left, abs=1e-5)
    # the rolling cone's delta_r exceeds 2 lambda y by the roll: lambda (1 + R dphi/dy)
    nominal = table.nominal
    first_order = slope * (1 + radius * nominal.roll_slope_per_mm)
    assert nominal.conicity == pytest.approx(first_order, rel=1e-4)
    assert nominal.conicity > 1.02 * slope
    # the exact slopes at the rows are the derivatives of the exact solution
    h = 1e-4
    roll = [_exact_cone_on_circle(2.0 + d, slope=slope, radius=radius, track=track)[0]
            for d in (h, -h)]  # fmt: skip
    fd = (roll[0] - roll[1]) / (2 * h)
    row = int(np.argmin(np.abs(table.shift_mm - 2.0)))
    assert table.slopes["roll_angle_rad"][row] == pytest.approx(fd, rel=1e-6)


PAIRS = [
    ("S1002", "60E1", "1:40"),
    ("EN15302-A", "EN15302-rail-A", "1:20"),
]


@pytest.mark.parametrize("roll", [False, True])
@pytest.mark.parametrize("wheel, rail, inclination", PAIRS)
def test_symmetric_pairs_give_antisymmetric_delta_r_and_mirrored_angles(
    wheel, rail, inclination, roll
):
    table = contact_table(wheel, rail, track_setup(inclination=inclination), roll=roll)
    y = table.shift_mm
    assert np.allclose(y, -y[::-1], atol=1e-12)
    flip = slice(None, None, -1)
    assert np.abs(table["delta_r_mm"] + table["delta_r_mm"][flip]).max() < 1e-9
    assert np.abs(table["roll_angle_rad"] + table["roll_angle_rad"][flip]).max() < 1e-12
    left, right = table["contact_angle_left_rad"], table["contact_angle_right_rad"]
    assert np.abs(left - right[flip]).max() < 1e-9
    assert np.abs(table["contact_y_left_mm"] + table["contact_y_right_mm"][flip]).max() < 1e-9
    mid = np.linspace(-3, 3, 13)
    assert np.allclose(table("delta_r_mm", mid), -table("delta_r_mm", -mid), atol=1e-9)


def _placed_rail(rail, track, step=0.002):
    """The rail in its side frame, computed here from its own spline (turn, gauge point by
    interpolation, shift): heights on a fine grid for np.interp."""
    angle = np.arctan(track.inclination) - np.arctan(rail.inclination)
    y = np.arange(*rail.extent, step)
    z = rail.height(y)
    u, v = np.cos(angle) * y - np.sin(angle) * z, np.sin(angle) * y + np.cos(angle) * z
    top = int(np.argmax(v))
    level = v[top] if rail.top_mm is None or angle else rail.top_mm
    gauge_side = slice(0, top + 1)
    u_gauge = np.interp(level - track.gauge_height_mm, v[gauge_side], u[gauge_side])
    return u - u_gauge + track.gauge_mm / 2, v - level


@pytest.mark.parametrize("roll", [False, True])
def test_contact_points_lie_on_both_profiles_and_the_profiles_do_not_overlap(roll):
    """Independent of the table's search: the whole wheel profile, sampled every 0.01 mm
    and placed where the table puts the wheelset, against the rail placed here."""
    track = track_setup(inclination="1:40")
    wheel, rail = load_profile("S1002"), load_profile("60E1")
    table = contact_table(wheel, rail, track, roll=roll)
    rail_u, rail_v = _placed_rail(rail, track)
    s = np.arange(-69.0, 59.9, 0.01)
    zw = wheel.height(s)
    offset = track.flange_back_mm / 2 + 70.0
    for y in (-6.0, -2.5, 0.0, 1.3, 4.0, table.flange_contact_mm[1] + 0.2):
        row = int(np.argmin(np.abs(table.shift_mm - y)))
        for side, sign in (("left", 1.0), ("right", -1.0)):
            phi, u_c = (
                sign * table["roll_angle_rad"][row],
                sign * table[f"contact_y_{side}_mm"][row],
            )
            height = table["axle_height_mm"][row] + phi * (0 if roll else u_c)
            y_a = sign * table["axle_shift_mm"][row]
            c, sn = np.cos(phi if roll else 0.0), np.sin(phi if roll else 0.0)
            u = y_a + c * (offset + s) - sn * (zw - track.radius(0))
            v = height + sn * (offset + s) + c * (zw - track.radius(0))
            over = (u > rail_u[0]) & (u < rail_u[-1])
            gap = v[over] - np.interp(u[over], rail_u, rail_v)
            assert gap.min() > -2e-6  # no overlap anywhere
            # the wheel's contact point, from the wheel profile, is the table's rail point
            k = np.interp(table[f"wheel_contact_{side}_mm"][row], s, np.arange(s.size))
            assert np.interp(k, np.arange(s.size), u) == pytest.approx(u_c, abs=1e-4)
            assert np.interp(u_c, rail_u, rail_v) == pytest.approx(
                table[f"contact_z_{side}_mm"][row], abs=2e-6
            )
            assert abs(gap.min()) < 1e-5  # and it touches (to the 0.01 mm sampling here)


def test_s1002_on_60e1_reports_flange_contact_jumps_and_two_point_contact():
    table = contact_table("S1002", "60E1", track_setup(inclination="1:40"))
    negative, positive = table.flange_contact_mm
    assert 5.0 < positive < 8.0 and negative == pytest.approx(-positive)
    assert np.degrees(table["contact_angle_left_rad"]).max() > 60  # it climbs the flank
    to_flange = [j for j in table.jumps if j.side == "left" and j.wheel_mm[1] < -25]
    assert to_flange, "the jump of the left contact to the flange root"
    row = int(np.argmin(np.abs(table.shift_mm - to_flange[0].shift_mm[0])))
    assert table["two_point_left"][row] or table["two_point_left"][row + 1]
    assert not table["two_point_left"][np.abs(table.shift_mm) < 0.5].all()


def test_table_dict_nominal_and_interpolants():
    table = contact_table("S1002", "60E1", track_setup(inclination="1:40"))
    data = table.as_dict()
    assert list(data)[0] == "rail_level_shift_mm"
    for key in ("delta_r_mm", "roll_angle_rad", "contact_angle_left_rad",
                "wheel_contact_right_mm", "rail_contact_left_mm"):  # fmt: skip
        assert key in data and data[key].shape == data["rail_level_shift_mm"].shape
    nominal = table.nominal
    assert nominal.rolling_radius_mm == pytest.approx(460, abs=1)
    assert 740 < nominal.contact_half_distance_mm < 770
    assert 0.0 < nominal.conicity < 0.5
    spline = table.interpolant("delta_r_mm")
    y = np.linspace(-2, 2, 9)
    assert np.allclose(spline.derivative()(y), table("delta_r_mm", y, nu=1))
    # the interpolant honours the exact slope at the rows where it is smooth
    row = int(np.argmin(np.abs(table.shift_mm)))
    assert spline.derivative()(0.0) == pytest.approx(table.slopes["delta_r_mm"][row])


BAD_TRACKS = [
    (dict(gauge_mm=3000.0), "gauge_mm = 3000"),
    (dict(flange_back_mm=1440.0), "flange_back_mm = 1440"),
    (dict(inclination=0.2), "inclination = 0.2"),
    (dict(rolling_radius_left_mm=0.0), "rolling_radius_left_mm = 0"),
    (dict(rolling_radius_right_mm=float("nan")), "rolling_radius_right_mm = nan"),
    (dict(gauge_height_mm=-1.0), "gauge_height_mm = -1"),
]


@pytest.mark.parametrize("values, message", BAD_TRACKS)
def test_track_values_outside_their_domain_are_refused(values, message):
    with pytest.raises(SetupError, match=message):
        Track(**values)


def test_wheels_that_cannot_touch_their_rails_at_the_gauge_are_refused():
    with pytest.raises(SetupError, match="sits on its flange"):
        contact_table("S1002", "60E1", Track(gauge_mm=1400.0, flange_back_mm=1360.0))
    with pytest.raises(SetupError, match="does not touch its rail"):
        contact_table("S1002", "60E1", Track(gauge_mm=1435.0, flange_back_mm=1200.0))
    with pytest.raises(ProfileError, match="'60E1' is a rail profile, not a wheel"):
        contact_table("60E1", "60E1")
    with pytest.raises(SetupError, match="flange_back_mm is needed: no nominal"):
        track_setup("metre")
    with pytest.raises(SetupError, match="step_mm = 0 must lie"):
        contact_table("S1002", "60E1", step_mm=0)
    with pytest.raises(SetupError, match="max_shift_mm = 'far' is not a number"):
        contact_table("S1002", "60E1", max_shift_mm="far")


def test_amplitudes_beyond_flange_contact_and_shifts_beyond_the_table_are_refused():
    table = contact_table("S1002", "60E1", track_setup(inclination="1:40"))
    with pytest.raises(AmplitudeError, match="beyond flange contact") as info:
        equivalent_conicity(table, [3.0, 12.0])
    assert "\n" not in str(info.value)
    with pytest.raises(AmplitudeError, match="finite length > 0"):
        equivalent_conicity(table, [0.0])
    with pytest.raises(SetupError, match="outside the contact table"):
        table("delta_r_mm", 15.0)


def test_the_interpolant_between_rows_matches_a_table_computed_there():
    """Hermite cubics with the exact row slopes: halfway between two rows of a 0.05 mm
    table, the contact geometry computed directly (a 0.025 mm table) is met to 1e-5 mm
    on the tread; across a contact jump nothing overshoots the rows either side."""
    track = track_setup(inclination="1:40")
    coarse = contact_table("S1002", "60E1", track, step_mm=0.05)
    fine = contact_table("S1002", "60E1", track, step_mm=0.025)
    mid = coarse.shift_mm[:-1] + 0.025
    mid = mid[np.abs(mid) < 4.5]
    for jump in coarse.jumps:
        mid = mid[(mid < jump.shift_mm[0] - 0.06) | (mid > jump.shift_mm[1] + 0.06)]
    for key, tolerance in (("delta_r_mm", 1e-5), ("contact_angle_left_rad", 1e-6),
                           ("wheel_contact_left_mm", 1e-4), ("roll_angle_rad", 1e-11)):  # fmt: skip
        assert np.abs(coarse(key, mid) - fine(key, mid)).max() < tolerance, key
    y = coarse.shift_mm
    jumps = [int(np.argmin(np.abs(y - j.shift_mm[0]))) for j in coarse.jumps]
    assert jumps
    for key in ("delta_r_mm", "contact_angle_left_rad", "contact_angle_right_rad"):
        values, spline = coarse[key], coarse.interpolant(key)
        for i in jumps:
            between = spline(np.linspace(y[i], y[i + 1], 11))
            low, high = sorted(values[i : i + 2])
            assert low - 1e-9 <= between.min() and between.max() <= high + 1e-9, (key, y[i])


def test_a_noisy_measured_wheel_smoothed_gives_the_clean_wheels_conicity():
    rng = np.random.default_rng(1)
    clean = load_profile("S1002")
    y = np.sort(rng.uniform(-69, 59, 1300))  # uneven, 5 um noise: a MiniProf-like scan
    measured = make_profile(
        y, clean.height(y) + rng.normal(0, 0.005, y.size), kind="wheel", name="measured"
    )
    track = track_setup(inclination="1:40")
    amplitudes = [1.0, 2.0, 3.0, 4.0, 6.0]
    expected = equivalent_conicity(contact_table(clean, "60E1", track), amplitudes).klingel
    smoothed = measured.resampled(step_mm=0.1, smooth_mm=0.3)
    ours = equivalent_conicity(contact_table(smoothed, "60E1", track), amplitudes).klingel
    assert np.abs(ours - expected).max() < 0.015  # at 1 mm: a contact jump at 0.2 mm
    assert abs(ours[2] - expected[2]) < 0.005  # at 3 mm


def test_a_gauge_for_the_track_works_and_other_things_are_refused_saying_what_to_pass():
    """railsym.contact_table('S1002', '60E1', 1676) raised AttributeError: a gauge (mm or
    name) is a track with track_setup's defaults; what is no track, table, contact or
    vehicle is an InputError saying what to pass, at each public contact entry point."""
    import railsym
    from railsym.errors import InputError

    by_number = railsym.contact_table("S1002", "60E1", 1676)
    assert by_number.setup["track"] == track_setup("indian-broad")
    assert railsym.contact_table("S1002", "60E1", "standard").setup["track"] == track_setup()
    coach = railsym.load("wheelset_knife_edge")
    on_gauge = railsym.on_profiles(coach, "S1002", "60E1", 1435.0)
    assert on_gauge["conicity"] == railsym.on_profiles(coach, "S1002", "60E1")["conicity"]
    table = railsym.contact_table("S1002", "60E1")
    contact = railsym.linear_contact(table)
    for call, message in [
        (lambda: railsym.contact_table("S1002", "60E1", {"gauge": 1676}), "track_setup"),
        (lambda: railsym.contact_table("S1002", "60E1", True), "is not a track"),
        (lambda: railsym.equivalent_conicity("S1002"), "contact_table"),
        (lambda: railsym.linear_contact(coach), "contact_table"),
        (lambda: railsym.with_contact(coach, table), "linear_contact"),
        (lambda: railsym.with_contact("icf37", contact), "railsym.load"),
        (lambda: railsym.on_profiles("icf37", "S1002", "60E1"), "railsym.load"),
    ]:
        with pytest.raises(InputError, match=message) as caught:
            call()
        assert "\n" not in str(caught.value)
