"""One wheel unlike the other (EN 15302 Annex E's E5-E9 kind of set-up): a smaller wheel
moves the oscillation off the track centre, a symmetric pair stays about it, each wheel
reads its own profile on its rail, and one rolling radius for both wheels moves r0 only."""

import numpy as np
import pytest
from conftest import DATA, en15302_reference

from railsym.contact import conicity_of_delta_r, contact_table, equivalent_conicity, track_setup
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
