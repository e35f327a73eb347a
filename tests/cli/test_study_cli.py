"""The command line of what studies/test_study.py checks through the library: its
options, exit codes, messages and the files it writes."""

import pytest
from conftest import interruptible


@pytest.mark.slow
def test_ctrl_c_on_a_dask_cluster_is_one_line(tmp_path):
    """Workers ignore Ctrl-C and the cluster shuts down quietly: one line, and how to
    resume (before: about 110 lines of Dask tracebacks)."""
    pytest.importorskip("dask.distributed")
    import signal
    import time

    out = tmp_path / "study"
    proc = interruptible(
        [
            *("study", "--model", "icf37", "--samples", "4000", "--vary", "primary_*=20%"),
            *("--scheduler", "local", "--workers", "2", "--output", str(out)),
        ]
    )
    # interrupt once the first chunk is written: the cluster is at work on the next ones
    csv = out / "study.csv"
    deadline = time.time() + 60
    while time.time() < deadline and proc.poll() is None:
        if csv.exists() and len(csv.read_text().splitlines()) > 1:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    lines = [x for x in err.strip().splitlines() if "cannot compile" not in x]  # no CC
    assert lines == ["railsym: interrupted; rerun the same command to resume"]


def test_study_command_writes_parquet(tmp_path):
    pytest.importorskip("pyarrow.parquet")
    import json

    from railsym.cli import main

    argv = ["study", "--model", "wheelset_restrained", "--samples", "3", "--quiet"]
    argv += ["--vary", "restraint_*=20%", "--format", "parquet", "--json"]
    assert main([*argv, "--output", str(tmp_path)]) == 0
    import pyarrow.parquet as pq

    assert pq.read_table(tmp_path / "study.parquet").num_rows == 3
    assert json.loads((tmp_path / "study.json").read_text())["rows"] == 3
