"""The stability-curving trade-off (railsym.studies.tradeoff): a front checked by hand on
the restrained wheelset, whose two objectives the test computes itself (the linear
critical speed from the wheelset's own equations of motion, the curving attack angle
from the linear curving closed form of tests/curving/test_curving.py), a reported front no
point of a dense sample dominates, the non-dominated filter on a table by hand, missing
values stated and kept off the front, and the refusals.

The restrained wheelset (y lateral, psi yaw; Kalker's linear law, no spin, a cone of
conicity lambda): m y'' + 2 f22 / V y' + ky y - 2 f22 psi = 0 and I psi'' + 2 f11 l0^2 /
V psi' + 2 f11 l0 lambda / r0 y + kpsi psi = 0, the curving test's stiffness matrix with
the creep damping of y' / V and l0 psi' / V.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    STUDY_FOLD_CONTACT,
    TRADEOFF_CURVE,
    TRADEOFF_FOLD_SPEEDS,
    TRADEOFF_PROFILES,
    TRADEOFF_SPEEDS,
    TRADEOFF_STIFFNESS,
    TRADEOFF_YAW,
    needs_compiler,
)
from scipy.optimize import brentq

import railsym
from railsym.errors import ParameterError
from railsym.hunting.fold import Search
from railsym.nonlinear.system import Contact
from railsym.studies.tradeoff import DesignRows, pareto_front, tradeoff

KMH = railsym.KMH


def _growth(v, speed, ky):
    """The largest real part of the wheelset's eigenvalues at `speed` (module docstring)."""
    f11, f22 = v["creep_longitudinal"], v["creep_lateral"]
    r0, l0, lam = v["rolling_radius"], v["contact_half_distance"], v["conicity"]
    mass = np.diag([v["wheelset_mass"], v["wheelset_yaw_inertia"]])
    damping = np.diag([2 * f22, 2 * f11 * l0**2]) / speed
    stiffness = np.array([[ky, -2 * f22], [2 * f11 * l0 * lam / r0, v["restraint_yaw_stiffness"]]])
    inverse = np.linalg.inv(mass)
    state = np.block([[np.zeros((2, 2)), np.eye(2)], [-inverse @ stiffness, -inverse @ damping]])
    return np.max(np.linalg.eigvals(state).real)


def _critical_kmh(v, ky):
    return brentq(lambda s: _growth(v, s, ky), *TRADEOFF_SPEEDS, xtol=1e-6) / KMH


def _attack_mrad(v, ky):
    """|psi| of the linear curving closed form (tests/curving/test_curving.py)."""
    k = 1 / TRADEOFF_CURVE.radius_m
    f11, f22 = v["creep_longitudinal"], v["creep_lateral"]
    r0, l0, lam = v["rolling_radius"], v["contact_half_distance"], v["conicity"]
    a = np.array([[ky, -2 * f22], [2 * f11 * l0 * lam / r0, v["restraint_yaw_stiffness"]]])
    speed = TRADEOFF_CURVE.speed
    _, psi = np.linalg.solve(a, [-v["wheelset_mass"] * speed**2 * k, -2 * f11 * l0**2 * k])
    return abs(psi) * 1e3


def test_a_restrained_wheelset_sweep_takes_both_closed_forms_and_its_front(tradeoff_wheelset):
    """Stiffer lateral restraint raises the critical speed; the attack angle passes zero
    (the centrifugal force's yaw against the creep's) and then grows: the front is every
    sweep point from the least attack up, the softer ones dominated by it."""
    found = tradeoff(
        tradeoff_wheelset,
        vary={TRADEOFF_STIFFNESS: (0.1, 10.0)},
        points=7,
        curves=[TRADEOFF_CURVE],
        objective="attack",
        speed_range=TRADEOFF_SPEEDS,
        linear=True,
    )
    rows = found.rows
    assert [r.factors[TRADEOFF_STIFFNESS] for r in rows] == pytest.approx(np.geomspace(0.1, 10, 7))
    ky = [tradeoff_wheelset[TRADEOFF_STIFFNESS] * r.factors[TRADEOFF_STIFFNESS] for r in rows]
    speed = [_critical_kmh(tradeoff_wheelset, k) for k in ky]
    attack = [_attack_mrad(tradeoff_wheelset, k) for k in ky]
    assert [r.critical_speed_km_h for r in rows] == pytest.approx(speed, rel=1e-4)
    assert [r.objective for r in rows] == pytest.approx(attack, rel=5e-3)
    assert [r.values[TRADEOFF_STIFFNESS] for r in rows] == pytest.approx(ky)
    assert np.all(np.diff(speed) > 0)  # the hand argument's premise
    least = int(np.argmin(attack))
    assert 0 < least < len(rows) - 1  # a dominated stretch and a front, both present
    assert [r.dominated for r in rows] == [k < least for k in range(len(rows))]
    assert [r.factors for r in found.front] == [r.factors for r in rows[least:]]
    assert found.current.factors == {TRADEOFF_STIFFNESS: 1.0} and not found.current.dominated
    assert found.notes == ()
    data = found.as_dict()
    assert data["front"] == list(range(least, len(rows)))
    assert sum(r["current"] for r in data["rows"]) == 1


def test_the_current_set_is_added_where_the_sweep_misses_it(tradeoff_wheelset):
    found = tradeoff(
        tradeoff_wheelset,
        vary={TRADEOFF_STIFFNESS: (0.5, 2.0)},
        points=2,
        curves=[TRADEOFF_CURVE],
        objective="attack",
        speed_range=TRADEOFF_SPEEDS,
        linear=True,
    )
    assert [r.factors[TRADEOFF_STIFFNESS] for r in found.rows] == [0.5, 1.0, 2.0]
    assert [r.current for r in found.rows] == [False, True, False]


def test_a_reported_front_point_is_not_dominated_by_a_dense_sample(tradeoff_wheelset):
    """The sweep's front against 60 designs of the same range, evaluated directly; the
    nonlinear curving on the cone (the default) both times."""
    found = tradeoff(
        tradeoff_wheelset,
        vary={TRADEOFF_STIFFNESS: (0.1, 10.0)},
        points=9,
        curves=[TRADEOFF_CURVE],
        objective="attack",
        speed_range=TRADEOFF_SPEEDS,
    )
    assert found.front
    evaluate = DesignRows((TRADEOFF_CURVE,), speed_range=TRADEOFF_SPEEDS)
    dense = []
    for factor in np.geomspace(0.1, 10.0, 60):
        got = evaluate(tradeoff_wheelset, {TRADEOFF_STIFFNESS: float(factor)})
        dense.append((got["critical_speed"] / KMH, got["curves"][0].attack_mrad))
    dense = np.array(dense)
    for row in found.front:
        at_least = (dense[:, 0] >= row.critical_speed_km_h) & (dense[:, 1] <= row.objective)
        better = (dense[:, 0] > row.critical_speed_km_h) | (dense[:, 1] < row.objective)
        assert not np.any(at_least & better), row.factors


def test_the_non_dominated_filter_on_a_table_by_hand():
    values = [
        [300.0, 5.0],  # front: the fastest of those with 5
        [250.0, 5.0],  # dominated by the first (as good in one, worse in the other)
        [200.0, 1.0],  # front: the least objective
        [300.0, 5.0],  # a tie with the first: neither dominates the other
        [220.0, 4.0],  # front: neither faster nor lower than both
        [np.nan, 0.1],  # a missing value: on no front
        [180.0, 2.0],  # dominated by the third
    ]
    front = pareto_front(values, ("max", "min"))
    assert front.tolist() == [True, False, True, True, True, False, False]
    assert pareto_front(values, ("min", "max")).tolist()[6]  # the other senses: 180 km/h, 2
    with pytest.raises(ParameterError, match="sense 'up'"):
        pareto_front(values, ("up", "min"))


def test_a_value_that_cannot_be_stated_is_missing_and_off_the_front(tradeoff_wheelset):
    """The restrained wheelset declares no wheel load: no Y/Q, said, no number; a yaw
    restraint three times stiffer leaves it stable up to 600 km/h: no critical speed."""
    found = tradeoff(
        tradeoff_wheelset,
        vary={TRADEOFF_STIFFNESS: (0.5, 2.0)},
        points=3,
        curves=[TRADEOFF_CURVE],
        objective="Y_over_Q",
        speed_range=TRADEOFF_SPEEDS,
        linear=True,
    )
    assert all(r.objective is None and r.dominated is None for r in found.rows)
    assert "declares no wheel load" in found.rows[0].missing
    assert found.front == [] and "3 of 3 designs lack a value" in found.notes[0]
    yaw = {"restraint_yaw_stiffness": (1.0, 3.0)}
    stiff = tradeoff(
        tradeoff_wheelset,
        vary=yaw,
        points=2,
        curves=[TRADEOFF_CURVE],
        objective="attack",
        speed_range=TRADEOFF_SPEEDS,
        linear=True,
    )
    last = stiff.rows[-1]
    assert last.critical_speed_km_h is None and last.dominated is None
    assert "stable over the whole range" in last.missing
    assert stiff.rows[0].dominated is False  # the only design with both values


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"vary": {"no_such_stiffness": (0.5, 2)}}, "no_such_stiffness.*no such parameter"),
        ({"vary": {}}, "varies at least one parameter"),
        ({"vary": {TRADEOFF_STIFFNESS: (0.0, 2)}}, "positive and increasing"),
        ({"vary": {TRADEOFF_STIFFNESS: (2, 0.5)}}, "positive and increasing"),
        ({"vary": {TRADEOFF_STIFFNESS: (float("nan"), 2)}}, "positive and increasing"),
        ({"vary": {TRADEOFF_STIFFNESS: (0.5,)}}, "give \\(low, high\\)"),
        ({"vary": {TRADEOFF_STIFFNESS: (1e-6, 2)}}, "reach beyond"),
        ({"points": 1}, "points must be"),
        ({"points": 10**6}, "points must be"),
        ({"points": 2.5}, "points must be"),
        ({"curves": []}, "curves: give 1 to"),
        ({"curves": [TRADEOFF_CURVE] * 11}, "curves: give 1 to"),
        ({"curves": ["R=600"]}, "not a SteadyCurve"),
        ({"curves": TRADEOFF_CURVE}, "curves: give 1 to"),
        ({"objective": "wear"}, "objective 'wear'"),
        ({"vary": {"conicity": (0.5, 2)}, "contact": TRADEOFF_PROFILES}, "conicity.*profiles"),
        ({"speed_range": (100 * KMH, 50 * KMH)}, "speed"),
        ({"search": Search()}, "search: the fold's search needs nonlinear"),
    ],
)
def test_bad_input_is_refused_in_one_line(tradeoff_wheelset, options, message):
    given = {
        "vary": {TRADEOFF_STIFFNESS: (0.5, 2.0)},
        "points": 3,
        "curves": [TRADEOFF_CURVE],
        **options,
    }
    with pytest.raises(ParameterError, match=message) as error:
        tradeoff(tradeoff_wheelset, **given)
    assert "\n" not in str(error.value)


# -- the command ------------------------------------------------------------------------


def test_worker_processes_give_the_same_designs(tradeoff_wheelset):
    """Designs run in chunks on 2 local processes (the vehicle rebuilt there) answer as in
    this one."""
    vary = {TRADEOFF_STIFFNESS: (0.1, 10.0), "restraint_yaw_stiffness": (0.3, 3.0)}
    given = {"vary": vary, "points": 12, "curves": [TRADEOFF_CURVE], "objective": "attack",
             "speed_range": TRADEOFF_SPEEDS}  # fmt: skip
    found = tradeoff(tradeoff_wheelset, **given)
    assert tradeoff(tradeoff_wheelset, workers=2, **given).as_dict() == found.as_dict()
    assert "the front of a sampled design" in found.notes[-1]  # said: it is not searched


def test_a_curve_without_an_equilibrium_is_a_missing_value(tradeoff_wheelset, monkeypatch):
    """A design whose curve the continuation cannot reach (here made so for the stiffest
    restraints: the real case, flange climb on profiles, takes seconds) states no curving
    value, says why, and is on no front; the rest of the front stands."""
    from railsym.curving import steady
    from railsym.studies import tradeoff as module

    def stops_short(nonlinear, curve):
        got = steady.steady_curving(nonlinear, curve)
        if nonlinear.linear[TRADEOFF_STIFFNESS] > 5 * tradeoff_wheelset[TRADEOFF_STIFFNESS]:
            why = "no equilibrium beyond 50.0% of the way"
            return steady.Solution(got.vehicle, curve, got.q / 2, 0.5, False, why, 0, "nonlinear")
        return got

    monkeypatch.setattr(module, "steady_curving", stops_short)
    found = tradeoff(
        tradeoff_wheelset,
        vary={TRADEOFF_STIFFNESS: (0.1, 10.0)},
        points=7,
        curves=[TRADEOFF_CURVE],
        objective="attack",
        speed_range=TRADEOFF_SPEEDS,
    )
    last = found.rows[-1]
    assert last.curves[0].attack_mrad is None and last.objective is None
    assert last.dominated is None and "no equilibrium beyond 50.0%" in last.missing
    assert last.critical_speed_km_h is not None  # its critical speed still stated
    assert [r.dominated for r in found.rows[:-1]] == [True, False, False, False, False, False]
    assert "1 of 7 designs lack a value" in found.notes[0]


def test_a_two_parameter_front_is_refined_until_a_dense_grid_does_not_dominate_it(
    tradeoff_wheelset,
):
    """Two restraints sampled by 24 designs: the sample's own front is dominated by a 15 x
    15 grid of the same ranges at 3 of its 4 points; after the refinement rounds about the
    front (the default with two parameters) no grid design dominates any front point."""
    vary = {TRADEOFF_STIFFNESS: (0.1, 10.0), "restraint_yaw_stiffness": (0.1, 10.0)}
    evaluate = DesignRows((TRADEOFF_CURVE,), linear=True, speed_range=TRADEOFF_SPEEDS)
    grid = []
    for a in np.geomspace(0.1, 10.0, 15):
        for b in np.geomspace(0.1, 10.0, 15):
            got = evaluate(
                tradeoff_wheelset,
                {TRADEOFF_STIFFNESS: float(a), "restraint_yaw_stiffness": float(b)},
            )
            speed = got["critical_speed"]
            grid.append((np.nan if speed is None else speed / KMH, got["curves"][0].attack_mrad))
    grid = np.array(grid)

    def dominated(front):
        out = 0
        for row in front:
            at_least = (grid[:, 0] >= row.critical_speed_km_h) & (grid[:, 1] <= row.objective)
            better = (grid[:, 0] > row.critical_speed_km_h) | (grid[:, 1] < row.objective)
            out += bool(np.any(at_least & better))
        return out

    common = dict(vary=vary, points=24, curves=[TRADEOFF_CURVE], objective="attack",
                  speed_range=TRADEOFF_SPEEDS, linear=True)  # fmt: skip
    assert dominated(tradeoff(tradeoff_wheelset, refine=0, **common).front) > 0  # the premise
    refined = tradeoff(tradeoff_wheelset, **common)
    assert refined.front and dominated(refined.front) == 0
    assert any("refined" in note for note in refined.notes)


# -- the nonlinear critical speed -------------------------------------------------------


@needs_compiler
def test_the_nonlinear_critical_speed_is_each_designs_fold(tradeoff_wheelset, tradeoff_folded):
    """The current set's is the fold of its whole branch from the Hopf point (110 orbits,
    tests/hunting/test_bifurcation.py) to 0.1 %; each design's is the fold of its own vehicle
    (the restraint scaled), rising with the restraint, where the attack falls: so the
    stiffest design that states one is the front; the two without a Hopf point in the
    range are missing with the reason and on no front; the curving is the linear
    trade-off's."""
    from conftest import smoothed_branch

    rows = tradeoff_folded.rows
    current = tradeoff_folded.current
    branch = smoothed_branch().nonlinear_critical_speed() / KMH
    assert current.critical_speed_km_h == pytest.approx(branch, rel=1e-3)
    stated = [r for r in rows if r.critical_speed_km_h is not None]
    assert len(stated) == 3 and stated[-1] is current
    for r in stated:
        own = railsym.nonlinear_critical_speed(
            STUDY_FOLD_CONTACT.on(tradeoff_wheelset.scaled(r.factors)),
            method="fold",
            speed_range=TRADEOFF_FOLD_SPEEDS,
        )
        fold = own.as_dict()["nonlinear_critical_speed_km_h"]
        assert r.critical_speed_km_h == pytest.approx(fold)
        assert r.fold["status"] == "stated" and r.fold["hopf_speed_km_h"] > r.critical_speed_km_h
    assert np.all(np.diff([r.critical_speed_km_h for r in stated]) > 5)
    assert np.all(np.diff([r.objective for r in rows]) < 0)
    assert [r.dominated for r in rows] == [True, True, False, None, None]
    for r in rows[3:]:
        assert r.missing.startswith("nonlinear critical speed: no Hopf point")
        assert r.fold["status"] == "no Hopf point" and r.objective is not None
    linear = tradeoff(
        tradeoff_wheelset,
        vary=TRADEOFF_YAW,
        points=5,
        curves=[TRADEOFF_CURVE],
        contact=TRADEOFF_PROFILES,
        objective="attack",
        speed_range=TRADEOFF_FOLD_SPEEDS,
    )
    assert [r.objective for r in rows] == [r.objective for r in linear.rows]
    assert [r.critical_speed_km_h for r in linear.rows] != [r.critical_speed_km_h for r in rows]


@needs_compiler
def test_a_nonlinear_trade_off_says_which_critical_speed_it_is(tradeoff_folded):
    """In its record, its table and its figure's axis; the fold's row beside."""
    import csv
    import io

    from railsym.present.tradeoff import figure, table_csv

    said = tradeoff_folded.as_dict()
    assert "nonlinear_critical_speed_km_h" in said["objectives"]
    assert "linear_critical_speed_km_h" not in said["objectives"]
    assert [r["nonlinear_critical_speed_km_h"] for r in said["rows"]][:3] == pytest.approx(
        [r.critical_speed_km_h for r in tradeoff_folded.rows[:3]]
    )
    assert said["fold"]["contact"]["smoothing"] == 1e-4 and "fold" in said["rows"][0]
    table = list(csv.DictReader(io.StringIO(table_csv(tradeoff_folded))))
    assert "linear_critical_speed_km_h" not in table[0]
    assert [r["nonlinear_critical_speed_km_h"] for r in table][3:] == ["", ""]
    assert [r["fold_status"] for r in table] == ["stated"] * 3 + ["no Hopf point"] * 2
    assert table[3]["missing"].startswith("nonlinear critical speed: no Hopf point")
    axis = figure(tradeoff_folded, units={}, title="t").axes[0].get_xlabel()
    assert axis.startswith("nonlinear critical speed (fold from a ramp's cycle) [km/h]")


@needs_compiler
def test_nonlinear_designs_on_worker_processes_are_the_same(tradeoff_wheelset, tradeoff_folded):
    again = tradeoff(
        tradeoff_wheelset,
        vary=TRADEOFF_YAW,
        points=5,
        curves=[TRADEOFF_CURVE],
        contact=TRADEOFF_PROFILES,
        objective="attack",
        speed_range=TRADEOFF_FOLD_SPEEDS,
        nonlinear=STUDY_FOLD_CONTACT,
        workers=2,
    )
    assert again.as_dict() == tradeoff_folded.as_dict()


@pytest.mark.parametrize(
    ("nonlinear", "message"),
    [
        (
            Contact(profiles=None, creep="linear", friction=None, surface=None, smoothing=0.0),
            "needs a Contact on profiles",
        ),  # fmt: skip
        ("S1002", "needs a Contact on profiles"),
    ],
)
def test_a_nonlinear_critical_speed_off_profiles_is_refused(tradeoff_wheelset, nonlinear, message):
    with pytest.raises(ParameterError, match=message):
        tradeoff(
            tradeoff_wheelset,
            vary=TRADEOFF_YAW,
            points=3,
            curves=[TRADEOFF_CURVE],
            nonlinear=nonlinear,
        )


# -- the report's section ---------------------------------------------------------------
