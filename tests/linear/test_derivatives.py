"""Exact structure and exact derivatives: the generator's blocks, its entry derivatives
(NumPy == C == SymPy == finite differences), eigenvalue derivatives and the sensitivity of
the critical speed against central differences."""

import numpy as np
import pytest
import sympy as sp
from conftest import PAPER_FIT, derivation, load, needs_compiler, random_parameters, vehicle

from railsym import Vehicle
from railsym.linear.derivatives import eigen_derivatives, polish_crossing
from railsym.linear.sensitivity import sensitivity
from railsym.linear.stability import critical_speed
from railsym.units import KMH
from railsym.vehicle.spectrum import state_matrix


def test_symmetric_vehicles_split_into_a_lateral_and_a_vertical_block():
    for name, lateral, vertical in (("icf37", 25, 12), ("manchester1", 21, 10)):
        meta = load(name).meta
        sizes = sorted((len(b.coordinates), b.speed_dependent) for b in meta.blocks)
        assert sizes == sorted([(lateral, True), (vertical, False)])
        for b in meta.blocks:
            dofs = {meta.coordinates[i].dof for i in b.coordinates}
            assert dofs <= ({"y", "roll", "yaw"} if b.speed_dependent else {"z", "pitch"})


def test_block_spectrum_equals_the_full_one():
    """The same eigenvalues, paired one to one by least distance (sorting is no pairing:
    a conjugate pair whose real parts differ in the last digit sorts either way)."""
    from scipy.optimize import linear_sum_assignment

    coach = Vehicle(load("icf37"))
    ours = coach.spectrum(30.0).values
    full = np.linalg.eigvals(state_matrix(*coach.matrices(30.0)))
    rows, cols = linear_sum_assignment(np.abs(ours[:, None] - full[None, :]))
    assert len(ours) == len(full) == len(rows)
    np.testing.assert_allclose(ours[rows], full[cols], rtol=1e-9, atol=1e-9)


def test_entry_derivatives_equal_finite_differences(model_name):
    model = load(model_name, "numpy")
    p = random_parameters(model, 3)
    values, entry, parameter = model.entry_derivatives(p)
    for j in np.unique(parameter):
        size = abs(p[j]) or 1.0  # a parameter at zero (e.g. a switched-off stiffness)
        h = 1e-6 * size
        up, down = p.copy(), p.copy()
        up[j] += h
        down[j] -= h
        fd = (model.coefficient_entries(up)[0] - model.coefficient_entries(down)[0]) / (2 * h)
        exact = np.zeros_like(fd)
        exact[entry[parameter == j]] = values[parameter == j]
        scale = np.maximum(np.abs(exact), np.abs(model.coefficient_entries(p)[0]) / size)
        assert np.all(np.abs(fd - exact) <= 1e-5 * scale + 1e-12), model.parameter_names[j]


@needs_compiler
def test_entry_derivatives_c_equals_numpy(model_name):
    c, numpy = load(model_name, "c"), load(model_name, "numpy")
    p = random_parameters(numpy, 5)
    np.testing.assert_allclose(
        c.entry_derivatives(p)[0], numpy.entry_derivatives(p)[0], rtol=1e-12, atol=0
    )


def test_entry_derivatives_equal_sympy_on_a_sample():
    name = "icf37"
    d = derivation(name)
    model = load(name, "numpy")
    p = random_parameters(model, 6)
    values, entry, parameter = model.entry_derivatives(p)
    symbols = {
        par.sym: sp.Float(v, 30) for par, v in zip(d.model.parameters.values(), p, strict=True)
    }
    derived = {x.sym: x.expr for x in d.model.derived.values()}
    flat = [(t, key) for t, term in enumerate(d.terms) for key in sorted(term.entries)]
    params = list(d.model.parameters.values())
    for k in np.random.default_rng(0).choice(len(values), 40, replace=False):
        t, key = flat[entry[k]]
        expr = d.terms[t].entries[key].xreplace(derived)
        expected = float(sp.diff(expr, params[parameter[k]].sym).xreplace(symbols))
        assert values[k] == pytest.approx(expected, rel=1e-10, abs=1e-12)


def test_eigenvalue_derivatives_equal_finite_differences():
    model = load("wheelset_restrained")
    p = model.vector(model.default_parameters())
    speed = 60.0
    found = eigen_derivatives(Vehicle(model, p), speed)

    def eigenvalues(x, speed):
        return np.linalg.eigvals(state_matrix(*model.matrices(x, speed)))

    for j in range(len(p)):
        size = abs(p[j]) or 1.0
        h = 1e-6 * size
        up, down = p.copy(), p.copy()
        up[j] += h
        down[j] -= h
        for k, lam in enumerate(found.values):
            a, b = (eigenvalues(x, speed) for x in (up, down))
            fd = (a[np.argmin(abs(a - lam))] - b[np.argmin(abs(b - lam))]) / (2 * h)
            assert abs(fd - found.by_parameter[k, j]) <= 1e-5 * abs(lam) / size
    h = 1e-4
    a, b = (eigenvalues(p, speed + s) for s in (h, -h))
    for k, lam in enumerate(found.values):
        fd = (a[np.argmin(abs(a - lam))] - b[np.argmin(abs(b - lam))]) / (2 * h)
        assert abs(fd - found.by_speed[k]) <= 1e-6 * abs(lam)


def test_polished_crossing_has_a_zero_real_part():
    coach = vehicle("icf37", PAPER_FIT)  # a crossing below 400 km/h
    found = critical_speed(coach)
    crossing = polish_crossing(coach, found.critical_speed, found.mode.eigenvalue)
    lam = crossing.derivatives.values[crossing.index]
    assert abs(lam.real) < 1e-9 * abs(lam)
    assert crossing.speed == pytest.approx(found.critical_speed, abs=0.01 / 3.6)


def polished(model, params, near=None):
    """The crossing of `params` polished by Newton's method: from the search's bracket, or
    from `near`, the crossing of a set 1e-4 away (well inside Newton's reach; no search)."""
    coach = Vehicle(model, params)
    if near is None:
        found = critical_speed(coach, kinds=False)
        return polish_crossing(coach, found.critical_speed, found.mode.eigenvalue)
    return polish_crossing(coach, near.speed, near.derivatives.values[near.index])


def parameters_of_every_kind_and_term(model, p, seed):
    """A random (seeded) sample of the parameters that are not zero: of every parameter
    kind one, and of the parameters entering each coefficient term (M inertia, C dampers,
    creep and gyroscopic, K elastic, preload, gravitational and creep) one, so that every
    way a parameter reaches the matrices is tried."""
    vector = model.vector(p)
    _, entry, parameter = model.entry_derivatives(vector)
    term = model.coefficient_entries(vector)[1]
    names = model.parameter_names
    groups = {}
    for e, j in zip(entry, parameter, strict=True):
        t = model.terms[term[e]]
        groups.setdefault(f"{t.matrix} {t.power} {t.source}", set()).add(names[j])
    for n in names:
        groups.setdefault(model.spec(n).kind, set()).add(n)
    rng = np.random.default_rng(seed)
    chosen = set()
    for key in sorted(groups):
        candidates = sorted(n for n in groups[key] if p[n] != 0)
        if candidates:
            chosen.add(candidates[rng.integers(len(candidates))])
    return [n for n in names if n in chosen]


@pytest.mark.slow
@pytest.mark.parametrize(
    "name, sampled", [("icf37", True), ("manchester1", False)], ids=["icf37-sample", "manchester1"]
)
def test_exact_elasticities_equal_central_differences(name, sampled):
    """Exact elasticity vs central differences of 1e-4 on the polished critical speed, to
    1e-3: every parameter of manchester1; of icf37 a seeded sample with one parameter of
    every kind and one entering every coefficient term (every parameter's entry
    derivatives are checked on their own by test_entry_derivatives_equal_finite_differences)."""
    model = load(name)
    p = model.parameters(PAPER_FIT) if name == "icf37" else model.default_parameters()
    exact = {r.parameter: r.elasticity for r in sensitivity(Vehicle(model, p)).rows}
    base = polished(model, p)
    names = parameters_of_every_kind_and_term(model, p, 4) if sampled else model.parameter_names
    for n in names:
        if p[n] == 0:
            continue
        h = 1e-4
        up = polished(model, p.with_values({n: p[n] * (1 + h)}), base).speed
        down = polished(model, p.with_values({n: p[n] * (1 - h)}), base).speed
        assert exact[n] == pytest.approx((up - down) / (2 * h * base.speed), abs=1e-3), n


def test_exact_ranking_matches_fd_on_the_coach():
    model = load("icf37")
    p = model.parameters(PAPER_FIT)  # a crossing below 400 km/h
    names = ["conicity", "creep_lateral", "wheelset_mass", "primary_longitudinal_stiffness"]
    exact = sensitivity(Vehicle(model, p), names)
    fd = sensitivity(Vehicle(model, p), names, step=0.01, method="fd")
    assert [r.parameter for r in exact.rows] == [r.parameter for r in fd.rows]
    for a, b in zip(
        sorted(exact.rows, key=lambda r: r.parameter),
        sorted(fd.rows, key=lambda r: r.parameter),
        strict=True,
    ):
        assert a.elasticity == pytest.approx(b.elasticity, abs=5e-3)


def test_mode_sensitivities_equal_finite_differences():
    from railsym.linear.derivatives import mode_sensitivities
    from railsym.linear.modal import modes as analyse

    model = load("wheelset_restrained")
    p = model.default_parameters()
    speed = 50.0
    modes = [m for m in analyse(Vehicle(model, p), speed).pairs if m.oscillatory]
    moves = mode_sensitivities(Vehicle(model, p), speed, modes)
    for j, name in enumerate(model.parameter_names):
        if p[name] == 0:
            continue
        h = 1e-6
        up = analyse(Vehicle(model, p.with_values({name: p[name] * (1 + h)})), speed).pairs
        down = analyse(Vehicle(model, p.with_values({name: p[name] * (1 - h)})), speed).pairs
        for mode, move in zip(modes, moves, strict=True):
            a = min(up, key=lambda m: abs(m.eigenvalue - mode.eigenvalue))
            b = min(down, key=lambda m: abs(m.eigenvalue - mode.eigenvalue))
            assert move.damping[j] == pytest.approx(
                (a.damping_ratio - b.damping_ratio) / (2 * h), abs=1e-6
            )
            assert move.frequency[j] == pytest.approx(
                (a.frequency_hz - b.frequency_hz) / (2 * h) / mode.frequency_hz, abs=1e-6
            )


def _dense_crossings(family, low_kmh, high_kmh):
    """Reference: growth rate on a 1 km/h grid, every sign change refined by Brent's
    method; (speed [km/h], rising) of each crossing, and whether unstable at the start."""
    from scipy.optimize import brentq

    speeds = np.arange(low_kmh, high_kmh + 0.5, 1.0) * KMH
    growth = np.array([family.growth(v) for v in speeds])
    found = []
    for k in np.flatnonzero(np.sign(growth[:-1]) != np.sign(growth[1:])):
        root = brentq(family.growth, speeds[k], speeds[k + 1], xtol=1e-4 * KMH)
        found.append((root / KMH, bool(growth[k + 1] > 0)))
    return found, bool(growth[0] > 0)


def _agrees(result, reference, at_start, family):
    """The search's crossings are the scan's (to 0.1 km/h, the same direction), its status
    at the range start too, and each crossing's kind is that of the eigenvalue leading
    just beyond it."""
    ours = [(c.speed / KMH, c.onset) for c in result.crossings]
    same = result.unstable_at_start == at_start and len(ours) == len(reference)
    same = same and all(
        abs(a - b) <= 0.1 and ra == rb for (a, ra), (b, rb) in zip(ours, reference, strict=False)
    )
    for c in result.crossings:
        after = family.spectrum(c.speed + (0.02 if c.onset else -0.02) * KMH)
        lead = int(np.argmax(after.values.real))
        same = same and (c.instability == "hunting") == bool(after.values[lead].imag != 0)
    return same


def search_mismatches(count, seed=11):
    """{validated: [(coach, its crossings, the scan's)]} where the search (on the 20 km/h
    grid, and validated) disagrees with a 1 km/h scan, over `count` random ICF coaches
    (suspension +/-30 %, conicity 0.05-0.4; the first 100 are the suite's). By hand:
    python -c "import sys; sys.path[:0] = ['tests', 'tests/linear']; import test_derivatives as t;
    print(t.search_mismatches(1000))"."""
    model = load("icf37")
    base = model.default_parameters()
    rng = np.random.default_rng(seed)
    suspension = [n for n in model.parameter_names if n.startswith(("primary_", "secondary_"))]
    suspension = [n for n in suspension if base[n] > 0 and model.spec(n).kind != "length"]
    mismatches = {False: [], True: []}
    for k in range(count):
        changes = {n: base[n] * rng.uniform(0.7, 1.3) for n in suspension}
        changes["conicity"] = rng.uniform(0.05, 0.4)
        family = Vehicle(model, base.with_values(changes))
        reference, at_start = _dense_crossings(family, 5, 400)
        for validated, found in mismatches.items():
            result = critical_speed(family, kinds=False, validated=validated)
            if not _agrees(result, reference, at_start, family):
                found.append((k, [(c.speed / KMH, c.onset) for c in result.crossings], reference))
    return mismatches


@pytest.mark.slow
def test_critical_speed_search_equals_a_dense_scan_on_random_coaches():
    """100 random ICF coaches (suspension +/-30 %, conicity 0.05-0.4): the safeguarded
    20 km/h search, and the validated one, find the same crossings as a 1 km/h scan refined
    by Brent (to 0.1 km/h), the same status at the range start, and the same kind (hunting
    or divergence) at each crossing. The scan is most of the time, so the sample size is
    what costs: when the sample was cut from 200 to these first 100, 10 of them had a
    stable window inside an unstable stretch and 4 failed without the branch safeguard
    (the 5 km/h windows the search used to miss; 6 of 200). 1000 coaches (by hand, see
    search_mismatches): no disagreement either way."""
    mismatches = search_mismatches(100)
    assert not mismatches[False] and not mismatches[True], mismatches


def test_aperiodic_modes_are_ranked_by_their_decay_rate():
    """An aperiodic mode's damping ratio is 1 whatever the parameters: its sensitivities
    were printed as '-0'; what moves it is its decay rate (the restrained wheelset at 80
    km/h: creep_lateral, elasticity +1.1)."""
    from railsym.linear.derivatives import mode_sensitivities, sensitivities_text
    from railsym.linear.modal import modes

    coach = vehicle("wheelset_restrained")
    result = modes(coach, 80 * KMH)
    sensitivities = mode_sensitivities(coach, result.speed, result.modes)
    found = dict(zip(map(id, result.modes), sensitivities, strict=True))
    names = coach.model.parameter_names
    text = sensitivities_text(result.pairs, found, names)
    assert " -0," not in text and not text.rstrip().endswith("-0")
    rows = text.split("what moves each mode most")[1].splitlines()[1:]
    assert any("(decay-rate elasticity): creep_lateral +1.1" in r for r in rows)
    assert any("(damping ratio)" in r for r in rows)
