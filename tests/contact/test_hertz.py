"""Hertz normal contact (railsym.contact.hertz) against closed forms, Johnson's defining
equations evaluated independently, a classical table, and the ICF parameter set's
documented derivation."""

import tomllib

import numpy as np
import pytest
from scipy.special import ellipe, ellipk

from railsym.contact import hertz
from railsym.contact.creep import creep_coefficients
from railsym.errors import ParameterError
from railsym.vehicle.parameters import bundled_path

STEEL = {"youngs_modulus": 2.1e11, "poisson_ratio": 0.3}


def e_star(youngs_modulus, poisson_ratio):
    return youngs_modulus / (2 * (1 - poisson_ratio**2))


@pytest.mark.parametrize("load", [1e2, 5.91e4, 2e5])
@pytest.mark.parametrize("radius", [0.01, 0.46])
@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
def test_sphere_on_plane(load, radius, nu):
    """A sphere of radius R on a plane: a = b = (3 N R / (4 E*))^(1/3), δ = a²/R,
    N = (4/3) E* sqrt(R) δ^(3/2), p0 = 3 N / (2 π a²) (Johnson 1985, §4.2)."""
    es = e_star(2.1e11, nu)
    out = hertz.hertz_contact(
        load,
        youngs_modulus=2.1e11,
        poisson_ratio=nu,
        rolling_radius=radius,
        wheel_transverse_curvature=1 / radius,
        rail_transverse_curvature=0.0,
    )
    a = (3 * load * radius / (4 * es)) ** (1 / 3)
    assert out.semi_axis_rolling == pytest.approx(a, rel=1e-13)
    assert out.semi_axis_lateral == pytest.approx(a, rel=1e-13)
    assert out.approach == pytest.approx(a**2 / radius, rel=1e-13)
    assert out.stiffness == pytest.approx(4 / 3 * es * np.sqrt(radius), rel=1e-13)
    assert out.peak_pressure == pytest.approx(3 * load / (2 * np.pi * a**2), rel=1e-13)


@pytest.mark.parametrize(
    "along, across", [(1.0, 1.0 + 1e-9), (1.0, 1.3), (1.0, 7.0), (2.5, 1.0), (1.0, 400.0)]
)
def test_johnsons_equations_hold(along, across):
    """The solution satisfies Johnson's (1985, §4.2) relations between the curvatures and
    the ellipse, evaluated here with scipy's Legendre-form K(e), E(e) (a different
    implementation from the Carlson forms of the code): with a the major semi-axis,
    e² = 1 - b²/a², p0 = 3N/(2πab): A = p0 b (K - E)/(E* e² a²), B = p0 b ((a/b)² E - K)/(E* e² a²),
    δ = p0 b K / E*; A belongs to the major axis direction."""
    load, es = 7e4, e_star(**STEEL)
    rolling_radius, rail_curvature = 1 / (2 * along), 2 * across  # A = 1/(2 r), B = κ/2
    out = hertz.hertz_contact(
        load, **STEEL, rolling_radius=rolling_radius, rail_transverse_curvature=rail_curvature
    )
    a, b = out.semi_axis_rolling, out.semi_axis_lateral
    small, large = min(along, across), max(along, across)
    major, minor = max(a, b), min(a, b)
    assert (a >= b) == (along <= across)
    m = 1 - (minor / major) ** 2
    p0 = 3 * load / (2 * np.pi * a * b)
    common = p0 * minor / (es * m * major**2)
    rel = 1e-6 if m < 1e-6 else 1e-11  # K - E cancels in scipy's form for a near circle
    assert common * (ellipk(m) - ellipe(m)) == pytest.approx(small, rel=rel)
    assert common * ((major / minor) ** 2 * ellipe(m) - ellipk(m)) == pytest.approx(large, rel=rel)
    assert out.approach == pytest.approx(p0 * minor * ellipk(m) / es, rel=1e-11)
    assert out.peak_pressure == pytest.approx(p0, rel=1e-13)


def test_symmetry():
    """Exchanging the rolling and lateral curvatures exchanges a and b and keeps δ and C_H;
    exchanging the wheel's and the rail's transverse curvature changes nothing."""
    common = {"normal_force": [3e4, 9e4], **STEEL}
    r0, rail = 0.45, 1 / 0.3  # A = 1/(2 r0), B = rail/2
    one = hertz.hertz_contact(**common, rolling_radius=r0, rail_transverse_curvature=rail)
    swapped = hertz.hertz_contact(
        **common, rolling_radius=1 / rail, rail_transverse_curvature=1 / r0
    )
    np.testing.assert_allclose(one.semi_axis_rolling, swapped.semi_axis_lateral, rtol=1e-13)
    np.testing.assert_allclose(one.semi_axis_lateral, swapped.semi_axis_rolling, rtol=1e-13)
    np.testing.assert_allclose(one.approach, swapped.approach, rtol=1e-13)
    np.testing.assert_allclose(one.stiffness, swapped.stiffness, rtol=1e-13)
    a = hertz.hertz_contact(
        **common, rolling_radius=r0, wheel_transverse_curvature=-0.5, rail_transverse_curvature=5.0
    )
    b = hertz.hertz_contact(
        **common, rolling_radius=r0, wheel_transverse_curvature=5.0, rail_transverse_curvature=-0.5
    )
    for name in ("semi_axis_rolling", "semi_axis_lateral", "approach", "stiffness"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_load_scaling_and_vectorised():
    """a, b ∝ N^(1/3) and δ ∝ N^(2/3) at fixed curvatures, and an array of contacts gives
    what each contact gives alone."""
    loads = np.array([1e3, 2e4, 8e4, 1.6e5])
    curvatures = np.array([0.5, 3.3, 10.0, 40.0])
    many = hertz.hertz_contact(
        loads, **STEEL, rolling_radius=0.46, rail_transverse_curvature=curvatures
    )
    for i, (n, k) in enumerate(zip(loads, curvatures, strict=True)):
        one = hertz.hertz_contact(n, **STEEL, rolling_radius=0.46, rail_transverse_curvature=k)
        assert many.semi_axis_rolling[i] == pytest.approx(one.semi_axis_rolling, rel=1e-14)
        assert many.approach[i] == pytest.approx(one.approach, rel=1e-14)
        double = hertz.hertz_contact(
            8 * n, **STEEL, rolling_radius=0.46, rail_transverse_curvature=k
        )
        assert double.semi_axis_lateral == pytest.approx(2 * one.semi_axis_lateral, rel=1e-13)
        assert double.approach == pytest.approx(4 * one.approach, rel=1e-13)
        assert double.stiffness == pytest.approx(one.stiffness, rel=1e-13)


# cos θ = |B - A|/(A + B): θ [deg], m, n from S. Timoshenko & J. N. Goodier, Theory of
# Elasticity, 2nd ed., McGraw-Hill 1951, §140 (Hertz's coefficients). The rows at 10° and
# 20° differ from the exact solution by 1-2.5 %, as D. H. Cooper, J. Appl. Mech. 36 (1969)
# 296-303 notes errors in Hertz's tables; the others agree to 0.3 % (three figures).
TIMOSHENKO_GOODIER = [
    (10, 6.612, 0.319, 0.03),
    (20, 3.778, 0.408, 0.012),
    (30, 2.731, 0.493, 0.003),
    (35, 2.397, 0.530, 0.003),
    (40, 2.136, 0.567, 0.003),
    (45, 1.926, 0.604, 0.003),
    (50, 1.754, 0.641, 0.003),
    (55, 1.611, 0.678, 0.003),
    (60, 1.486, 0.717, 0.003),
    (65, 1.378, 0.759, 0.003),
    (70, 1.284, 0.802, 0.003),
    (75, 1.202, 0.846, 0.003),
    (80, 1.128, 0.893, 0.003),
    (85, 1.061, 0.944, 0.003),
    (90, 1.000, 1.000, 1e-12),
]


@pytest.mark.parametrize("theta, m, n, tolerance", TIMOSHENKO_GOODIER)
def test_tabulated_hertz_coefficients(theta, m, n, tolerance):
    c = np.cos(np.radians(theta))
    major, minor = hertz.hertz_coefficients((1 - c) / 2, (1 + c) / 2)
    assert major == pytest.approx(m, rel=tolerance)
    assert minor == pytest.approx(n, rel=tolerance)


def test_icf_parameter_set_derivation():
    """The ICF set documents its contact: N = 59.1 kN, rolling radius 0.4575 m, flat
    transverse tread, rail crown radius 0.30 m, E = 2.1e11 Pa, ν = 0.3 give a = 5.994 mm,
    b = 4.525 mm, a contact stiffness 1.5 N/δ = 1.21e9 N/m and, through Kalker's table,
    the set's creep coefficients (rounded to four figures there). No textbook example of
    Kalker coefficients from a computed ellipse was found; this checks the set against the
    library instead."""
    table = tomllib.loads(bundled_path("icf_gs_loaded").read_text(encoding="utf-8"))
    p = {name: entry["value"] for name, entry in table["parameters"].items()}
    out = hertz.hertz_contact(
        59.1e3, **STEEL, rolling_radius=0.4575, rail_transverse_curvature=1 / 0.3
    )
    assert out.semi_axis_rolling == pytest.approx(5.994e-3, abs=0.5e-6)
    assert out.semi_axis_lateral == pytest.approx(4.525e-3, abs=0.5e-6)
    assert 1.5 * 59.1e3 / out.approach == pytest.approx(
        p["track_rail_vertical_stiffness"], rel=5e-3
    )
    f = creep_coefficients(out.semi_axis_rolling, out.semi_axis_lateral, **STEEL)
    for name in ("creep_longitudinal", "creep_lateral", "creep_lateral_spin"):
        assert f[name] == pytest.approx(p[name], rel=5e-4), name


def test_contact_angle_shortens_the_rolling_curvature():
    """At a contact angle γ the rolling-direction curvature is cos γ / r: the same as a
    wheel of radius r / cos γ at γ = 0."""
    gamma = np.radians(60.0)
    tilted = hertz.hertz_contact(
        5e4, **STEEL, rolling_radius=0.45, rail_transverse_curvature=1 / 0.013, contact_angle=gamma
    )
    flat = hertz.hertz_contact(
        5e4, **STEEL, rolling_radius=0.45 / np.cos(gamma), rail_transverse_curvature=1 / 0.013
    )
    assert tilted.semi_axis_rolling == pytest.approx(flat.semi_axis_rolling, rel=1e-13)
    assert tilted.semi_axis_lateral == pytest.approx(flat.semi_axis_lateral, rel=1e-13)


def test_penetration_and_normal_force_are_inverse():
    contact = hertz.hertz_contact(
        [1e4, 6e4], **STEEL, rolling_radius=0.46, rail_transverse_curvature=1 / 0.3
    )
    c = contact.stiffness
    np.testing.assert_allclose(hertz.normal_force(contact.approach, stiffness=c), [1e4, 6e4])
    np.testing.assert_allclose(hertz.penetration([1e4, 6e4], stiffness=c), contact.approach)
    assert np.all(hertz.normal_force([-1e-5, 0.0], stiffness=c) == 0.0)  # lifted wheel


@pytest.mark.parametrize(
    "change, named",
    [
        ({"normal_force": -1.0}, "normal_force"),
        ({"normal_force": np.nan}, "normal_force"),
        ({"poisson_ratio": 0.5}, "poisson_ratio"),
        ({"youngs_modulus": 0.0}, "youngs_modulus"),
        ({"rolling_radius": -0.46}, "rolling_radius"),
        ({"rail_transverse_curvature": 0.0}, "lateral direction"),
        ({"wheel_transverse_curvature": -5.0}, "lateral direction"),  # conformal
        ({"contact_angle": np.pi / 2}, "contact_angle"),
    ],
)
def test_bad_input_is_named(change, named):
    args = {"normal_force": 5e4, **STEEL, "rolling_radius": 0.46, "rail_transverse_curvature": 3.3}
    args.update(change)
    with pytest.raises(ParameterError, match=named):
        hertz.hertz_contact(**args)
    with pytest.raises(ParameterError, match="stiffness"):
        hertz.normal_force(1e-5, stiffness=-1.0)
