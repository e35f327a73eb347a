"""The command line of what nonlinear/test_en14363.py checks through the library: its
options, exit codes, messages and the files it writes."""

import json

import pytest
from conftest import (
    EN14363_DURATION_S,
    EN14363_KICK_M,
    EN14363_KMH,
    EN14363_OPTIONS,
    needs_compiler,
    run,
)

from railsym.nonlinear.assessment import assess

PROFILE_OPTIONS = ["--wheel", "S1002", "--rail", "60E1", "--gauge", "indian-broad",
                   "--flange-back", "1600"]  # fmt: skip


@needs_compiler
def test_simulate_reports_the_assessment_per_speed(tmp_path, capsys, en14363_runs):
    """--json: per run its en14363 block, the library's assessment of the same run (its
    verdicts are tests/nonlinear/test_en14363.py's: passes at 200 km/h, fails at 450);
    printed: one line per speed; each speed's files in its own folder."""
    out = tmp_path / "out"
    argv = ["simulate", *EN14363_OPTIONS, "--duration", f"{EN14363_DURATION_S:g}", "--kick",
            f"{EN14363_KICK_M * 1e3:g}mm", "--no-plots", "--quiet", "--output", str(out),
            "--speed", *(f"{v:g}" for v in EN14363_KMH)]  # fmt: skip
    code, text, err = run(capsys, *argv, "--json")
    assert code == 0, err
    runs = json.loads(text)["runs"]
    assert [r["speed_km_h"][0] for r in runs] == list(EN14363_KMH)
    for kmh, summary in zip(EN14363_KMH, runs, strict=True):
        assert summary["en14363"] == json.loads(json.dumps(assess(en14363_runs[kmh]).as_dict()))
        assert json.loads((out / f"{kmh:g}_km_h" / "summary.json").read_text()) == summary
    wheelset = runs[1]["en14363"]["wheelsets"][1]
    assert {"sum_Y_rms_max_kN", "limit_kN", "ratio", "passes", "static_wheel_load_kN"} <= set(
        wheelset
    )
    frame = runs[1]["en14363"]["bogie_frames"][0]
    assert {"acceleration_rms_max_m_s2", "limit_m_s2", "bogie_mass_t"} <= set(frame)
    code, text, _ = run(capsys, *argv)
    rows = [line.split() for line in text.splitlines() if line.split()[:1] in (["200"], ["450"])]
    verdicts = ["passes" if r["en14363"]["passes"] else "FAILS" for r in runs]
    assert [row[-1] for row in rows] == verdicts


@needs_compiler
def test_a_run_too_short_to_assess_says_so(tmp_path, capsys):
    """30 km/h for 2 s is 16.7 m of track: the run stands, its assessment says why not."""
    code, text, err = run(capsys, "simulate", "--model", "icf37", "--speed", "30",
                          "--duration", "2", "--no-plots", "--quiet", "--json",
                          "--output", str(tmp_path / "out"))  # fmt: skip
    assert code == 0, err
    found = json.loads(text)["en14363"]
    assert found["assessed"] is False and "16.7 m" in found["reason"]


@pytest.mark.parametrize(
    ("speeds", "says"),
    [
        (["100", "100"], "--speed 100 km/h given twice"),
        ([str(v) for v in range(100, 190, 10)], "--speed takes at most 8 speeds, got 9"),
    ],
)
def test_bad_speeds_are_one_line_and_nothing_written(tmp_path, capsys, speeds, says):
    out = tmp_path / "out"
    code, _, err = run(capsys, "simulate", "--model", "icf37", "--speed", *speeds,
                       "--output", str(out))  # fmt: skip
    assert code == 2 and says in err and len(err.strip().splitlines()) == 1
    assert not out.exists()
