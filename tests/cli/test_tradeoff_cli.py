"""The command line of what studies/test_tradeoff.py checks through the library: its
options, exit codes, messages and the files it writes."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import (
    TRADEOFF_COACH_PROFILES,
    TRADEOFF_CURVE,
    TRADEOFF_SPEEDS,
    TRADEOFF_STIFFNESS,
    needs_compiler,
)

from railsym.studies.tradeoff import tradeoff

CONE = ["--model", "wheelset_restrained", "--curve", "R=1000,cant=0,speed=72", "--linear",
        "--creep-law", "linear", "--objective", "attack", "--speed-range", "5", "600"]  # fmt: skip


def _cli(capsys, *argv):
    from railsym.cli import main

    code = main(["tradeoff", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_the_command_writes_the_table_json_and_figure_of_the_front(
    capsys, tmp_path, tradeoff_wheelset
):
    """The same sweep as the library's: the JSON's rows, the CSV's and the figure."""
    import csv
    import json

    code, out, err = _cli(capsys, *CONE, "--vary", f"{TRADEOFF_STIFFNESS}=0.1:10x", "--points", "7",
                          "--json", "--output", str(tmp_path))  # fmt: skip
    assert code == 0, err
    answer = json.loads(out)
    found = tradeoff(
        tradeoff_wheelset,
        vary={TRADEOFF_STIFFNESS: (0.1, 10.0)},
        points=7,
        curves=[TRADEOFF_CURVE],
        objective="attack",
        speed_range=TRADEOFF_SPEEDS,
        linear=True,
    )
    assert answer["front"] == found.as_dict()["front"]
    assert [r["objective"] for r in answer["rows"]] == pytest.approx(
        [r.objective for r in found.rows]
    )
    rows = list(csv.DictReader((tmp_path / "tradeoff.csv").open()))
    assert [r["dominated"] for r in rows] == [str(r.dominated) for r in found.rows]
    assert [float(r[f"{TRADEOFF_STIFFNESS}_factor"]) for r in rows] == pytest.approx(
        np.geomspace(0.1, 10, 7), rel=1e-5
    )
    assert (tmp_path / "tradeoff.png").stat().st_size > 10_000
    assert json.loads((tmp_path / "tradeoff.json").read_text())["front"] == answer["front"]


def test_the_command_says_where_the_current_set_lies(capsys, tmp_path):
    code, out, _ = _cli(capsys, *CONE, "--vary", f"{TRADEOFF_STIFFNESS}=0.1:10x", "--points", "7",
                        "--no-plots", "--output", str(tmp_path))  # fmt: skip
    assert code == 0
    assert "front: 6 of 7 designs" in out and "current set: on the front" in out
    assert "restraint_lateral_stiffness 2e+06 N/m: 395.9 km/h, 0.167 mrad (attack 0.17 mrad" in out
    assert "|sum Y| 3.3 kN)  <- current set" in out and "|Y/Q|" not in out  # no wheel load
    assert not (tmp_path / "tradeoff.png").exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--vary", "no_such_stiffness=0.5:2x"], "no_such_stiffness"),
        (["--vary", f"{TRADEOFF_STIFFNESS}=2:0.5x"], "positive and LOW below HIGH"),
        (["--vary", f"{TRADEOFF_STIFFNESS}=0.5:2"], "NAME=LOW:HIGHx"),
        (["--vary", f"{TRADEOFF_STIFFNESS}=0:2x"], "positive"),
        (["--vary", f"{TRADEOFF_STIFFNESS}=1e-9:2x"], "reach beyond"),
        (
            ["--vary", f"{TRADEOFF_STIFFNESS}=0.5:2x", "--vary", "restraint_*=0.5:2x"],
            "varied twice",
        ),
        ([], "at least one --vary"),
        (["--vary", f"{TRADEOFF_STIFFNESS}=0.5:2x", "--points", "1"], "--points must be between 2"),
        (
            ["--vary", f"{TRADEOFF_STIFFNESS}=0.5:2x", "--points", "5000"],
            "--points must be between 2",
        ),
        (["--vary", f"{TRADEOFF_STIFFNESS}=0.5:2x", "--curve", "R=600"], "expected R=METRES"),
        (
            [
                "--vary",
                f"{TRADEOFF_STIFFNESS}=0.5:2x",
                "--curve",
                "R=600,cant=0,deficiency=0,speed=80",
            ],
            "cant or deficiency, not both",
        ),
        (
            ["--vary", f"{TRADEOFF_STIFFNESS}=0.5:2x", "--curve", "R=100,cant=0,speed=80"],
            "below 150 m",
        ),
        (
            ["--vary", f"{TRADEOFF_STIFFNESS}=0.5:2x", "--curve", "R=600,deficiency=75mm,speed=80"],
            "--cant-base is needed",
        ),
        (
            ["--vary", f"{TRADEOFF_STIFFNESS}=0.5:2x", "--curve", "R=600,cant=0,speed=80,speed=90"],
            "speed given twice",
        ),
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
            ["--model", "wheelset_restrained", "--vary", f"{TRADEOFF_STIFFNESS}=0.5:2x"],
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


@needs_compiler
def test_the_command_states_the_nonlinear_critical_speed(capsys, tmp_path, tradeoff_folded):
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
    assert record["rows"] == tradeoff_folded.as_dict()["rows"]


_CONE = ["--model", "wheelset_restrained", "--creep-law", "linear", "--vary",
         f"{TRADEOFF_STIFFNESS}=0.5:2x"]  # fmt: skip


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


REPORT = [
    "report",
    "--model",
    "icf37",
    *TRADEOFF_COACH_PROFILES,
    "--no-sensitivity",
    "--track",
    "none",
    "--points",
    "10",
    "--speed-range",
    "5",
    "600",
]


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
    code = main(["tradeoff", "--model", "icf37", *TRADEOFF_COACH_PROFILES, "--vary", *sweep, *curve,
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
            [*TRADEOFF_COACH_PROFILES, "--tradeoff", "primary_longitudinal_stiffness=0.5:2x"],
            "give at least one --curve",
        ),  # fmt: skip
        (
            [
                *TRADEOFF_COACH_PROFILES,
                "--tradeoff",
                "no_such_stiffness=0.5:2x",
                "--curve",
                "R=600,cant=0,speed=80",
            ],
            "no_such_stiffness",
        ),  # fmt: skip
        (
            [
                *TRADEOFF_COACH_PROFILES,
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
            [
                *TRADEOFF_COACH_PROFILES,
                "--tradeoff",
                "conicity=0.5:2x",
                "--curve",
                "R=600,cant=0,speed=80",
            ],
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
