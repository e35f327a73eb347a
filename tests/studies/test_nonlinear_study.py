"""The nonlinear critical speed of every parameter set of a study (railsym study
--nonlinear, railsym.studies.nonlinear.FoldRows): each row's fold is the vehicle's, not
its ramp's (the whole branch from the Hopf point, or a fold found from another ramp, at
the row's values); the linear columns are the linear model's at those values; a study
resumes, extends, runs on workers and writes typed Parquet as the linear one does, and
never appends to a study of other settings. The restrained wheelset on S1002/60E1 at
1435 mm: its rows take a fraction of a second."""

import json

import pytest
from conftest import linear_critical_speed, needs_compiler, run, smoothed_branch, vehicle

from railsym.errors import ParameterError
from railsym.hunting.fold import fold_from_ramp
from railsym.hunting.hopf import hopf_point
from railsym.hunting.ramp import ramp
from railsym.nonlinear.system import Contact, Profiles
from railsym.studies import study
from railsym.studies.nonlinear import FoldRows
from railsym.units import KMH

pytestmark = needs_compiler

_STUDY = [
    "study", "--nonlinear", "--model", "wheelset_restrained", "--creep-law", "linear",
    "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard", "--speed-range", "5", "700",
]  # fmt: skip
CONTACT = Contact(
    profiles=Profiles("S1002", "60E1", "standard"),
    creep="linear",
    friction=None,
    surface=None,
    smoothing=1e-4,
)


def rows_of(path):
    import csv

    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def grid(tmp_path_factory):
    """A grid of three yaw stiffnesses (8 MN m/rad +/- 20 %) through the command."""
    out = tmp_path_factory.mktemp("grid")
    from railsym.cli import main

    code = main([*_STUDY, "--design", "grid", "--levels", "3", "--vary",
                 "restraint_yaw_stiffness=20%", "--output", str(out), "--quiet"])  # fmt: skip
    assert code == 0
    return out


def test_each_row_states_the_fold_of_its_own_vehicle(grid):
    """The middle row (the default set) is the whole branch's fold to 0.1 %; the outer
    rows the fold found from a ramp of another start, rate and kick at their value (a
    fold of the vehicle, not of the ramp), to the 1 km/h the issue asks of a fold (at
    9.6 MN m/rad they differ by 0.4 km/h, and the whole branch gives 179.6 against the
    row's 179.8 km/h: each interpolates the fold between its own orbits); every row's
    linear critical speed is the linear model's with the table's slopes at its value."""
    rows = rows_of(grid / "study.csv")
    assert [r["status"] for r in rows] == ["stated"] * 3
    stiffness = [float(r["restraint_yaw_stiffness"]) for r in rows]
    assert stiffness == pytest.approx([6.4e6, 8e6, 9.6e6])
    speeds = [float(r["nonlinear_critical_speed_km_h"]) for r in rows]
    assert speeds[1] == pytest.approx(smoothed_branch().nonlinear_critical_speed() / KMH, rel=1e-3)
    for r, k, v in zip(rows, stiffness, speeds, strict=True):
        nonlinear = CONTACT.on(vehicle("wheelset_restrained", restraint_yaw_stiffness=k))
        linear = linear_critical_speed(nonlinear)
        assert float(r["linear_critical_speed_zero_amplitude_km_h"]) == pytest.approx(
            linear / KMH, abs=0.01
        )
        hopf = hopf_point(nonlinear, linear)
        assert float(r["hopf_speed_km_h"]) == pytest.approx(hopf.speed / KMH, abs=0.01)
        assert r["hopf_lyapunov"] == "subcritical (order 3)" and int(r["fold_orbits"]) < 20
        if k == 8e6:
            continue
        other = ramp(nonlinear, start_speed=0.7 * hopf.speed, end_speed=0.25 * hopf.speed,
                     rate=3 * KMH, kick=3e-3)  # fmt: skip
        fold = fold_from_ramp(nonlinear, hopf, other).nonlinear_critical_speed()
        assert v == pytest.approx(fold / KMH, abs=1.0)
    assert speeds[0] < speeds[1] < speeds[2] < min(float(r["hopf_speed_km_h"]) for r in rows)
    record = json.loads((grid / "study.json").read_text())
    assert record["nonlinear"]["contact"]["creep"] == "linear"


def test_a_nonlinear_study_is_not_appended_to_another(grid, capsys):
    """The linear study (its columns), or the nonlinear one at another smoothing or ramp
    rate (its record), in the same folder: refused in one line, the table untouched."""
    before = (grid / "study.csv").read_text()
    common = ["--design", "grid", "--levels", "3", "--vary", "restraint_yaw_stiffness=20%",
              "--output", str(grid)]  # fmt: skip
    linear = ["study", "--model", "wheelset_restrained", "--speed-range", "5", "700"]
    for argv, words in (
        ([*linear, *common], "has other columns: not this study"),
        ([*_STUDY, *common, "--contact-smoothing", "0.05"], "holds a different study"),
        ([*_STUDY, *common, "--ramp-rate", "2"], "holds a different study"),
    ):
        code, _, err = run(capsys, *argv)
        assert code == 2 and words in err, argv
        assert len(err.strip().splitlines()) == 1
    code, _, err = run(capsys, *_STUDY[:-2], "5", "600", *common)
    assert code == 2 and "--speed-range 5 700" in err
    code, out, _ = run(capsys, *_STUDY, *common)  # the same study: nothing left to run
    assert code == 0 and "(0 run now, 3 already there)" in out
    assert (grid / "study.csv").read_text() == before
    speeds = [float(r["nonlinear_critical_speed_km_h"]) for r in rows_of(grid / "study.csv")]
    least = min(speeds)
    said = f"lowest nonlinear critical speed: {least:.1f} km/h, row {speeds.index(least)} (3 of 3"
    assert said in out


def test_a_nonlinear_study_extends_and_runs_on_workers(tmp_path):
    """Two Monte Carlo rows, extended to three, equal three run at once on two worker
    processes, row by row and byte for byte."""
    wheelset = vehicle("wheelset_restrained")
    variation = study.parse_variation(["restraint_yaw_stiffness=15%"], wheelset.model)
    evaluate = FoldRows(contact=CONTACT, speed_range=(5 * KMH, 700 * KMH))

    def plan(samples):
        return study.design(wheelset, "monte-carlo", variation, samples=samples, seed=4)

    path, _ = study.run(wheelset, plan(2), tmp_path / "one", evaluate=evaluate, chunk=1)
    _, done = study.run(wheelset, plan(3), tmp_path / "one", evaluate=evaluate, chunk=1)
    pooled, _ = study.run(wheelset, plan(3), tmp_path / "two", evaluate=evaluate, workers=2)
    assert done == 1 and path.read_text() == pooled.read_text()
    assert [r["status"] for r in rows_of(path)] == ["stated"] * 3


@pytest.mark.slow
def test_a_nonlinear_study_on_a_dask_local_cluster_equals_the_serial_one(tmp_path):
    """The row evaluator (contact, search, speed range) pickled to Dask workers gives the
    same rows, byte for byte."""
    pytest.importorskip("dask.distributed")
    wheelset = vehicle("wheelset_restrained")
    variation = study.parse_variation(["restraint_yaw_stiffness=15%"], wheelset.model)
    plan = study.design(wheelset, "grid", variation, levels=2)
    evaluate = FoldRows(contact=CONTACT, speed_range=(5 * KMH, 700 * KMH))
    a, _ = study.run(wheelset, plan, tmp_path / "serial", evaluate=evaluate)
    b, _ = study.run(wheelset, plan, tmp_path / "dask", evaluate=evaluate, scheduler="local",
                     workers=2)  # fmt: skip
    assert a.read_text() == b.read_text() and a.read_text().count(",stated,") == 2


def test_the_parquet_table_types_the_nonlinear_columns(tmp_path):
    """Floats, an int orbit count and text; a row whose linear model has no Hopf point in
    the range says so, its speeds null."""
    pq = pytest.importorskip("pyarrow.parquet")
    wheelset = vehicle("wheelset_restrained")
    variation = study.parse_variation(["restraint_yaw_stiffness=5000000:8000000"], wheelset.model)
    plan = study.design(wheelset, "oat", variation, levels=2)
    evaluate = FoldRows(contact=CONTACT, speed_range=(5 * KMH, 450 * KMH))
    folder, _ = study.run(wheelset, plan, tmp_path, evaluate=evaluate, table="parquet")
    table = pq.read_table(folder)
    types = {f.name: str(f.type) for f in table.schema}
    assert types["fold_orbits"] == "int64" and types["status"] == "string"
    assert types["nonlinear_critical_speed_km_h"] == "double"
    rows = table.to_pylist()
    assert [r["status"] for r in rows] == ["no Hopf point", "stated", "no Hopf point"]
    assert rows[0]["nonlinear_critical_speed_km_h"] is None and "450" in rows[0]["reason"]
    assert isinstance(rows[1]["fold_orbits"], int)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--vary", "restraint_yaw_stiffness=20%", "--kick", "2mm"], "--kick has no effect "
         "without --nonlinear"),
        (["--nonlinear", "--vary", "restraint_yaw_stiffness=20%"], "needs the profiles"),
        (["--nonlinear", "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard",
          "--creep-law", "linear", "--vary", "conicity=0.1:0.2"],
         "conicity: it comes from the profiles"),
        (["--nonlinear", "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard",
          "--vary", "restraint_yaw_stiffness=20%"], "no wheel load"),
        (["--nonlinear", "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard",
          "--creep-law", "linear", "--amplitude", "2", "--vary", "restraint_yaw_stiffness=20%"],
         "--amplitude has no effect"),
        (["--nonlinear", "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard",
          "--creep-law", "linear", "--ramp-rate", "0", "--vary", "restraint_yaw_stiffness=20%"],
         "ramp rate"),

    ],
)  # fmt: skip
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys, argv, words):
    out = tmp_path / "out"
    code, _, err = run(capsys, "study", "--model", "wheelset_restrained", *argv,
                       "--output", str(out))  # fmt: skip
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1, err
    assert not out.exists()


def test_a_linear_study_resumed_over_another_speed_range_is_refused(tmp_path):
    wheelset = vehicle("wheelset_restrained")
    variation = study.parse_variation(["restraint_*=10%"], wheelset.model)
    plan = study.design(wheelset, "monte-carlo", variation, samples=2)
    study.run(wheelset, plan, tmp_path)
    wider = study.LinearRows((5 * KMH, 600 * KMH))
    with pytest.raises(ParameterError, match="resume it with --speed-range 5 400"):
        study.run(wheelset, plan, tmp_path, evaluate=wider)


def test_polachs_law_is_refused_before_any_row(tmp_path, capsys):
    """Its steady state has no Hopf point (not differentiable at zero creepage): the
    study says so in one line before any row, instead of one failed row per set."""
    out = tmp_path / "out"
    code, _, err = run(capsys, "study", "--model", "icf37", "--nonlinear", "--wheel", "S1002",
                       "--rail", "60E1", "--gauge", "indian-broad", "--creep-law", "polach",
                       "--vary", "secondary_lateral_damping=10%", "--output", str(out))  # fmt: skip
    assert code == 2 and "not differentiable at zero creepage" in err
    assert len(err.strip().splitlines()) == 1 and not out.exists()
