"""One wheel unlike the other (EN 15302 Annex E's E5-E9 kind of set-up): a smaller wheel
moves the oscillation off the track centre, a symmetric pair stays about it, each wheel
reads its own profile on its rail, and one rolling radius for both wheels moves r0 only."""

import numpy as np
import pytest
from conftest import DATA, en15302_reference

from railsym.contact import (
    conicity_of_delta_r,
    contact_table,
    equilibrium_shift_mm,
    equivalent_conicity,
    linear_contact,
    track_setup,
)
from railsym.contact.quasilinear import origin

E1 = dict(flange_back_mm=1360, inclination="1:20")  # EN 15302 Annex E case E1's track


def e1_table(*, left_mm=460.0, right_mm=None, wheel="EN15302-A"):
    """Case E1's contact table (wheels A on rail A, 1435 mm, 1:20) with the rolling radii
    given (right: the left one's where None)."""
    track = track_setup(1435, **E1, rolling_radius_mm=left_mm, rolling_radius_right_mm=right_mm)
    return contact_table(wheel, "EN15302-rail-A", track)


def e1_turned_into_one_smaller_wheel(radius_difference_mm):
    """EN 15302 case E1's reference delta_r, with one wheel's rolling radius smaller by
    `radius_difference_mm` (positive: the right one): for the level wheelset each wheel's
    contact point does not depend on its radius, so its rolling radius, and delta_r =
    r_left - r_right, moves by that much exactly. Returns (shift grid, delta_r); the
    conicity by Annex B of it is the reference for that set-up (as Annex E5-E8's, whose
    results are not in the data, with one wheel of 918 mm)."""
    y, delta_r, _ = en15302_reference("E1")
    return y, delta_r + radius_difference_mm


@pytest.mark.parametrize("left_mm, right_mm, difference", [(460, 459, 1.0), (459, 460, -1.0)])
def test_one_wheel_of_918_mm_moves_the_oscillation_off_centre(left_mm, right_mm, difference):
    """E1 with one wheel 1 mm smaller in radius: the equivalent conicity about the
    oscillation's own centre within the EN 15302 tolerance of the reference delta_r's, at
    every reference amplitude whose oscillation that delta_r still holds (1 to 5.4 mm:
    its centre lies 2.6 mm off), and the centre and the equilibrium shift where that
    delta_r puts them (within 0.1 mm: the reference and our delta_r differ by up to 0.15
    mm on this conformal tread); on the side of the smaller wheel."""
    y, delta_r = e1_turned_into_one_smaller_wheel(difference)
    reachable = conicity_of_delta_r(y, delta_r)  # every 0.1 mm its delta_r holds
    reference_amplitudes = np.loadtxt(DATA / "en15302" / "en15302_E1_conicity.dat")[:, 0]
    amplitudes = reference_amplitudes[reference_amplitudes <= reachable.amplitude_mm[-1] + 1e-9]
    assert amplitudes.min() == 1.0 and amplitudes.max() == pytest.approx(5.4)
    expected = conicity_of_delta_r(y, delta_r, amplitudes)
    table = e1_table(left_mm=left_mm, right_mm=right_mm)
    curve = equivalent_conicity(table, amplitudes)
    tolerance = np.minimum(0.05, 0.5 * expected.klingel)
    assert np.all(np.abs(curve.klingel - expected.klingel) <= tolerance)
    assert np.abs(curve.centre_mm - expected.centre_mm).max() < 0.1
    assert curve.equilibrium_mm == pytest.approx(expected.equilibrium_mm, abs=0.1)
    assert -np.sign(difference) * curve.equilibrium_mm > 2.5  # towards the smaller wheel
    assert "rolling radii" in origin(table)
    lines = equivalent_conicity(table, [3.0]).text().splitlines()
    assert lines[0].startswith(f"equilibrium shift {curve.equilibrium_mm:.3f} mm")
    assert lines[1].split()[-2:] == ["centre", "[mm]"]
    assert float(lines[2].split()[-1]) == pytest.approx(curve.centre_mm[20], abs=5e-4)


def test_a_symmetric_pair_runs_about_the_centre_and_prints_as_before():
    """E1's pair: the oscillation runs about the track centre (no equilibrium shift, no
    centre off 0); the same wheel named for both sides with the default radius given is
    the same set-up, in words and in its conicity table (no centre column)."""
    plain = e1_table()
    curve = equivalent_conicity(plain, [3.0])
    assert curve.equilibrium_mm == 0.0 and abs(curve.centre_mm[0]) < 1e-9
    alike = e1_table(left_mm=460.0, right_mm=460.0, wheel=("EN15302-A", "EN15302-A"))
    assert origin(alike) == origin(plain)
    text = equivalent_conicity(alike, [3.0]).text()
    assert text == curve.text() and "centre" not in text and "equilibrium" not in text


def test_each_wheel_reads_its_own_profile_on_its_rail():
    """Wheels A (left) and I (right) (EN 15302 E9's kind of pair): the level wheelset
    lowers each wheel onto its rail alone, so the left columns are case E1's table's and
    the right ones case E4's (each checked against the standard in
    test_contact_en15302.py), and delta_r = r_left - r_right of the two."""
    pair = e1_table(wheel=("EN15302-A", "EN15302-I"))
    assert "EN15302-A (left) / EN15302-I (right)" in origin(pair)
    left, right = e1_table(), e1_table(wheel="EN15302-I")
    y = pair.shift_mm
    pairs = (("rolling_radius_left_mm", left), ("rolling_radius_right_mm", right),
             ("contact_angle_left_rad", left), ("contact_y_right_mm", right))  # fmt: skip
    for key, table in pairs:
        inside = (y >= table.range_mm[0] - 1e-9) & (y <= table.range_mm[1] + 1e-9)
        assert inside.sum() > 250  # all but the rows beyond the other wheel's flange
        rows = np.searchsorted(table.shift_mm, y[inside] - 1e-9)
        assert np.abs(pair[key][inside] - table[key][rows]).max() < 1e-9, key
    radii = pair["rolling_radius_left_mm"] - pair["rolling_radius_right_mm"]
    assert np.allclose(radii, pair["delta_r_mm"])
    centred = int(np.argmin(np.abs(y)))
    assert pair["delta_r_mm"][centred] != 0.0 and equilibrium_shift_mm(pair) != 0.0


def test_one_rolling_radius_for_both_wheels_moves_r0_and_keeps_the_conicity():
    """Rolling radius 457.5 mm for both wheels (ICF's 915 mm wheels) on S1002/60E1: both
    wheels' radii move by 2.5 mm, so delta_r and the conicity stay and r0 falls by 2.5 mm,
    and the origin says so."""
    plain = linear_contact(contact_table("S1002", "60E1", track_setup(1435, inclination="1:40")))
    track = track_setup(1435, inclination="1:40", rolling_radius_mm=457.5)
    table = contact_table("S1002", "60E1", track)
    small = linear_contact(table)
    assert small.conicity == pytest.approx(plain.conicity, abs=1e-9)
    assert small.rolling_radius_m == pytest.approx(plain.rolling_radius_m - 2.5e-3, abs=1e-9)
    assert small.origin.endswith("rolling radius 457.5 mm")
    assert equilibrium_shift_mm(table) == 0


def test_unlike_wheels_put_the_equilibrium_on_the_smaller_wheels_side():
    """E1 with the right wheel 1 mm smaller: the linear analyses run about delta_r = 0 at
    -2.68 mm (towards the right rail), where the origin names both radii."""
    table = e1_table(right_mm=459.0)
    assert round(equilibrium_shift_mm(table), 2) == -2.68
    assert "rolling radii 460 (left) / 459 (right) mm" in origin(table)
