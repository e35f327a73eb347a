"""Parameter sets as data: what `dumps` writes `load` reads back, bases are checked, and
the calibrated coach set differs from its base only where the calibration fitted."""

import json

import pytest
from conftest import MODELS, load

import railsym
from railsym.cli import main
from railsym.studies import calibration
from railsym.vehicle import parameters


@pytest.mark.parametrize("name", MODELS)
def test_dumps_then_load_gives_the_same_set(tmp_path, name):
    model = load(name)
    original = model.default_parameters()
    path = tmp_path / "set.toml"
    path.write_text(
        parameters.dumps(original, {"record": {"note": 'a "quoted" text', "rows": [{"a": 1.5}]}})
    )
    again = parameters.load(path, model.meta)
    assert again.values == original.values
    assert (again.name, again.title, again.description, again.references) == (
        original.name,
        original.title,
        original.description,
        original.references,
    )


def test_unknown_basis_is_refused(tmp_path):
    model = load("bogie_rigid")
    text = parameters.bundled_path("bogie_rigid_textbook").read_text()
    path = tmp_path / "set.toml"
    path.write_text(text.replace('basis = "textbook"', 'basis = "guessed"', 1))
    with pytest.raises(parameters.ParameterError, match="basis 'guessed'.*documented"):
        parameters.load(path, model.meta)


def test_calibrated_coach_differs_from_its_base_only_where_fitted():
    model = load("icf37")
    cal = calibration.load("icf37_sharma2013")
    base = model.parameters(cal.base)
    fitted = model.parameters(cal.output)
    free = {f.parameter for f in cal.free}
    for name in model.parameter_names:
        if name in free:
            assert fitted.values[name].basis == "fitted"
            assert fitted.values[name].source.startswith("fitted by railsym calibrate")
        else:
            assert fitted.values[name] == base.values[name], name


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
