"""The command line of what nonlinear/test_two_point.py checks through the library: its
options, exit codes, messages and the files it writes."""

from __future__ import annotations

import pytest


@pytest.mark.parametrize(
    "command",
    [
        ["tradeoff", "--vary", "primary_longitudinal_stiffness=0.5:2x", "--curve",
         "R=600,cant=100mm,speed=80", "--linear"],
        ["simulate", "--speed", "80", "--duration", "1"],
    ],
)  # fmt: skip
def test_the_other_commands_refuse_two_points_where_they_cannot_be(capsys, tmp_path, command):
    """tradeoff --linear has one contact per wheel; simulate without profiles no flange."""
    from railsym.cli import main

    code = main([*command, "--model", "icf37", "--cant-base", "1676", "--two-point",
                 "--output", str(tmp_path / "out")])  # fmt: skip
    _, err = capsys.readouterr()
    assert code == 2 and err.strip().count("\n") == 0 and "--two-point" in err
    assert not (tmp_path / "out").exists()
