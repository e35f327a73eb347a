"""The linear model's contact from profiles: the second-order geometry it uses against an
independent expansion, a cone on a knife-edge rail against the typed conicity, and the
gravitational stiffness of S1002 on 60E1 against the rigid wheelset of the contact tables."""

import numpy as np
import pytest
import sympy as sp
from conftest import condensed_gravitational

import railsym
from generator import contact_geometry as cg
from railsym.contact import cone, contact_table, make_profile, track_setup
from railsym.contact.quasilinear import linear_contact, with_contact

T, C_W, RHO = sp.symbols("t c_w rho", real=True)


def _general_gap_expansion(side):
    """h to second order for a tread of revolution of slope t and radius curvature c_w
    (R(s) = r0 - side t s + c_w s^2 / 2 about the contact) on a rail head of height
    side t Y - Y^2 / (2 rho): the vertical gap minimised over the tread's angle a and
    lateral position e, by the stationary point of its quadratic part. Also the first-order
    change of the rolling radius at the minimiser."""
    eps, a, e = sp.symbols("epsilon a e")
    radius = cg.RADIUS - side * T * e + C_W * e**2 / 2
    tread = sp.Matrix([radius * sp.sin(a), side * cg.HALF_DISTANCE + e, -radius * sp.cos(a)])
    y, z, phi, psi = (eps * v for v in cg.LOCAL)
    rz = sp.Matrix([[sp.cos(psi), -sp.sin(psi), 0], [sp.sin(psi), sp.cos(psi), 0], [0, 0, 1]])
    rx = sp.Matrix([[1, 0, 0], [0, sp.cos(phi), -sp.sin(phi)], [0, sp.sin(phi), sp.cos(phi)]])
    point = sp.Matrix([0, y, cg.RADIUS + z]) + rz * rx * tread
    lateral = point[1] - side * cg.HALF_DISTANCE
    gap = point[2] - (side * T * lateral - lateral**2 / (2 * RHO))
    rest = {a: 0, e: 0, eps: 0}
    v = (a, e)
    b = sp.Matrix([sp.diff(gap, eps, x).subs(rest) for x in v])
    hessian = sp.Matrix(2, 2, lambda i, j: sp.diff(gap, v[i], v[j]).subs(rest))
    first = sp.diff(gap, eps).subs(rest)
    second = sp.diff(gap, eps, 2).subs(rest) / 2 - (b.T * hessian.inv() * b)[0] / 2
    e_star = (-hessian.inv() * b)[1]
    return first, second, sp.diff(radius, e).subs(e, 0) * e_star


@pytest.mark.parametrize("side", [1, -1])
def test_profile_terms_are_the_exact_second_order_gap_but_the_crown_roll_term(side):
    """generator.contact_geometry's h with t, kappa = c_w / (1 - c_w rho) and d = rho (1 +
    t^2) equals the independent expansion less -rho (1 + t^2)^2 phi^2 / 2 (the term its
    docstring leaves out); the exact rolling-radius change is t / (1 - c_w rho) times
    u = y + (r0 + d) phi."""
    first, second, radius_change = _general_gap_expansion(side)
    kappa, depth = C_W / (1 - C_W * RHO), RHO * (1 + T**2)
    ours = cg.solve_contact(side).height.subs(
        {cg.TANGENT: T, cg.ANGLE_SLOPE: kappa, cg.DEPTH: depth}, simultaneous=True
    )
    ours_first = cg.first_order(ours)
    left_out = -RHO * (1 + T**2) ** 2 * cg.PHI**2 / 2
    assert sp.simplify(ours_first - first) == 0
    assert sp.simplify(sp.expand(ours - ours_first) + left_out - second) == 0
    u = cg.Y + (cg.RADIUS + depth) * cg.PHI
    assert sp.simplify(radius_change - side * T / (1 - C_W * RHO) * u) == 0


def knife_edge_rail():
    """A wedge with flanks of slope 2: a cone's contact stays on its edge."""
    y = np.round(np.arange(-20.0, 20.005, 0.01), 10)
    return make_profile(y, -2.0 * np.abs(y), kind="rail", name="knife edge")


def crown_rail(radius):
    y = np.linspace(-0.9 * radius, 0.9 * radius, 1801)
    return make_profile(y, np.sqrt(radius**2 - y**2) - radius, kind="rail", name="crown")


def _typed(vehicle, table, conicity, *, depth_m=0.0):
    """Today's model: the typed conicity with the table's rolling radius and l0, on a rail
    head whose centre of curvature lies `depth_m` below the contact (0: a knife edge)."""
    n = table.nominal
    return vehicle.with_values(
        {
            "conicity": conicity,
            "rolling_radius": n.rolling_radius_mm / 1e3,
            "contact_half_distance": n.contact_half_distance_mm / 1e3,
            "rail_curvature_depth": depth_m,
        }
    )


def _same_matrices(a, b, rtol):
    for speed in (5.0, 30.0, 90.0):
        for x, y in zip(a.matrices(speed), b.matrices(speed), strict=True):
            assert np.abs(x - y).max() <= rtol * np.abs(y).max()
    for x, y in zip(a.input_matrices(), b.input_matrices(), strict=True):
        assert x.shape == y.shape
        assert y.size == 0 or np.abs(x - y).max() <= rtol * np.abs(y).max()


@pytest.mark.parametrize("model", ["wheelset_knife_edge", "icf37"])
@pytest.mark.parametrize("slope", [0.05, 0.15])
def test_a_cone_on_a_knife_edge_rail_gives_the_typed_conicity_model(model, slope):
    """Profiles that are a cone on a knife-edge rail, level wheelset: the same M, C, K and
    input matrices as the typed conicity, to 1e-12 of each matrix's largest entry by the
    regression method; Klingel's quadrature reaches the cone's conicity to 1e-11 only. The
    wedge's spline rounds its tip over the 0.01 mm rail samples, a crown 1.5 um deep: that
    depth is the typed model's too (it enters the roll term of the rolling radius)."""
    table = contact_table(cone(slope), knife_edge_rail(), track_setup(inclination="none"),
                          max_shift_mm=8.0)  # fmt: skip
    vehicle = railsym.load(model)
    regression = linear_contact(table, amplitude_mm=3.0, method="regression")
    assert 0.0 < regression.rail_curvature_depth_m < 2e-6
    typed = _typed(vehicle, table, slope, depth_m=regression.rail_curvature_depth_m)
    assert (
        regression.contact_angle_slope_per_m == 0.0
        or abs(regression.contact_angle_slope_per_m) < 1e-9
    )
    _same_matrices(with_contact(vehicle, regression), typed, 1e-12)
    klingel = linear_contact(table, amplitude_mm=3.0, method="klingel")
    _same_matrices(with_contact(vehicle, klingel), typed, 1e-10)


@pytest.mark.parametrize("rail", ["60E1", "crown"])
def test_a_cone_on_a_crowned_rail_is_the_cone_model_with_the_crowns_depth(rail):
    """A cone keeps its contact angle on any rail (kappa = 0), and its delta_r is 2 lambda y
    on any rail; what a crown changes is the roll: the rolled wheelset's contact moves over
    the crown, the rolling radius by lambda (r0 + d) phi (contact_geometry). The model from
    the table is the typed cone model with the crown's depth d, and differs from the
    knife edge's (d = 0) in the wheelset's yaw against its roll only, by (r0 + d) / r0."""
    if rail == "crown":  # 5 mm radius, the gauge measured 1 mm below its top
        rail, track = crown_rail(5.0), track_setup(inclination="none", gauge_height_mm=1.0)
    else:
        track = track_setup(inclination="1:40")
    table = contact_table(cone(0.1), rail, track, max_shift_mm=6.0)
    vehicle = railsym.load("wheelset_knife_edge")
    contact = linear_contact(table, amplitude_mm=2.0, method="regression")
    depth = contact.rail_curvature_depth_m
    on_profiles = with_contact(vehicle, contact)
    _same_matrices(on_profiles, _typed(vehicle, table, 0.1, depth_m=depth), 1e-12)
    _, _, K = on_profiles.matrices(30.0)
    _, _, knife_edge = _typed(vehicle, table, 0.1).matrices(30.0)
    index = {c.split(".")[1]: i for i, c in enumerate(vehicle.coordinates)}
    yaw_roll = (index["yaw"], index["roll"])
    r0 = contact.rolling_radius_m
    assert K[yaw_roll] == pytest.approx(knife_edge[yaw_roll] * (r0 + depth) / r0, rel=1e-12)
    K[yaw_roll] = knife_edge[yaw_roll]
    assert np.abs(K - knife_edge).max() <= 1e-12 * np.abs(K).max()


def test_s1002_on_60e1_gravitational_stiffness_is_the_rigid_wheelsets():
    """On (almost) rigid rails the model with S1002/60E1 linearised at y = 0 rolls and
    rises as the rigid wheelset of the contact tables (roll=True, a geometry solved
    without this model's expansion): lateral gravitational stiffness W z''(y) and roll per
    lateral shift of the axle. Within 5e-5: the crown's roll term left out is 2.7e-5 of
    it here, the table's second difference of exact slopes 0.002 mm apart 1e-6."""
    track = track_setup(gauge=1435, flange_back_mm=1360, inclination="1:40")
    contact = linear_contact(contact_table("S1002", "60E1", track), amplitude_mm=0.0)
    assert contact.method == "nominal"
    vehicle = with_contact(railsym.load("wheelset_knife_edge"), contact)
    K, roll_per_y = condensed_gravitational(vehicle.model, vehicle.params)
    W = vehicle["axle_load"]
    rigid = contact_table("S1002", "60E1", track, roll=True, step_mm=0.002, max_shift_mm=0.15)
    i = int(np.argmin(np.abs(rigid.shift_mm)))
    slope = rigid.slopes
    axle = slope["axle_shift_mm"][i]
    height = (slope["axle_height_mm"][i + 1] - slope["axle_height_mm"][i - 1]) / (
        rigid.shift_mm[i + 1] - rigid.shift_mm[i - 1]
    )
    assert K[0, 0] / W == pytest.approx(1e3 * height / axle**2, rel=5e-5)
    assert roll_per_y[1, 0] == pytest.approx(1e3 * slope["roll_angle_rad"][i] / axle, rel=1e-5)
    # the yaw term: -W t (l0 - r0 t), t the tangent of the contact angle (not the conicity)
    t, l0, r0 = (contact.contact_angle_tangent, contact.contact_half_distance_m,
                 contact.rolling_radius_m)  # fmt: skip
    assert K[1, 1] / W == pytest.approx(-t * (l0 - r0 * t), rel=1e-6)
    assert t == pytest.approx(np.tan(rigid.nominal.contact_angle_left_rad), rel=1e-12)


@pytest.mark.parametrize("model", ["wheelset_free", "bogie_rigid"])
def test_a_lateral_yaw_model_takes_conicity_r0_and_l0_from_profiles_and_says_so(model):
    """The textbook lateral-yaw models have no contact-angle terms (no vertical or roll
    freedom for them to act on): with profiles they take the conicity, rolling radius and
    contact half-distance alone, with their sources, and warn that the rest is left out."""
    table = contact_table("S1002", "60E1", track_setup(gauge=1435, inclination="1:40"))
    contact = linear_contact(table, amplitude_mm=3.0)
    vehicle = railsym.load(model)
    with pytest.warns(UserWarning, match="no contact-angle terms"):
        on = with_contact(vehicle, contact)
    typed = vehicle.with_values(
        {
            "conicity": contact.conicity,
            "rolling_radius": contact.rolling_radius_m,
            "contact_half_distance": contact.contact_half_distance_m,
        }
    )
    _same_matrices(on, typed, 1e-15)
    assert "S1002" in on.params.values["conicity"].source
    assert on["conicity"] == contact.conicity != vehicle["conicity"]


def test_unlike_wheels_are_linearised_about_their_equilibrium_not_the_centre():
    """A right wheel 1 mm smaller in radius: delta_r = 1 mm at y = 0, so y = 0 is no
    running position. The linear contact at amplitude 0 is the slope of delta_r (and
    the other slopes) where delta_r = 0, and its 'centred' values are the contact there;
    at an amplitude the conicity is the oscillation's about its own centre. A symmetric
    pair stays exactly at y = 0 (the table's rows, as before)."""
    from railsym.contact import equilibrium_shift_mm, equivalent_conicity

    track = track_setup("standard", inclination="1:40", rolling_radius_right_mm=459.0)
    table = contact_table("S1002", "60E1", track)
    assert table.nominal.delta_r_mm == pytest.approx(1.0, abs=1e-9)
    y_e = equilibrium_shift_mm(table)
    assert -5.0 < y_e < -1.0 and abs(table("delta_r_mm", y_e)) < 1e-9
    at_rest = linear_contact(table, amplitude_mm=0.0)
    assert at_rest.equilibrium_mm == y_e
    assert at_rest.conicity == pytest.approx(0.5 * table("delta_r_mm", y_e, nu=1), rel=1e-12)
    half = 0.5 * (table("contact_y_left_mm", y_e) - table("contact_y_right_mm", y_e))
    assert at_rest.contact_half_distance_m == pytest.approx(half * 1e-3, rel=1e-12)
    assert at_rest.conicity != pytest.approx(table.nominal.conicity, rel=0.05)
    quasi = linear_contact(table, amplitude_mm=3.0)
    assert quasi.conicity == equivalent_conicity(table, [3.0]).klingel[0]
    assert "about the equilibrium shift" in quasi.describe()
    assert "equilibrium shift" in quasi.sources()["rolling_radius"]
    symmetric = contact_table("S1002", "60E1", track_setup("standard", inclination="1:40"))
    assert equilibrium_shift_mm(symmetric) == 0.0
    plain = linear_contact(symmetric, amplitude_mm=0.0)
    assert plain.conicity == symmetric.nominal.conicity and plain.equilibrium_mm == 0.0
    assert "equilibrium" not in plain.describe() + "".join(plain.sources().values())


def test_the_paper_fit_on_s1002_at_1_mm_is_stable_again_to_the_end_of_the_range():
    """icf37's paper fit on S1002/60E1 (broad gauge) at 1 mm amplitude: unstable first,
    then stable again from 389.6 km/h to the end of the range (400 km/h), the one window
    `railsym sweep --amplitudes 1` prints."""
    from conftest import PAPER_FIT, vehicle

    from railsym.contact import on_profiles
    from railsym.linear.stability import critical_speed
    from railsym.units import KMH

    coach = on_profiles(vehicle("icf37", PAPER_FIT), "S1002", "60E1",
                        track_setup("indian-broad"), amplitude_mm=1.0)  # fmt: skip
    (low, high), *_ = critical_speed(coach).stable_windows()
    assert f"{low / KMH:.1f}-{high / KMH:.1f}" == "389.6-400.0"
