"""The command line of what linear/test_derivatives.py checks through the library: its
options, exit codes, messages and the files it writes."""

from conftest import load


def test_modes_sensitivity_on_the_command_line(capsys):
    import json

    from railsym.cli import main

    assert (
        main(
            ["modes", "--model", "wheelset_restrained", "--speed", "200", "--sensitivity", "--json"]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    moves = data["modes"][0]["sensitivity"]
    assert set(moves["damping_ratio_per_relative_change"]) == set(
        load("wheelset_restrained").parameter_names
    )
