"""Linear critical speed, tracked root loci, sensitivity and calibration."""

import json

import numpy as np
import pytest
from conftest import load, vehicle

import railsym
from railsym.linear import stability
from railsym.linear.locus import mac, root_locus
from railsym.linear.modal import Mode
from railsym.linear.sensitivity import sensitivity, sweep
from railsym.linear.stability import critical_speed
from railsym.present.tables import locus_csv
from railsym.studies.calibration import Calibration, Free, Target, calibrate
from railsym.units import KMH
from railsym.vehicle.parameters import parse_scale
from railsym.vehicle.spectrum import Kind, Spectrum, Stability, state_matrix

SOFT_COACH = {"track_ballast_lateral_stiffness": 5e6, "primary_longitudinal_stiffness": 1e6}


def dense_scan(coach, low_kmh, high_kmh, step_kmh=0.1):
    """Independent check: first speed of a plain scan with an eigenvalue of Re > 0 (A
    formed from M, C, K at each speed)."""
    for v in np.arange(low_kmh, high_kmh + step_kmh / 2, step_kmh):
        if np.linalg.eigvals(state_matrix(*coach.matrices(v * KMH))).real.max() > 0:
            return v
    return None


def test_restrained_wheelset_agrees_with_dense_scan():
    coach = vehicle("wheelset_restrained")
    result = critical_speed(coach)
    coarse = dense_scan(coach, 5, 400, 2.0)
    scan = dense_scan(coach, coarse - 2.0, coarse, 0.1)
    assert result.critical_speed / KMH == pytest.approx(scan, abs=0.1)
    assert result.mode.hunting_kind == "secondary" and result.mode.name == "wheelset lateral-yaw"
    assert result.status == (
        "stable up to 395.9 km/h, unstable from there to the end of the range (400 km/h)"
    )
    assert result.secondary.speed == pytest.approx(result.critical_speed, abs=0.01 * KMH)
    assert result.primary is None
    data = result.as_dict()
    assert data["label"] == "linear critical speed" and data["kind"] == "secondary"
    assert data["linear_critical_speed_km_h"] == pytest.approx(395.9, abs=0.1)
    assert data["mode"] == "wheelset lateral-yaw"


def test_coach_agrees_with_dense_scan():
    coach = vehicle("icf37", **SOFT_COACH)
    result = critical_speed(coach, speed_range=(5 * KMH, 450 * KMH))
    coarse = dense_scan(coach, 5, 450, 2.0)
    scan = dense_scan(coach, coarse - 2.0, coarse, 0.1)
    assert result.critical_speed / KMH == pytest.approx(scan, abs=0.1)
    assert result.mode.hunting_kind == "secondary"
    assert "bogie" in result.mode.name


def test_stable_over_the_whole_range():
    result = critical_speed(vehicle("wheelset_restrained"), speed_range=(5 * KMH, 300 * KMH))
    assert result.status == "stable over the whole range" and result.critical_speed is None
    assert result.as_dict()["linear_critical_speed_km_h"] is None


def test_unstable_at_every_speed():
    result = critical_speed(vehicle("wheelset_free"))
    assert result.unstable_at_start and result.critical_speed is None
    assert result.unstable_from == pytest.approx(5 * KMH)
    assert result.status == (
        "unstable over the whole range, already at 5 km/h (the lowest speed examined)"
    )


class _Window:
    """A stand-in vehicle: one mode, unstable between 50 and 80 m/s only."""

    name = "bogie_rigid"
    parameter_set = "synthetic"

    def check_restrained(self, v):
        pass

    def growth(self, v, kind=None):
        if kind is Kind.PRIMARY:
            return -1.0  # the one mode is a running-gear (secondary) mode
        return -(v - 50.0) * (v - 80.0) * 0.01

    def spectrum(self, v, vectors=False):
        g = self.growth(v)
        return Spectrum(v, np.array([complex(g, 20.0), complex(g, -20.0)]), 1e-12)

    def modes(self, v):
        g = self.growth(v)
        stability = Stability.UNSTABLE if g > 0 else Stability.STABLE
        return (Mode(complex(g, 20.0), 3.2, -g / 20, "bogie lateral", "b.y", 0.0, stability),)

    def least_damping(self, v):
        return 0.1


def test_mode_that_restabilises(monkeypatch):
    """A synthetic growth rate (no blocks to prove steps on): the grid alone."""
    monkeypatch.setattr(stability, "_modes", lambda window, v: window.modes(v))
    result = critical_speed(_Window(), speed_range=(10.0, 120.0), step=1.0, validated=False)
    assert [round(c.speed, 3) for c in result.crossings] == [50.0, 80.0]
    assert [c.onset for c in result.crossings] == [True, False]
    assert [(round(i.low, 2), round(i.high, 2), i.stable) for i in result.intervals] == [
        (10.0, 50.0, True),
        (50.0, 80.0, False),
        (80.0, 120.0, True),
    ]
    assert (
        result.status == "stable 36.0-180.0 km/h; unstable 180.0-288.0 km/h; stable "
        "288.0-432.0 km/h"
    )
    assert result.critical_speed == pytest.approx(50.0, abs=0.01 * KMH)
    assert result.secondary.speed == pytest.approx(50.0, abs=0.01 * KMH)


def test_damping_threshold_speed():
    coach = vehicle("wheelset_restrained")
    result = critical_speed(coach, damping_threshold=0.05)
    assert coach.least_damping(result.threshold_speed) == pytest.approx(0.05, abs=1e-4)
    assert result.threshold_speed < result.critical_speed


def test_mac():
    a = np.random.default_rng(0).normal(size=(6, 3)) + 1j
    m = mac(a, a * (2 - 1j))
    np.testing.assert_allclose(np.diag(m), 1.0)
    assert np.all(m <= 1 + 1e-12)


def test_tracked_locus_is_continuous_and_follows_the_critical_mode():
    coach = vehicle("icf37", **SOFT_COACH)
    speeds = np.linspace(100, 450, 141) * KMH
    locus = root_locus(coach, speeds)
    j = locus.least_stable_mode()
    lam = locus.eigenvalues[:, j]
    steps = np.abs(np.diff(lam))
    assert steps.max() < 5 * np.median(steps) + 1e-9  # no jump to another mode
    crit = critical_speed(coach, speed_range=(100 * KMH, 450 * KMH))
    k = np.searchsorted(speeds, crit.critical_speed)
    assert lam.real[k - 1] < 0 < lam.real[k]
    assert abs(abs(lam.imag[k]) / (2 * np.pi) - crit.mode.frequency_hz) < 0.05
    assert locus_csv(locus).startswith("speed_km_h,mode_index,mode_name,branch")


def test_locus_names_agree_with_modes_at_every_speed():
    """Each point of a branch carries the name `modes` gives at that speed (before, a
    branch kept the name of one end: at 80 km/h the 2 Hz wheelset kinematic branch was
    drawn as 'car body yaw', and the real 0.86 Hz car-body yaw as 'car body yaw (2)')."""
    coach = vehicle("icf37")
    speeds = np.array([40.0, 80.0, 300.0]) * KMH
    locus = root_locus(coach, speeds)

    def key(lam):
        return round(lam.real, 5), round(lam.imag, 5)

    for k, v in enumerate(speeds):
        named = sorted((key(m.eigenvalue), m.name) for m in railsym.modes(coach, v).modes)
        here = zip(locus.eigenvalues[k], locus.point_names[k], strict=True)
        assert sorted((key(lam), name) for lam, name in here) == named
    k = 1
    yaw = [j for j in locus.upper_modes() if locus.point_names[k, j] == "car body yaw"]
    assert len(yaw) == 1
    assert abs(locus.eigenvalues[k, yaw[0]].imag) / (2 * np.pi) == pytest.approx(0.86, abs=0.05)
    for j in locus.upper_modes():
        assert locus.label(j).endswith(" km/h)")  # a branch says where it was named


def test_sensitivity_signs_and_scaling():
    model = load("wheelset_restrained")
    result = sensitivity(
        vehicle("wheelset_restrained"),
        ["restraint_yaw_stiffness", "wheelset_mass"],
        speed_range=(5 * KMH, 800 * KMH),
    )
    rows = {r.parameter: r for r in result.rows}
    assert rows["restraint_yaw_stiffness"].elasticity > 0  # stiffer yaw restraint: faster
    assert rows["wheelset_mass"].elasticity < 0
    factors = parse_scale(["restraint_*=-25%"], model)
    assert factors == {"restraint_lateral_stiffness": 0.75, "restraint_yaw_stiffness": 0.75}


def test_conicity_sweep_lowers_the_critical_speed():
    result = sweep(
        vehicle("wheelset_restrained"),
        "conicity",
        [0.15, 0.25, 0.35],
        speed_range=(5 * KMH, 800 * KMH),
    )
    speeds = [r["linear_critical_speed_km_h"] for r in result.rows]
    assert speeds[0] > speeds[1] > speeds[2]


def test_calibration_recovers_known_parameters():
    model = load("wheelset_restrained")
    base = model.default_parameters()
    truth = base.with_values(
        {"restraint_lateral_stiffness": 3.0e6, "restraint_yaw_stiffness": 6.0e6}
    )
    from railsym.studies.calibration import evaluate

    probe = [
        Target("frequency", 1.0, 100.0, "wheelset.y", "lateral"),
        Target("critical_speed", 100.0, label="critical"),
    ]
    f_true, v_true = (r.reached for r in evaluate(railsym.Vehicle(model, truth), probe))
    cal = Calibration(
        "synthetic",
        model.name,
        base.name,
        "out",
        "",
        [
            Target("frequency", f_true, 100.0, "wheelset.y", "lateral"),
            Target("critical_speed", v_true, label="critical"),
        ],
        [
            Free("restraint_lateral_stiffness", 1e6, 1e7, "test"),
            Free("restraint_yaw_stiffness", 1e6, 1e8, "test"),
        ],
    )
    result = calibrate(railsym.Vehicle(model, base), cal, samples=4, starts=1)
    assert all(t.met for t in result.targets)
    assert result.params["restraint_lateral_stiffness"] == pytest.approx(3.0e6, rel=0.01)
    assert result.params["restraint_yaw_stiffness"] == pytest.approx(6.0e6, rel=0.01)
    record = result.as_dict()
    assert json.loads(json.dumps(record)) == record  # a plain-data record, as written to JSON
    assert record["all_met"] and [t["met"] for t in record["targets"]] == [True, True]
    assert record["fitted"]["restraint_lateral_stiffness"]["fitted"] == pytest.approx(
        3.0e6, rel=0.01
    )


def test_unmet_targets_are_reported_not_forced():
    model = load("wheelset_restrained")
    base = model.default_parameters()
    cal = Calibration(
        "impossible",
        model.name,
        base.name,
        "out",
        "",
        [Target("frequency", 50.0, 100.0, "wheelset.y", "lateral")],
        [Free("restraint_lateral_stiffness", 1e6, 1e7, "test")],
    )
    result = calibrate(railsym.Vehicle(model, base), cal, samples=2, starts=1)
    assert not result.targets[0].met
    assert result.at_bounds == ["restraint_lateral_stiffness"]


def test_study_with_two_workers_equals_serial(tmp_path):
    from railsym.studies import study

    coach = vehicle("icf37")
    plan = study.design(
        coach, "oat", study.parse_variation(["conicity=0.1:0.3"], coach.model), levels=3
    )
    a, _ = study.run(coach, plan, tmp_path / "serial")
    b, _ = study.run(coach, plan, tmp_path / "pool", workers=2)
    assert a.read_text() == b.read_text()


@pytest.mark.slow
def test_study_on_a_dask_local_cluster_equals_the_local_run(tmp_path):
    pytest.importorskip("dask.distributed")
    from railsym.studies import study

    coach = vehicle("icf37")
    plan = study.design(
        coach,
        "monte-carlo",
        study.parse_variation(["secondary_*=20%"], coach.model),
        samples=6,
        seed=3,
    )
    a, _ = study.run(coach, plan, tmp_path / "local")
    b, _ = study.run(coach, plan, tmp_path / "dask", scheduler="local", workers=2, chunk=3)
    assert a.read_text() == b.read_text()


def test_swept_values_are_in_model_units_and_checked_before_any_run():
    """A sweep's values (railsym.linear.sensitivity.swept_values): typed ones with their
    unit converted, --percent's nine about the vehicle's value, a value outside the
    parameter's domain refused by name before anything runs."""
    from railsym.errors import ParameterError
    from railsym.linear.sensitivity import swept_values

    wheelset = vehicle("wheelset_restrained")
    assert swept_values(wheelset, "restraint_lateral_stiffness", ["5 MN/m", 2e6]) == [5e6, 2e6]
    around = swept_values(wheelset, "conicity", percent=10)
    base = wheelset["conicity"]
    assert len(around) == 9
    assert around[0] == pytest.approx(0.9 * base) and around[-1] == pytest.approx(1.1 * base)
    with pytest.raises(ParameterError, match="sweep: parameter 'conicity' = -1"):
        swept_values(wheelset, "conicity", [0.1, -1])


def test_a_critical_speed_found_without_a_damping_threshold_prints_its_text():
    """The text of a result without a threshold (the library's default) has the verdict
    and no line about damping below a threshold that was never asked for; with one, it
    has that line (the text once failed on the missing threshold)."""
    coach = vehicle("icf37")
    plain = critical_speed(coach, speed_range=(5 * KMH, 400 * KMH)).text()
    assert "status:" in plain and "least damping ratio" not in plain
    asked = critical_speed(coach, speed_range=(5 * KMH, 400 * KMH), damping_threshold=0.05)
    assert "least damping ratio (lateral modes below 20 Hz) below 0.05:" in asked.text()
