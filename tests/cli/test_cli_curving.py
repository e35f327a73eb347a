"""railsym curving: the JSON a script reads, the refusals of bad input (exit 2, one line,
nothing written) and a curve without an equilibrium said to be one (exit 1)."""

from __future__ import annotations

import json

import pytest

import railsym
from railsym.cli import main
from railsym.curving.curve import SteadyCurve
from railsym.curving.results import curving_result
from railsym.curving.steady import linear_curving
from railsym.nonlinear import NonlinearVehicle
from railsym.units import KMH

PROFILES = ["--wheel", "S1002", "--rail", "60E1", "--gauge", "indian-broad", "--flange-back",
            "1600"]  # fmt: skip


def run(capsys, *argv):
    code = main(["curving", *argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_a_curve_on_profiles_prints_the_librarys_wheel_forces_and_criteria(
    capsys, tmp_path, coach_on_a_curve
):
    """The profile options reach the contact and the curve options the curve: the JSON is
    the library's curving of the same inputs (its physics is tests/curving/test_curving.py's),
    with every wheel's fields and a verdict a criterion, and the JSON and CSV are written."""
    code, out, err = run(capsys, "--model", "icf37", *PROFILES, "--radius", "600", "--cant",
                         "100", "--speed", "80", "--json", "--output", str(tmp_path))  # fmt: skip
    assert code == 0, err
    (curve,) = json.loads(out)["curves"]
    assert curve == json.loads(json.dumps(coach_on_a_curve.as_dict()))
    assert curve["curve"]["cant_base_mm"] == 1750.0
    for side in ("outer", "inner"):
        assert set(curve["wheelsets"][0]["wheels"][side]) >= {"Y_kN", "Q_kN", "Y_over_Q",
            "T_gamma_N", "contact_angle_rad", "flange_contact"}  # fmt: skip
    assert all(c["verdict"] in ("pass", "fail") for c in curve["assessment"])
    assert (tmp_path / "curving.json").exists() and (tmp_path / "curving.csv").exists()


def test_the_linear_answer_on_the_cone(capsys, tmp_path):
    """--linear gives the library's linear curving of the curve typed (its pure-rolling
    shift is tests/curving/test_curving.py's)."""
    code, out, _ = run(capsys, "--model", "wheelset_free", "--radius", "1000", "--cant", "0",
                       "--speed", "1", "--linear", "--json", "--output", str(tmp_path))  # fmt: skip
    assert code == 0
    (curve,) = json.loads(out)["curves"]
    assert curve["method"] == "linear"
    vehicle = NonlinearVehicle(railsym.load("wheelset_free"))
    (axle,) = curving_result(linear_curving(vehicle, SteadyCurve(1000.0, 0.0, 1 * KMH))).axles
    (wheelset,) = curve["wheelsets"]
    assert wheelset["lateral_shift_mm"] == axle.lateral_shift_mm
    assert wheelset["angle_of_attack_mrad"] == axle.angle_of_attack_mrad


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--radius", "100", "--cant", "0", "--speed", "50"], "below 150 m"),
        (["--radius", "-3", "--cant", "0", "--speed", "50"], "curve radius must be in"),
        (["--radius", "600", "--cant", "400", "--speed", "50"], "cant must be in"),
        (["--radius", "600", "--cant-deficiency", "500", "--speed", "50"], "cant deficiency"),
        (["--radius", "600", "--cant", "0", "--cant-deficiency", "50", "--speed", "50"],
         "not allowed with"),
        (["--radii", "600", "700", "--cant", "0", "--speeds", "50", "60"], "not both"),
        (["--radii", "600", "600", "--cant", "0", "--speed", "50"], "each value once"),
        (["--radius", "600", "--cant", "100", "--speed", "50"], "--cant-base is needed"),
        (["--radius", "2000", "--cant-deficiency", "100", "--speed", "40", "--gauge",
          "indian-broad", "--wheel", "S1002"], "needs a negative cant"),
        (["--radius", "600", "--cant", "0", "--speed", "50", "--direction", "up"], "direction"),
    ],
)  # fmt: skip
def test_bad_input_is_refused_in_one_line_and_nothing_is_written(capsys, tmp_path, argv, message):
    out_dir = tmp_path / "out"
    code, out, err = run(capsys, "--model", "wheelset_free", *argv, "--output", str(out_dir))
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1
    assert not out_dir.exists()


@pytest.mark.slow
def test_a_curve_without_an_equilibrium_is_said_to_be_one(capsys, tmp_path):
    code, out, err = run(capsys, "--model", "icf37", *PROFILES, "--radius", "150", "--cant",
                         "0", "--speed", "160", "--output", str(tmp_path))  # fmt: skip
    assert code == 1
    assert "NOT CONVERGED" in out
    assert "no converged equilibrium" in err and "of the way to the curve" in err


def test_the_report_curving_section_needs_profiles(capsys, tmp_path):
    code = main(["report", "--model", "icf37", "--curving", "--output", str(tmp_path / "r")])
    _, err = capsys.readouterr()
    assert code == 2 and "report --curving needs profiles" in err
    assert not (tmp_path / "r").exists()


@pytest.mark.slow
def test_the_report_has_a_curving_section(capsys, tmp_path):
    code = main(["report", "--model", "icf37", *PROFILES, "--curving", "--no-sensitivity",
                 "--track", "none", "--points", "10", "--output", str(tmp_path)])  # fmt: skip
    capsys.readouterr()
    assert code == 0
    text = (tmp_path / "report.md").read_text()
    section = text.split("## Steady curving")[1].split("\n## ")[0]
    rows = [line for line in section.splitlines() if line.startswith("| ") and "R [m]" not in line]
    assert len(rows) == 10 and all("no converged" not in r for r in rows)
    assert (tmp_path / "curving.png").exists()


@pytest.mark.slow
def test_a_curve_without_an_equilibrium_gives_no_numbers_in_json(capsys, tmp_path):
    code, out, _ = run(capsys, "--model", "icf37", *PROFILES, "--radius", "150", "--cant",
                       "0", "--speed", "160", "--json", "--output", str(tmp_path))  # fmt: skip
    assert code == 1
    (curve,) = json.loads(out)["curves"]
    assert not curve["converged"] and curve["reason"]
    assert curve["wheelsets"] == [] and curve["assessment"] == []
    rows = (tmp_path / "curving.csv").read_text().splitlines()
    assert len(rows) == 1  # the header only: no numbers of a curve that has none


def test_two_point_contact_reports_each_wheels_points(capsys, tmp_path):
    code, out, err = run(capsys, "--model", "icf37", *PROFILES, "--radius", "300",
                         "--cant-deficiency", "75", "--speed", "70", "--two-point", "--json",
                         "--no-plots", "--output", str(tmp_path))  # fmt: skip
    assert code == 0, err
    answer = json.loads(out)
    assert "two-point contact" in answer["contact"]
    wheel = answer["curves"][0]["wheelsets"][0]["wheels"]["outer"]
    assert set(wheel["points"]) == {"tread", "flange"}
    total = sum(p["Q_kN"] for p in wheel["points"].values())
    assert wheel["Q_kN"] == pytest.approx(total)
    import csv

    rows = list(csv.DictReader((tmp_path / "curving.csv").read_text().splitlines()))
    lead = next(r for r in rows if r["axle"] == "front_leading_wheelset" and r["side"] == "outer")
    assert float(lead["flange_point_Q_kN"]) == pytest.approx(
        wheel["points"]["flange"]["Q_kN"], 1e-4
    )


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--linear"], "--two-point: the linear model (--linear) has one contact per wheel"),
        ([], "--two-point needs wheel and rail profiles"),
    ],
)
def test_two_point_contact_is_refused_where_it_cannot_be(capsys, tmp_path, extra, message):
    profiles = PROFILES if extra else ["--cant-base", "1676"]
    code, out, err = run(capsys, "--model", "icf37", *profiles, "--radius", "600", "--cant",
                         "100", "--speed", "80", "--two-point", *extra, "--output",
                         str(tmp_path / "out"))  # fmt: skip
    assert code == 2 and out == ""
    assert err.strip().count("\n") == 0 and message in err
    assert not (tmp_path / "out").exists()
