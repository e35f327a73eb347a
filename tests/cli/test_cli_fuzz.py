"""Every option of every command, fed random strings, numbers and edge values: the command
answers with exit status 0 or 2 (a usage or input error in one line), never a traceback,
and leaves no file behind when it refuses (validation by kind, cli/options.py, not by a
list of the cases someone tried). The commands run with --dry-run, which checks every
input, model-dependent ones included, and stops; a second test runs cheap commands for
real on random parameter assignments."""

import argparse
import contextlib
import io

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from railsym.cli import build_parser, main
from railsym.cli.options import KINDS

#: What a command needs to run at all (its required options), with valid values.
REQUIRED = {
    "modes": ["--speed", "80"],
    "sweep": ["--parameter", "conicity", "--values", "0.1", "0.2"],
    "contact": ["--wheel", "S1002", "--rail", "60E1", "--gauge", "1435"],
    "conicity": ["--wheel", "S1002", "--rail", "60E1", "--gauge", "1435"],
    "tradeoff": [
        "--vary",
        "primary_longitudinal_stiffness=0.5:2x",
        "--curve",
        "R=600,cant=0,speed=80",
    ],  # fmt: skip
}
SKIP = {"-h", "--help", "--json", "--debug", "--quiet", "--dry-run", "--output"}

EDGES = [
    "",
    " ",
    "0",
    "-0",
    "-1",
    "1",
    "2",
    "0.5",
    "1e-300",
    "1e309",
    "-1e309",
    "nan",
    "inf",
    "-inf",
    "1,5",
    "80 km/h",
    "22 m/s",
    "5 MN/m",
    "abc",
    "=",
    "a=",
    "=1",
    "conicity=0.2",
    "conicity=-1",
    "conicity=nan",
    "primary_*=20%",
    "primary_*=200%",
    "x=1,2,3",
    "seat=1,2",
    "tcp://",
    "tcp://localhost:0",
    "local",
    "/",
    "/dev/null",
    ".",
    "..",
    "nonexistent.toml",
    "nonexistent.csv",
    "fra-4",
    "icf37",
    "wheelset_free",
    "*",
    "[",
    "1" * 400,
    "\x00",
    "é",
    "9" * 30,
    "-9" * 10,
]


def _commands():
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, command in sub.choices.items():
        for action in command._actions:
            flags = [f for f in action.option_strings if f.startswith("--")]
            if flags and flags[0] not in SKIP:
                yield name, flags[0], action


CASES = sorted({(name, flag) for name, flag, _ in _commands()})
NARGS = {(name, flag): action.nargs for name, flag, action in _commands()}
FLAGS = {(name, flag): action.nargs == 0 for name, flag, action in _commands()}

numbers = st.one_of(
    st.integers(min_value=-(10**12), max_value=10**12).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(min_value=-1e3, max_value=1e3).map(lambda x: f"{x:g}"),
)
texts = st.text(
    alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
    max_size=30,
)
values = st.one_of(st.sampled_from(EDGES), numbers, texts)


def _run(argv):
    """(exit status, stderr) of the CLI in this process; a traceback fails the test."""
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse's usage errors
            code = exc.code
    return code, err.getvalue()


def _nvalues(nargs):
    if nargs is None:
        return 1
    if isinstance(nargs, int):
        return nargs
    return 2 if nargs == "+" else 1


@pytest.mark.slow
@pytest.mark.parametrize("command, option", CASES, ids=[f"{c} {o}" for c, o in CASES])
@settings(
    max_examples=12,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(data=st.data())
def test_every_option_answers_cleanly(tmp_path, monkeypatch, command, option, data):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out"
    given_values = [] if FLAGS[(command, option)] else [
        data.draw(values) for _ in range(_nvalues(NARGS[(command, option)]))
    ]  # fmt: skip
    argv = ["--dry-run", command, *REQUIRED.get(command, [])]
    argv += (
        ["--output", str(out / "modes.html" if _writes_page(command) else out)]
        if _writes(command)
        else []
    )
    argv += [option, *given_values]
    code, err = _run(argv)
    assert code in (0, 2), (argv, code, err)
    assert "Traceback" not in err, err
    if not any(v.startswith("-") for v in given_values):  # argparse reads those as options
        assert "unrecognized arguments" not in err, err  # the test's own argv is valid
    if code == 2:
        lines = [line for line in err.splitlines() if line.strip()]
        assert len(lines) == 1 and lines[0].startswith("railsym"), err
    assert not out.exists(), f"{argv}: a dry run or a refused run wrote {out}"
    assert not list(tmp_path.iterdir()), f"{argv}: wrote {list(tmp_path.iterdir())}"


def _writes(command):
    """Whether a command has an output folder."""
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return any("--output" in a.option_strings for a in sub.choices[command]._actions)


def _writes_page(command):
    """Whether a command's --output is one HTML page (railsym view), not a folder."""
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    action = next(a for a in sub.choices[command]._actions if "--output" in a.option_strings)
    return action.type is KINDS["page"]


assignments = st.tuples(
    st.sampled_from(
        ["restraint_lateral_stiffness", "restraint_yaw_stiffness", "conicity", "wheelset_mass"]
    ),
    st.one_of(st.sampled_from(EDGES), numbers),
).map(lambda t: f"{t[0]}={t[1]}")


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(assignment=assignments, command=st.sampled_from(["modes", "critical-speed"]))
def test_real_runs_on_random_values_answer_cleanly(assignment, command):
    """Run for real on the restrained wheelset: a value is refused in one line (exit 2),
    or the analysis answers (0), or says in one line why it cannot (1: an unrestrained
    wheelset has no verdict)."""
    argv = [command, "--model", "wheelset_restrained", "--set", assignment]
    argv += ["--speed", "80"] if command == "modes" else []
    code, err = _run(argv)
    assert "Traceback" not in err
    assert code in (0, 1, 2), (argv, code, err)
    if code:
        assert len([line for line in err.splitlines() if line.strip()]) == 1, err
        if code == 1:
            assert err.startswith("railsym: analysis failed:"), err


def test_the_fuzz_covers_every_command():
    commands = {c for c, _ in CASES}
    assert {
        "modes",
        "critical-speed",
        "locus",
        "sweep",
        "ride",
        "study",
        "report",
        "view",
    } <= commands
    assert len(CASES) > 60
