"""The command line of what present/test_progress.py checks through the library: its
options, exit codes, messages and the files it writes."""

import pytest
from conftest import needs_compiler, run

from railsym.present import progress


@needs_compiler
def test_the_bifurcation_command_off_a_terminal_says_each_few_orbits_where_it_is(
    tmp_path, capsys, monkeypatch
):
    """Each line's speed, amplitude and stability are those of that orbit in branch.csv."""
    monkeypatch.setattr(progress, "LINES_FROM_S", 0.0)
    out = tmp_path / "out"
    code, _, err = run(
        capsys,
        "bifurcation",
        "--model", "wheelset_restrained",
        "--creep-law", "linear",
        "--points", "40",
        "--start-amplitude", "1mm",
        "--output", str(out),
    )  # fmt: skip
    assert code == 0
    lines = err.splitlines()
    assert lines[0].startswith("railsym: branch: up to 40 orbits, about")
    rows = [r.split(",") for r in (out / "branch.csv").read_text().splitlines()[1:]]
    said = [line for line in lines if "/40 orbits: " in line]
    assert len(said) == len(range(2, len(rows), 2))
    for line in said:
        done = int(line.split("/40")[0].rsplit(" ", 1)[1])
        speed, size, _, stable, _ = rows[done - 1]
        stability = "stable" if stable == "1" else "unstable"
        assert f": {float(speed):.1f} km/h, {float(size):.3f} mm, {stability}; " in line
    assert lines[-1].startswith(f"railsym: branch: done, {len(rows)} orbits in")


@needs_compiler  # short on the compiled path
@pytest.mark.parametrize("quiet", [["--quiet"], []])
def test_a_short_bifurcation_writes_no_progress_on_stderr(tmp_path, capsys, quiet):
    code, _, err = run(
        capsys,
        *quiet,
        "bifurcation",
        "--model", "wheelset_restrained",
        "--creep-law", "linear",
        "--points", "5",
        "--start-amplitude", "1mm",
        "--output", str(tmp_path / "out"),
    )  # fmt: skip
    assert code == 0 and "railsym: branch" not in err
