"""The command line of what studies/test_curving_sensitivity.py checks through the library: its
options, exit codes, messages and the files it writes."""

from __future__ import annotations

import fnmatch
import json

import pytest
from conftest import SENSITIVITY_CONTACT, SENSITIVITY_CURVE

from railsym.cli import main
from railsym.studies.curving_sensitivity import curving_sensitivity
from railsym.vehicle.vehicle import load as load_vehicle


def test_an_equilibrium_on_a_contact_point_jump_is_refused(capsys, tmp_path,
                                                           sensitivity_on_a_jump):  # fmt: skip
    """--contact-smoothing 0 reaches the table: exit 1 with the library's reason (its
    physics is tests/studies/test_curving_sensitivity.py's), nothing written."""
    out_dir = tmp_path / "out"
    code, _, err = sensitivity_cli(capsys, *CLI_CURVE, "--contact-smoothing", "0", "--output",
                                   str(out_dir))  # fmt: skip
    assert code == 1 and "is not differentiable here" in err
    assert any(a.why and a.why in err for a in sensitivity_on_a_jump.objectives.values())
    assert not out_dir.exists()


def sensitivity_cli(capsys, *argv):
    code = main(["sensitivity", *argv])
    out, err = capsys.readouterr()
    return code, out, err


CLI_CURVE = ["--model", "icf37", "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard",
             "--curve", "R=600,cant=75mm,speed=80"]  # fmt: skip


def test_sensitivity_of_a_curving_objective_on_the_command_line(capsys, tmp_path):
    code, out, err = sensitivity_cli(capsys, *CLI_CURVE, "--objective", "attack",
                                     "--parameters", "primary_l*", "friction", "--json",
                                     "--output", str(tmp_path))  # fmt: skip
    assert code == 0, err
    answer = json.loads(out)
    (objective,) = answer["objectives"]
    assert objective["objective"] == "attack" and objective["unit"] == "mrad"
    assert objective["differentiable"] and answer["method"].startswith("exact")
    names = [r["parameter"] for r in objective["elasticities"]]
    model = load_vehicle("icf37").model.parameter_names
    assert set(names) == {n for n in model if fnmatch.fnmatchcase(n, "primary_l*")} | {"friction"}
    assert "primary_lateral_stiffness" in names
    library = curving_sensitivity(
        SENSITIVITY_CONTACT.on(load_vehicle("icf37")), SENSITIVITY_CURVE, objectives=["attack"]
    )
    expected = {r.parameter: r.elasticity for r in library.objectives["attack"].rows}
    for row in objective["elasticities"]:
        assert row["elasticity"] == pytest.approx(expected[row["parameter"]], rel=1e-9)
    sizes = [abs(r["elasticity"]) for r in objective["elasticities"]]
    assert sizes == sorted(sizes, reverse=True)
    assert (tmp_path / "curving_sensitivity.csv").exists()
    assert (tmp_path / "curving_sensitivity.png").exists()
    code, out, _ = sensitivity_cli(capsys, *CLI_CURVE, "--output", str(tmp_path))
    assert code == 0 and "largest wear number T gamma" in out and "friction" in out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        ([*CLI_CURVE, "--step", "0.1"], "--step has no effect with --curve"),
        (["--model", "icf37", "--objective", "attack"], "--objective has no effect without"),
        ([*CLI_CURVE, "--parameters", "primary_lateral_stifness"], "did you mean"),
        ([*CLI_CURVE, "--curve", "R=700,cant=0,speed=50"], "--curve given twice"),
        ([*CLI_CURVE, "--amplitude", "3"], "--amplitude has no effect"),
        ([*CLI_CURVE[:8], "--curve", "R=100,cant=0,speed=50"], "below 150 m"),
        (["--model", "bogie_rigid", "--creep-law", "linear", "--cant-base", "1500",
          "--curve", "R=600,cant=0,speed=50"], "each axle on its own body"),
    ],
)  # fmt: skip
def test_bad_input_is_refused_in_one_line_and_nothing_is_written(capsys, tmp_path, argv, message):
    out_dir = tmp_path / "out"
    code, out, err = sensitivity_cli(capsys, *argv, "--output", str(out_dir))
    assert code == 2
    assert message in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert "--linear" not in err
    assert not out_dir.exists()
