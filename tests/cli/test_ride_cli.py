"""The command line of what ride_quality/test_ride.py checks through the library: its
options, exit codes, messages and the files it writes."""

import json

import pytest
from conftest import run

import railsym
from railsym.cli import main
from railsym.ride_quality import response as ride
from railsym.units import KMH


def test_ride_command(tmp_path, capsys):
    out = tmp_path / "ride"
    assert (
        main(
            [
                "--quiet",
                "ride",
                "--model",
                "icf37",
                "--speed",
                "80",
                "--track",
                "fra-4",
                "--output",
                str(out),
            ]
        )
        == 0
    )
    text = capsys.readouterr().out
    assert "Sperling Wz" in text and "over front bogie" in text
    assert (out / "ride_psd.png").stat().st_size > 0
    header = (out / "ride_psd.csv").read_text().splitlines()[0]
    assert "(m/s^2)^2/Hz" in header
    assert (
        main(
            [
                "--quiet",
                "ride",
                "--speeds",
                "60",
                "120",
                "--step",
                "30",
                "--json",
                "--points",
                "seat=5,1,1.6",
                "--output",
                str(out),
            ]
        )
        == 0
    )
    record = json.loads(capsys.readouterr().out)
    assert [r["speed_km_h"] for r in record["results"]] == [60, 90, 120]
    assert record["results"][0]["points"][0]["name"] == "seat"
    assert (out / "ride.csv").read_text().count("\n") == 1 + 3 * 2


@pytest.mark.parametrize(
    "args, message",
    [
        (["--track", "fra-9"], "unknown track 'fra-9'"),
        (["--points", "seat=1,2"], "--points: point 'seat=1,2': expected NAME=x,y,z"),
        (["--band", "5", "1"], "frequency band must be 0 < low < high"),
        (["--speeds", "100", "50"], "--speeds: MIN must be below MAX"),
    ],
)
def test_ride_input_errors(tmp_path, capsys, args, message):
    try:
        code = main(["--quiet", "ride", *args, "--output", str(tmp_path / "out")])
    except SystemExit as usage:  # a value of the wrong kind: argparse's exit
        code = usage.code
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()  # nothing written


def test_ride_refuses_a_speed_where_the_linear_model_is_unstable(ride_coach, tmp_path, capsys):
    """Above the linear critical speed (icf37: 439.5 km/h) the response grows without
    bound: no PSD is a stationary one. The API, the CLI and the report refuse, naming the
    unstable mode and its growth rate."""
    with pytest.raises(railsym.UnstableError) as refused:
        ride.ride(ride_coach, 480 * KMH, "fra-4", count=50)
    assert refused.value.growth > 0 and "bogie frames lateral" in refused.value.mode
    assert "Re λ = +" in str(refused.value) and "480 km/h" in str(refused.value)
    code, out, err = run(
        capsys, "ride", "--model", "icf37", "--speed", "480", "--output", str(tmp_path / "a")
    )
    assert code == 1 and "unstable" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "a").exists()
    ride.ride(ride_coach, 420 * KMH, "fra-4", count=50)  # stable below: answered


def test_ride_against_speed_answers_the_stable_part_and_names_the_rest(tmp_path, capsys):
    out = tmp_path / "r"
    code, text, err = run(
        capsys, "--quiet", "ride", "--model", "icf37", "--speeds", "400", "460", "--step",
        "20", "--frequencies", "50", "--json", "--output", str(out),
    )  # fmt: skip
    record = json.loads(text)
    assert code == 1 and "no ride response at 440, 460 km/h" in err
    assert [r["speed_km_h"] for r in record["results"]] == [400, 420]
    assert [u["speed_km_h"] for u in record["unstable"]] == [440, 460]
    assert all(u["growth_1_s"] > 0 and u["mode"] for u in record["unstable"])
    rows = (out / "ride.csv").read_text().splitlines()[1:]
    assert {r.split(",")[0] for r in rows} == {"400", "420"}
    assert (out / "ride.png").stat().st_size > 0
    code, _, err = run(
        capsys, "ride", "--model", "icf37", "--speeds", "460", "480", "--step", "20",
        "--output", str(tmp_path / "none"),
    )  # fmt: skip
    assert code == 1 and "unstable" in err and not (tmp_path / "none").exists()


@pytest.mark.parametrize("point", ["seat=500,0,1.6", "seat=0,2,1.6", "seat=0,0,-0.1"])
def test_a_ride_point_lies_on_the_car_body(tmp_path, capsys, point):
    code, _, err = run(
        capsys, "ride", "--model", "icf37", "--points", point, "--output", str(tmp_path / "o")
    )
    assert code == 2 and "lies off the car body" in err and "21.337 m long" in err
    assert not (tmp_path / "o").exists()
