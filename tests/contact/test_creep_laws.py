"""Creep-force laws (railsym.contact.creep_laws): the linear model's convention, the
small-creepage limit, Coulomb's bound, the published saturation curves and parameter sets,
and every derivative against central differences."""

import numpy as np
import pytest
from conftest import load
from hypothesis import given, settings
from hypothesis import strategies as st

from railsym.contact.creep import creep_coefficients, shear_modulus
from railsym.contact.creep_laws import (
    POLACH_SURFACES,
    ContactPatch,
    KalkerLinear,
    Polach,
    ShenHedrickElkins,
    creep_law,
)
from railsym.contact.hertz import hertz_contact
from railsym.errors import ParameterError

STEEL = {"youngs_modulus": 2.1e11, "poisson_ratio": 0.3}
LOAD = 59.1e3  # the ICF coach's static wheel load [N] (icf_gs_loaded)
# A Kalker C33 of the order of Kalker's table (about 1 for a/b near 1): an input of these
# tests, which only the spin moment reads.
C33 = 1.0


def icf_patch(n=8, **extra):
    """The ICF coach's contact (icf_gs_loaded: 59.1 kN, r0 = 0.4575 m, rail crown 0.30 m)."""
    h = hertz_contact(LOAD, **STEEL, rolling_radius=0.4575, rail_transverse_curvature=1 / 0.3)
    a, b = np.full(n, h.semi_axis_rolling), np.full(n, h.semi_axis_lateral)
    g = shear_modulus(**STEEL)
    return ContactPatch.from_ellipse(a, b, **STEEL, creep_spin=g * (a * b) ** 2 * C33, **extra)


def patch_for(a, b):
    f = creep_coefficients(a, b, **STEEL)
    spin = shear_modulus(**STEEL) * (a * b) ** 2 * C33
    return ContactPatch(**f, creep_spin=spin, semi_axis_rolling=a, semi_axis_lateral=b)


SATURATING = [
    ShenHedrickElkins(friction=0.4),
    Polach.for_surface("dry"),
    Polach.for_surface("wet"),
    Polach(friction=0.4),  # Polach 1999: kA = kS = 1, constant friction
]
ALL_LAWS = [KalkerLinear(), *SATURATING]
NAMES = ["linear", "she", "polach-dry", "polach-wet", "polach-1999"]


# -- the linear model's convention -------------------------------------------------------
@pytest.mark.parametrize("speed", [2.0, 30.0, 80.0])
def test_linear_law_is_the_linear_models_creep(speed):
    """On the knife-edge wheelset (lateral, vertical, roll, yaw; spin creep on) with a rail
    head 0.3 m deep, the generalised forces of KalkerLinear at the README's linear
    creepages (ξx = ∓(λ(y + (r0 + d)φ)/r0 + l0ψ̇/V), ξy = (ẏ + r0φ̇)/V - ψ, φ_spin = ψ̇/V) on
    each wheel equal the generated model's creep terms -K q - C(V) q̇ (signs and
    coefficient names pinned)."""
    model = load("wheelset_knife_edge")
    p = model.default_parameters().with_values({"rail_curvature_depth": 0.3}, "this test")
    terms = model.matrices_by_source(p)
    stiffness, damping = terms[("K", 0, "creep")], terms[("C", -1, "creep")] / speed
    names = ("creep_longitudinal", "creep_lateral", "creep_lateral_spin", "creep_spin")
    f = {n: np.full(2, p[n]) for n in names}
    patch = ContactPatch(
        **f, semi_axis_rolling=np.full(2, 6e-3), semi_axis_lateral=np.full(2, 5e-3)
    )
    l0, r0, lam = p["contact_half_distance"], p["rolling_radius"], p["conicity"]
    d = p["rail_curvature_depth"]
    index = {c.split(".")[1]: i for i, c in enumerate(model.coordinates)}
    side = np.array([1.0, -1.0])  # left, right
    rng = np.random.default_rng(7)
    for _ in range(5):
        q, qd = rng.normal(size=4) * 1e-3, rng.normal(size=4) * 1e-2
        y, roll, yaw = (q[index[k]] for k in ("y", "roll", "yaw"))
        yd, rolld, yawd = (qd[index[k]] for k in ("y", "roll", "yaw"))
        creepage = np.array(
            [
                -side * (lam * (y + (r0 + d) * roll) / r0 + l0 * yawd / speed),
                np.full(2, (yd + r0 * rolld) / speed - yaw),
                np.full(2, yawd / speed),
            ]
        )
        fx, fy, mz = KalkerLinear()(creepage, np.full(2, LOAD), patch, speed=speed).force
        generalised = np.zeros(4)
        generalised[index["y"]] = fy.sum()
        generalised[index["roll"]] = r0 * fy.sum()  # contact point r0 below the axle
        generalised[index["yaw"]] = np.sum(-side * l0 * fx) + mz.sum()
        np.testing.assert_allclose(generalised, -stiffness @ q - damping @ qd, rtol=1e-12)


@pytest.mark.parametrize("law", ALL_LAWS, ids=NAMES)
def test_forces_oppose_creepage(law):
    """ξx > 0 gives Fx < 0, ξy > 0 gives Fy < 0 and Mz > 0 (f23 ξy), φ > 0 gives Fy < 0 and
    Mz < 0, as in the linear model (F = -f ξ)."""
    patch = icf_patch(3)
    creepage = 1e-4 * np.eye(3) * np.array([1.0, 1.0, 30.0])[:, None]
    fx, fy, mz = law(creepage, np.full(3, LOAD), patch, speed=30.0).force
    assert fx[0] < 0 and fx[1] == 0 and fx[2] == 0
    assert fy[1] < 0 and fy[2] < 0 and fy[0] == 0
    assert mz[1] > 0 and mz[2] < 0


# -- the small-creepage limit --------------------------------------------------------------
def test_saturating_laws_are_linear_at_small_creepage():
    """At creepages of 1e-7 (|F| about 1e-4 μN): Shen-Hedrick-Elkins equals Kalker's linear
    law to u/3 = 2e-5 relative; Polach with kA = kS = 1 equals it along each creepage alone,
    and for combined (ξx, ξy) gives F = -G a b c_jj ξ with c_jj = |(c11 ξx, c22 ξy)|/s, which
    lies between the two, as Polach (1999) states. Polach's published sets reduce the
    linear forces by (kA + kS)/2 (his reduction of Kalker's coefficient) except the lateral
    force of spin, which keeps -f23 φ."""
    patch, n = icf_patch(4), np.full(4, LOAD)
    alone = 1e-7 * np.array([[1, 0, 0, 0.6], [0, 1, 0, -0.8], [0, 0, 30.0, 0]])
    linear = KalkerLinear()(alone, n, patch, speed=30.0).force
    she = ShenHedrickElkins(0.4)(alone, n, patch, speed=30.0).force
    np.testing.assert_allclose(she, linear, rtol=2e-5, atol=0)
    classic = Polach(0.4)(alone, n, patch, speed=30.0).force
    np.testing.assert_allclose(classic[:, :3], linear[:, :3], rtol=1e-5, atol=1e-12)
    f11, f22 = patch.creep_longitudinal[3], patch.creep_lateral[3]
    c_jj = np.hypot(0.6 * f11, 0.8 * f22)  # G a b c_jj for the unit creepage (0.6, -0.8)
    np.testing.assert_allclose(classic[:2, 3], -c_jj * alone[:2, 3], rtol=1e-5)
    for surface, values in POLACH_SURFACES.items():
        reduced = Polach.for_surface(surface)(alone, n, patch, speed=30.0).force
        factor = (values["adhesion_reduction"] + values["slip_reduction"]) / 2
        assert reduced[0, 0] == pytest.approx(factor * linear[0, 0], rel=1e-5)
        assert reduced[1, 1] == pytest.approx(factor * linear[1, 1], rel=1e-5)
        assert reduced[1, 2] == pytest.approx(linear[1, 2], rel=1e-5)
        np.testing.assert_allclose(reduced[2, :3], factor * linear[2, :3], rtol=1e-5)


def test_jacobian_at_zero_creepage():
    """At rest the derivatives are Kalker's coefficients for the linear and Shen-Hedrick-
    Elkins laws and their (kA + kS)/2 reduction for Polach (one-sided partials along +ξ:
    Polach's force is not differentiable at zero when c11 != c22)."""
    patch, n = icf_patch(1), np.full(1, LOAD)
    zero = np.zeros((3, 1))
    expected = KalkerLinear()(zero, n, patch, speed=30.0).jacobian
    f = patch
    assert expected[:3, :3, 0] == pytest.approx(
        np.array(
            [
                [-f.creep_longitudinal[0], 0, 0],
                [0, -f.creep_lateral[0], -f.creep_lateral_spin[0]],
                [0, f.creep_lateral_spin[0], -f.creep_spin[0]],
            ]
        )
    )
    she = ShenHedrickElkins(0.4)(zero, n, patch, speed=30.0).jacobian
    np.testing.assert_allclose(she, expected, rtol=1e-14, atol=0)
    dry = Polach.for_surface("dry")(zero, n, patch, speed=30.0).jacobian
    factor = (1.0 + 0.4) / 2
    assert dry[0, 0, 0] == pytest.approx(factor * expected[0, 0, 0], rel=1e-12)
    assert dry[1, 1, 0] == pytest.approx(factor * expected[1, 1, 0], rel=1e-12)
    assert dry[1, 2, 0] == pytest.approx(expected[1, 2, 0], rel=1e-12)
    np.testing.assert_allclose(dry[2], factor * expected[2], rtol=1e-12)


# -- Coulomb's bound -------------------------------------------------------------------------
def signed_decades(low, high):
    magnitude = st.floats(low, high).map(lambda e: 10.0**e)
    return st.tuples(st.sampled_from([-1.0, 1.0]), magnitude).map(lambda t: t[0] * t[1])


@settings(max_examples=300, deadline=None)
@given(
    longitudinal=signed_decades(-8, 0),
    lateral=signed_decades(-8, 0),
    spin=signed_decades(-6, 1.5),
    normal_force=st.floats(1e2, 2e5),
    friction=st.floats(0.02, 1.0),
    semi_axis=st.floats(1e-3, 1.2e-2),
    shape=st.floats(np.log(0.12), np.log(8.0)),
    speed=st.floats(0.0, 100.0),
    surface=st.sampled_from(["dry", "wet", None]),
)
def test_creep_force_never_exceeds_friction_times_load(
    longitudinal, lateral, spin, normal_force, friction, semi_axis, shape, speed, surface
):
    """|(Fx, Fy)| <= μN for Shen-Hedrick-Elkins and Polach (μ0 N, its friction falling from
    μ0) over creepages from 1e-8 to 1, spins to 30 1/m, loads, friction and ellipses with
    a/b from 0.12 to 8 (Kalker's table)."""
    a, b = semi_axis, semi_axis / np.exp(shape)
    patch = patch_for(a, b)
    creepage = np.array([longitudinal, lateral, spin])
    polach = Polach(friction) if surface is None else Polach.for_surface(surface, friction=friction)
    for law in (ShenHedrickElkins(friction), polach):
        fx, fy, _ = law(creepage, normal_force, patch, speed=speed, jacobian=False).force
        assert np.hypot(fx, fy) <= friction * normal_force * (1 + 1e-12)


# -- published curves and sets --------------------------------------------------------------
def test_shen_hedrick_elkins_follows_the_cubic():
    """Along pure longitudinal creepage, |F'|/(μN) = u - u²/3 + u³/27 for u = f11 |ξx|/(μN)
    up to 3, and 1 beyond (Shen, Hedrick & Elkins 1983, after Johnson & Vermeulen 1964)."""
    mu, patch = 0.3, icf_patch(1)
    u = np.array([0.0, 0.01, 0.5, 1.0, 2.0, 2.9, 3.0, 3.1, 5.0, 50.0])
    creepage = np.zeros((3, u.size))
    creepage[0] = u * mu * LOAD / patch.creep_longitudinal[0]
    force = ShenHedrickElkins(mu)(creepage, np.full(u.size, LOAD), patch, speed=30.0).force
    cubic = np.where(u <= 3, u - u**2 / 3 + u**3 / 27, 1.0)
    np.testing.assert_allclose(-force[0] / (mu * LOAD), cubic, rtol=1e-13, atol=1e-15)


def test_polach_surface_sets_are_the_papers():
    """O. Polach, Wear 258 (2005) 992-1000, recommended parameters for dry and wet rail:
    kA, kS, μ0, A, B [s/m] = 1.00, 0.40, 0.55, 0.40, 0.60 (dry); 0.30, 0.10, 0.30, 0.40, 0.20
    (wet)."""
    published = {"dry": (1.00, 0.40, 0.55, 0.40, 0.60), "wet": (0.30, 0.10, 0.30, 0.40, 0.20)}
    for surface, (ka, ks, mu0, a, b) in published.items():
        law = creep_law("polach", surface=surface)
        assert (law.adhesion_reduction, law.slip_reduction) == (ka, ks)
        assert (law.friction, law.friction_ratio, law.friction_decay) == (mu0, a, b)
    assert creep_law("polach").friction == 0.55  # dry by default
    assert creep_law("polach", surface="wet", friction=0.25).slip_reduction == 0.10


def test_polach_1999_closed_form():
    """With kA = kS = 1 and constant friction, F/(μN) = (2/π)(ε/(1 + ε²) + arctan ε),
    ε = π G a b c11 s / (4 μ N) (Polach 1999) along pure longitudinal creepage."""
    mu, patch = 0.35, icf_patch(1)
    eps = np.array([1e-3, 0.1, 0.5, 1.0, 2.0, 10.0, 1e3])
    creepage = np.zeros((3, eps.size))
    creepage[0] = eps * 4 * mu * LOAD / (np.pi * patch.creep_longitudinal[0])
    force = Polach(mu)(creepage, np.full(eps.size, LOAD), patch, speed=40.0).force
    expected = 2 / np.pi * (eps / (1 + eps**2) + np.arctan(eps))
    np.testing.assert_allclose(-force[0] / (mu * LOAD), expected, rtol=1e-13)


def test_polach_adhesion_optimum_and_falling_friction():
    """Polach (2005): the creep force - creep function has a maximum (the adhesion optimum)
    and falls beyond it with the friction μ = μ0 [(1 - A) exp(-B w) + A], w = V s, to A μ0 N
    (approached from just below, as kS < kA); faster running (larger slip velocity at the
    same creepage) transmits less."""
    law, patch = Polach.for_surface("dry"), icf_patch(1)
    creep = np.geomspace(1e-5, 1.0, 400)
    creepage = np.zeros((3, creep.size))
    creepage[0] = creep
    loads = np.full(creep.size, LOAD)
    force = -law(creepage, loads, patch, speed=20.0).force[0] / LOAD
    peak = int(np.argmax(force))
    assert 0 < peak < creep.size - 1
    falling = peak + np.searchsorted(creep[peak:], 0.1)  # w = 2 m/s: μ near A μ0
    assert np.all(np.diff(force[: peak + 1]) > 0) and np.all(np.diff(force[peak:falling]) < 0)
    far = -law(np.array([[1e6], [0.0], [0.0]]), LOAD, patch, speed=20.0).force[0, 0] / LOAD
    assert far == pytest.approx(0.40 * 0.55, rel=1e-6)  # A μ0
    faster = -law(creepage, loads, patch, speed=60.0).force[0] / LOAD
    assert np.all(faster[peak:] < force[peak:])


def test_polach_spin_term():
    """The lateral force of pure spin is -f23 φ at small spin and follows Polach's (1999)
    F_yS = -(9/16) a μN K_M k_s φ/s_C with his polynomial form of K_M (k_s = 1 + 6.3 (1 -
    exp(-a/b))): it rises, peaks and falls as the contact slides."""
    mu, patch = 0.4, icf_patch(1)
    a, b, f23 = patch.semi_axis_rolling[0], patch.semi_axis_lateral[0], patch.creep_lateral_spin[0]
    spin = np.geomspace(1e-4, 50.0, 60)
    creepage = np.zeros((3, spin.size))
    creepage[2] = spin
    fy = Polach(mu)(creepage, np.full(spin.size, LOAD), patch, speed=30.0).force[1]
    k_s = 1 + 6.3 * (1 - np.exp(-a / b))
    eps_m = 8 / 3 * f23 / a * spin * a / (LOAD * mu * k_s)  # |s_yC| = φ a for pure spin
    delta = (eps_m**2 - 1) / (eps_m**2 + 1)
    k_m = eps_m * (delta**3 / 3 - delta**2 / 2 + 1 / 6) - np.sqrt((1 - delta**2) ** 3) / 3
    published = 9 / 16 * a * LOAD * mu * k_m * k_s / a  # φ/s_C = 1/a
    np.testing.assert_allclose(fy, published, rtol=1e-9)
    assert fy[0] == pytest.approx(-f23 * spin[0], rel=1e-6)
    peak = int(np.argmin(fy))
    assert 0 < peak < spin.size - 1


# -- derivatives -------------------------------------------------------------------------------
def central_difference(law, x, patch, speed):
    jac = np.zeros((3, 4, x.shape[1]))
    for j in range(4):
        h = 1e-6 * (np.abs(x[j]) + (1e-6 if j < 3 else 1.0))
        up, down = x.copy(), x.copy()
        up[j] += h
        down[j] -= h
        f_up = law(up[:3], up[3], patch, speed=speed, jacobian=False).force
        f_down = law(down[:3], down[3], patch, speed=speed, jacobian=False).force
        jac[:, j] = (f_up - f_down) / (2 * h)
    return jac


def near_a_kink(law, x, patch):
    """Points within 1e-3 (relative) of a switch of branch, where a central difference
    straddles the kink: Polach's spin correction and Coulomb limit, the linear/saturated
    join of Shen-Hedrick-Elkins is C1 and needs no exclusion."""
    if not isinstance(law, Polach):
        return np.zeros(x.shape[1], dtype=bool)
    a = patch.semi_axis_rolling
    corrected, lateral = np.abs(x[1] + x[2] * a), np.abs(x[1])
    switch = np.abs(corrected - lateral) <= 1e-3 * (corrected + lateral)
    fx, fy, _ = law(x[:3], x[3], patch, speed=30.0, jacobian=False).force
    limit = np.abs(np.hypot(fx, fy) / (law.friction * x[3]) - 1) < 1e-3
    return switch | limit


@pytest.mark.parametrize("law", ALL_LAWS, ids=NAMES)
@pytest.mark.parametrize("scale", [1e-6, 1e-4, 3e-3, 3e-2])
@pytest.mark.parametrize("hertz_scaled", [False, True])
def test_derivatives_equal_central_differences(law, scale, hertz_scaled):
    """Every partial derivative of Fx, Fy, Mz by ξx, ξy, φ and N, at creepages of several
    sizes, with coefficients fixed or following Hertz with the load, within 1e-6 of each
    output's largest entry."""
    n = 64
    rng = np.random.default_rng(int(scale * 1e7) + hertz_scaled)
    patch = icf_patch(n, reference_load=np.full(n, LOAD) if hertz_scaled else None)
    x = np.vstack(
        [
            rng.normal(size=(2, n)) * scale,
            rng.normal(size=(1, n)) * scale * 30,
            rng.uniform(0.3, 1.7, size=(1, n)) * LOAD,
        ]
    )
    exact = law(x[:3], x[3], patch, speed=30.0).jacobian
    numeric = central_difference(law, x, patch, 30.0)
    keep = ~near_a_kink(law, x, patch)
    size = np.abs(exact[:, :, keep]).max(axis=(1, 2), keepdims=True)
    error = np.abs(exact - numeric)[:, :, keep] / size
    assert error.max() < 1e-6, np.unravel_index(error.argmax(), error.shape)


def test_hertz_scaled_patch_follows_the_load():
    """A patch with a reference load holds at any load what Hertz and Kalker's table give
    there: a, b ∝ N^(1/3), C_ij fixed by a/b, so f11, f22 ∝ N^(2/3), f23 ∝ N."""
    scaled = icf_patch(1, reference_load=[LOAD])
    h = hertz_contact(2 * LOAD, **STEEL, rolling_radius=0.4575, rail_transverse_curvature=1 / 0.3)
    direct = creep_coefficients(h.semi_axis_rolling, h.semi_axis_lateral, **STEEL)
    f11, f22, f23, _, a, b = scaled.at_load(np.array([2 * LOAD]))
    assert a[0] == pytest.approx(h.semi_axis_rolling, rel=1e-13)
    assert b[0] == pytest.approx(h.semi_axis_lateral, rel=1e-13)
    assert f11[0] == pytest.approx(direct["creep_longitudinal"], rel=1e-12)
    assert f22[0] == pytest.approx(direct["creep_lateral"], rel=1e-12)
    assert f23[0] == pytest.approx(direct["creep_lateral_spin"], rel=1e-12)


def test_contacts_are_independent_and_jacobian_optional():
    """A batch of contacts gives what each gives alone; jacobian=False the same forces (to
    rounding: complex arithmetic rounds differently)."""
    patch = icf_patch(5)
    rng = np.random.default_rng(3)
    x = rng.normal(size=(3, 5)) * 2e-3
    loads = rng.uniform(2e4, 9e4, 5)
    for law in ALL_LAWS:
        batch = law(x, loads, patch, speed=25.0)
        plain = law(x, loads, patch, speed=25.0, jacobian=False)
        assert plain.jacobian is None
        np.testing.assert_allclose(plain.force, batch.force, rtol=1e-14)
        one = law(x[:, 2:3], loads[2:3], icf_patch(1), speed=25.0)
        np.testing.assert_allclose(one.force[:, 0], batch.force[:, 2], rtol=1e-15)


def test_unloaded_wheel_has_no_creep_force():
    patch = icf_patch(2)
    x = np.full((3, 2), 1e-3)
    for law in SATURATING:
        out = law(x, np.array([0.0, LOAD]), patch, speed=30.0)
        assert np.all(out.force[:, 0] == 0) and np.all(out.force[:, 1] != 0)
        assert np.all(np.isfinite(out.jacobian))


# -- the lookup and bad input ---------------------------------------------------------------
def test_creep_law_lookup():
    assert isinstance(creep_law("linear"), KalkerLinear)
    assert creep_law("shen-hedrick-elkins", friction=0.3) == ShenHedrickElkins(0.3)
    assert isinstance(creep_law("polach", surface="wet"), Polach)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: creep_law("fastrip"), "unknown creep law 'fastrip'"),
        (lambda: creep_law("fastsim"), "fastsim creep law needs friction="),
        (lambda: creep_law("linear", friction=0.0), r"friction coefficient must be in \(0, 1\]"),
        (lambda: creep_law("shen-hedrick-elkins", friction=1.2), "friction coefficient"),
        (lambda: creep_law("shen-hedrick-elkins", friction=float("nan")), "friction"),
        (lambda: creep_law("shen-hedrick-elkins", friction="dry"), "friction"),
        (lambda: creep_law("shen-hedrick-elkins"), "needs friction"),
        (lambda: creep_law("polach", friction=-0.3), "friction coefficient"),
        (lambda: creep_law("polach", surface="icy"), "unknown surface 'icy'"),
        (lambda: creep_law("linear", surface="dry"), "not surface"),
        (lambda: Polach(0.4, adhesion_reduction=0.3, slip_reduction=0.5), "kS <= adhesion"),
        (lambda: Polach(0.4, friction_ratio=0.0), "friction_ratio"),
        (lambda: Polach(0.4, friction_decay=-1.0), "friction_decay"),
    ],
)
def test_bad_law_is_one_clear_error(call, message):
    with pytest.raises(ParameterError, match=message):
        call()


@pytest.mark.parametrize(
    "arguments, message",
    [
        ({"creepage": np.zeros((2, 8))}, "creepage must be finite, of shape"),
        ({"creepage": np.full((3, 8), np.inf)}, "creepage"),
        ({"normal_force": np.full(8, -1.0)}, "normal_force must be finite and >= 0"),
        ({"speed": -3.0}, "speed"),
        ({"normal_force": np.full(5, LOAD)}, "do not match"),
    ],
)
def test_bad_call_is_one_clear_error(arguments, message):
    call = {"creepage": np.zeros((3, 8)), "normal_force": np.full(8, LOAD), "speed": 30.0}
    call.update(arguments)
    law = Polach.for_surface("dry")
    with pytest.raises(ParameterError, match=message):
        law(call["creepage"], call["normal_force"], icf_patch(8), speed=call["speed"])


def test_bad_patch_is_one_clear_error():
    with pytest.raises(ParameterError, match="semi_axis_lateral"):
        ContactPatch.from_ellipse(6e-3, -1.0, **STEEL, creep_spin=50.0)
    with pytest.raises(ParameterError, match="creep_spin"):
        ContactPatch.from_ellipse(6e-3, 4e-3, **STEEL, creep_spin=-1.0)
    with pytest.raises(ParameterError, match="creep_lateral must be"):
        ContactPatch(1e7, 0.0, 1e4, 50.0, 6e-3, 4e-3)
