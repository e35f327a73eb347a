"""The command line of what hunting/test_critical_speed.py checks through the library: its
options, exit codes, messages and the files it writes."""

import json

from conftest import needs_compiler, run, vehicle

from railsym.units import KMH

pytestmark = needs_compiler


def test_critical_speed_method_fold_without_speeds_is_the_study_rows_answer(capsys):
    """`critical-speed --nonlinear --method fold` with no --speeds: the ramp a study row
    takes (0.8 of the Hopf speed, a kick of 0.8 of the flange clearance, 5 km/h per s),
    said in the text; its speed is the row's."""
    from railsym.nonlinear.system import Contact, Profiles
    from railsym.studies.nonlinear import FoldRows

    argv = ["critical-speed", "--model", "wheelset_restrained", "--nonlinear", "--creep-law",
            "linear", "--wheel", "S1002", "--rail", "60E1", "--gauge", "standard",
            "--speed-range", "5", "700", "--method", "fold"]  # fmt: skip
    code, out, _ = run(capsys, *argv, "--json")
    said = json.loads(out)
    contact = Contact(profiles=Profiles("S1002", "60E1", "standard"), creep="linear",
                      friction=None, surface=None, smoothing=1e-4)  # fmt: skip
    rows = FoldRows(contact=contact, speed_range=(5 * KMH, 700 * KMH))
    row = rows(vehicle("wheelset_restrained"), {})
    assert code == 0 and row["status"] == "stated"
    assert said["nonlinear_critical_speed_km_h"] == row["nonlinear_critical_speed_km_h"]
    assert said["ramp"]["from_km_h"] == row["ramp_start_km_h"]
    assert said["ramp_start_fraction_of_hopf"] == 0.8 and said["ramp_rate_km_h_per_s"] == 5
    code, out, _ = run(capsys, *argv)
    assert code == 0 and "0.8 of the Hopf speed, chosen as study --nonlinear chooses it" in out
