"""The command line of what present/test_viewer.py checks through the library: its
options, exit codes, messages and the files it writes."""

import contextlib
import io
import json

import pytest
from conftest import embedded_data

from railsym.cli import main


def _run(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(argv)
    return code, out.getvalue(), err.getvalue()


def test_view_writes_one_page_with_the_speeds_asked_for(tmp_path):
    page = tmp_path / "pages" / "modes.html"
    code, out, err = _run(
        ["view", "--model", "wheelset_restrained", "--speed", "90", "--speeds", "50", "120",
         "--output", str(page), "--json"]
    )  # fmt: skip
    assert code == 0, err
    answer = json.loads(out)
    assert answer["page"] == str(page) and page.is_file()
    assert answer["speeds_km_h"] == [50.0, 90.0, 120.0]
    data = embedded_data(page.read_text())
    assert data["initial"] == 1 and len(data["speeds"]) == 3


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--points", "4"], "--points has no effect without --speed-range"),
        (["--output", "page.txt"], "the page is an HTML file"),
        (["--speeds", *map(str, range(10, 530, 10))], "at most 50"),
        (["--speeds", "100", "--speed-range", "50", "200"], "not allowed with"),
    ],
)
def test_view_refuses_bad_input_in_one_line(tmp_path, monkeypatch, argv, message):
    monkeypatch.chdir(tmp_path)
    code, _, err = _run(["view", "--model", "wheelset_restrained", *argv])
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err
    assert not list(tmp_path.iterdir())


def test_a_dry_run_writes_nothing(tmp_path):
    page = tmp_path / "out" / "modes.html"
    code, out, _ = _run(["--dry-run", "view", "--speed-range", "50", "300", "--output", str(page)])
    assert code == 0 and "dry run" in out
    assert not (tmp_path / "out").exists()
