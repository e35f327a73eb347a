"""The stability-curving trade-off (railsym.studies.tradeoff): a front checked by hand on
the restrained wheelset, whose two objectives the test computes itself (the linear
critical speed from the wheelset's own equations of motion, the curving attack angle
from the linear curving closed form of tests/test_curving.py), a reported front no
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
from conftest import needs_compiler
from scipy.optimize import brentq

import railsym
from railsym.curving.curve import SteadyCurve
from railsym.errors import ParameterError
from railsym.hunting.fold import Search
from railsym.nonlinear.system import Contact, Profiles
from railsym.studies.tradeoff import DesignRows, pareto_front, tradeoff

KMH = railsym.KMH
CURVE = SteadyCurve(1000.0, 0.0, 20.0)
SPEEDS = (5 * KMH, 600 * KMH)
STIFFNESS = "restraint_lateral_stiffness"


@pytest.fixture(scope="module")
def wheelset():
    return railsym.load("wheelset_restrained")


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
    return brentq(lambda s: _growth(v, s, ky), *SPEEDS, xtol=1e-6) / KMH


def _attack_mrad(v, ky):
    """|psi| of the linear curving closed form (tests/test_curving.py)."""
    k = 1 / CURVE.radius_m
    f11, f22 = v["creep_longitudinal"], v["creep_lateral"]
    r0, l0, lam = v["rolling_radius"], v["contact_half_distance"], v["conicity"]
    a = np.array([[ky, -2 * f22], [2 * f11 * l0 * lam / r0, v["restraint_yaw_stiffness"]]])
    speed = CURVE.speed
    _, psi = np.linalg.solve(a, [-v["wheelset_mass"] * speed**2 * k, -2 * f11 * l0**2 * k])
    return abs(psi) * 1e3


def test_a_restrained_wheelset_sweep_takes_both_closed_forms_and_its_front(wheelset):
    """Stiffer lateral restraint raises the critical speed; the attack angle passes zero
    (the centrifugal force's yaw against the creep's) and then grows: the front is every
    sweep point from the least attack up, the softer ones dominated by it."""
    found = tradeoff(wheelset, vary={STIFFNESS: (0.1, 10.0)}, points=7, curves=[CURVE],
                     objective="attack", speed_range=SPEEDS, linear=True)  # fmt: skip
    rows = found.rows
    assert [r.factors[STIFFNESS] for r in rows] == pytest.approx(np.geomspace(0.1, 10, 7))
    ky = [wheelset[STIFFNESS] * r.factors[STIFFNESS] for r in rows]
    speed = [_critical_kmh(wheelset, k) for k in ky]
    attack = [_attack_mrad(wheelset, k) for k in ky]
    assert [r.critical_speed_km_h for r in rows] == pytest.approx(speed, rel=1e-4)
    assert [r.objective for r in rows] == pytest.approx(attack, rel=5e-3)
    assert [r.values[STIFFNESS] for r in rows] == pytest.approx(ky)
    assert np.all(np.diff(speed) > 0)  # the hand argument's premise
    least = int(np.argmin(attack))
    assert 0 < least < len(rows) - 1  # a dominated stretch and a front, both present
    assert [r.dominated for r in rows] == [k < least for k in range(len(rows))]
    assert [r.factors for r in found.front] == [r.factors for r in rows[least:]]
    assert found.current.factors == {STIFFNESS: 1.0} and not found.current.dominated
    assert found.notes == ()
    data = found.as_dict()
    assert data["front"] == list(range(least, len(rows)))
    assert sum(r["current"] for r in data["rows"]) == 1


def test_the_current_set_is_added_where_the_sweep_misses_it(wheelset):
    found = tradeoff(wheelset, vary={STIFFNESS: (0.5, 2.0)}, points=2, curves=[CURVE],
                     objective="attack", speed_range=SPEEDS, linear=True)  # fmt: skip
    assert [r.factors[STIFFNESS] for r in found.rows] == [0.5, 1.0, 2.0]
    assert [r.current for r in found.rows] == [False, True, False]


def test_a_reported_front_point_is_not_dominated_by_a_dense_sample(wheelset):
    """The sweep's front against 60 designs of the same range, evaluated directly; the
    nonlinear curving on the cone (the default) both times."""
    found = tradeoff(wheelset, vary={STIFFNESS: (0.1, 10.0)}, points=9, curves=[CURVE],
                     objective="attack", speed_range=SPEEDS)  # fmt: skip
    assert found.front
    evaluate = DesignRows((CURVE,), speed_range=SPEEDS)
    dense = []
    for factor in np.geomspace(0.1, 10.0, 60):
        got = evaluate(wheelset, {STIFFNESS: float(factor)})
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


def test_a_value_that_cannot_be_stated_is_missing_and_off_the_front(wheelset):
    """The restrained wheelset declares no wheel load: no Y/Q, said, no number; a yaw
    restraint three times stiffer leaves it stable up to 600 km/h: no critical speed."""
    found = tradeoff(wheelset, vary={STIFFNESS: (0.5, 2.0)}, points=3, curves=[CURVE],
                     objective="Y_over_Q", speed_range=SPEEDS, linear=True)  # fmt: skip
    assert all(r.objective is None and r.dominated is None for r in found.rows)
    assert "declares no wheel load" in found.rows[0].missing
    assert found.front == [] and "3 of 3 designs lack a value" in found.notes[0]
    yaw = {"restraint_yaw_stiffness": (1.0, 3.0)}
    stiff = tradeoff(wheelset, vary=yaw, points=2, curves=[CURVE], objective="attack",
                     speed_range=SPEEDS, linear=True)  # fmt: skip
    last = stiff.rows[-1]
    assert last.critical_speed_km_h is None and last.dominated is None
    assert "stable over the whole range" in last.missing
    assert stiff.rows[0].dominated is False  # the only design with both values


PROFILES = Contact(profiles=Profiles("S1002", "60E1", "standard"), creep="linear", friction=None,
                   surface=None, smoothing=0.0)  # fmt: skip


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"vary": {"no_such_stiffness": (0.5, 2)}}, "no_such_stiffness.*no such parameter"),
        ({"vary": {}}, "varies at least one parameter"),
        ({"vary": {STIFFNESS: (0.0, 2)}}, "positive and increasing"),
        ({"vary": {STIFFNESS: (2, 0.5)}}, "positive and increasing"),
        ({"vary": {STIFFNESS: (float("nan"), 2)}}, "positive and increasing"),
        ({"vary": {STIFFNESS: (0.5,)}}, "give \\(low, high\\)"),
        ({"vary": {STIFFNESS: (1e-6, 2)}}, "reach beyond"),
        ({"points": 1}, "points must be"),
        ({"points": 10**6}, "points must be"),
        ({"points": 2.5}, "points must be"),
        ({"curves": []}, "curves: give 1 to"),
        ({"curves": [CURVE] * 11}, "curves: give 1 to"),
        ({"curves": ["R=600"]}, "not a SteadyCurve"),
        ({"curves": CURVE}, "curves: give 1 to"),
        ({"objective": "wear"}, "objective 'wear'"),
        ({"vary": {"conicity": (0.5, 2)}, "contact": PROFILES}, "conicity.*profiles"),
        ({"speed_range": (100 * KMH, 50 * KMH)}, "speed"),
        ({"search": Search()}, "search: the fold's search needs nonlinear"),
    ],
)
def test_bad_input_is_refused_in_one_line(wheelset, options, message):
    given = {"vary": {STIFFNESS: (0.5, 2.0)}, "points": 3, "curves": [CURVE], **options}
    with pytest.raises(ParameterError, match=message) as error:
        tradeoff(wheelset, **given)
    assert "\n" not in str(error.value)


# -- the command ------------------------------------------------------------------------

CONE = ["--model", "wheelset_restrained", "--curve", "R=1000,cant=0,speed=72", "--linear",
        "--creep-law", "linear", "--objective", "attack", "--speed-range", "5", "600"]  # fmt: skip


def _cli(capsys, *argv):
    from railsym.cli import main

    code = main(["tradeoff", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_the_command_writes_the_table_json_and_figure_of_the_front(capsys, tmp_path, wheelset):
    """The same sweep as the library's: the JSON's rows, the CSV's and the figure."""
    import csv
    import json

    code, out, err = _cli(capsys, *CONE, "--vary", f"{STIFFNESS}=0.1:10x", "--points", "7",
                          "--json", "--output", str(tmp_path))  # fmt: skip
    assert code == 0, err
    answer = json.loads(out)
    found = tradeoff(wheelset, vary={STIFFNESS: (0.1, 10.0)}, points=7, curves=[CURVE],
                     objective="attack", speed_range=SPEEDS, linear=True)  # fmt: skip
    assert answer["front"] == found.as_dict()["front"]
    assert [r["objective"] for r in answer["rows"]] == pytest.approx(
        [r.objective for r in found.rows]
    )
    rows = list(csv.DictReader((tmp_path / "tradeoff.csv").open()))
    assert [r["dominated"] for r in rows] == [str(r.dominated) for r in found.rows]
    assert [float(r[f"{STIFFNESS}_factor"]) for r in rows] == pytest.approx(
        np.geomspace(0.1, 10, 7), rel=1e-5
    )
    assert (tmp_path / "tradeoff.png").stat().st_size > 10_000
    assert json.loads((tmp_path / "tradeoff.json").read_text())["front"] == answer["front"]


def test_the_command_says_where_the_current_set_lies(capsys, tmp_path):
    code, out, _ = _cli(capsys, *CONE, "--vary", f"{STIFFNESS}=0.1:10x", "--points", "7",
                        "--no-plots", "--output", str(tmp_path))  # fmt: skip
    assert code == 0
    assert "front: 6 of 7 designs" in out and "current set: on the front" in out
    assert "restraint_lateral_stiffness 2e+06 N/m: 395.9 km/h, 0.167 mrad (attack 0.17 mrad" in out
    assert "|sum Y| 3.3 kN)  <- current set" in out and "|Y/Q|" not in out  # no wheel load
    assert not (tmp_path / "tradeoff.png").exists()


def test_the_objectives_the_command_offers_are_the_librarys():
    import argparse

    from railsym.cli import build_parser
    from railsym.studies.tradeoff import MAX_DESIGNS, OBJECTIVES

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    options = sub.choices["tradeoff"]._option_string_actions
    assert tuple(options["--objective"].choices) == tuple(OBJECTIVES)
    options["--points"].type(str(MAX_DESIGNS))
    with pytest.raises(argparse.ArgumentTypeError, match=f"between 2 and {MAX_DESIGNS}"):
        options["--points"].type(str(MAX_DESIGNS + 1))


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--vary", "no_such_stiffness=0.5:2x"], "no_such_stiffness"),
        (["--vary", f"{STIFFNESS}=2:0.5x"], "positive and LOW below HIGH"),
        (["--vary", f"{STIFFNESS}=0.5:2"], "NAME=LOW:HIGHx"),
        (["--vary", f"{STIFFNESS}=0:2x"], "positive"),
        (["--vary", f"{STIFFNESS}=1e-9:2x"], "reach beyond"),
        (["--vary", f"{STIFFNESS}=0.5:2x", "--vary", "restraint_*=0.5:2x"], "varied twice"),
        ([], "at least one --vary"),
        (["--vary", f"{STIFFNESS}=0.5:2x", "--points", "1"], "--points must be between 2"),
        (["--vary", f"{STIFFNESS}=0.5:2x", "--points", "5000"], "--points must be between 2"),
        (["--vary", f"{STIFFNESS}=0.5:2x", "--curve", "R=600"], "expected R=METRES"),
        (
            ["--vary", f"{STIFFNESS}=0.5:2x", "--curve", "R=600,cant=0,deficiency=0,speed=80"],
            "cant or deficiency, not both",
        ),  # fmt: skip
        (["--vary", f"{STIFFNESS}=0.5:2x", "--curve", "R=100,cant=0,speed=80"], "below 150 m"),
        (
            ["--vary", f"{STIFFNESS}=0.5:2x", "--curve", "R=600,deficiency=75mm,speed=80"],
            "--cant-base is needed",
        ),  # fmt: skip
        (
            ["--vary", f"{STIFFNESS}=0.5:2x", "--curve", "R=600,cant=0,speed=80,speed=90"],
            "speed given twice",
        ),  # fmt: skip
    ],
)
def test_the_command_refuses_bad_input_in_one_line_writing_nothing(capsys, tmp_path, argv, message):
    out = tmp_path / "out"
    base = ["--model", "wheelset_restrained", "--linear", "--creep-law", "linear"]
    if not any(a == "--curve" for a in argv):
        base += ["--curve", "R=1000,cant=0,speed=72"]
    code, _, err = _cli(capsys, *base, *argv, "--output", str(out))
    assert code == 2, err
    assert message in err and len(err.strip().splitlines()) == 1, err
    assert not out.exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--model", "bogie_rigid", "--creep-law", "linear", "--vary", "bogie_mass=0.5:2x"],
            "use the linear curving",
        ),  # fmt: skip
        (
            ["--model", "wheelset_restrained", "--vary", f"{STIFFNESS}=0.5:2x"],
            "declares no wheel load",
        ),  # fmt: skip
    ],
)
def test_what_the_curving_would_refuse_is_refused_by_a_dry_run(capsys, tmp_path, argv, message):
    from railsym.cli import main

    code = main(["--dry-run", "tradeoff", *argv, "--curve", "R=1000,cant=0,speed=72",
                 "--output", str(tmp_path / "out")])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "out").exists()


def test_a_profile_value_is_not_varied_with_profiles(capsys, tmp_path):
    code, _, err = _cli(capsys, "--model", "icf37", "--wheel", "S1002", "--rail", "60E1",
                        "--gauge", "standard", "--vary", "conicity=0.5:2x", "--curve",
                        "R=600,cant=0,speed=80", "--output", str(tmp_path / "out"))  # fmt: skip
    assert code == 2 and "conicity" in err and "profiles" in err, err
    assert not (tmp_path / "out").exists()


def test_worker_processes_give_the_same_designs(wheelset):
    """Designs run in chunks on 2 local processes (the vehicle rebuilt there) answer as in
    this one."""
    vary = {STIFFNESS: (0.1, 10.0), "restraint_yaw_stiffness": (0.3, 3.0)}
    given = {"vary": vary, "points": 12, "curves": [CURVE], "objective": "attack",
             "speed_range": SPEEDS}  # fmt: skip
    found = tradeoff(wheelset, **given)
    assert tradeoff(wheelset, workers=2, **given).as_dict() == found.as_dict()
    assert "the front of a sampled design" in found.notes[-1]  # said: it is not searched


def test_a_curve_without_an_equilibrium_is_a_missing_value(wheelset, monkeypatch):
    """A design whose curve the continuation cannot reach (here made so for the stiffest
    restraints: the real case, flange climb on profiles, takes seconds) states no curving
    value, says why, and is on no front; the rest of the front stands."""
    from railsym.curving import steady
    from railsym.studies import tradeoff as module

    def stops_short(nonlinear, curve):
        got = steady.steady_curving(nonlinear, curve)
        if nonlinear.linear[STIFFNESS] > 5 * wheelset[STIFFNESS]:
            why = "no equilibrium beyond 50.0% of the way"
            return steady.Solution(got.vehicle, curve, got.q / 2, 0.5, False, why, 0, "nonlinear")
        return got

    monkeypatch.setattr(module, "steady_curving", stops_short)
    found = tradeoff(wheelset, vary={STIFFNESS: (0.1, 10.0)}, points=7, curves=[CURVE],
                     objective="attack", speed_range=SPEEDS)  # fmt: skip
    last = found.rows[-1]
    assert last.curves[0].attack_mrad is None and last.objective is None
    assert last.dominated is None and "no equilibrium beyond 50.0%" in last.missing
    assert last.critical_speed_km_h is not None  # its critical speed still stated
    assert [r.dominated for r in found.rows[:-1]] == [True, False, False, False, False, False]
    assert "1 of 7 designs lack a value" in found.notes[0]


def test_a_two_parameter_front_is_refined_until_a_dense_grid_does_not_dominate_it(wheelset):
    """Two restraints sampled by 24 designs: the sample's own front is dominated by a 15 x
    15 grid of the same ranges at 3 of its 4 points; after the refinement rounds about the
    front (the default with two parameters) no grid design dominates any front point."""
    vary = {STIFFNESS: (0.1, 10.0), "restraint_yaw_stiffness": (0.1, 10.0)}
    evaluate = DesignRows((CURVE,), linear=True, speed_range=SPEEDS)
    grid = []
    for a in np.geomspace(0.1, 10.0, 15):
        for b in np.geomspace(0.1, 10.0, 15):
            got = evaluate(wheelset, {STIFFNESS: float(a), "restraint_yaw_stiffness": float(b)})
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

    common = dict(vary=vary, points=24, curves=[CURVE], objective="attack",
                  speed_range=SPEEDS, linear=True)  # fmt: skip
    assert dominated(tradeoff(wheelset, refine=0, **common).front) > 0  # the premise
    refined = tradeoff(wheelset, **common)
    assert refined.front and dominated(refined.front) == 0
    assert any("refined" in note for note in refined.notes)


# -- the nonlinear critical speed -------------------------------------------------------

#: The fold's contact as `railsym study --nonlinear` takes it on the restrained wheelset
#: (S1002/60E1 at 1435 mm, linear creep, the table smoothed over 0.1 mm).
FOLD = Contact(profiles=Profiles("S1002", "60E1", "standard"), creep="linear", friction=None,
               surface=None, smoothing=1e-4)  # fmt: skip
YAW = {"restraint_yaw_stiffness": (0.5, 2.0)}
#: 5 to 700 km/h: the two stiffest yaw restraints have no Hopf point in it.
FOLD_SPEEDS = (5 * KMH, 700 * KMH)


@pytest.fixture(scope="module")
def folded(wheelset):
    """Five yaw restraints, the nonlinear critical speed against the curving's attack."""
    return tradeoff(wheelset, vary=YAW, points=5, curves=[CURVE], contact=PROFILES,
                    objective="attack", speed_range=FOLD_SPEEDS, nonlinear=FOLD)  # fmt: skip


@needs_compiler
def test_the_nonlinear_critical_speed_is_each_designs_fold(wheelset, folded):
    """The current set's is the fold of its whole branch from the Hopf point (110 orbits,
    tests/test_bifurcation.py) to 0.1 %; each design's is the fold of its own vehicle
    (the restraint scaled), rising with the restraint, where the attack falls: so the
    stiffest design that states one is the front; the two without a Hopf point in the
    range are missing with the reason and on no front; the curving is the linear
    trade-off's."""
    from test_bifurcation import smoothed_branch

    rows = folded.rows
    current = folded.current
    branch = smoothed_branch().nonlinear_critical_speed() / KMH
    assert current.critical_speed_km_h == pytest.approx(branch, rel=1e-3)
    stated = [r for r in rows if r.critical_speed_km_h is not None]
    assert len(stated) == 3 and stated[-1] is current
    for r in stated:
        own = railsym.nonlinear_critical_speed(FOLD.on(wheelset.scaled(r.factors)),
                                               method="fold", speed_range=FOLD_SPEEDS)  # fmt: skip
        fold = own.as_dict()["nonlinear_critical_speed_km_h"]
        assert r.critical_speed_km_h == pytest.approx(fold)
        assert r.fold["status"] == "stated" and r.fold["hopf_speed_km_h"] > r.critical_speed_km_h
    assert np.all(np.diff([r.critical_speed_km_h for r in stated]) > 5)
    assert np.all(np.diff([r.objective for r in rows]) < 0)
    assert [r.dominated for r in rows] == [True, True, False, None, None]
    for r in rows[3:]:
        assert r.missing.startswith("nonlinear critical speed: no Hopf point")
        assert r.fold["status"] == "no Hopf point" and r.objective is not None
    linear = tradeoff(wheelset, vary=YAW, points=5, curves=[CURVE], contact=PROFILES,
                      objective="attack", speed_range=FOLD_SPEEDS)  # fmt: skip
    assert [r.objective for r in rows] == [r.objective for r in linear.rows]
    assert [r.critical_speed_km_h for r in linear.rows] != [r.critical_speed_km_h for r in rows]


@needs_compiler
def test_a_nonlinear_trade_off_says_which_critical_speed_it_is(folded):
    """In its record, its table and its figure's axis; the fold's row beside."""
    import csv
    import io

    from railsym.present.tradeoff import figure, table_csv

    said = folded.as_dict()
    assert "nonlinear_critical_speed_km_h" in said["objectives"]
    assert "linear_critical_speed_km_h" not in said["objectives"]
    assert [r["nonlinear_critical_speed_km_h"] for r in said["rows"]][:3] == pytest.approx(
        [r.critical_speed_km_h for r in folded.rows[:3]]
    )
    assert said["fold"]["contact"]["smoothing"] == 1e-4 and "fold" in said["rows"][0]
    table = list(csv.DictReader(io.StringIO(table_csv(folded))))
    assert "linear_critical_speed_km_h" not in table[0]
    assert [r["nonlinear_critical_speed_km_h"] for r in table][3:] == ["", ""]
    assert [r["fold_status"] for r in table] == ["stated"] * 3 + ["no Hopf point"] * 2
    assert table[3]["missing"].startswith("nonlinear critical speed: no Hopf point")
    axis = figure(folded, units={}, title="t").axes[0].get_xlabel()
    assert axis.startswith("nonlinear critical speed (fold from a ramp's cycle) [km/h]")


@needs_compiler
def test_nonlinear_designs_on_worker_processes_are_the_same(wheelset, folded):
    again = tradeoff(wheelset, vary=YAW, points=5, curves=[CURVE], contact=PROFILES,
                     objective="attack", speed_range=FOLD_SPEEDS, nonlinear=FOLD,
                     workers=2)  # fmt: skip
    assert again.as_dict() == folded.as_dict()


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
def test_a_nonlinear_critical_speed_off_profiles_is_refused(wheelset, nonlinear, message):
    with pytest.raises(ParameterError, match=message):
        tradeoff(wheelset, vary=YAW, points=3, curves=[CURVE], nonlinear=nonlinear)


@needs_compiler
def test_the_command_states_the_nonlinear_critical_speed(capsys, tmp_path, folded):
    import json

    argv = ["--model", "wheelset_restrained", "--wheel", "S1002", "--rail", "60E1", "--gauge",
            "standard", "--creep-law", "linear", "--contact-smoothing", "0", "--objective",
            "attack", "--curve", "R=1000,cant=0,speed=72", "--vary",
            "restraint_yaw_stiffness=0.5:2x", "--points", "5", "--speed-range", "5", "700",
            "--nonlinear", "--no-plots", "--output", str(tmp_path)]  # fmt: skip
    code, out, err = _cli(capsys, *argv)
    assert code == 0, err
    assert "nonlinear critical speed (fold from a ramp's cycle) (higher); front: 1 of 5" in out
    assert "smoothed over 0.1 mm" in out and "163.6 km/h" in out
    record = json.loads((tmp_path / "tradeoff.json").read_text())
    assert record["rows"] == folded.as_dict()["rows"]


_CONE = ["--model", "wheelset_restrained", "--creep-law", "linear", "--vary",
         f"{STIFFNESS}=0.5:2x"]  # fmt: skip
_COACH = ["--model", "icf37", "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard",
          "--nonlinear", "--vary", "primary_longitudinal_stiffness=0.5:2x"]  # fmt: skip


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        ([*_CONE, "--nonlinear"], "tradeoff --nonlinear needs the profiles"),
        ([*_CONE, "--kick", "3mm"], "--kick has no effect without --nonlinear"),
        ([*_CONE, "--ramp-rate", "2"], "--ramp-rate has no effect without --nonlinear"),
        ([*_COACH, "--amplitude", "2"], "--amplitude has no effect"),
        ([*_COACH, "--creep-law", "polach"], "not differentiable at zero creepage"),
    ],
)
def test_the_commands_nonlinear_options_are_refused_in_one_line(capsys, tmp_path, argv, message):
    code, _, err = _cli(capsys, *argv, "--curve", "R=1000,cant=0,speed=72", "--output",
                        str(tmp_path / "out"))  # fmt: skip
    said = [line for line in err.splitlines() if not line.startswith("railsym: cannot compile")]
    assert code == 2 and message in err and len(said) == 1, err  # (no compiler: said once)
    assert not (tmp_path / "out").exists()


# -- the report's section ---------------------------------------------------------------

COACH_PROFILES = ["--wheel", "S1002", "--rail", "60E1", "--gauge", "indian-broad",
                  "--flange-back", "1600"]  # fmt: skip
REPORT = ["report", "--model", "icf37", *COACH_PROFILES, "--no-sensitivity", "--track", "none",
          "--points", "10", "--speed-range", "5", "600"]  # fmt: skip


@pytest.mark.slow
def test_the_report_has_a_tradeoff_section(capsys, tmp_path):
    """report --tradeoff: the section's front is the tradeoff command's (the same designs,
    the linear critical speed on the profiles' linearised contact, the curving on
    railsym curving's), the current set placed on it, and the figure."""
    import json

    from railsym.cli import main

    sweep = ["primary_longitudinal_stiffness=0.3:3x"]
    curve = ["--curve", "R=600,deficiency=75mm,speed=100"]
    code = main([*REPORT, "--tradeoff", *sweep, *curve, "--output", str(tmp_path / "r")])
    assert code == 0 and capsys.readouterr()
    code = main(["tradeoff", "--model", "icf37", *COACH_PROFILES, "--vary", *sweep, *curve,
                 "--no-plots", "--json", "--output", str(tmp_path / "t")])  # fmt: skip
    answer = json.loads(capsys.readouterr().out)
    text = (tmp_path / "r" / "report.md").read_text()
    section = text.split("## Stability against curving")[1].split("\n## ")[0]
    rows = [line.split(" | ") for line in section.splitlines() if line.startswith("| ")][1:]
    front = [answer["rows"][k] for k in answer["front"]]
    assert len(rows) == len(front) == 10
    for cells, want in zip(rows, front, strict=True):
        assert float(cells[1]) == pytest.approx(want["linear_critical_speed_km_h"], abs=0.05)
        assert float(cells[2]) == pytest.approx(want["objective"], rel=5e-3)
    assert [c[-1].strip(" |") for c in rows].count("current set") == 1
    assert "The current set (417.6 km/h, 246 N) is on the front" in section
    assert "the next faster: primary_longitudinal_stiffness 1.27e+07 N/m (426.9 km/h" in section
    assert (tmp_path / "r" / "tradeoff.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            [
                "--tradeoff",
                "primary_longitudinal_stiffness=0.5:2x",
                "--curve",
                "R=600,cant=0,speed=80",
            ],
            "report --tradeoff needs profiles",
        ),  # fmt: skip
        (["--curve", "R=600,cant=0,speed=80"], "--curve has no effect without --tradeoff"),
        (
            [*COACH_PROFILES, "--tradeoff", "primary_longitudinal_stiffness=0.5:2x"],
            "give at least one --curve",
        ),  # fmt: skip
        (
            [
                *COACH_PROFILES,
                "--tradeoff",
                "no_such_stiffness=0.5:2x",
                "--curve",
                "R=600,cant=0,speed=80",
            ],
            "no_such_stiffness",
        ),  # fmt: skip
        (
            [
                *COACH_PROFILES,
                "--tradeoff",
                "primary_longitudinal_stiffness=0.5:2x",
                "--tradeoff",
                "primary_*=0.5:2x",
                "--curve",
                "R=600,cant=0,speed=80",
            ],
            "--tradeoff: ",
        ),  # fmt: skip
        (
            [*COACH_PROFILES, "--tradeoff", "conicity=0.5:2x", "--curve", "R=600,cant=0,speed=80"],
            "profiles",
        ),  # fmt: skip
    ],
)
def test_the_reports_tradeoff_refuses_bad_input_writing_nothing(capsys, tmp_path, argv, message):
    from railsym.cli import main

    code = main(["report", "--model", "icf37", *argv, "--output", str(tmp_path / "r")])
    err = capsys.readouterr().err
    said = [line for line in err.splitlines() if not line.startswith("railsym: cannot compile")]
    assert code == 2 and message in err and len(said) == 1, err
    assert not (tmp_path / "r").exists()
