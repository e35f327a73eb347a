"""The command line of what nonlinear/test_en14363.py checks through the library: its
options, exit codes, messages and the files it writes."""

import json

import pytest
from conftest import needs_compiler, run

PROFILE_OPTIONS = ["--wheel", "S1002", "--rail", "60E1", "--gauge", "indian-broad",
                   "--flange-back", "1600"]  # fmt: skip


@needs_compiler
def test_simulate_reports_the_assessment_per_speed(tmp_path, capsys):
    """--json: per run its en14363 block (keys with units); printed: one line per speed;
    each speed's files in its own folder."""
    out = tmp_path / "out"
    argv = ["simulate", "--model", "icf37", "--duration", "4", "--kick", "5mm",
            *PROFILE_OPTIONS, "--no-plots", "--quiet", "--output", str(out)]  # fmt: skip
    code, text, err = run(capsys, *argv, "--speed", "200", "450", "--json")
    assert code == 0, err
    runs = json.loads(text)["runs"]
    assert [r["speed_km_h"][0] for r in runs] == [200.0, 450.0]
    assert [r["en14363"]["passes"] for r in runs] == [True, False]
    wheelset = runs[1]["en14363"]["wheelsets"][1]
    assert {"sum_Y_rms_max_kN", "limit_kN", "ratio", "passes", "static_wheel_load_kN"} <= set(
        wheelset
    )
    assert wheelset["ratio"] == pytest.approx(wheelset["sum_Y_rms_max_kN"] / wheelset["limit_kN"])
    frame = runs[1]["en14363"]["bogie_frames"][0]
    assert {"acceleration_rms_max_m_s2", "limit_m_s2", "bogie_mass_t"} <= set(frame)
    for kmh, summary in zip(("200", "450"), runs, strict=True):
        assert json.loads((out / f"{kmh}_km_h" / "summary.json").read_text()) == summary
    code, text, _ = run(capsys, *argv, "--speed", "200", "450")
    rows = [line.split() for line in text.splitlines() if line.split()[:1] in (["200"], ["450"])]
    assert [row[-1] for row in rows] == ["passes", "FAILS"]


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
