"""The command line of what linear/test_stability.py checks through the library: its
options, exit codes, messages and the files it writes."""

import pytest


@pytest.mark.slow
def test_study_resumes_after_a_kill(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    args = [
        sys.executable,
        "-m",
        "railsym.cli",
        "--quiet",
        "study",
        "--model",
        "icf37",
        "--samples",
        "40",
        "--chunk",
        "4",
        "--vary",
        "primary_*=20%",
        "--vary",
        "conicity=0.1:0.3",
    ]
    full = tmp_path / "full"
    subprocess.run(args + ["--output", str(full)], check=True, capture_output=True)
    broken = tmp_path / "broken"
    proc = subprocess.Popen(
        args + ["--output", str(broken)], stdout=subprocess.PIPE, stderr=subprocess.PIPE
    )
    csv_path = broken / "study.csv"
    deadline = time.time() + 60
    while time.time() < deadline:  # kill once some, not all, chunks are written
        if csv_path.exists() and len(csv_path.read_text().splitlines()) >= 9:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    written = csv_path.read_bytes().count(b"\n") - 1  # complete rows after the header
    assert 0 < written < 40
    result = subprocess.run(
        args + ["--output", str(broken)], check=True, capture_output=True, text=True
    )
    assert f"40 rows ({40 - written} run now, {written} already there)" in result.stdout
    assert csv_path.read_text() == (full / "study.csv").read_text()


def test_the_sweep_table_prints_every_window_the_csv_has_and_the_files(tmp_path, capsys):
    """icf37's paper fit on S1002/60E1 at 1 mm amplitude is stable again from 389.6 km/h
    to the end of the range (the library's answer: tests/contact/test_contact_linear.py):
    the printed row says so, as the CSV does, and the files are listed."""
    from conftest import PAPER_FIT, run

    out = tmp_path / "s"
    code, text, _ = run(capsys, "sweep", "--model", "icf37", "--wheel", "S1002", "--rail",
                        "60E1", "--gauge", "indian-broad", "--amplitudes", "1", "--output",
                        str(out), "--quiet", "--params", PAPER_FIT)  # fmt: skip
    row = next(line for line in text.splitlines() if line.strip().startswith("1 "))
    assert code == 0 and "stable again 389.6-400.0 km/h" in row
    assert "stable again 389.6-400.0 km/h" in (out / "sweep.csv").read_text()
    assert str(out / "sweep.csv") in text and str(out / "sweep.png") in text
