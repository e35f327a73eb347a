"""EN 15302 Annex E reference cases E1 (wheels A on rail A) and E4 (wheels I on rail A):
delta_r against the reference values and equivalent conicity within the Annex F
tolerance at every amplitude given (data: tests/data/en15302/, see its README).

The set-up, as the transcription's own numbers and the profiles say (the standard's text
was not available to check): wheel diameter 920 mm, so the nominal rolling radius is
460 mm (the transcription's code uses 920 mm as the radius); flange-back distance 1360 mm,
the inner faces at y = -70 mm of the wheel profiles, which puts the tape circles 1500 mm
apart; rail A as its points are (canted 1:20: turned back by 1:20 the head is symmetric),
placed so that its gauge point (-32.5, -14) lies 1435/2 mm from the track centre. Its
origin then lies under the tape circle, and the gauge measured 14 mm below the rail's
highest point is 1435.2 mm: the transcription's "gauge 1435.16 mm" is this distance (its
code uses it as the distance of the profiles' reference points, 65 mm too little).
Measured with this set-up (level wheelset, the EN 15302 simplification): delta_r within
0.15 mm of the reference (rms 0.05 mm) up to |y| = 6.6 mm, where the contact climbs the
flange and delta_r rises 20 mm per mm of shift; there the reference points lie within
0.08 mm of our curve. The tread contact of these profiles is nearly conformal (the gap
varies by less than 0.01 mm over 8 mm of tread), so the contact point jumps with profile
detail at the level of the points' rounding: delta_r follows the reference on average,
the conicity to within 0.015 (E1) and 0.04 (E4).
"""

import numpy as np
import pytest
from conftest import en15302_reference as reference

from railsym.contact import (
    conicity_of_delta_r,
    contact_table,
    equivalent_conicity,
    max_amplitude_mm,
    track_setup,
)

CASES = {"E1": "EN15302-A", "E4": "EN15302-I"}


def table_for(case, roll):
    track = track_setup("standard", flange_back_mm=1360.0, inclination="1:20",
                        rolling_radius_mm=460.0)  # fmt: skip
    return contact_table(CASES[case], "EN15302-rail-A", track, roll=roll)


@pytest.mark.parametrize("roll", [False, True])
@pytest.mark.parametrize("case", sorted(CASES))
def test_conicity_within_the_annex_f_tolerance_at_every_amplitude(case, roll):
    _, _, conicity = reference(case)
    table = table_for(case, roll)
    amplitude, expected = conicity[:, 0], conicity[:, 1]
    assert max_amplitude_mm(table) >= amplitude.max() - 1e-9  # the table reaches 7.5 mm
    ours = equivalent_conicity(table, amplitude).klingel
    tolerance = np.minimum(0.05, 0.5 * expected)  # Annex F: +-min(0.05, 0.5 tan gamma_e)
    assert np.all(np.abs(ours - expected) <= tolerance + 1e-12), amplitude[
        np.abs(ours - expected) > tolerance
    ]
    assert np.all((ours <= conicity[:, 4] + 1e-12) & (ours >= conicity[:, 5] - 1e-12))


@pytest.mark.parametrize("case", sorted(CASES))
def test_delta_r_follows_the_reference(case):
    y, expected, _ = reference(case)
    table = table_for(case, roll=False)
    ours = table("delta_r_mm", y)
    tread = np.abs(y) <= 6.6
    difference = ours[tread] - expected[tread]
    assert np.abs(difference).max() < 0.16
    assert np.sqrt(np.mean(difference**2)) < 0.05
    # in the flange climb compare positions: each reference point's distance from our
    # curve in the (y, delta_r) plane, both in mm
    curve_y = np.linspace(*table.range_mm, 40001)
    curve = table("delta_r_mm", curve_y)
    steep = ~tread
    distance = np.hypot(curve_y[None, :] - y[steep, None], curve[None, :] - expected[steep, None])
    assert distance.min(axis=1).max() < 0.08


def test_the_conicity_method_reproduces_the_reference_from_the_reference_delta_r():
    """Annex B applied to the standard's own delta_r gives its conicity: the method
    checked apart from the geometry."""
    for case in sorted(CASES):
        y, delta_r, conicity = reference(case)
        inside = conicity[:, 0] <= 6.8  # the reference delta_r ends at 6.8 mm (E1)
        curve = conicity_of_delta_r(y, delta_r, conicity[inside, 0])
        assert np.abs(curve.klingel - conicity[inside, 1]).max() < 0.0051
