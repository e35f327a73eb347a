"""The command line of what present/test_hunting_report.py checks through the library: its
options, exit codes, messages and the files it writes."""

from conftest import run


def test_report_nonlinear_needs_profiles(tmp_path, capsys):
    code, out, err = run(
        capsys, "report", "--model", "icf37", "--nonlinear", "--output", str(tmp_path / "r")
    )
    assert code == 2 and "needs profiles" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "r").exists()
