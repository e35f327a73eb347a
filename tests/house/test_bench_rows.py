"""benchmarks/run.py states each row's result as its method's answer: every ramp it runs
starts where its kick hunts (a ramp started on no cycle stops where the kick dies out,
which says nothing: the icf37 ramp row once timed a 3 mm kick at 450 km/h, "hunting stops
at 449.0 km/h"), and the restrained wheelset's ramp row says the method's documented
158.1 km/h (README; test_critical_speed)."""

import importlib.util
import os
from pathlib import Path

import pytest
from conftest import needs_compiler

from railsym.hunting import start_point
from railsym.hunting.excitation import excitation
from railsym.units import KMH

#: Ramps, folds, branches, excitations and two small studies on profiles: about a minute
#: of CPU on the 2-core machine.
pytestmark = [needs_compiler, pytest.mark.slow]
BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "run.py"


@pytest.fixture(scope="module")
def bench():
    """benchmarks/run.py as a module (its single-threaded BLAS setting left out of this
    process's environment)."""
    saved = dict(os.environ)
    spec = importlib.util.spec_from_file_location("bench", BENCH)
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    finally:
        os.environ.clear()
        os.environ.update(saved)
    return module


def test_the_wheelset_ramp_row_says_the_documented_answer(bench):
    wheelset = bench.wheelset_on_profiles()
    start = start_point(wheelset, (5 * KMH, 700 * KMH), without_jacobian=True)
    answer = bench.ramp_answer(wheelset, start, **bench.RAMPS["restrained wheelset"])
    assert round(answer.speed / KMH, 1) == 158.1


def test_the_fold_rows_say_the_documented_folds_and_the_baseline_their_accuracy(bench):
    """The fold row's answers are the folds docs/nonlinear.md states (the restrained
    wheelset's the branch's own, tests/hunting/test_bifurcation.py), and the restrained
    wheelset's slow ramp, its baseline, stops within the 0.5 km/h the row claims of it
    (icf37's baseline, 30 s of CPU, is measured in the docstring of benchmarks/run.py)."""
    wheelset, coach = bench.wheelset_on_profiles(), bench.icf37_on_profiles()
    first, second = bench.FOLDS["restrained wheelset"], bench.FOLDS["icf37"]
    fold = bench.fold_answer(wheelset, ramp_from=first["ramp_from"], kick=first["kick"])
    assert round(fold / KMH, 1) == 159.5
    slow = bench.slow_ramp_answer(wheelset, slow=first["slow"], kick=first["kick"])
    assert abs(slow.speed - fold) < 0.5 * KMH
    icf37 = bench.fold_answer(coach, ramp_from=second["ramp_from"], kick=second["kick"])
    assert round(icf37 / KMH, 1) == 245.9


def test_every_ramp_of_the_icf37_rows_starts_where_its_kick_hunts(bench):
    """The ramp row's and the fold row's START (and the fold row's slow baseline ramp's):
    a 10 s run of the kick there is sustained hunting; the kick the ramp row once used
    dies out at its START."""
    coach = bench.icf37_on_profiles()
    ramp, fold = bench.RAMPS["icf37"], bench.FOLDS["icf37"]
    starts = {(ramp["ramp_from"], ramp["kick"]), (fold["ramp_from"], fold["kick"])}
    starts.add((fold["slow"][0], fold["kick"]))
    for speed, kick in sorted(starts):
        run = excitation(coach, [speed * KMH], kick=kick, duration=10.0).runs[0]
        assert run.verdict == "sustained", (speed, kick, run.verdict)
    old = excitation(coach, [450 * KMH], kick=3e-3, duration=10.0).runs[0]
    assert old.verdict != "sustained"


def test_the_branch_ramp_and_excitation_rows_say_the_documented_answers(bench):
    """docs/nonlinear.md's table: the restrained wheelset's 110 orbits from its
    subcritical Hopf point at 490.3 km/h reach the fold at 159.5 km/h, and a 1 mm kick
    hunts from 160.0 km/h; on icf37 a 5 mm kick at 1 km/h per s from 450 km/h stops hunting
    at 241.0 km/h and hunts from 340.0 km/h on the 10 km/h grid; its 40 orbits from the
    Hopf point at 553.4 km/h, whose kind they leave undetermined, end before the fold
    (about 41 orbits on), so they state no nonlinear critical speed."""
    wheelset, coach = bench.wheelset_on_profiles(), bench.icf37_on_profiles()
    settings = bench.BRANCHES["restrained wheelset"]
    _, hopf, branch = bench.branch_answer(
        wheelset, points=settings["points"], amplitude=settings["amplitude"]
    )
    assert round(hopf.speed / KMH, 1) == 490.3 and branch.kind == "subcritical"
    assert round(branch.nonlinear_critical_speed() / KMH, 1) == 159.5
    _, found = bench.excitation_answer(wheelset, settings["excite"])
    assert round(found.speed / KMH, 1) == 160.0
    start = start_point(coach, (5 * KMH, 700 * KMH), without_jacobian=True)
    answer = bench.ramp_answer(coach, start, **bench.RAMPS["icf37"])
    assert round(answer.speed / KMH, 1) == 241.0
    _, found = bench.excitation_answer(coach, bench.BRANCHES["icf37"]["excite"])
    assert round(found.speed / KMH, 1) == 340.0
    settings = bench.BRANCHES["icf37"]
    _, hopf, branch = bench.branch_answer(
        coach, points=settings["points"], amplitude=settings["amplitude"]
    )
    assert round(hopf.speed / KMH, 1) == 553.4 and branch.kind == "undetermined"
    assert branch.nonlinear_critical_speed() is None and not branch.doubts


def test_the_linear_rows_say_the_default_sets_verdicts(bench):
    """The critical speed row's 'stable over the whole range' (5-400 km/h) and the
    sensitivity row's 439.5 km/h over SENSITIVITY_RANGE_KMH: the default set's critical
    speed the README's critical-speed example states."""
    from railsym import critical_speed, load

    coach = load("icf37")
    assert critical_speed(coach, kinds=False).critical_speed is None
    speeds = tuple(v * KMH for v in bench.SENSITIVITY_RANGE_KMH)
    found = critical_speed(coach, kinds=False, speed_range=speeds)
    assert round(found.critical_speed / KMH, 1) == 439.5


def test_the_nonlinear_study_rows_state_their_folds(bench, tmp_path):
    """The study rows' 'folds stated': all five of the restrained wheelset's yaw
    stiffnesses (docs/nonlinear.md), and both of two icf37 sets drawn as the row draws
    its eight (8 of 8 stated there; two keep this test at about 10 s)."""
    from railsym.studies import study

    for vehicle, plan, evaluate in (bench.wheelset_study(), bench.icf37_study(2)):
        path, _ = study.run(vehicle, plan, tmp_path / vehicle.name, evaluate=evaluate)
        said = study.lowest(path, evaluate)
        assert said["rows_stating_it"] == said["rows"] == len(plan.rows)
