"""The command line of what present/test_viewer_simulation.py checks through the library: its
options, exit codes, messages and the files it writes."""

import contextlib
import io
import json

from conftest import embedded_data, needs_compiler

from railsym.cli import main
from railsym.present import viewer


def _run(*argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


@needs_compiler
def test_simulate_view_writes_the_page_beside_the_runs_files(tmp_path):
    out = tmp_path / "run"
    code, text, err = _run(
        "simulate", "--model", "icf37", "--speed", "200", "--duration", "2", "--kick", "2mm",
        "--view", "--no-plots", "--json", "--quiet", "--output", str(out),
    )  # fmt: skip
    assert code == 0, err
    assert sorted(p.name for p in out.iterdir()) == [
        "histories.csv",
        "simulation.html",
        "summary.json",
    ]
    assert str(out / "simulation.html") in json.loads(text)["files"]
    history = embedded_data((out / "simulation.html").read_text())["history"]
    assert len(history["time_s"]) == 2 * viewer.FRAME_RATE_HZ + 1


def test_simulate_view_dry_run_writes_nothing(tmp_path):
    out = tmp_path / "run"
    code, text, _ = _run(
        "--dry-run", "simulate", "--model", "icf37", "--view", "--output", str(out)
    )
    assert code == 0 and "dry run" in text
    assert not out.exists()
