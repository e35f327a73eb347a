"""railsym simulate: what it writes and prints, its refusals (one line, exit 2, nothing
written), a diverging run reported as such, and an interrupted run that leaves nothing."""

import json
import os

import conftest
import pytest
from conftest import (
    BISTABLE_DURATION_S,
    BISTABLE_KICK_M,
    BISTABLE_KMH,
    interrupt_after,
    interruptible,
    needs_compiler,
    run,
)

from railsym.cli.options import MAX_RUNS as MAX_KICK_RUNS


@needs_compiler
def test_a_run_writes_histories_figures_and_a_summary(tmp_path, capsys):
    out = tmp_path / "out"
    code, text, err = run(
        capsys,
        "simulate",
        "--model",
        "icf37",
        "--speed",
        "200",
        "--duration",
        "3",
        "--kick",
        "1mm",
        "--json",
        "--quiet",
        "--output",
        str(out),
    )
    assert code == 0, err
    summary = json.loads(text)
    assert summary["diverged"] is False and summary["event"] is None
    axles = [w["axle"] for w in summary["wheelsets"]]
    assert axles == [
        "front_leading_wheelset",
        "front_trailing_wheelset",
        "rear_leading_wheelset",
        "rear_trailing_wheelset",
    ]
    assert all(w["lateral_amplitude_mm"] >= 0 for w in summary["wheelsets"])
    written = sorted(p.name for p in out.iterdir())
    assert written == [
        "displacements.png",
        "forces.png",
        "histories.csv",
        "phase_plane.png",
        "summary.json",
    ]
    assert sorted(os.path.basename(f) for f in summary["files"]) == written
    assert json.loads((out / "summary.json").read_text()) == summary
    header = (out / "histories.csv").read_text().splitlines()[0].split(",")
    for column in (
        "time_s",
        "front_leading_wheelset.lateral_mm",
        "front_leading_wheelset.left_contact.Y_kN",
        "front_leading_wheelset.left_contact.Q_kN",
        "front_leading_wheelset.left_contact.Y_over_Q",
        "front_leading_wheelset.sum_Y_kN",
        "car_body.lateral_acceleration_m_s2",
        "front_bogie_frame.lateral_acceleration_m_s2",
        "front_leading_wheelset.left_contact.creepage_lateral",
    ):
        assert column in header


def test_a_dry_run_checks_everything_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    code, text, _ = run(
        capsys,
        "--dry-run",
        "simulate",
        "--wheel",
        "S1002",
        "--rail",
        "60E1",
        "--gauge",
        "indian-broad",
        "--creep-law",
        "polach",
        "--output",
        str(out),
    )
    assert code == 0 and "dry run" in text
    assert not out.exists()


def record(tmp_path, header, rows=6):
    path = tmp_path / "record.csv"
    lines = [header] + [
        ",".join([f"{0.5 * k}"] + ["0.1"] * (header.count(","))) for k in range(rows)
    ]
    path.write_text("\n".join(lines) + "\n")
    return str(path)


@pytest.mark.parametrize(
    "options, says",
    [
        (["--creep-law", "fastsim"], "--creep-law"),
        (["--friction", "0"], "friction"),
        (["--friction", "1.5"], "friction"),
        (["--duration", "-1"], "duration"),
        (["--ramp", "10", "700"], "700 km/h"),
        (["--kick", "1 km"], "kick"),
        (["--kick", "25mm"], "past the cone's extent (a lateral shift from -20 to 20 mm)"),
        (["--wheel", "S1002", "--kick", "-9mm"], "past its flange-climb point"),
        (["--surface", "wet"], "--surface"),
        (["--creep-law", "linear", "--friction", "0.3"], "--friction"),
        (["--seed", "3"], "--seed"),
        (["--track-record", "RECORD:distance_m,alignment"], "alignment"),
        (["--track-record", "RECORD:distance_m,speed_mm"], "speed_mm"),
        (["--track-record", "RECORD:time_s,alignment_mm"], "time_s"),
        (["--track-record", "RECORD:distance_m,alignment_mm"], "covers"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, capsys, options, says):
    options = [
        record(tmp_path, o.split(":", 1)[1]) if o.startswith("RECORD:") else o for o in options
    ]
    out = tmp_path / "out"
    code, _, err = run(
        capsys, "simulate", "--model", "wheelset_free", *options, "--output", str(out)
    )
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2 and len(lines) == 1 and lines[0].startswith("railsym"), err
    assert says in lines[0]
    assert not out.exists()


@needs_compiler
@pytest.mark.parametrize(
    "options, what",
    [
        ([], "left the contact geometry"),
        (["--wheel", "S1002", "--rail", "60E1"], "flange climb"),
    ],
)
def test_a_diverging_run_says_when_which_wheel_and_what(tmp_path, capsys, options, what):
    """The free wheelset is unstable at every speed (closed_forms.md, case 1): with linear
    creep its oscillation grows until it leaves the cone, or with profiles until a wheel
    passes the steepest point of its flange (its model has no flange force: no
    gravitational stiffness). Exit 2, one line on stderr, the run's files complete."""
    out = tmp_path / "out"
    code, text, err = run(
        capsys,
        "simulate",
        "--model",
        "wheelset_free",
        "--speed",
        "100",
        "--duration",
        "20",
        "--kick",
        "2mm",
        "--creep-law",
        "linear",
        "--json",
        "--quiet",
        *options,
        "--output",
        str(out),
    )
    assert code == 2
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("railsym: diverged at t = "), err
    assert what in lines[0] and "wheelset." in lines[0]
    summary = json.loads(text)
    assert summary["diverged"] is True and summary["event"]["what"] == what
    assert 0 < summary["event"]["time_s"] < 20
    assert (out / "histories.csv").exists() and (out / "summary.json").exists()


@needs_compiler
@pytest.mark.slow
def test_an_interrupted_run_leaves_nothing(tmp_path):
    out = tmp_path / "out"
    proc = interruptible(
        [
            "simulate",
            "--model",
            "icf37",
            "--speed",
            "300",
            "--duration",
            "3600",
            "--wheel",
            "S1002",
            "--kick",
            "5mm",
            "--output",
            str(out),
        ]
    )
    err = interrupt_after(proc, 4.0, timeout=120)
    assert proc.returncode == 130 and "interrupted" in err and "Traceback" not in err
    assert not out.exists()


def _report(capsys, out, *speeds):
    return run(capsys, "report", "--model", "wheelset_free", "--points", "10",
               "--no-sensitivity", "--track", "none", "--simulate", *speeds, "--quiet",
               "--output", str(out))  # fmt: skip


def test_a_report_simulates_what_its_section_says(tmp_path, capsys):
    """Each row is railsym simulate's default run at that speed (its amplitudes equal a
    direct run's), beside the linear model's verdict there, with one figure per speed;
    the section names the kick, duration, contact and creep law it ran, and each row
    gives the EN 14363 verdict of that run (railsym.nonlinear.assessment.assess)."""
    import railsym
    from railsym.errors import InputError
    from railsym.nonlinear import NonlinearVehicle, inputs, lateral_amplitudes, simulate, system
    from railsym.nonlinear.assessment import assess
    from railsym.nonlinear.envelope import kick_outcome
    from railsym.units import KMH

    out = tmp_path / "report"
    code, _, err = _report(capsys, out, "20", "60")
    assert code == 0, err
    section = (out / "report.md").read_text().split("## Nonlinear simulation")[1]
    section = section.split("\n## ")[0]
    for said in (f"displaced {inputs.KICK_M * 1e3:g} mm", f"{inputs.DURATION_S:g} s at",
                 "cone (conicity", "knife-edge rail", f"μ = {system.FRICTION:g}",
                 "Shen–Hedrick–Elkins", "EN 14363 stability"):  # fmt: skip
        assert said in section, said
    vehicle = railsym.load("wheelset_free")
    nonlinear = NonlinearVehicle(vehicle, creep=system.CREEP_LAW, friction=system.FRICTION)
    for kmh in (20, 60):
        row = next(line for line in section.splitlines() if line.startswith(f"| {kmh} |"))
        cells = [c.strip() for c in row.strip("|").split("|")]
        growth = vehicle.spectrum(kmh * KMH).growth()
        assert cells[1] == f"{growth:.3g} ({'unstable' if growth > 0 else 'stable'})"
        direct = simulate(nonlinear, speed=kmh * KMH, duration=inputs.DURATION_S,
                          kick=inputs.KICK_M)  # fmt: skip
        assert cells[2:-2] == [f"{a:.3g}" for a in lateral_amplitudes(direct).values()]
        assert cells[-2].startswith("full run, the kick ") == (direct.event is None)
        if direct.event is None:
            assert cells[-2].endswith(kick_outcome(direct)["outcome"])
        try:
            judged = assess(direct)
        except InputError as exc:  # 20 km/h: 44 m of track, less than one window
            assert kmh == 20 and cells[-1] == f"not assessed: {exc}"
            continue
        worst = judged.worst()
        assert cells[-1].startswith("passes" if judged.passes else "**fails**")
        unit = worst.unit.replace("^2", "²")
        assert f"rms {worst.rms_max:.3g} {unit}, {worst.ratio:.0%} of its limit" in cells[-1]
        assert (out / f"simulation_{kmh}_km_h.png").exists()
        assert f"](simulation_{kmh}_km_h.png)" in section


@pytest.mark.parametrize(
    ("speeds", "says"),
    [
        ([str(10 * k) for k in range(1, MAX_KICK_RUNS + 2)],
         f"--simulate takes at most {MAX_KICK_RUNS} speeds, got {MAX_KICK_RUNS + 1}"),
        (["0"], "--simulate"),
    ],
)  # fmt: skip
def test_a_report_refuses_bad_simulation_speeds(tmp_path, capsys, speeds, says):
    out = tmp_path / "report"
    code, _, err = _report(capsys, out, *speeds)
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2 and len(lines) == 1 and says in lines[0], err
    assert not out.exists()


def test_a_kick_that_dies_out_says_it_is_a_verdict_on_that_kick(tmp_path, capsys):
    """A kick that dies out says so and no more: the summary records the kick and its
    outcome, and with the nonlinear critical speed known whether a stable cycle exists at
    the run's speed (bistable above the fold, where a larger disturbance hunts)."""
    from railsym.nonlinear import NonlinearVehicle
    from railsym.nonlinear.envelope import kick_outcome
    from railsym.nonlinear.simulate import simulate
    from railsym.units import KMH

    code, text, err = run(
        capsys, "simulate", "--model", "icf37", "--speed", "120", "--duration", "3",
        "--kick", "2mm", "--json", "--quiet", "--output", str(tmp_path / "o"),
    )  # fmt: skip
    kick = json.loads(text)["kick"]
    assert code == 0 and kick["kick_mm"] == 2 and kick["outcome"] == "died out"
    assert "a verdict on this kick only" in kick["meaning"]
    sim = simulate(NonlinearVehicle(conftest.vehicle("icf37")), speed=120 * KMH, duration=3,
                   kick=2e-3)  # fmt: skip
    above = kick_outcome(sim, nonlinear_critical_speed=100 * KMH)
    below = kick_outcome(sim, nonlinear_critical_speed=150 * KMH)
    assert above["stable_cycle_at_this_speed"] and "bistable" in above["meaning"]
    assert not below["stable_cycle_at_this_speed"] and "below" in below["meaning"]
    assert above["nonlinear_critical_speed_km_h"] == 100


@needs_compiler  # the fold's ramp and branch: minutes on the NumPy path
def test_simulate_finds_the_nonlinear_critical_speed_and_says_the_vehicle_is_bistable(
    tmp_path, capsys, restrained_bistable
):
    """--nonlinear-critical-speed: the kick's verdict is the library's on the same run
    and fold (the fold near 160 km/h and the bistability are
    tests/hunting/test_critical_speed.py's); without profiles the option is refused
    before anything runs."""
    from railsym.nonlinear.envelope import kick_outcome

    options = ["simulate", "--model", "wheelset_restrained", "--wheel", "S1002", "--rail",
               "60E1", "--gauge", "standard", "--creep-law", "linear", "--kick",
               f"{BISTABLE_KICK_M * 1e3:g}mm", "--duration", f"{BISTABLE_DURATION_S:g}",
               "--nonlinear-critical-speed", "--json", "--quiet"]  # fmt: skip
    code, text, _ = run(capsys, *options, "--speed", f"{BISTABLE_KMH:g}", "--output",
                        str(tmp_path / "a"))  # fmt: skip
    fold, library_run = restrained_bistable
    assert code == 0
    assert json.loads(text)["kick"] == kick_outcome(library_run, nonlinear_critical_speed=fold)
    bare = ["simulate", "--model", "wheelset_restrained", "--creep-law", "linear"]
    code, _, err = run(capsys, *bare, "--nonlinear-critical-speed", "--output", str(tmp_path / "b"))
    assert code == 2 and "needs the profiles" in err and not (tmp_path / "b").exists()
