"""The command line of what hunting/test_bifurcation.py checks through the library: its
options, exit codes, messages and the files it writes."""

import numpy as np
import pytest
from conftest import (
    PAPER_FIT,
    linear_critical_speed,
    needs_compiler,
    run,
    smoothed_branch,
    vehicle,
    wheelset,
)

from railsym.contact import contact_table, track_setup
from railsym.nonlinear.system import NonlinearVehicle
from railsym.units import KMH

pytestmark = needs_compiler


def test_the_bifurcation_command_writes_the_diagram_csv_and_json(tmp_path, capsys):
    import json

    out = tmp_path / "out"
    code, text, _ = run(
        capsys,
        "bifurcation",
        "--model", "wheelset_restrained",
        "--creep-law", "linear",
        "--points", "5",
        "--start-amplitude", "1mm",
        "--output", str(out),
        "--json",
    )  # fmt: skip
    assert code == 0
    summary = json.loads(text)
    linear = linear_critical_speed(wheelset(False)) / KMH
    assert summary["linear_critical_speed_zero_amplitude_km_h"] == pytest.approx(linear, abs=0.01)
    assert summary["hopf"] == "supercritical" and not summary["partial"]
    assert summary["contact_smoothing_mm"] is None  # a cone: no table to smooth, none said
    assert sorted(p.name for p in out.iterdir()) == [
        "bifurcation.json",
        "bifurcation.png",
        "branch.csv",
    ]
    rows = (out / "branch.csv").read_text().splitlines()
    assert rows[0].startswith("speed_km_h,amplitude_mm") and len(rows) == 6


def test_critical_speed_nonlinear_gives_the_three_verdicts(capsys):
    import json

    code, text, _ = run(
        capsys,
        "critical-speed",
        "--model", "wheelset_restrained",
        "--nonlinear",
        "--creep-law", "linear",
        "--points", "4",
        "--start-amplitude", "1mm",
        "--speed-range", "5", "600",
        "--json",
    )  # fmt: skip
    assert code == 0
    verdict = json.loads(text)
    assert verdict["hopf"] == "supercritical"
    assert verdict["nonlinear_critical_speed_km_h"] == pytest.approx(
        verdict["linear_critical_speed_zero_amplitude_km_h"], abs=0.05
    )
    linear = verdict["linear_zero_amplitude"]  # the whole linear verdict, under its name
    assert (
        linear["linear_critical_speed_km_h"] == verdict["linear_critical_speed_zero_amplitude_km_h"]
        and "linear_critical_speed_km_h" not in verdict
    )


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--speed-range", "5", "300"], "no Hopf point"),
        (["--points", "2"], "--points"),
        (["--start-amplitude", "-1mm"], "start-amplitude"),
        (["--creep-law", "polach"], "no wheel load"),
        (["--contact-smoothing", "-0.1"], "contact smoothing"),
        (["--contact-smoothing", "6"], "contact smoothing"),
    ],
)
def test_bad_input_is_one_line_exit_2_nothing_written(tmp_path, capsys, argv, words):
    out = tmp_path / "out"
    base = ["bifurcation", "--model", "wheelset_restrained", "--output", str(out)]
    if "--creep-law" not in argv:
        base += ["--creep-law", "linear"]
    code, _, err = run(capsys, *base, *argv)
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_critical_speed_refuses_branch_options_without_nonlinear(capsys):
    code, _, err = run(capsys, "critical-speed", "--model", "icf37", "--points", "5")
    assert code == 2 and "--nonlinear" in err


_METHOD = [
    "critical-speed", "--model", "wheelset_restrained", "--nonlinear", "--creep-law", "linear",
    "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard", "--speed-range", "5", "600",
]  # fmt: skip


def test_critical_speed_nonlinear_names_the_method_and_its_setting(capsys):
    import json

    code, text, _ = run(capsys, *_METHOD, "--method", "excitation", "--speeds", "150", "175",
                         "--step", "5", "--kick", "1mm", "--json")  # fmt: skip
    verdict = json.loads(text)
    found = verdict["excitation"]
    assert code == 0 and verdict["method"] == "excitation" and verdict["hopf"] is None
    assert verdict["kick_mm"] == 1.0 and verdict["duration_s"] == 10.0
    assert verdict["nonlinear_critical_speed_km_h"] == found["speed_km_h"]
    assert found["died_out_below_km_h"] < found["speed_km_h"] < verdict["hopf_speed_km_h"]
    code, text, _ = run(capsys, *_METHOD, "--method", "ramp", "--speeds", "250", "100",
                         "--ramp-rate", "5", "--json")  # fmt: skip
    verdict = json.loads(text)
    assert code == 0 and verdict["method"] == "ramp" and verdict["ramp_rate_km_h_per_s"] == 5
    assert verdict["start"]["verdict"] == "sustained"
    assert 100 < verdict["nonlinear_critical_speed_km_h"] == verdict["ramp"]["speed_km_h"] < 250


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--method", "excitation", "--ramp-rate", "2"], "--ramp-rate has no effect"),
        (["--method", "ramp", "--points", "5", "--speeds", "250", "100"], "--points"),
        (["--method", "excitation", "--speeds", "150", "160", "170", "--step", "5"], "--step"),
        (["--method", "ramp"], "needs --speeds"),
        (["--method", "ramp", "--speeds", "100", "250"], "START above END"),
        (["--method", "ramp", "--speeds", "250", "100", "--ramp-rate", "0"], "ramp rate"),
        (["--method", "ramp", "--speeds", "250", "100", "--kick", "0.1mm"], "no cycle"),
        (["--kick", "1mm", "--speeds", "250"], "--kick has no effect"),
    ],
)
def test_critical_speed_method_options_refused_in_one_line(capsys, argv, words):
    code, _, err = run(capsys, *_METHOD, *argv)
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1


def test_critical_speed_refuses_method_options_without_nonlinear(capsys):
    code, _, err = run(capsys, "critical-speed", "--model", "icf37", "--method", "ramp")
    assert code == 2 and "--method has no effect without --nonlinear" in err


def test_a_branch_in_doubt_exits_2_naming_why_with_its_partial_diagram(
    tmp_path, capsys, monkeypatch
):
    """The branch entering S1002's contact jump with collapsing steps (COLLAPSE raised so
    that 8 orbits show it): no verdict, one line saying why and what to try."""
    import json

    from railsym.hunting import trust

    monkeypatch.setattr(trust, "COLLAPSE", 1 / 64)
    out = tmp_path / "out"
    code, text, err = run(
        capsys,
        "bifurcation",
        "--model", "wheelset_restrained",
        "--creep-law", "linear",
        "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard",
        "--contact-smoothing", "0",
        "--points", "8",
        "--start-amplitude", "0.1mm",
        "--output", str(out),
        "--json",
    )  # fmt: skip
    summary = json.loads(text)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "partial" in err and "collapsed" in err and "try" in err
    assert summary["partial"] and summary["nonlinear_critical_speed_km_h"] is None
    assert (out / "bifurcation.png").exists()


def test_a_branch_with_polachs_law_is_refused_saying_why(tmp_path, capsys):
    """No Hopf point to start from: one line, exit 2, nothing written (it used to start
    from the crossing of the slopes along the axes, 280.2 km/h on manchester1, where no
    small cycle is: they stand at 293.5 km/h). The methods that only simulate run it:
    icf37 on S1002/60E1 with a 5 mm kick hunts at 500 km/h and not at 450, and states
    no Hopf point or Lyapunov coefficient."""
    import json

    out = tmp_path / "bif"
    polach = ["--model", "manchester1", "--creep-law", "polach", "--speed-range", "5", "700"]
    for argv in (["bifurcation", *polach, "--output", str(out)],
                 ["critical-speed", "--nonlinear", *polach]):  # fmt: skip
        code, _, err = run(capsys, *argv)
        assert code == 2 and "not differentiable at zero creepage" in err, err
        assert len(err.strip().splitlines()) == 1
    assert not out.exists()
    code, text, _ = run(capsys, "critical-speed", "--nonlinear", "--model", "icf37",
                        "--params", PAPER_FIT, "--creep-law", "polach", "--wheel", "S1002",
                        "--rail", "60E1",
                        "--gauge", "indian-broad", "--flange-back", "1600", "--speed-range",
                        "5", "700", "--method", "excitation", "--speeds", "450", "500",
                        "--kick", "5mm", "--json")  # fmt: skip
    found = json.loads(text)
    assert code == 0 and found["hopf_speed_km_h"] is None and found["lyapunov"] is None
    assert "not differentiable" in found["hopf_evidence"]
    assert found["nonlinear_critical_speed_km_h"] == 500
    assert found["excitation"]["died_out_below_km_h"] == 450


_SWEEP = [
    "sweep", "--nonlinear", "--model", "wheelset_restrained", "--creep-law", "linear",
    "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard", "--speed-range", "5", "700",
]  # fmt: skip


def test_the_nonlinear_sweep_gives_a_row_per_value_and_no_value_for_a_partial_branch(
    tmp_path, capsys
):
    """Two yaw stiffnesses of the restrained wheelset, the table as computed:
    at 8 MN m/rad the branch reaches its fold; at 6 MN m/rad its steps collapse in the
    contact jump, and the fold the continuation did pass later is no verdict: the row
    states none. Each row's linear critical speed is the linear model's at its value."""
    import json

    from railsym.nonlinear.system import RAIL, WHEEL

    out = tmp_path / "out"
    code, text, _ = run(capsys, *_SWEEP, "--parameter", "restraint_yaw_stiffness", "--values",
                         "6e6", "8e6", "--points", "95", "--start-amplitude", "0.02mm",
                         "--contact-smoothing", "0", "--output", str(out), "--json")  # fmt: skip
    assert code == 0
    rows = json.loads(text)["rows"]
    setup = track_setup("standard", inclination="1:40", rolling_radius_mm=460.0)
    table = contact_table(WHEEL, RAIL, setup)
    for r in rows:
        v = vehicle("wheelset_restrained", restraint_yaw_stiffness=r["value"])
        linear = linear_critical_speed(NonlinearVehicle(v, table=table))
        assert r["linear_critical_speed_zero_amplitude_km_h"] == pytest.approx(
            linear / KMH, abs=0.01
        )
    partial, whole = rows
    assert partial["partial"] and partial["nonlinear_critical_speed_km_h"] is None
    assert any(e["kind"] == "fold" for e in partial["events"])  # passed, not believed
    assert not whole["partial"] and whole["hopf"] == "subcritical"
    fold = [e["speed_km_h"] for e in whole["events"] if e["kind"] == "fold"]
    assert whole["nonlinear_critical_speed_km_h"] == min(fold) < whole["hopf_speed_km_h"]
    lines = (out / "nonlinear_sweep.csv").read_text().splitlines()
    assert (
        lines[0].startswith("value,linear_critical_speed_zero_amplitude_km_h") and len(lines) == 3
    )
    assert lines[1].split(",")[4] == ""  # the partial row: no nonlinear critical speed
    assert (out / "nonlinear_sweep.png").stat().st_size > 0


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--parameter", "friction", "--values", "0.2", "0.4"], "no wheel load"),
        (["--parameter", "friction", "--values", "0.2", "--creep-law", "linear"], "saturating"),
        (["--parameter", "friction", "--values", "2"], "friction coefficient"),
        (["--parameter", "conicity", "--values", "0.1", "--creep-law", "linear"], "profiles"),
        (["--parameter", "restraint_yaw_stiffness", "--values", "-1", "--creep-law", "linear"],
         "restraint_yaw_stiffness"),
        (["--parameter", "inclination", "--values", "1:20", "--inclination", "1:40",
          "--creep-law", "linear"], "--inclination has no effect"),
        (["--parameter", "friction", "--percent", "10"], "--percent"),
        (["--parameter", "friction", "--values", "0.3", "--map"], "--map"),
    ],
)  # fmt: skip
def test_the_nonlinear_sweep_refuses_bad_input_in_one_line(tmp_path, capsys, argv, words):
    out = tmp_path / "out"
    base = [w for w in _SWEEP if w not in ("--creep-law", "linear")]
    code, _, err = run(capsys, *base, *argv, "--output", str(out))
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1
    assert not out.exists()


def test_sweep_refuses_branch_options_without_nonlinear(capsys):
    code, _, err = run(capsys, "sweep", "--model", "icf37", "--parameter", "conicity",
                        "--values", "0.1", "--workers", "2")  # fmt: skip
    assert code == 2 and "--workers has no effect without --nonlinear" in err


def test_critical_speed_method_fold_gives_the_branchs_fold(capsys):
    """`critical-speed --nonlinear --method fold`: a ramp, then the stretch from its cycle
    to the fold, on the command's default smoothing (0.1 mm): the fold of the whole
    branch from the Hopf point on the same table, to 0.1 % (163.57 against 163.48 km/h:
    the two interpolate the fold between differently spaced orbits; the issue asks for
    1 km/h), with the Lyapunov kind."""
    import json

    full = smoothed_branch()
    code, out, _ = run(
        capsys,
        "critical-speed", "--model", "wheelset_restrained", "--nonlinear",
        "--creep-law", "linear", "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard",
        "--speed-range", "5", "600", "--method", "fold", "--speeds", "250", "100",
        "--kick", "3mm", "--ramp-rate", "5", "--json",
    )  # fmt: skip
    found = json.loads(out)
    assert code == 0 and found["method"] == "fold" and found["fold"]["orbits"] < 20
    assert found["nonlinear_critical_speed_km_h"] == pytest.approx(
        full.nonlinear_critical_speed() / KMH, rel=1e-3
    )
    assert found["lyapunov"]["kind"] == "subcritical"


def test_a_doubt_at_the_branchs_start_counts_no_orbit_and_a_cone_has_no_smoothing(tmp_path, capsys):
    """A branch whose stability flickers in its first orbits is in doubt from orbit 0 (it
    said '-1 orbits before the first doubt' and bounded the speed with the orbits after
    it); and a cone has no contact table, so no smoothing is said."""
    import json
    from types import SimpleNamespace

    from railsym.hunting.trust import doubts

    orbits = [SimpleNamespace(speed=100.0 - k, amplitude=1e-4 * (k + 1), stable=s,
                              multipliers=[1.0], multiplier_error=0.0)
              for k, s in enumerate([True, False, True, True, True, True])]  # fmt: skip
    branch = SimpleNamespace(
        orbits=orbits, stable=np.array([o.stable for o in orbits]), events=[],
        steps=[None] * len(orbits), speeds=np.array([o.speed for o in orbits]),
        amplitudes=np.array([o.amplitude for o in orbits]), hopf=SimpleNamespace(speed=100.0),
        vehicle=None,
    )  # fmt: skip
    (first, why), *_ = doubts(branch, first_step=1.0)
    assert first == 0 and "flickers" in why
    argv = ["bifurcation", "--model", "wheelset_restrained", "--creep-law", "linear",
            "--points", "6", "--speed-range", "5", "600", "--quiet",
            "--output", str(tmp_path)]  # fmt: skip
    code, text, _ = run(capsys, *argv, "--json")
    assert json.loads(text)["contact_smoothing_mm"] is None
    code, text, _ = run(capsys, *argv)
    assert "smoothed" not in text
