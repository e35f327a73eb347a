"""One question, one answer (railsym.nonlinear_critical_speed, railsym.hunting.critical):
each method on the restrained wheelset on S1002/60E1 gives the speed of the route it
wraps (the branch, the fold from a ramp's cycle, the ramp, the excitation method) in one
result type, whose as_dict has the same keys for every method and is where its speeds
become km/h; the start point takes the caller's speed range; the command line's
`--method fold` without `--speeds` chooses its ramp as a study row does and says which."""

import json

import pytest
from conftest import branch, linear_critical_speed, needs_compiler, wheelset

import railsym
from railsym.errors import InputError
from railsym.hunting import ContinuationError, NonlinearCriticalSpeed, start_point
from railsym.hunting.fold import Search, fold_from_ramp
from railsym.hunting.hopf import hopf_point
from railsym.hunting.ramp import ramp
from railsym.units import KMH

pytestmark = needs_compiler

RANGE = (5 * KMH, 600 * KMH)
#: The keys every method's as_dict has (the documented ones among them).
COMMON = {
    "method",
    "linear_critical_speed_zero_amplitude_km_h",
    "hopf_speed_km_h",
    "hopf",
    "hopf_evidence",
    "lyapunov",
    "contact_smoothing_mm",
    "nonlinear_critical_speed_km_h",
    "nonlinear_critical_speed_bound_km_h",
    "partial",
    "stopped",
    "linear_zero_amplitude",
}
_ANSWERS = {}


def answer(method, **settings):
    """The restrained wheelset's answer by `method`, once per settings."""
    key = (method, repr(sorted(settings.items())))
    if key not in _ANSWERS:
        _ANSWERS[key] = railsym.nonlinear_critical_speed(
            wheelset(True), method=method, speed_range=RANGE, **settings
        )
    return _ANSWERS[key]


BY_METHOD = {
    "branch": dict(points=110, start_amplitude=2e-5),
    "fold": dict(speeds=(250 * KMH, 100 * KMH), kick=3e-3, rate=5 * KMH),
    "ramp": dict(speeds=(250 * KMH, 100 * KMH), kick=3e-3),
    "excitation": dict(speeds=tuple(v * KMH for v in range(155, 166)), kick=1e-3),
}


def test_each_method_gives_the_speed_of_the_route_it_wraps():
    """The same numbers as the routes the commands took before (README: the branch's
    fold 159.5 km/h, the ramp at 1 km/h per s stops at 158.1, a 1 mm kick hunts from 160
    and died out at 159 km/h), the fold from a ramp's cycle on the branch's to 0.05 %."""
    nonlinear = wheelset(True)
    whole = branch(True, amplitude=2e-5, points=110)
    assert answer("branch", **BY_METHOD["branch"]).speed == whole.nonlinear_critical_speed()
    assert round(whole.nonlinear_critical_speed() / KMH, 1) == 159.5
    caught = ramp(nonlinear, start_speed=250 * KMH, end_speed=100 * KMH, rate=5 * KMH, kick=3e-3)
    fold = answer("fold", **BY_METHOD["fold"])
    assert fold.speed == fold_from_ramp(nonlinear, whole.hopf, caught).nonlinear_critical_speed()
    assert fold.speed == pytest.approx(whole.nonlinear_critical_speed(), rel=5e-4)
    slow = ramp(nonlinear, start_speed=250 * KMH, end_speed=100 * KMH, rate=1 * KMH, kick=3e-3)
    assert answer("ramp", **BY_METHOD["ramp"]).speed == slow.speed
    assert round(slow.speed / KMH, 1) == 158.1
    kicked = answer("excitation", **BY_METHOD["excitation"])
    assert (kicked.speed / KMH, kicked.evidence.below / KMH) == pytest.approx((160, 159))


@pytest.mark.parametrize("method", list(BY_METHOD))
def test_one_result_type_whose_as_dict_has_the_same_keys_for_every_method(method):
    """Speeds in km/h to 0.01 from the result's own m/s, the linear critical speed with
    the range it was computed over, the Hopf point (and its kind only where a branch was
    followed), the field's kind, and the method's evidence."""
    found = answer(method, **BY_METHOD[method])
    said = found.as_dict()
    assert isinstance(found, NonlinearCriticalSpeed) and COMMON <= set(said)
    assert said["method"] == method and found.stated and not found.partial
    assert said["nonlinear_critical_speed_km_h"] == round(found.speed / KMH, 2)
    assert said["hopf_speed_km_h"] == round(found.hopf.speed / KMH, 2)
    assert said["linear_zero_amplitude"]["speed_range_km_h"] == [5, 600]
    assert said["linear_critical_speed_zero_amplitude_km_h"] == pytest.approx(
        linear_critical_speed(wheelset(True)) / KMH, abs=0.01
    )
    assert said["lyapunov"]["kind"] == "subcritical"
    assert (said["hopf"] == "subcritical") == (method == "branch")
    assert json.loads(json.dumps(said)) == said  # what --json prints
    evidence = {"branch": "events", "fold": "fold", "ramp": "ramp", "excitation": "excitation"}
    assert evidence[method] in said


@pytest.mark.parametrize(
    "method, words",
    [
        ("branch", "nonlinear critical speed: 159.5 km/h"),
        ("fold", "the fold after"),
        ("ramp", "hunting stops at 158.1 km/h"),
        ("excitation", "160.0 km/h (died out at 159 km/h)"),
    ],
)
def test_the_text_says_the_answer_after_the_linear_critical_speed_and_the_hopf_point(method, words):
    lines = answer(method, **BY_METHOD[method]).text().splitlines()
    assert lines[0].startswith("wheelset_restrained: linear critical speed at zero amplitude")
    assert "Hopf point of the nonlinear vehicle 490.3 km/h" in lines[0]
    assert lines[1].startswith("nonlinear critical speed") and words in lines[1]
    assert lines[2].startswith("first Lyapunov coefficient")


def test_the_fold_without_a_start_chooses_its_ramp_as_a_study_row_and_says_which():
    """From the first of the Search's fractions of the Hopf speed where the kick hunts;
    the answer names the fraction."""
    found = answer("fold", search=Search(start_fractions=(0.5,), kick=3e-3))
    said = found.as_dict()
    assert said["ramp_start_fraction_of_hopf"] == 0.5
    assert said["ramp"]["from_km_h"] == pytest.approx(0.5 * found.hopf.speed / KMH)
    assert found.speed == pytest.approx(answer("fold", **BY_METHOD["fold"]).speed, rel=1e-3)
    assert "(0.5 of the Hopf speed, chosen as study --nonlinear chooses it)" in found.text()


def test_a_kick_that_dies_out_above_the_fold_leaves_the_wheelset_bistable(
    restrained_bistable,
):
    """The restrained wheelset on S1002/60E1 (the model's 460 mm rolling radius): its fold
    (about 160 km/h) lies below 165 km/h, where a 0.1 mm kick dies out: bistable, said so."""
    from railsym.nonlinear.envelope import kick_outcome

    fold, run = restrained_bistable
    assert 155 < fold / KMH < 165
    kick = kick_outcome(run, nonlinear_critical_speed=fold)
    assert kick["outcome"] == "died out" and kick["stable_cycle_at_this_speed"]
    assert "bistable" in kick["meaning"]


def test_the_start_point_takes_the_callers_speed_range():
    """One routine for every method, command, row and report section: the linear critical
    speed over the range given, and the Hopf point beside it; below the Hopf point the
    range given is named in the error."""
    nonlinear = wheelset(True)
    hopf, linear = start_point(nonlinear, RANGE)
    assert linear.speed_range == RANGE
    assert hopf.speed == hopf_point(nonlinear, linear_critical_speed(nonlinear)).speed
    with pytest.raises(ContinuationError, match="in 5-400 km/h"):
        start_point(nonlinear, (5 * KMH, 400 * KMH))
    with pytest.raises(ContinuationError, match="in 5-400 km/h"):
        railsym.nonlinear_critical_speed(nonlinear, speed_range=(5 * KMH, 400 * KMH))


@pytest.mark.parametrize(
    "method, settings, words",
    [
        ("continuation", {}, "method must be one of"),
        ("branch", {"kick": 1e-3}, "the branch method takes no kick"),
        ("excitation", {"rate": 1.0}, "the excitation method takes no rate"),
        ("ramp", {"speeds": (250 * KMH, 100 * KMH)}, "the ramp method needs kick"),
        ("ramp", {"speeds": (100 * KMH, 250 * KMH), "kick": 1e-3}, "START above END"),
        ("ramp", {"speeds": (250 * KMH, 100 * KMH), "kick": 1e-4}, "no cycle to start on"),
        ("fold", {"speeds": (250 * KMH, 100 * KMH)}, "the fold method needs kick"),
        ("fold", {"speeds": (250 * KMH, 100 * KMH), "kick": 1e-3, "search": Search()}, "not both"),
    ],
)
def test_a_setting_the_method_cannot_use_is_refused(method, settings, words):
    with pytest.raises(InputError, match=words):
        railsym.nonlinear_critical_speed(
            wheelset(True), method=method, speed_range=RANGE, **settings
        )


def test_the_figure_draws_each_methods_evidence(tmp_path):
    """One drawing function for every method (railsym.present.bifurcation.figure): the
    branch's cycles, the fold's stretch beside the ramp's half-cycle peaks, the ramp's
    peaks, the excitation's runs by verdict; the nonlinear critical speed in the title."""
    from railsym.present.bifurcation import figure

    drawn = {}
    for method, settings in BY_METHOD.items():
        fig = figure(answer(method, **settings))
        fig.savefig(tmp_path / f"{method}.png", dpi=80)
        ax = fig.axes[0]
        drawn[method] = {line.get_label() for line in ax.lines}
        assert "nonlinear critical speed" in ax.get_title(), method
    assert {"stable cycles", "unstable cycles"} <= drawn["branch"]
    assert any(label.startswith("the ramp's half-cycle peaks") for label in drawn["fold"])
    assert "stable cycles" in drawn["fold"]
    assert any(label.startswith("hunting stops") for label in drawn["ramp"])
    assert {"hunting sustained", "died out"} <= drawn["excitation"]
