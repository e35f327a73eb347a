"""The command line of what vehicle/test_parameters.py checks through the library: its
options, exit codes, messages and the files it writes."""

import json

import pytest
from conftest import load

from railsym.cli import main


def test_calibrate_command_on_a_small_model(tmp_path, capsys, small_calibration):
    """`railsym calibrate --calibration FILE` writes the library's fit of that file (its
    recovery of the known value is tests/studies/test_calibration.py's) as a parameter set
    that loads back with the fitted value."""
    spec, result = small_calibration
    out = tmp_path / "out"
    argv = ["--quiet", "calibrate", "--model", "wheelset_restrained", "--calibration",
            str(spec), "--output", str(out), "--json"]  # fmt: skip
    assert main(argv) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["all_met"] == result.all_met
    assert record["file"] == str(out / "small_fitted.toml")
    written = load("wheelset_restrained").parameters(str(out / "small_fitted.toml"))
    (fitted,) = (v for _, v, _, _ in result.fitted.values())
    assert written["restraint_lateral_stiffness"] == pytest.approx(fitted, rel=1e-12)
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
