"""The command line of what curving/test_dynamic_curving.py checks through the library: its
options, exit codes, messages and the files it writes."""

import json

import pytest
from conftest import TOML, axle_poses, run

import railsym
from railsym.curving.curve import SteadyCurve
from railsym.curving.steady import steady_curving
from railsym.nonlinear.system import NonlinearVehicle


def test_the_command_runs_through_a_curve(tmp_path, capsys):
    out = tmp_path / "out"
    code, _, err = run(capsys, "simulate", "--model", "wheelset_restrained", "--creep-law",
                       "linear", "--curve", "600", "--cant", "100", "--cant-base", "1750",
                       "--speed", "72", "--duration", "8", "--kick", "0", "--no-plots",
                       "--quiet", "--output", str(out))  # fmt: skip
    assert code == 0, err
    lines = (out / "histories.csv").read_text().splitlines()
    header = lines[0].split(",")
    last = dict(zip(header, map(float, lines[-1].split(",")), strict=True))
    assert last["curvature_1_m"] == pytest.approx(1 / 600) and last["cant_mm"] == 100
    assert last["layout_distance_m"] == pytest.approx(160.0)
    nonlinear = NonlinearVehicle(railsym.load("wheelset_restrained"), creep="linear")
    steady = steady_curving(nonlinear, SteadyCurve(600.0, 100.0, 20.0, "left", 1750.0))
    shift, _ = axle_poses(steady.vehicle, steady.q)
    assert last["wheelset.lateral_mm"] == pytest.approx(shift[0] * 1e3, rel=0.01)


def layout_csv(tmp_path, length_m=100.0):
    path = tmp_path / "layout.csv"
    path.write_text(f"distance_m,radius_m,cant_mm\n0,inf,0\n{length_m},inf,0\n")
    return str(path)


@pytest.mark.parametrize(
    "options, says",
    [
        (["--cant", "100"], "--cant has no effect without --curve or --layout"),
        (["--curve", "600"], "--curve needs --cant"),
        (["--curve", "100", "--cant", "0"], "--curve 100 m is sharper than the 150 m"),
        (["--curve", "600", "--cant", "100"], "--cant-base is needed"),
        (["--layout", "CSV"], "--cant-base is needed"),
        (["--layout", "CSV", "--cant-base", "1500"], "runs from 0 to 100 m; the run needs"),
        (["--layout", "CSV", "--cant-base", "1500", "--transition", "30"], "--transition"),
        (["--curve", "600", "--layout", "CSV"], "not allowed with argument"),
        (["--model", "bogie_rigid", "--curve", "600", "--cant", "0"], "own body"),
    ],
)
def test_bad_curve_input_is_one_line_exit_2_and_nothing_written(tmp_path, capsys, options,
                                                                says):  # fmt: skip
    options = [layout_csv(tmp_path) if o == "CSV" else o for o in options]
    model = [] if "--model" in options else ["--model", "wheelset_restrained"]
    out = tmp_path / "out"
    code, _, err = run(capsys, "simulate", *model, "--creep-law", "linear", *options,
                       "--duration", "10", "--output", str(out))  # fmt: skip
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2 and len(lines) == 1 and lines[0].startswith("railsym"), err
    assert says in lines[0]
    assert not out.exists()


def test_the_command_runs_over_a_toml_layout(tmp_path, capsys):
    path = tmp_path / "layout.toml"
    path.write_text(TOML)
    out = tmp_path / "out"
    code, text, err = run(capsys, "simulate", "--model", "wheelset_restrained", "--creep-law",
                          "linear", "--layout", str(path), "--speed", "72", "--duration", "8",
                          "--json", "--quiet", "--output", str(out))  # fmt: skip
    assert code == 0, err
    summary = json.loads(text)
    assert summary["layout"] == {"source": str(path), "from_m": 0.0, "to_m": 160.0}
    assert summary["kick"]["outcome"] is None
    assert (out / "curving.png").exists()
    lines = (out / "histories.csv").read_text().splitlines()
    last = dict(zip(lines[0].split(","), map(float, lines[-1].split(",")), strict=True))
    assert last["curvature_1_m"] == pytest.approx(-1 / 800) and last["cant_mm"] == 80
    assert last["wheelset.lateral_mm"] > 1.0  # a right curve's outer rail is the left one
    code, _, err = run(capsys, "simulate", "--model", "wheelset_restrained", "--creep-law",
                       "linear", "--layout", str(path), "--cant-base", "1500", "--output",
                       str(tmp_path / "other"))  # fmt: skip
    assert code == 2 and "cant_base_mm = 1750 in the file, 1500.0 given" in err
    assert not (tmp_path / "other").exists()
