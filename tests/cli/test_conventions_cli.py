"""The command line of what house/test_conventions.py checks through the library: its
options, exit codes, messages and the files it writes."""

import json

import pytest


def test_cli_speed_is_km_h(capsys):
    from railsym.cli import main

    assert main(["modes", "--model", "wheelset_free", "--speed", "36", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["speed_m_s"] == pytest.approx(10.0)
    assert out["speed_km_h"] == pytest.approx(36.0)
