"""Parameter sets as data: what `dumps` writes `load` reads back, bases are checked, and
the calibrated coach set differs from its base only where the calibration fitted."""

import pytest
from conftest import MODELS, load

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
