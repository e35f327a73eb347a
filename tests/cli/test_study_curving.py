"""railsym study --curve: each row's steady curving as columns beside its critical speed
(railsym.studies.curving.CurvingRows), as the curving itself gives them, beside the linear
or (--nonlinear) the nonlinear critical speed; the curves in the study's record, so a study
resumes only with the same curves; refusals in one line."""

from __future__ import annotations

import csv

import pytest
from conftest import needs_compiler

from railsym.cli import main

PROFILES = ["--wheel", "S1002", "--rail", "60E1", "--gauge", "indian-broad", "--flange-back",
            "1600"]  # fmt: skip
STUDY = ["study", "--model", "icf37", *PROFILES, "--speed-range", "5", "600", "--design",
         "oat", "--vary", "primary_longitudinal_stiffness=20%", "--levels", "3", "--curve",
         "R=600,deficiency=75mm,speed=100"]  # fmt: skip


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def rows(folder):
    with open(folder / "study.csv", newline="") as f:
        return list(csv.DictReader(f))


def test_a_studys_curving_columns_are_the_curvings_answers(capsys, tmp_path):
    from railsym.curving.curve import SteadyCurve
    from railsym.nonlinear.system import Contact, Profiles
    from railsym.studies.tradeoff import curving_objectives
    from railsym.vehicle.vehicle import Vehicle

    code, _, err = run(capsys, *STUDY, "--output", str(tmp_path))
    assert code == 0, err
    table = rows(tmp_path)
    assert len(table) == 4
    from railsym.contact import on_profiles, track_setup

    # the study's vehicle: its linear contact from the profiles at 3 mm (Klingel), as the
    # linear critical speed takes it, and so its centred rolling radius under the curving
    track = track_setup("indian-broad", flange_back_mm=1600)
    base = on_profiles(Vehicle.load("icf37"), "S1002", "60E1", track)
    contact = Contact(profiles=Profiles("S1002", "60E1", "indian-broad", flange_back_mm=1600),
                      creep="shen-hedrick-elkins", friction=0.4, surface=None,
                      smoothing=5e-4)  # fmt: skip
    curve = SteadyCurve.with_deficiency(radius_m=600.0, deficiency_mm=75.0, speed=100 / 3.6,
                                        cant_base_mm=1750.0)  # fmt: skip
    for row in table:
        value = row["primary_longitudinal_stiffness"]
        vehicle = base.with_values({"primary_longitudinal_stiffness": float(value)}) if value \
            else base  # fmt: skip
        (want,) = curving_objectives(vehicle, [curve], contact=contact)
        assert float(row["curve1_attack_mrad"]) == pytest.approx(want.attack_mrad, abs=1e-4)
        assert float(row["curve1_T_gamma_N"]) == pytest.approx(want.t_gamma_n, abs=1e-4)
        assert float(row["curve1_Y_over_Q"]) == pytest.approx(want.y_over_q, abs=1e-5)
        assert row["curve1_flange_contact"] == str(want.flange_contact)
        assert row["curve1_missing"] == ""
    # the default set's row is railsym curving's answer in the README (3.40 mrad)
    assert float(table[0]["curve1_attack_mrad"]) == pytest.approx(3.40, abs=5e-3)


def test_a_study_resumes_only_with_its_curves(capsys, tmp_path):
    assert run(capsys, *STUDY, "--output", str(tmp_path))[0] == 0
    code, out, _ = run(capsys, *STUDY, "--output", str(tmp_path))
    assert code == 0 and "0 run now, 4 already there" in out
    other = [a.replace("deficiency=75mm", "deficiency=50mm") for a in STUDY]
    code, _, err = run(capsys, *other, "--output", str(tmp_path))
    assert code == 2 and "holds a different study" in err


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--cant-base", "1750"], "--cant-base has no effect without --curve"),
        (["--creep-law", "polach"], "--creep-law has no effect without --nonlinear or --curve"),
    ],
)
def test_curving_options_without_a_curve_are_refused(capsys, tmp_path, extra, message):
    argv = ["study", "--model", "icf37", "--design", "oat", "--vary",
            "primary_longitudinal_stiffness=20%", "--levels", "3", *extra]  # fmt: skip
    code, _, err = run(capsys, *argv, "--output", str(tmp_path / "o"))
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_too_many_curves_are_refused(capsys, tmp_path):
    curves = [a for k in range(11) for a in ("--curve", f"R={600 + k},cant=0,speed=80")]
    argv = ["study", "--model", "icf37", "--design", "oat", "--vary",
            "primary_longitudinal_stiffness=20%", "--levels", "3", *curves]  # fmt: skip
    code, _, err = run(capsys, *argv, "--output", str(tmp_path / "o"))
    assert code == 2 and "at most 10 curves" in err
    assert not (tmp_path / "o").exists()


NONLINEAR_STUDY = ["study", "--nonlinear", "--model", "wheelset_restrained", "--creep-law",
                   "linear", "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard",
                   "--speed-range", "5", "700", "--design", "oat", "--vary",
                   "restraint_yaw_stiffness=20%", "--levels", "3", "--quiet"]  # fmt: skip


@needs_compiler
def test_a_nonlinear_studys_rows_carry_the_curving_columns(capsys, tmp_path):
    """study --nonlinear --curve on the restrained wheelset (S1002/60E1 at 1435 mm, linear
    creep; seconds): each row's fold columns are the nonlinear study's without the curve,
    its curve columns the curving of the row's vehicle on the study's one contact (the
    table smoothed over 0.1 mm, as the fold's); the record names both."""
    import json

    from conftest import vehicle

    from railsym.curving.curve import SteadyCurve
    from railsym.nonlinear.system import Contact, Profiles
    from railsym.studies.nonlinear import FOLD_COLUMNS
    from railsym.studies.tradeoff import curving_objectives

    code, _, err = run(capsys, *NONLINEAR_STUDY, "--curve", "R=1000,cant=0,speed=72",
                       "--output", str(tmp_path / "curved"))  # fmt: skip
    assert code == 0, err
    code, _, err = run(capsys, *NONLINEAR_STUDY, "--output", str(tmp_path / "plain"))
    assert code == 0, err
    curved, plain = rows(tmp_path / "curved"), rows(tmp_path / "plain")
    assert len(curved) == 4 and [r["status"] for r in curved] == ["stated"] * 4
    for column in FOLD_COLUMNS:
        assert [r[column.name] for r in curved] == [r[column.name] for r in plain]
    contact = Contact(profiles=Profiles("S1002", "60E1", "standard"), creep="linear",
                      friction=None, surface=None, smoothing=1e-4)  # fmt: skip
    curve = SteadyCurve(1000.0, 0.0, 72 / 3.6, "left", 1500.0)
    for row in curved:
        value = row["restraint_yaw_stiffness"]
        changed = {"restraint_yaw_stiffness": float(value)} if value else {}
        (want,) = curving_objectives(vehicle("wheelset_restrained", **changed), [curve],
                                     contact=contact)  # fmt: skip
        assert float(row["curve1_attack_mrad"]) == pytest.approx(want.attack_mrad, abs=1e-4)
        assert float(row["curve1_sum_Y_kN"]) == pytest.approx(want.sum_y_kn, abs=1e-4)
        assert row["curve1_Y_over_Q"] == "" and "declares no wheel load" in row["curve1_missing"]
    attacks = [float(r["curve1_attack_mrad"]) for r in curved[1:]]
    assert attacks[0] > attacks[1] > attacks[2]  # the yaw restraint swept: its rows differ
    record = json.loads((tmp_path / "curved" / "study.json").read_text())
    assert record["curving"]["contact"] == record["nonlinear"]["contact"]
    assert record["curving"]["contact"]["smoothing"] == 1e-4
