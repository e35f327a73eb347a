"""Stability verdicts: undamped is not unstable, hunting is not divergence, stable windows
and damping intervals are reported, and `modes` and `critical-speed` agree."""

import numpy as np
import pytest
import scipy.linalg
from conftest import PAPER_FIT, load, random_parameters, vehicle

import railsym
from railsym.errors import AnalysisError
from railsym.linear.modal import modes
from railsym.linear.sensitivity import Elasticity, _smoothness
from railsym.linear.stability import critical_speed
from railsym.units import KMH
from railsym.vehicle.spectrum import Stability, classified, mass_solver, solve, state_matrix

UNDAMPED_VERTICAL = {"primary_vertical_damping": 0, "secondary_vertical_damping": 0}


def dense_unstable(v, speed):
    """Independent verdict at one speed, away from any crossing (where every eigenvalue is
    clearly on one side): an eigenvalue of the whole A with Re > 1e-6 |lambda|, A formed
    from M, C, K at that speed (not from the vehicle's speed structure)."""
    lam = np.linalg.eigvals(state_matrix(*v.matrices(speed)))
    return bool((lam.real > 1e-6 * np.abs(lam)).any())


def test_undamped_modes_are_not_crossings():
    """Manchester vehicle without vertical dampers: its vertical modes are undamped at every
    speed; they are reported as undamped and never as hunting or as a crossing."""
    v = vehicle("manchester1", **UNDAMPED_VERTICAL)
    result = critical_speed(v, speed_range=(5 * KMH, 300 * KMH))
    assert result.crossings == [] and result.critical_speed is None
    assert result.status.startswith("stable over the whole range, but with undamped")
    names = [m.name for m in result.undamped]
    assert "car body bounce" in names and all("lateral" not in n for n in names)
    found = modes(v, 100 * KMH)
    assert found.unstable == [] and len(found.undamped) == len(result.undamped)
    assert all(m.stability is Stability.UNDAMPED and m.damping_ratio == 0 for m in found.undamped)


def test_undamped_modes_leave_one_hunting_crossing():
    """Up to 400 km/h the same vehicle hunts once; its undamped vertical modes add no
    crossing (before, rounding noise made a dozen alternating ones)."""
    result = critical_speed(vehicle("manchester1", **UNDAMPED_VERTICAL))
    assert [c.onset for c in result.crossings] == [True]
    assert result.mode.instability == "hunting" and "lateral" in result.mode.name
    assert "vertical" not in result.mode.name


def test_stable_window_is_reported():
    """Conicity 0.28: unstable, stable again in a window narrower than the search grid
    (321.7-339.5 km/h on the paper fit, a 20 km/h grid), unstable again; status,
    intervals and crossings say the same, and an independent eigenvalue check agrees
    inside the window and on both sides of it."""
    v = vehicle("icf37", PAPER_FIT, conicity=0.28)
    result = critical_speed(v)
    assert [i.stable for i in result.intervals] == [True, False, True, False]
    window = result.intervals[2]
    assert window.high - window.low < critical_speed.__kwdefaults__["step"]
    assert f"stable {window.low / KMH:.1f}-{window.high / KMH:.1f} km/h" in result.status
    assert [c.onset for c in result.crossings] == [True, False, True]
    edges = [i.low for i in result.intervals[1:]]
    assert [c.speed for c in result.crossings] == pytest.approx(edges)
    assert not dense_unstable(v, (window.low + window.high) / 2)
    assert dense_unstable(v, window.low - 0.5 * KMH)
    assert dense_unstable(v, window.high + 0.5 * KMH)


def test_damping_threshold_intervals():
    """At a threshold of 0.04 the least lateral damping of the coach is below it at low
    speed, recovers, and falls below it again towards the critical speed."""
    v = vehicle("icf37", PAPER_FIT)
    result = critical_speed(v, damping_threshold=0.04)
    spans = [(i.low / KMH, i.high / KMH) for i in result.threshold_intervals]
    assert len(spans) == 2 and spans[0][0] == pytest.approx(5.0)
    assert spans[0][1] < spans[1][0] < result.critical_speed / KMH and spans[1][1] == 400
    gap = (spans[0][1] + spans[1][0]) / 2 * KMH
    assert v.least_damping(gap) > 0.04 > v.least_damping(spans[1][1] * KMH)
    assert all(i.modes for i in result.threshold_intervals)


def test_unrestrained_is_an_analysis_error_in_the_api():
    v = vehicle("icf37", primary_lateral_stiffness=0, preload_geometry=0)
    for call in (lambda: modes(v, 20.0), lambda: critical_speed(v)):
        with pytest.raises(AnalysisError, match="not restrained"):
            call()


@pytest.mark.parametrize(
    "name, overrides, seed",
    [
        ("manchester1", UNDAMPED_VERTICAL, 1),
        ("manchester1", UNDAMPED_VERTICAL, 2),
        ("icf37", {"contact_half_distance": 0.05}, 3),
        ("icf37", {}, 4),
        ("wheelset_restrained", {}, 5),
        ("bogie_rigid", {}, 6),
    ],
)
def test_verdict_matches_a_dense_scan(name, overrides, seed):
    """Random physical sets (+-30 %), some with undamped or divergent modes: the interval
    verdict at every speed of a 2 km/h scan equals an independent eigenvalue check there
    (speeds within 0.2 km/h of an interval edge excepted)."""
    model = load(name)
    vector = random_parameters(model, seed)
    p = model.parameters(
        overrides=dict(zip(model.parameter_names, vector, strict=True)) | overrides
    )
    coach = railsym.Vehicle(model, p)
    result = critical_speed(coach, step=5 * KMH)
    edges = np.array([i.low for i in result.intervals[1:]])
    for v in np.arange(5, 400, 2.0) * KMH:
        if edges.size and np.abs(edges - v).min() < 0.2 * KMH:
            continue
        interval = next(i for i in result.intervals if i.low <= v <= i.high)
        assert interval.stable != dense_unstable(coach, v), f"{v / KMH:.1f} km/h"


def test_smoothness_notes():
    from railsym.linear.modal import Mode

    a = Mode(complex(0, 40), 6.4, 0.0, "front bogie frame lateral", "x", 0.0)
    b = Mode(complex(0, 20), 3.2, 0.0, "car body yaw", "y", 0.3)
    assert "critical mode changes" in _smoothness(100.0, a, [(95.0, b), (105.0, a)], 0.05)
    assert "kink" in _smoothness(100.0, a, [(99.0, a), (110.0, a)], 0.05)
    # the same one-sided values with an exact slope that the central difference matches:
    # smooth and curved, not a kink; opposite one-sided signs: a smooth extremum
    assert "curved" in _smoothness(100.0, a, [(99.0, a), (110.0, a)], 0.05, exact=1.1)
    assert "kink" in _smoothness(100.0, a, [(99.0, a), (110.0, a)], 0.05, exact=2.0)
    note = _smoothness(100.0, a, [(100.2, a), (100.1, a)], 0.05, exact=-0.01)
    assert note.startswith("smooth extremum")
    assert _smoothness(100.0, a, [(95.0, a), (105.2, a)], 0.05) == ""


def test_sensitivity_of_a_smooth_case_has_no_notes():
    from railsym.linear.sensitivity import sensitivity

    result = sensitivity(
        vehicle("wheelset_restrained"),
        ["restraint_yaw_stiffness"],
        speed_range=(5 * KMH, 800 * KMH),
    )
    row = result.rows[0]
    assert isinstance(row, Elasticity) and row.note == "" and row.elasticity > 0


@pytest.mark.parametrize("stiffness", [1e9, 1e10, 1e11, 1e12, 1e13])
def test_verdict_does_not_depend_on_a_stiff_rail_support(stiffness):
    """A 10^13 N/m rail support makes ||A|| huge; the wheelset's slow lateral mode still
    grows from about 9.9 km/h (Re +5e-4 1/s at 15 km/h), and it is called unstable, not
    undamped (before: 'stable up to 21.7 km/h' at 1e13, 9.8 at 1e9)."""
    v = vehicle("wheelset_knife_edge", rail_support_stiffness=stiffness)
    result = critical_speed(v)
    assert result.critical_speed / KMH == pytest.approx(9.9, abs=0.5)
    slow = min(modes(v, 15 * KMH).pairs, key=lambda m: abs(m.eigenvalue))
    assert slow.eigenvalue.real > 1e-4 and slow.stability is Stability.UNSTABLE


def _modal_system(rng, omega, zeta, gyroscopic=0.0):
    """M, C, K with natural frequencies omega and damping ratios zeta, mixed by a random
    congruence (so no coordinate is a mode), plus a skew gyroscopic part."""
    n = len(omega)
    T = np.eye(n) + 0.3 * rng.standard_normal((n, n))
    G = rng.standard_normal((n, n))
    G = gyroscopic * (G - G.T) * omega.max()
    M = T.T @ T
    K = T.T @ np.diag(omega**2) @ T
    C = T.T @ (np.diag(2 * zeta * omega) + G) @ T
    return M, C, K


@pytest.mark.parametrize("seed", range(40))
def test_no_growing_eigenvalue_is_called_neutral(seed):
    """Random stiff systems (frequencies over up to six decades, mixed densely) with known
    eigenvalues: every computed eigenvalue lies within its error bound of the exact one;
    undamped systems (zeta = 0, with and without gyroscopic coupling, which keeps the
    spectrum on the imaginary axis) are called neutral; and a slow mode growing or
    decaying (|Re| = 1e-4 omega_0) is called unstable or stable wherever its real part
    exceeds its own bound: neutral only where the bound says its sign is unknown."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 19))
    omega = np.sort(10 ** rng.uniform(0, rng.uniform(1, 6), n))
    zeta = np.zeros(n)
    found = classified(1.0, *_solved(state_matrix(*_modal_system(rng, omega, zeta))))
    assert found.neutral.all(), found.values[~found.neutral]
    found = classified(1.0, *_solved(state_matrix(*_modal_system(rng, omega, zeta, 0.1))))
    assert found.neutral.all(), found.values[~found.neutral]
    growing = bool(rng.integers(2))
    zeta[0] = -1e-4 if growing else 1e-4
    found = classified(1.0, *_solved(state_matrix(*_modal_system(rng, omega, zeta))))
    root = -zeta * omega + 1j * omega * np.sqrt(1 - zeta**2)
    exact = np.concatenate([root, root.conj()])
    error = np.abs(found.values[:, None] - exact[None, :]).min(axis=1)
    assert (error <= found.tolerance).all()
    decided = np.abs(exact.real[np.abs(found.values[:, None] - exact).argmin(axis=1)])
    decided = decided > 2 * found.tolerance
    sign = np.sign(found.values.real)
    assert (found.unstable[decided] == (sign[decided] > 0)).all()
    assert not found.neutral[decided].any()
    assert (found.unstable == (found.values.real > found.tolerance)).all()


def _solved(A):
    out = solve(A)
    return out.values, out.bounds


def test_the_mass_solver_solves_diagonal_and_coupled_mass_matrices():
    """M^-1 X by the factor's triangular solves, or for a diagonal M (every bundled model:
    coordinates at the bodies' centres of gravity) by its reciprocal pivots."""
    rng = np.random.default_rng(5)
    X = rng.normal(size=(5, 12))
    coupled = rng.normal(size=(5, 5))
    for M in (np.diag(rng.uniform(1.0, 1e4, 5)), coupled @ coupled.T + 5 * np.eye(5)):
        expected = np.linalg.solve(M, X)
        assert np.allclose(mass_solver(M)(X), expected, rtol=1e-13, atol=0)


def test_solved_vectors_are_the_unbalanced_matrixs_where_balancing_permutes_and_scales():
    """The solver works on the balanced matrix B = T^-1 A T; the vectors it returns are A's
    (T applied as the permutation and scaling it is). A row and a column with only their
    diagonal entry are permuted aside; a big entry is scaled."""
    rng = np.random.default_rng(3)
    A = rng.normal(size=(6, 6))
    A[3, :], A[3, 3] = 0.0, 2.0
    A[:, 1], A[1, 1] = 0.0, -1.0
    A[0, 4] = 1e6
    found = solve(A, vectors=True)
    assert (scipy.linalg.matrix_balance(A, separate=True)[1][1] != np.arange(6)).any()
    x = found.vectors
    assert np.abs(A @ x - x * found.values).max() <= 1e-9 * np.abs(A).max()


def test_a_window_narrower_than_the_grid_is_sampled_by_the_parabola():
    """An unstable window of 6.3 km/h centred between two samples of a 20 km/h grid, on
    an otherwise stable growth rate: every grid sample is negative, so no sign change
    shows it; the parabola through three neighbours turns above zero between them, the
    safeguard samples there and both crossings are found (Brent's method on the
    function). A window the parabola does not reach (a narrow spike) stays missed, as
    the scan's docstring says."""
    from railsym.linear.stability import _roots, _safeguard

    def growth(v):
        return 0.1 - ((v - 110.0) / 10.0) ** 2

    speeds = np.arange(0.0, 201.0, 20.0)
    values = growth(speeds)
    assert (values < 0).all() and not _roots(growth, speeds, values)
    dense, sampled = _safeguard(growth, speeds, values)
    assert 110.0 in dense and sampled[list(dense).index(110.0)] > 0
    (up, rising), (down, falling) = _roots(growth, dense, sampled)
    edge = 10.0 * np.sqrt(0.1)
    assert rising and not falling
    assert (up, down) == pytest.approx((110.0 - edge, 110.0 + edge), abs=1e-6)

    def spike(v):
        return -1.0 + 2.0 * np.exp(-(((v - 110.0) / 1.0) ** 2))

    values = spike(speeds)
    dense, sampled = _safeguard(spike, speeds, values)
    assert not _roots(spike, dense, sampled)  # the documented limit: a smaller step sees it


@pytest.mark.parametrize("ratio", [1e-13, 5e-12, 1e-11, 2e-11, 1e-10, 1e-9, 2e-9, 1e-6])
def test_the_restrained_check_answers_as_the_singular_values_do(ratio):
    """The cheap bound (norms of K and K^-1) only ever skips the SVD where the SVD would
    pass too; near the threshold the SVD decides, as it always did."""
    from railsym.vehicle.spectrum import SINGULAR_STIFFNESS, _clearly_restrained, check_restrained

    rng = np.random.default_rng(7)
    rotation, _ = np.linalg.qr(rng.standard_normal((4, 4)))
    K = rotation @ np.diag([3.0, 1.0, 0.5, ratio * 3.0]) @ rotation.T  # sigma_min/max = ratio
    sigma = np.linalg.svd(K, compute_uv=False)
    by_svd = sigma.min() > SINGULAR_STIFFNESS * sigma.max()
    assert not _clearly_restrained([K]) or by_svd
    if by_svd:
        check_restrained(np.eye(4), K, list("abcd"))
    else:
        with pytest.raises(AnalysisError, match="not restrained"):
            check_restrained(np.eye(4), K, list("abcd"))
    if ratio <= 1e-9:  # the bound never exceeds the ratio, nor 100 x the threshold here
        assert not _clearly_restrained([K])
    if ratio >= 1e-6:  # and is within a few times of it: the SVD skipped
        assert _clearly_restrained([K])
