"""docs/tutorial.md is true: its model generates, and railsym prints what it shows."""

import os
import re
import shlex
import subprocess
import sys

from conftest import ROOT, source_copy


def blocks(text, language):
    return re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)


def test_tutorial_runs_as_written(tmp_path):
    text = (ROOT / "docs" / "tutorial.md").read_text()
    (model,), (params,) = blocks(text, "python"), blocks(text, "toml")
    modes_out, critical_out, ride_out, *profile_outs = blocks(text, "text")
    source_copy(tmp_path)
    (tmp_path / "generator" / "models" / "my_bogie.py").write_text(model)
    (tmp_path / "my_bogie_set.toml").write_text(params)
    (wheel_file,) = blocks(text, "csv")
    (tmp_path / "my_wheel.csv").write_text(wheel_file)
    subprocess.run(
        [sys.executable, "-m", "generator", "my_bogie"],
        cwd=tmp_path,
        check=True,
        capture_output=True,
    )
    env = dict(os.environ, RAILSYM_GENERATED=str(tmp_path / "generated"))

    def railsym(*argv, params=True):
        """The command's whole output, run where the tutorial's reader runs it (the set
        given as its file, the backend named as the tutorial shows it)."""
        extra = ["--params", str(tmp_path / "my_bogie_set.toml")] if params else []
        result = subprocess.run(
            [sys.executable, "-m", "railsym.cli", *argv, *extra],
            capture_output=True,
            text=True,
            env=env,
            cwd=tmp_path,
            check=True,
        )
        return result.stdout.replace("numpy assembly)", "c assembly)")

    assert railsym("modes", "--model", "my_bogie", "--speed", "100") == modes_out
    assert (
        railsym("critical-speed", "--model", "my_bogie", "--speed-range", "20", "500")
        == critical_out
    )
    check_profile_section(text, profile_outs, tmp_path, env)
    ride = ["ride", "--model", "icf37", "--speed", "120", "--track", "erri-low"]
    assert railsym(*ride, params=False) == ride_out


def profile_commands(text):
    """Section 6's railsym commands with wheel and rail profiles, in order."""
    section = text[text.index("## 6. ") : text.index("## 7. ")]
    lines = [line for block in blocks(section, "sh") for line in block.splitlines()]
    return [shlex.split(line)[1:] for line in lines if "--wheel" in line]


def check_profile_section(text, outputs, tmp_path, env):
    """Section 6 as written: each profiles command, run where my_wheel.csv lies, prints
    the text block that follows it (the bogie with its own parameter set)."""
    commands = profile_commands(text)
    assert len(commands) == len(outputs) == 3
    for argv, expected in zip(commands, outputs, strict=True):
        if "my_bogie" in argv:
            argv = [*argv, "--params", str(tmp_path / "my_bogie_set.toml")]
        result = subprocess.run(
            [sys.executable, "-m", "railsym.cli", *argv],
            capture_output=True,
            text=True,
            env=env,
            cwd=tmp_path,
            check=True,
        )
        assert result.stdout == expected, " ".join(argv)
