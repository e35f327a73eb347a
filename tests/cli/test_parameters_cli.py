"""The command line of what vehicle/test_parameters.py checks through the library: its
options, exit codes, messages and the files it writes."""

import json

import pytest
from conftest import load

import railsym
from railsym.cli import main
from railsym.studies import calibration


def test_calibrate_command_on_a_small_model(tmp_path, capsys):
    """`railsym calibrate` fits a restrained wheelset to figures of a known set and writes
    a parameter set that loads back with those values."""
    model = load("wheelset_restrained")
    truth = railsym.load("wheelset_restrained").with_values({"restraint_lateral_stiffness": 3.0e6})
    lateral, critical = (
        r.reached
        for r in calibration.evaluate(
            truth,
            [
                calibration.Target("frequency", 1.0, 100.0, "wheelset.y"),
                calibration.Target("critical_speed", 100.0),
            ],
        )
    )
    spec = tmp_path / "small.toml"
    spec.write_text(f"""[calibration]
name = "small"
model = "wheelset_restrained"
base = "wheelset_restrained_textbook"
output = "small_fitted"

[[target]]
kind = "frequency"
label = "lateral at 100 km/h"
coordinate = "wheelset.y"
speed_km_h = 100.0
value = {lateral!r}

[[target]]
kind = "critical_speed"
label = "critical speed"
value = {critical!r}

[[free]]
parameter = "restraint_lateral_stiffness"
low = 1e6
high = 1e7
reason = "test"
""")
    out = tmp_path / "out"
    assert (
        main(
            [
                "--quiet",
                "calibrate",
                "--model",
                "wheelset_restrained",
                "--calibration",
                str(spec),
                "--output",
                str(out),
                "--json",
            ]
        )
        == 0
    )
    record = json.loads(capsys.readouterr().out)
    assert record["all_met"] and record["file"] == str(out / "small_fitted.toml")
    written = model.parameters(str(out / "small_fitted.toml"))
    assert written["restraint_lateral_stiffness"] == pytest.approx(3.0e6, rel=0.01)
    assert written.values["restraint_lateral_stiffness"].basis == "fitted"


@pytest.mark.parametrize("value", [0.5, 2, -1, 0.999])
def test_a_switch_takes_only_its_declared_values(value, capsys):
    """A model-choice switch is 0 or 1, not a scale between: every other number is refused
    by kind (railsym.contract.DISCRETE), on the command line and in a set alike."""
    from railsym.errors import ParameterError

    model = load("icf37")
    with pytest.raises(ParameterError, match="is a switch: 0 or 1"):
        model.parameters(overrides={"preload_geometry": value})
    code = main(["modes", "--model", "icf37", "--speed", "80", "--set",
                 f"preload_geometry={value}"])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and "'preload_geometry'" in err and "is a switch: 0 or 1" in err
    for allowed in (0, 1):
        assert model.parameters(overrides={"preload_geometry": allowed})["preload_geometry"] == (
            allowed
        )
