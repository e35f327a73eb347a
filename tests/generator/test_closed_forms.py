"""The validation models reproduce the closed forms of tests/data/closed_forms.md.

Every expected number below is the closed form's, never an input to the code under test.
"""

import math

import pytest
from conftest import DATA, condensed_gravitational, derivation, load

import railsym
from railsym.contact.creep import creep_coefficients, kalker_c, shear_modulus


def kinematic_mode(model, params, speed):
    result = railsym.modes(railsym.Vehicle(model, params), speed)
    oscillatory = [m for m in result.modes if m.oscillatory and m.eigenvalue.imag > 0]
    assert len(oscillatory) == 1
    return oscillatory[0].eigenvalue


@pytest.mark.parametrize(
    "conicity, wavelength", [(0.05, 16.5046), (0.15, 9.52892), (0.30, 6.73797)]
)
def test_klingel_wavelength(conicity, wavelength):
    """Free wheelset: at low speed the kinematic frequency is V / Lambda (rel. 1e-4)."""
    model = load("wheelset_free")
    p = model.parameters(overrides={"conicity": conicity})
    speed = 0.5
    lam = kinematic_mode(model, p, speed)
    assert 2 * math.pi * speed / lam.imag == pytest.approx(wavelength, rel=1e-4)
    assert lam.real > 0  # unrestrained: unstable at every speed


def test_klingel_low_speed_frequency_any_creep():
    """0.659380 rad/s at V = 1 m/s, r0 = 0.46, l0 = 0.75, lambda = 0.15, for any creep."""
    model = load("wheelset_free")
    for f in (2e6, 1e7, 5e7):
        p = model.parameters(overrides={"creep_longitudinal": f, "creep_lateral": 0.7 * f})
        assert kinematic_mode(model, p, 1.0).imag == pytest.approx(0.659380, rel=1e-4)


def test_klingel_frequency_at_50_m_s():
    """f = V / Lambda at 50 m/s: 5.2472 Hz (lambda = 0.15), in the kinematic limit where the
    inertia is negligible against creep (a wheelset of 10 g)."""
    model = load("wheelset_free")
    p = model.parameters(overrides={"wheelset_mass": 0.01, "wheelset_yaw_inertia": 0.01})
    assert kinematic_mode(model, p, 50.0).imag / (2 * math.pi) == pytest.approx(5.2472, rel=1e-4)


@pytest.mark.parametrize("conicity, wavelength", [(0.15, 18.8488), (0.05, 32.6470)])
def test_rigid_bogie_wavelength(conicity, wavelength):
    model = load("bogie_rigid")
    p = model.parameters(overrides={"conicity": conicity})
    speed = 0.5
    lam = kinematic_mode(model, p, speed)
    assert 2 * math.pi * speed / lam.imag == pytest.approx(wavelength, rel=1e-4)


def test_rigid_bogie_wavelength_unequal_creep():
    """With unequal coefficients a^2 / l0^2 is multiplied by lateral / longitudinal."""
    model = load("bogie_rigid")
    p = model.parameters(overrides={"creep_lateral": 0.5e7})
    r0, l0, a, lam = 0.46, 0.75, 1.28, 0.15
    expected = 2 * math.pi * math.sqrt(r0 * l0 / lam * (1 + a**2 / l0**2 * 0.5))
    speed = 0.2
    assert 2 * math.pi * speed / kinematic_mode(model, p, speed).imag == pytest.approx(
        expected, rel=1e-4
    )


def test_gravitational_stiffness_knife_edge():
    """Exact values at r0 = 0.46, l0 = 0.75, lambda = 0.05, per unit AXLE load (rel 1e-4)."""
    model = load("wheelset_knife_edge")
    p = model.default_parameters()
    W = p["axle_load"]
    K, roll_per_y = condensed_gravitational(model, p)
    assert K[0, 0] / W == pytest.approx(0.13990, rel=1e-4)
    assert K[1, 1] / W == pytest.approx(-0.036350, rel=1e-4)
    assert roll_per_y[1, 0] == pytest.approx(0.068776, rel=1e-4)
    assert abs(K[0, 1]) < 1e-9 * W


def test_gravitational_stiffness_can_be_switched_off():
    free = derivation("wheelset_free")
    assert not any(t.source == "gravitational" for t in free.terms)


def test_kalker_table_values():
    assert kalker_c(1, 1, 0.25) == pytest.approx((4.12, 3.67, 1.47))
    assert kalker_c(0.5, 1, 0.25) == pytest.approx((3.62, 3.01, 0.929))
    assert kalker_c(1, 0.5, 0.25) == pytest.approx((5.10, 4.90, 2.62))
    assert kalker_c(0.8, 1, 0.25)[2] == pytest.approx(1.25)  # not the circulating 1.15


def test_bundled_kalker_table_matches_the_reference_copy():
    """The table railsym ships equals an independent copy of Kalker's Table E.3."""
    from railsym.contact.creep import table

    text = (DATA / "kalker_coefficients.csv").read_text().splitlines()
    rows = [r.split(",") for r in text if r and not r.startswith("#")][1:]
    assert len(table()) == len(rows)
    for ours, theirs in zip(table(), rows, strict=True):
        assert ours == (theirs[0],) + tuple(float(x) for x in theirs[1:])


@pytest.mark.parametrize(
    "set_name, a, b",
    [("icf_gs_loaded", 5.994e-3, 4.525e-3), ("manchester1_passenger", 5.837e-3, 4.439e-3)],
)
def test_bundled_creep_coefficients_follow_from_their_contact_ellipse(set_name, a, b):
    """The derived creep values of the coach sets are Kalker's for the contact ellipse their
    sources state (semi-axes a, b; E = 2.1e11 Pa, nu = 0.3), to the 4 digits quoted."""
    from railsym.vehicle.parameters import bundled_path
    from railsym.vehicle.parameters import load as load_set

    model = load("icf37" if set_name.startswith("icf") else "manchester1")
    params = load_set(bundled_path(set_name), model.meta)
    for name, value in creep_coefficients(a, b, 2.1e11, 0.3).items():
        assert params[name] == pytest.approx(value, rel=2e-3), name


def test_shear_modulus():
    assert shear_modulus(2.1e11, 0.3) == pytest.approx(8.0769e10, rel=1e-4)


def restrained_critical_speed(v, conicity):
    """Closed form of closed_forms.md, case 5 [m/s], from the set's own values."""
    m, inertia = v["wheelset_mass"], v["wheelset_yaw_inertia"]
    r0, l0 = v["rolling_radius"], v["contact_half_distance"]
    f11, f22 = v["creep_longitudinal"], v["creep_lateral"]
    k_y, k_psi = v["restraint_lateral_stiffness"], v["restraint_yaw_stiffness"]
    w2 = (f22 * k_psi + f11 * l0**2 * k_y) / (f22 * inertia + f11 * l0**2 * m)
    brackets = (k_y - m * w2) * (k_psi - inertia * w2)
    return math.sqrt(4 * f11 * f22 * l0**2 * w2 / (4 * f11 * f22 * conicity * l0 / r0 + brackets))


def test_restrained_wheelset_critical_speed_is_the_closed_form():
    """395.869 km/h at conicity 0.15 (closed_forms.md, case 5)."""
    from railsym.studies.calibration import Target, evaluate

    coach = railsym.load("wheelset_restrained")
    assert restrained_critical_speed(coach, 0.15) * 3.6 == pytest.approx(395.869, rel=1e-6)
    (found,) = evaluate(coach, [Target("critical_speed", 1.0)])
    assert found.reached * railsym.KMH == pytest.approx(
        restrained_critical_speed(coach, 0.15), rel=1e-5
    )


@pytest.mark.parametrize("change, conicity", [("+2 %", 0.153), ("+0.02", 0.17), ("-10 %", 0.135)])
def test_change_of_critical_speed_with_conicity_absolute_and_relative(change, conicity):
    """The change target, relative ('+2 %': 0.15 -> 0.153) or absolute ('+0.02': 0.15 ->
    0.17), is the closed form's V_c(lambda')/V_c(lambda) - 1 (case 5), within what the
    crossing search's speed tolerance allows on the two speeds."""
    from railsym.linear.stability import SPEED_TOLERANCE
    from railsym.studies.calibration import Target, evaluate

    coach = railsym.load("wheelset_restrained")
    target = Target("critical_speed_change", 1.0, parameter="conicity", change=change)
    (found,) = evaluate(coach, [target])
    moved = restrained_critical_speed(coach, conicity)
    ratio = moved / restrained_critical_speed(coach, 0.15)
    assert found.reached == pytest.approx(100 * (ratio - 1), abs=100 * 2 * SPEED_TOLERANCE / moved)
    assert target.name.endswith(f"conicity {change}")
