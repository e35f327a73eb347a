"""Numbers in README and docs/ come from commands this file reruns: each claim runs the
command the document shows and finds every quoted figure both in the command's output and
in the document's text. Where a figure changes, the claim fails and names the command to
rerun; the document is then updated from that output, never typed.

The ICF coach's branch of 162 orbits (minutes of CPU) is too long to rerun here:
its numbers are checked against the stored branch (tests/data), and its first 20 orbits
are recomputed to lie on that file's branch, so the file is today's code's branch.
The nonlinear claims need the compiled loop: on the NumPy path (no C compiler) their runs
take minutes each, and make test-numpy checks that path's answers against the compiled
ones instead."""

import json
import re

import numpy as np
import pytest
from conftest import DATA, PAPER_FIT, ROOT, needs_compiler, run

PROFILES = ["--wheel", "S1002", "--rail", "60E1", "--gauge", "1676", "--flange-back", "1600"]
NONLINEAR = ["critical-speed", "--model", "icf37", "--params", PAPER_FIT, "--nonlinear", *PROFILES]

#: (document, the command after `railsym`, figures quoted from its output)
CLAIMS = [
    ("docs/curving.md", ["curving", "--model", "icf37", *PROFILES, "--radius", "600",
                         "--cant-deficiency", "75", "--speed", "100"],
     ["cant 154 mm", "shift +6.48 mm, attack +3.40 mrad, outer Y 19.4 kN Q 70.4 kN Y/Q 0.28",
      "shift +0.98 mm, attack -0.21 mrad", "Y_qst: 19.4 kN"]),
    ("docs/curving.md", ["curving", "--model", "icf37", *PROFILES, "--radius", "300",
                         "--cant-deficiency", "75", "--speed", "70"],
     ["shift +6.74 mm, attack +7.77 mrad, outer Y 31.3 kN Q 70.2 kN Y/Q 0.45"]),
    ("docs/curving.md", ["curving", "--model", "icf37", *PROFILES, "--radius", "600", "--cant",
                         "100", "--speed", "80", "--contact-smoothing", "0"],
     ["shift +5.51 mm, attack +4.18 mrad", "Y/Q 0.48", "inner Y/Q 0.36"]),
    ("docs/curving.md", ["curving", "--model", "icf37", *PROFILES, "--radius", "300",
                         "--cant-deficiency", "75", "--speed", "70", "--two-point"],
     ["shift +6.77 mm, attack +8.02 mrad, outer Y 32.7 kN Q 69.4 kN Y/Q 0.47 flange (flange "
      "point Y 32.7 kN Q 69.4 kN at 26 deg)", "13 %"]),
    ("docs/curving.md", ["curving", "--model", "icf37", *PROFILES, "--radius", "1000",
                         "--cant-deficiency", "75", "--speed", "100", "--two-point"],
     ["shift +5.84 mm, attack +1.70 mrad, outer Y 11.1 kN Q 67.6 kN Y/Q 0.16 flange (flange "
      "point Y 11.1 kN Q 66.6 kN at 18 deg)"]),
    ("docs/curving.md", ["curving", "--model", "icf37", *PROFILES, "--radius", "300",
                         "--cant-deficiency", "75", "--speed", "70"],
     ["up to 7.73 kN, 11 % of Q", "normal load (10 % more)"]),
    ("docs/tutorial.md", ["curving", "--model", "icf37", *PROFILES, "--radius", "300",
                          "--cant-deficiency", "75", "--speed", "70", "--two-point"],
     ["0.47", "8.02 mrad"]),
    ("docs/tutorial.md", ["curving", "--model", "icf37", *PROFILES, "--radius", "300",
                          "--cant-deficiency", "75", "--speed", "70"],
     ["6.74 mm", "7.77 mrad", "31.3 kN", "70.2 kN", "0.45", "1.12"]),
    ("docs/tutorial.md", ["curving", "--model", "icf37", *PROFILES, "--radius", "600",
                          "--cant-deficiency", "75", "--speed", "100"],
     ["3.40 mrad", "19.4 kN"]),
    ("docs/stability-curving.md", ["tradeoff", "--model", "icf37", *PROFILES, "--vary",
                                   "primary_longitudinal_stiffness=0.3:3x", "--curve",
                                   "R=600,deficiency=75mm,speed=100", "--no-plots", "--output",
                                   "OUT"],
     ["front: 10 of 10 designs", "current set: on the front",
      "1e+07 N/m: 417.6 km/h, 246 N (attack 3.40 mrad", "1.27e+07 N/m: 426.9 km/h, 253 N "
      "(attack 3.62 mrad", "7.11e+06 N/m: 402.2 km/h, 232 N (attack 2.99 mrad",
      "3e+06 N/m: 361.8 km/h, 128 N (attack 1.39 mrad", "3e+07 N/m: 450.5 km/h, 269 N (attack "
      "4.13 mrad", "5.33e+06 N/m: 388.1 km/h, 213 N (attack 2.51 mrad, T gamma 213 N, |Y/Q| "
      "0.28, |sum Y| 7.2 kN)\n"]),
    ("docs/stability-curving.md", ["tradeoff", "--model", "icf37", *PROFILES, "--vary",
                                   "primary_longitudinal_stiffness=0.3:3x", "--vary",
                                   "primary_lateral_stiffness=0.3:3x", "--curve",
                                   "R=600,deficiency=75mm,speed=100", "--points", "16",
                                   "--no-plots", "--output", "OUT"],
     ["front: 83 of 205 designs", "current set (417.6 km/h, 246 N): dominated by 96 designs",
      "8.77e+06 N/m, primary_lateral_stiffness 9e+06 N/m: 595.7 km/h, 241 N (attack 3.31",
      "5.93e+06 N/m, primary_lateral_stiffness 9e+06 N/m: 507.2 km/h, 222 N",
      "11 of 205 designs lack a value", "note: the front of a sampled design refined"]),
    ("docs/stability-curving.md", ["tradeoff", "--model", "icf37", *PROFILES, "--vary",
                                   "primary_longitudinal_stiffness=0.3:3x", "--curve",
                                   "R=600,deficiency=75mm,speed=100", "--nonlinear",
                                   "--speed-range", "5", "1000", "--no-plots", "--output",
                                   "OUT"],
     ["front: 8 of 10 designs", "current set: on the front", "smoothed over 0.1 mm",
      "1e+07 N/m: 319.6 km/h, 247 N (attack 3.40 mrad", "3e+07 N/m: 348.6 km/h, 270 N",
      "4e+06 N/m: 282.1 km/h, 175 N", "2 of 10 designs lack a value",
      "no cycle near the ramp's state at 307.6 km/h"]),
    ("docs/stability-curving.md", ["sensitivity", "--model", "icf37", *PROFILES,
                                   "--speed-range", "5", "600", "--parameters",
                                   "primary_longitudinal_stiffness", "semi_wheelbase",
                                   "--output", "OUT"],
     ["linear critical speed 417.6 km/h", "+0.7318", "+0.1009"]),
    ("docs/stability-curving.md", ["sensitivity", "--model", "icf37", *PROFILES, "--curve",
                                   "R=600,deficiency=75mm,speed=100", "--parameters",
                                   "primary_longitudinal_stiffness", "semi_wheelbase",
                                   "friction", "creep_longitudinal", "--output", "OUT"],
     ["largest wear number T gamma 246.7 N at rear_leading_wheelset outer wheel", "+1.0474",
      "+0.5792", "+0.1397", "-0.1039"]),
    ("docs/curving.md", ["sensitivity", "--model", "icf37", *PROFILES, "--curve",
                         "R=600,deficiency=75mm,speed=100", "--objective", "attack", "--output",
                         "OUT"],
     ["3.397 mrad", "+0.9577", "+0.3003", "-0.3769"]),
    ("README.md", ["critical-speed", "--model", "icf37", "--speed-range", "5", "600"],
     ["439.5 km/h"]),
    ("docs/commands.md", ["critical-speed", "--model", "icf37", "--speed-range", "5", "600",
                          *PROFILES], ["conicity 0.1648", "417.6 km/h"]),
    ("docs/commands.md", ["critical-speed", "--model", "icf37", "--speed-range", "5", "600",
                          "--set", "conicity=0.1648"], ["413.4 km/h"]),
    ("docs/commands.md", ["sweep", "--model", "icf37", "--speed-range", "5", "600",
                          "--amplitudes", "1", "4", *PROFILES, "--output", "OUT"],
     ["313.1", "449.5"]),
    ("docs/nonlinear.md", ["critical-speed", "--model", "icf37", "--params", PAPER_FIT,
                           *PROFILES, "--amplitude", "0", "--speed-range", "5", "700"],
     ["555.8 km/h"]),
    ("docs/nonlinear.md", ["critical-speed", "--model", "icf37", "--nonlinear", *PROFILES,
                           "--method", "fold", "--speeds", "450", "100", "--kick", "5mm",
                           "--speed-range", "5", "900"], ["319.5 km/h"]),
    ("docs/tutorial.md", [*NONLINEAR, "--speed-range", "5", "700", "--method", "fold",
                          "--speeds", "450", "100", "--kick", "5mm", "--ramp-rate", "5"],
     ["553.4 km/h", "-0.000481"]),
    ("docs/nonlinear.md", ["bifurcation", "--model", "wheelset_restrained", "--creep-law",
                           "linear", "--wheel", "S1002", "--rail", "60E1", "--gauge",
                           "standard", "--set", "rolling_radius=0.4575", "--contact-smoothing",
                           "0", "--start-amplitude", "0.02mm", "--points", "110",
                           "--speed-range", "5", "600", "--output", "OUT"],
     ["490.3 km/h", "159.5 km/h"]),
    ("docs/nonlinear.md", [*NONLINEAR, "--speed-range", "5", "600", "--method", "excitation",
                           "--speeds", "300", "560", "--step", "10", "--kick", "5mm"],
     ["340.0 km/h", "died out at 330"]),
    ("docs/nonlinear.md", [*NONLINEAR, "--speed-range", "5", "600", "--method", "ramp",
                           "--speeds", "360", "100", "--kick", "5mm"], ["241.1 km/h"]),
    ("docs/tutorial.md", [*NONLINEAR, "--speed-range", "5", "600", "--method", "ramp",
                          "--speeds", "360", "100", "--kick", "5mm"], ["241.1 km/h"]),
    ("docs/nonlinear.md", ["simulate", "--model", "icf37", "--params", PAPER_FIT, "--speed",
                           "450", "--duration", "10", "--kick", "5mm", *PROFILES, "--no-plots",
                           "--output", "OUT"],
     ["6.4", "36.3 kN", "24.7 kN", "24.6 m/s", "5.39 m/s"]),
    ("docs/tutorial.md", ["simulate", "--model", "icf37", "--params", PAPER_FIT, "--speed",
                          "450", "--duration", "10", "--kick", "5mm", *PROFILES, "--no-plots",
                          "--output", "OUT"], ["6.4", "36.3 kN", "24.6 m/s"]),
]  # fmt: skip


def _nonlinear(argv):
    """A nonlinear command's claim runs on the compiled loop only (module docstring)."""
    return argv[0] in ("simulate", "bifurcation") or "--nonlinear" in argv


def _said(document, figure):
    text = (ROOT / document).read_text()
    return figure in text or figure.replace("-", "−") in text


@pytest.mark.slow
@pytest.mark.parametrize(
    ("document", "argv", "figures"),
    [pytest.param(d, a, f, marks=[needs_compiler] if _nonlinear(a) else []) for d, a, f in CLAIMS],
    ids=[f"{d}: {' '.join(a[:4])}" for d, a, _ in CLAIMS],
)
def test_a_documented_figure_is_what_its_command_prints(tmp_path, capsys, document, argv, figures):
    argv = [str(tmp_path / "out") if a == "OUT" else a for a in argv]
    code, out, err = run(capsys, "--quiet", *argv)
    assert code == 0, err
    for figure in figures:
        assert figure in out, f"railsym {' '.join(argv)} no longer prints {figure!r}"
        assert _said(document, figure), f"{document} does not quote {figure!r}"


def test_the_documented_ride_table_is_what_ride_prints(tmp_path, capsys):
    """The ride block of docs/commands.md is the command's table at 80 km/h on FRA class 4."""
    text = (ROOT / "docs" / "commands.md").read_text()
    block = text.split("ride --model icf37 --speed 80 --track fra-4")[1].split("```text\n")[1]
    expected = block.split("```")[0].splitlines()
    code, out, _ = run(capsys, "--quiet", "ride", "--model", "icf37", "--speed", "80",
                       "--track", "fra-4", "--output", str(tmp_path))  # fmt: skip
    lines = out.splitlines()
    assert code == 0 and len(expected) == 7 and lines[1 : 1 + len(expected)] == expected


BRANCH = DATA / "branch-icf37-s1002-mu0.4"


def _distance(p, a, b):
    """The distance of point p from each segment a[i]-b[i]."""
    t = np.clip(np.einsum("ij,ij->i", p - a, b - a) / np.einsum("ij,ij->i", b - a, b - a), 0, 1)
    return np.linalg.norm(a + t[:, None] * (b - a) - p, axis=1)


@needs_compiler
def test_the_stored_branch_is_todays_and_gives_the_documents_events(tmp_path, capsys):
    """docs/nonlinear.md's and the tutorial's figures of the mu 0.4 branch (tori, folds, the Hopf
    point) are those of the stored branch, on which the first 20 orbits of a run today lie."""
    code, _, err = run(capsys, "--quiet", "bifurcation", "--model", "icf37", "--params",
                       PAPER_FIT, "--wheel", "S1002", "--rail", "60E1", "--gauge",
                       "indian-broad", "--flange-back", "1600", "--friction", "0.4", "--points",
                       "20", "--speed-range", "5", "700", "--output", str(tmp_path))  # fmt: skip
    assert code in (0, 2), err  # 20 orbits end before the fold: a partial branch is exit 2
    fresh = np.loadtxt(tmp_path / "branch.csv", delimiter=",", skiprows=1)
    stored = np.loadtxt(BRANCH / "branch.csv", delimiter=",", skiprows=1)
    # every fresh orbit lies on the stored branch (its speed and amplitude on the polyline
    # through the stored orbits, in units of the Hopf speed and of 1 mm); where along it the
    # continuation steps depends on its step control (a last-bit change of the start moves
    # the steps), not on the branch, so an orbit between two stored ones may lie off their
    # chord by as much as the polyline bends there: the sagitta of the segment's ends (the
    # distance of each stored orbit from the chord of its neighbours), plus 1e-4
    scale = np.array([553.4, 1.0])
    points, line = fresh[:, :2] / scale, stored[:, :2] / scale
    a, b = line[:-1], line[1:]
    sagitta = np.zeros(len(line))
    sagitta[1:-1] = [_distance(line[i], line[i - 1 : i], line[i + 1 : i + 2])[0]
                     for i in range(1, len(line) - 1)]  # fmt: skip
    for p in points:
        distance = _distance(p, a, b)
        k = int(np.argmin(distance))
        assert distance[k] < 1e-4 + max(sagitta[k], sagitta[k + 1]), p * scale
    assert len(stored) == 162  # the 162 orbits the documents describe
    summary = json.loads((BRANCH / "bifurcation.json").read_text())
    events = {(e["kind"], f"{e['speed_km_h']:.1f}") for e in summary["events"]}
    assert {("torus", "430.6"), ("torus", "312.0"), ("fold", "245.8")} <= events
    assert f"{summary['hopf_speed_km_h']:.1f}" == "553.4"
    for figure in ("430.6 and 312.0 km/h", "245.8 km/h", "553.4 km/h", "482.8-484.2 km/h"):
        assert _said("docs/nonlinear.md", figure), figure
    assert _said("README.md", "245.8 km/h")  # the README's tour quotes the fold


def test_the_readmes_equation_is_the_generated_latex():
    """The README's excerpt of the equations of motion is generated/icf37.tex's, line for
    line (make generate rewrites it; the excerpt is copied, so it is checked)."""
    text = (ROOT / "README.md").read_text()
    (excerpt,) = re.findall(r"```latex\n(.*?)```", text, flags=re.S)
    assert excerpt.count("\n") == 4 and excerpt in (ROOT / "generated" / "icf37.tex").read_text()
