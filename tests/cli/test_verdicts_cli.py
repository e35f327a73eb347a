"""The command line of what linear/test_verdicts.py checks through the library: its
options, exit codes, messages and the files it writes."""

import json

import pytest
from conftest import PAPER_FIT, run, vehicle

import railsym
from railsym.linear.stability import critical_speed
from railsym.units import KMH


def test_divergence_is_not_hunting(capsys):
    """Without the contact half-distance the coach has a real positive eigenvalue: a
    static instability, not primary hunting at 0 Hz."""
    result = critical_speed(vehicle("icf37", contact_half_distance=0))
    assert result.unstable_at_start and result.critical_speed is None
    assert result.mode.instability == "divergence" and not result.mode.oscillatory
    assert result.primary is None or result.primary.mode.oscillatory
    code, out, _ = run(capsys, "critical-speed", "--set", "contact_half_distance=0")
    assert code == 0 and "divergence, a static instability" in out
    assert "primary hunting), 0.00 Hz" not in out
    data = json.loads(
        run(capsys, "critical-speed", "--set", "contact_half_distance=0", "--json")[1]
    )
    assert data["instability"] == "divergence" and data["kind"] is None
    code, out, _ = run(capsys, "modes", "--speed", "80", "--set", "contact_half_distance=0")
    assert code == 0 and "UNSTABLE (DIVERGENCE)" in out


def test_unstable_at_the_start_is_worded_as_such(capsys):
    code, out, _ = run(capsys, "critical-speed", "--model", "wheelset_free")
    assert code == 0
    assert "unstable already at 5 km/h (the lowest speed examined)" in out
    assert "linear critical speed: 5.0" not in out
    data = json.loads(run(capsys, "critical-speed", "--model", "wheelset_free", "--json")[1])
    assert data["linear_critical_speed_km_h"] is None and data["unstable_at_start"]
    assert data["unstable_from_km_h"] == 5.0


@pytest.mark.parametrize("command", [["modes", "--speed", "80"], ["critical-speed"]])
def test_modes_and_critical_speed_agree_on_an_unrestrained_coach(capsys, command):
    code, _, err = run(
        capsys, *command, "--set", "primary_lateral_stiffness=0", "--set", "preload_geometry=0"
    )
    assert code == 1 and "car_body.y" in err and "not restrained" in err


def test_modes_table_lists_each_pair_once(capsys):
    code, out, _ = run(capsys, "modes", "--model", "icf37", "--speed", "80")
    result = railsym.modes(vehicle("icf37"), 80 * KMH)
    rows = [line for line in out.splitlines()[3:] if line[:3].strip().isdigit()]
    assert code == 0 and len(rows) == len(result.pairs) == 74 - result.complex_pairs
    assert f"{len(result.pairs)} modes ({result.complex_pairs} oscillatory" in out
    assert f"{len(result.unstable)} unstable" in out


def test_hunting_kinds_agree_with_the_verdict_at_the_range_start(capsys):
    """bogie_rigid is unstable from the lowest speed: 'secondary hunting: 5.0 km/h' beside
    'linear critical speed: none' contradicted itself; both now say 'already at 5 km/h'."""
    code, out, _ = run(capsys, "critical-speed", "--model", "bogie_rigid")
    assert code == 0
    line = next(t for t in out.splitlines() if t.startswith("secondary hunting:"))
    assert "unstable already at 5 km/h" in line and "5.0 km/h (" not in line


def test_sweep_shows_the_stable_window_its_csv_has(capsys, tmp_path):
    """The sweep's row and its CSV give the critical speed and the stable window that
    critical_speed finds for the same vehicle (conicity 0.4 on the paper fit)."""
    code, out, _ = run(capsys, "sweep", "--parameter", "conicity", "--values", "0.4", "--params",
                       PAPER_FIT, "--output", str(tmp_path))  # fmt: skip
    assert code == 0
    found = critical_speed(vehicle("icf37", PAPER_FIT, conicity=0.4))
    (low, high), *_ = found.stable_windows()  # the paper fit has one there
    window = f"stable again {low / KMH:.1f}-{high / KMH:.1f} km/h"
    row = out.splitlines()[1]
    assert f"{found.critical_speed / KMH:.1f}" in row and window in row
    assert window in (tmp_path / "sweep.csv").read_text()


def test_modes_sensitivity_prints_the_librarys_ranking(capsys):
    """modes --sensitivity ends with the library's ranking of what moves each mode (an
    aperiodic one's by its decay rate: tests/linear/test_derivatives.py)."""
    from railsym.linear.derivatives import mode_sensitivities, sensitivities_text
    from railsym.linear.modal import modes

    code, out, _ = run(
        capsys, "modes", "--model", "wheelset_restrained", "--speed", "80", "--sensitivity"
    )
    assert code == 0
    coach = vehicle("wheelset_restrained")
    result = modes(coach, 80 * KMH)
    found = mode_sensitivities(coach, result.speed, result.modes)
    moves = dict(zip(map(id, result.modes), found, strict=True))
    names = coach.model.parameter_names
    assert out.endswith(sensitivities_text(result.pairs, moves, names) + "\n")
