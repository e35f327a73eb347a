"""The command line of what studies/test_calibration.py checks through the library: its
options, exit codes, messages and the files it writes."""

import json
import tomllib

from railsym.cli import main


def test_inverse_study_command_on_a_reduced_target_set(tmp_path, capsys):
    """`railsym calibrate` on two car-body targets with wide bounds writes the inferred
    set (each fitted value marked as inferred, with its physical range), the summary
    table, the JSON record and the trade-off figure."""
    spec = tmp_path / "reduced.toml"
    spec.write_text("""[calibration]
name = "reduced"
model = "icf37"
base = "icf_gs_loaded"
output = "reduced_inferred"
tolerance = 0.05
inferred = true

[[target]]
kind = "frequency"
label = "car body bounce"
coordinate = "car_body.z"
speed_km_h = 80.0
value = 0.65

[[target]]
kind = "frequency"
label = "car body pitch"
coordinate = "car_body.pitch"
speed_km_h = 80.0
value = 0.69

[[published]]
kind = "complex_pairs"
label = "complex pairs"
speed_km_h = 80.0
value = 15

[tradeoff]
x = "car body bounce"
y = "car body pitch"
values = [0.6, 0.7]

[[free]]
parameter = "secondary_vertical_stiffness"
low = 2e4
high = 4e6
physical_low = 1.5e5
physical_high = 6e5
reason = "test"

[[free]]
parameter = "car_body_pitch_inertia"
low = 2e5
high = 1e7
physical_low = 1e6
physical_high = 1.8e6
reason = "test"
""")
    out = tmp_path / "out"
    args = ["--quiet", "calibrate", "--calibration", str(spec), "--samples", "2"]
    assert main([*args, "--starts", "1", "--conflicts", "--output", str(out), "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["all_met"] and [t["met"] for t in record["targets"]] == [True, True]
    assert record["checks"][0]["label"] == "complex pairs" and not record["checks"][0]["met"]
    assert "conflicts" not in record  # nothing unmet, nothing searched
    assert [round(r["x"], 2) for r in record["tradeoff"]] == [0.6, 0.7]
    written = tomllib.loads((out / "reduced_inferred.toml").read_text())
    value = written["parameters"]["secondary_vertical_stiffness"]
    assert value["basis"] == "inferred" and "not data" in value["source"]
    summary = (out / "calibration.md").read_text()
    assert "| car body bounce (80 km/h) | 0.65 Hz |" in summary
    assert "| complex pairs | 15 |" in summary and (out / "tradeoff.png").stat().st_size > 0
    assert json.loads((out / "calibration.json").read_text())["all_met"]


def test_the_calibrate_command_says_which_values_the_targets_identify(tmp_path, capsys):
    """`railsym calibrate` prints the rank and each value's status, and writes them to
    calibration.md and calibration.json."""
    spec = tmp_path / "identify.toml"
    spec.write_text("""[calibration]
name = "identify"
model = "icf37"
base = "icf_gs_loaded"
output = "identify_fitted"

[[target]]
kind = "frequency"
label = "car body bounce"
coordinate = "car_body.z"
speed_km_h = 80.0
value = 0.9

[[free]]
parameter = "secondary_vertical_stiffness"
low = 1e5
high = 2e6
reason = "test"

[[free]]
parameter = "track_ballast_lateral_stiffness"
low = 5e6
high = 2e8
reason = "test"
""")
    out = tmp_path / "out"
    args = ["--quiet", "calibrate", "--calibration", str(spec), "--samples", "1"]
    assert main([*args, "--starts", "1", "--output", str(out)]) == 0
    text = capsys.readouterr().out
    assert "identifiability: rank 1 of 2" in text
    assert "  secondary_vertical_stiffness: identified by car body bounce" in text
    assert "  track_ballast_lateral_stiffness: not identified: no fitted target moves" in text
    summary = (out / "calibration.md").read_text()
    assert "## Which values the targets identify" in summary
    section = summary.split("## Which values the targets identify")[1].splitlines()
    row = next(r for r in section if r.startswith("| track_ballast_lateral_"))
    assert "| 5e+06 – 2e+08 | no | NO | not identified: no fitted target moves" in row
    record = json.loads((out / "calibration.json").read_text())["identifiability"]
    assert record["rank"] == 1 and record["parameters"][1] == "track_ballast_lateral_stiffness"
    assert record["values"]["track_ballast_lateral_stiffness"]["identified"] is False
