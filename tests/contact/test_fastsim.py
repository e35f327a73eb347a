"""Kalker's FASTSIM (railsym.contact.fastsim, creep_laws.Fastsim): the small-creepage limit
is Kalker's linear law, full slip is Coulomb's, the signs are railsym's, and the forces are
those of the published reference outputs of Vollebregt's CONTACT (FASTSIM and the exact
theory)."""

import numpy as np
import pytest

from railsym.contact import fastsim
from railsym.contact.creep import shear_modulus
from railsym.contact.creep_laws import ContactPatch, Fastsim, KalkerLinear, creep_law
from railsym.contact.hertz import hertz_contact
from railsym.errors import ParameterError
from railsym.nonlinear.system import law_of

# The material of CONTACT's examples (G = 82000 N/mm², ν = 0.28: fastsim.ref_out and
# tractcurv.ref_out, below); E = 2 G (1 + ν).
CONTACT_STEEL = {"youngs_modulus": 2 * 82e9 * 1.28, "poisson_ratio": 0.28}
ICF_STEEL = {"youngs_modulus": 2.1e11, "poisson_ratio": 0.3}
ICF_LOAD = 59.1e3  # the ICF coach's static wheel load [N] (icf_gs_loaded)

# E. A. H. Vollebregt, CONTACT open-source version (github.com/eve70a/CONTACT, Apache 2.0),
# examples/fastsim.inp and its reference output examples/fastsim.ref_out (revision 2707,
# 2025-07-23): semi-axes a = 8 mm, b = 4 mm, N = 82 kN, μ = 0.3, ξx = 0, ξy = -6.25e-4,
# φ = 6.25e-4 /mm (a flange-like spin). CONTACT's simplified-theory flexibilities FLX1..3
# [mm³/N]; its FASTSIM with the parabolical traction bound and 3 flexibilities on 220 x 220
# elements (case 5); its exact theory (case 1, 44 x 44). Forces [N], Mz [N mm].
SPIN_CASE = {"a": 8e-3, "b": 4e-3, "load": 82e3, "friction": 0.3, "creepage": (0, -6.25e-4, 0.625)}
SPIN_CASE_FLEXIBILITY = (0.4937e-4, 0.5152e-4, 0.4090e-4)
SPIN_CASE_FASTSIM = {"Fy": -1.564e4, "Mz": -3.798e4}
SPIN_CASE_EXACT = {"Fy": -1.494e4, "Mz": -4.821e4}

# The same source, examples/tractcurv.ref_out: pure longitudinal creepage, a = 6.304 mm,
# b = 12.61 mm, N = 106.7 kN, μ = 0.33 (the Eurosprinter case of Polach 2005 and
# Vollebregt 2014); |Fx| [N] of the exact theory (cases 2-12, 48 x 44 elements) and of the
# original FASTSIM (cases 62-72, same grid).
CURVE_CASE = {"a": 6.304e-3, "b": 12.61e-3, "load": 106.7e3, "friction": 0.33}
CURVE_FLEXIBILITY = (0.5491e-4, 0.6773e-4, 0.4526e-4)
CURVE_CREEPAGE = (4e-4, 8e-4, 1.2e-3, 1.6e-3, 2e-3, 2.4e-3, 2.8e-3, 3.2e-3, 3.6e-3, 4e-3, 4.4e-3)
CURVE_EXACT = (9112, 16700, 22820, 27570, 31040, 33330, 34620, 35130, 35180, 35180, 35190)
CURVE_FASTSIM = (9075, 16380, 22110, 26480, 29690, 31960, 33470, 34400, 34910, 35130, 35210)


def patch_for(a, b, n=1, steel=CONTACT_STEEL, **extra):
    """A patch of n equal contacts from Kalker's table (railsym.contact.creep)."""
    g = shear_modulus(**steel)
    axes = np.full(n, a), np.full(n, b)
    return ContactPatch.from_ellipse(*axes, **steel, creep_spin=g * (a * b) ** 2, **extra)


def icf_patch(n=1, **extra):
    h = hertz_contact(
        ICF_LOAD, **ICF_STEEL, rolling_radius=0.4575, rail_transverse_curvature=1 / 0.3
    )
    return patch_for(h.semi_axis_rolling, h.semi_axis_lateral, n, ICF_STEEL, **extra)


def forces(law, creepage, load, patch):
    return law(np.asarray(creepage, float), load, patch, speed=30.0, jacobian=False).force


@pytest.mark.parametrize(
    ("a", "b"), [(8e-3, 4e-3), (6.304e-3, 12.61e-3), (6e-3, 6e-3)], ids=["a/b=2", "a/b=0.5", "a=b"]
)
@pytest.mark.parametrize("grid", [20, 100])
def test_small_creepage_gives_kalkers_linear_forces(a, b, grid):
    """Fx = -f11 ξx, Fy = -f22 ξy, Fy = -f23 φ: 0.2 % on the default 20 x 20 grid (the
    midpoint rule across the strips), 0.01 % on 100 x 100."""
    patch = patch_for(a, b, 3)
    creepage = np.diag([1e-7, 1e-7, 1e-7 / np.sqrt(a * b)])
    law = Fastsim(0.3, strips=grid, cells=grid)
    got, linear = (forces(x, creepage, 80e3, patch) for x in (law, KalkerLinear()))
    tolerance = 2e-3 if grid == 20 else 1e-4
    for row, column in ((0, 0), (1, 1), (1, 2)):
        assert got[row, column] == pytest.approx(linear[row, column], rel=tolerance)
    assert got[0, 0] < 0 and got[1, 1] < 0 and got[1, 2] < 0


def test_fastsims_own_spin_moment_at_small_creepage():
    """FASTSIM's Mz slopes are the spring bed's integrals, not Kalker's f23 and f33:
    dMz/dξy = 3π a f22 / 32, dMz/dφ = -32 b² f23 / (15π a) (railsym.contact.fastsim)."""
    a, b = 5e-3, 9e-3
    patch = patch_for(a, b, 2)
    got = forces(Fastsim(0.3, strips=100, cells=100), [[0, 0], [1e-8, 0], [0, 1e-8]], 8e4, patch)
    assert got[2, 0] / 1e-8 == pytest.approx(3 * np.pi * a * patch.creep_lateral[0] / 32, rel=5e-4)
    spin = -32 * b * b * patch.creep_lateral_spin[0] / (15 * np.pi * a)
    assert got[2, 1] / 1e-8 == pytest.approx(spin, rel=5e-4)


def test_full_slip_gives_coulombs_force():
    """|F| = μN at large creepage, against the creepage; with three flexibilities the
    force points along (ξx / L1, ξy / L2), not quite along (ξx, ξy) (Kalker's trial
    traction: see railsym.contact.fastsim)."""
    patch = patch_for(8e-3, 4e-3, 4)
    creepage = np.array([[0.05, 0.0, 0.03, -0.02], [0.0, 0.05, -0.04, -0.03], [0.0, 0.0, 0.0, 0.1]])
    got = forces(Fastsim(0.3, strips=100, cells=100), creepage, 60e3, patch)
    size = np.hypot(got[0], got[1])
    assert size[:3] == pytest.approx(0.3 * 60e3, rel=1e-9)
    assert size[3] == pytest.approx(0.3 * 60e3, rel=1e-3) and size[3] <= 0.3 * 60e3  # spin
    values = (patch.creep_longitudinal, patch.creep_lateral, patch.creep_lateral_spin)
    l1, l2, _ = fastsim.flexibilities(*values, 8e-3, 4e-3)
    trial = creepage[:2, :3] / np.stack([l1[:3], l2[:3]])
    assert np.allclose(got[:2, :3] / size[:3], -trial / np.hypot(*trial), atol=1e-6)


def test_the_force_never_passes_coulombs_bound():
    rng = np.random.default_rng(3)
    creepage = rng.normal(size=(3, 64)) * np.array([[3e-3], [3e-3], [0.5]])
    got = forces(Fastsim(0.25), creepage, 50e3, icf_patch(64))
    assert np.hypot(got[0], got[1]).max() <= 0.25 * 50e3 * (1 + 1e-12)


def test_pure_spin_pushes_the_wheel_as_kalkers_coefficient_says_and_fades_in_full_slip():
    """Small spin: Fy = -f23 φ (Kalker's sign: the same as a positive lateral creepage's);
    the spin moment opposes the spin. Large spin: the slip turns about the centre, so the
    lateral force passes a maximum below μN and falls back."""
    patch = icf_patch()
    law = Fastsim(0.3, strips=60, cells=60)
    spins = np.array([1e-4, 0.1, 0.5, 2.0, 20.0, 200.0])
    got = forces(
        law,
        np.stack([0 * spins, 0 * spins, spins]),
        ICF_LOAD,
        patch_for(patch.semi_axis_rolling[0], patch.semi_axis_lateral[0], len(spins), ICF_STEEL),
    )
    assert got[1, 0] == pytest.approx(-patch.creep_lateral_spin[0] * 1e-4, rel=1e-3)
    assert (got[1] < 0).all() and (got[2] < 0).all() and np.allclose(got[0], 0, atol=1e-6)
    lateral = -got[1] / (0.3 * ICF_LOAD)
    peak = int(np.argmax(lateral))
    assert 0 < peak < len(spins) - 1 and lateral[peak] < 1 and lateral[-1] < 0.5 * lateral[peak]


def test_the_flexibilities_are_contacts():
    """railsym's L1, L2, L3 (Kalker's table, linear interpolation) against CONTACT's FLX1..3
    for both reference ellipses: 1.5 %."""
    for case, published in ((SPIN_CASE, SPIN_CASE_FLEXIBILITY), (CURVE_CASE, CURVE_FLEXIBILITY)):
        patch = patch_for(case["a"], case["b"])
        values = (patch.creep_longitudinal, patch.creep_lateral, patch.creep_lateral_spin)
        got = fastsim.flexibilities(*values, case["a"], case["b"])
        assert np.ravel(got) == pytest.approx(np.array(published) * 1e-9, rel=0.015)


def _spin_case(flexibility=None, grid=220):
    """(Fy [N], Mz [N mm]) of CONTACT's spin case: with CONTACT's flexibilities (the
    algorithm alone) or, without, by the creep law from railsym's Kalker table."""
    c = SPIN_CASE
    creepage = np.array(c["creepage"], float)[:, None]
    if flexibility is None:
        law = Fastsim(c["friction"], strips=grid, cells=grid)
        got = forces(law, creepage, c["load"], patch_for(c["a"], c["b"]))
    else:
        axes, flex = (np.array([c["a"]]), np.array([c["b"]])), np.array(flexibility)[:, None]
        got = fastsim.tangential_forces(
            creepage,
            np.array([c["load"]]),
            axes,
            flex * 1e-9,
            friction=c["friction"],
            grid=(grid, grid),
        )
    return got[1, 0], got[2, 0] * 1e3


def test_a_flange_like_spin_case_gives_contacts_fastsim_forces():
    """With CONTACT's flexibilities, 220 x 220: Fy and Mz 1.2 % from CONTACT's FASTSIM
    on 220 x 220 (found 1.0 % and 0.8 %; both discretisations converge at first order from
    either side: CONTACT's 44 x 44 and 220 x 220 extrapolate to -1.579e4 N and -3.772e4 N mm,
    railsym's 400 x 400 gives -1.580e4 and -3.769e4). Through the creep law (railsym's
    Kalker table, flexibilities 1 % off CONTACT's): 2.5 %."""
    fy, mz = _spin_case(SPIN_CASE_FLEXIBILITY)
    assert fy == pytest.approx(SPIN_CASE_FASTSIM["Fy"], rel=0.012)
    assert mz == pytest.approx(SPIN_CASE_FASTSIM["Mz"], rel=0.012)
    fy, mz = _spin_case()
    assert fy == pytest.approx(SPIN_CASE_FASTSIM["Fy"], rel=0.025)
    assert mz == pytest.approx(SPIN_CASE_FASTSIM["Mz"], rel=0.025)


def test_fastsims_spin_moment_falls_short_of_the_exact_theory_as_contacts_does():
    """The gap FASTSIM has, as published: in CONTACT's spin case FASTSIM's lateral force is
    4.7 % above the exact theory's and its spin moment 21 % below; railsym's FASTSIM shows
    the same gaps (to 2 % of the exact values)."""
    fy, mz = _spin_case(grid=100)
    published = {k: SPIN_CASE_FASTSIM[k] / SPIN_CASE_EXACT[k] for k in SPIN_CASE_EXACT}
    assert fy / SPIN_CASE_EXACT["Fy"] == pytest.approx(published["Fy"], abs=0.03)
    assert mz / SPIN_CASE_EXACT["Mz"] == pytest.approx(published["Mz"], abs=0.02)
    assert 0.75 < mz / SPIN_CASE_EXACT["Mz"] < 0.82


def test_a_longitudinal_creep_curve_is_contacts():
    """CONTACT's Eurosprinter curve: railsym's FASTSIM (the law, 100 x 100) within 2.5 %
    of CONTACT's FASTSIM (found 0.02-2.2 %: CONTACT's 48 x 44 grid is 3 % stiff at
    small creepage) and within 5.5 % of the exact theory (found 0.03-5.1 %, FASTSIM
    below it where the slip area grows, as Kalker 1982 reports)."""
    c, xi = CURVE_CASE, np.array(CURVE_CREEPAGE)
    creepage = np.stack([xi, 0 * xi, 0 * xi])
    law = Fastsim(c["friction"], strips=100, cells=100)
    got = -forces(law, creepage, c["load"], patch_for(c["a"], c["b"], len(xi)))[0]
    assert got == pytest.approx(np.array(CURVE_FASTSIM, float), rel=0.025)
    assert got == pytest.approx(np.array(CURVE_EXACT, float), rel=0.055)
    assert (got <= np.array(CURVE_EXACT) * 1.002).all()


def test_mirror_and_reversal_symmetry():
    """y -> -y: (ξx, ξy, φ) -> (ξx, -ξy, -φ) gives (Fx, -Fy, -Mz); reversing every
    creepage reverses every force."""
    rng = np.random.default_rng(7)
    creepage = rng.normal(size=(3, 16)) * np.array([[2e-3], [2e-3], [0.4]])
    patch, law = icf_patch(16), Fastsim(0.3)
    base = forces(law, creepage, ICF_LOAD, patch)
    mirrored = forces(law, creepage * np.array([[1], [-1], [-1]]), ICF_LOAD, patch)
    scale = 0.3 * ICF_LOAD
    assert np.allclose(mirrored * np.array([[1], [-1], [-1]]), base, atol=1e-9 * scale)
    assert np.allclose(forces(law, -creepage, ICF_LOAD, patch), -base, atol=1e-9 * scale)


def test_shapes_zero_load_and_the_jacobian_in_the_linear_range():
    patch = icf_patch(4, reference_load=np.full(4, ICF_LOAD))
    law = creep_law("fastsim", friction=0.3)
    creepage = np.zeros((3, 2, 4))
    creepage[0] = 1e-6
    load = np.array([ICF_LOAD, 0.0, 2 * ICF_LOAD, ICF_LOAD])
    result = law(creepage, load, patch, speed=20.0)
    assert result.force.shape == (3, 2, 4) and result.jacobian.shape == (3, 4, 2, 4)
    assert np.all(result.force[:, :, 1] == 0)
    f11 = patch.creep_longitudinal[0]
    assert result.jacobian[0, 0, 0, 0] == pytest.approx(-f11, rel=3e-3)
    # Hertz: f11 ∝ N^(2/3), so dFx/dN = 2/3 Fx / N in the linear range
    fx = result.force[0, 0, 2]
    assert result.jacobian[0, 3, 0, 2] == pytest.approx(2 / 3 * fx / (2 * ICF_LOAD), rel=1e-3)


def test_the_nonlinear_vehicle_refuses_fastsim():
    assert isinstance(creep_law("fastsim", friction=0.2, strips=30), Fastsim)
    for creep in ("fastsim", Fastsim(0.3)):
        with pytest.raises(ParameterError, match="no generated code"):
            law_of(creep, 0.3)


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda: Fastsim(0.3, strips=1), "strips must be an integer in 2..400, got 1"),
        (lambda: Fastsim(0.3, cells=401), "cells must be an integer in 2..400, got 401"),
        (lambda: Fastsim(0.3, cells=20.0), "cells must be an integer"),
        (lambda: Fastsim(0.3, strips=True), "strips must be an integer"),
        (lambda: Fastsim(1.5), "friction coefficient must be in (0, 1]"),
        (lambda: Fastsim(), "needs friction="),
        (lambda: creep_law("fastsim", friction=0.3, surface="dry"), "not surface"),
        (lambda: patch_for(-1e-3, 4e-3), "semi_axis_rolling must be finite and > 0"),
        (lambda: patch_for(5e-3, 0.0), "semi_axis_lateral must be finite and > 0"),
        (lambda: forces(Fastsim(0.3), [1e-3, 0, 0], -5.0, icf_patch()), "normal_force must be"),
        (lambda: forces(Fastsim(0.3), [1e-3, 0], 5e4, icf_patch()), "creepage must be"),
    ],
)
def test_bad_input_is_refused_in_one_line(make, words):
    with pytest.raises(ParameterError) as caught:
        make()
    assert words in str(caught.value) and "\n" not in str(caught.value)
