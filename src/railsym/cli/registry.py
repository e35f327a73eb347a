"""Every option of every command, declared once: its flag, kind, default and help. A
command composes its options by name (and named groups of them) with `declare`; a
flag that means different things in different commands (--method, --points, --speeds,
--step, --nonlinear) has one entry per meaning, each with its own help and choices.
Defaults the library owns are imported from it; a command may give an option another
default (`declare(p, "... contact_smoothing", contact_smoothing=0.5)`), said in the help.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

from ..contact.creep_laws import declarations
from ..curving.curve import MAX_CURVES
from ..curving.dynamic import STRAIGHT_M, TRANSITION_M
from ..errors import RailsymError
from ..hunting.critical import BRANCH_SMOOTHING_MM, METHODS, RAMP_RATE
from ..hunting.fold import Search
from ..nonlinear.inputs import DURATION_S, KICK_M
from ..nonlinear.system import CREEP_LAW, FRICTION
from ..ride_quality.response import DEFAULT_BAND_HZ, DEFAULT_FREQUENCIES
from ..studies.calibration import DEFAULT_CALIBRATION, MAX_CONFLICT_SIZE
from ..studies.study import LINEAR_CHUNK, NONLINEAR_CHUNK
from ..studies.study import MAX_ROWS as MAX_SAMPLES
from ..studies.tradeoff import MAX_DESIGNS, OBJECTIVES
from ..units import KMH
from .options import (
    MAX_BRANCH_POINTS,
    MAX_CHUNK,
    MAX_FIT_SAMPLES,
    MAX_FREQUENCIES,
    MAX_LEVELS,
    MAX_POINTS,
    MAX_RUNS,
    MAX_STARTS,
    MAX_VIEW_SPEEDS,
    SpeedRange,
    add,
    count,
)


@dataclass(frozen=True)
class Option:
    flag: str
    help: str
    settings: dict


def _o(flag, help_text, **settings):
    return Option(flag, help_text, settings)


def _flag(flag, help_text):
    return Option(flag, help_text, {"action": "store_true"})


def _creep_laws():
    """(names, words) of the declared creep laws; where the generated code cannot be read
    (stale), no choices: creep_law() says why on use."""
    try:
        laws = declarations()
    except RailsymError:
        return None, "a declared creep law"
    no_hopf = (" (it has no Hopf point: only simulations take it, railsym simulate and "
               "critical-speed --nonlinear --method ramp or excitation)")  # fmt: skip
    words = [d["label"] + ("" if d["differentiable_at_zero"] else no_hopf) for d in laws]
    return tuple(d["name"] for d in laws), ", ".join(words)


_LAWS, _LAW_WORDS = _creep_laws()
_CURVE = "R=METRES,cant=MM,speed=KMH or R=METRES,deficiency=MM,speed=KMH"
_SEARCH = Search()

OPTIONS = {
    # the vehicle
    "model": _o("--model", "model name (see 'railsym models'; default icf37)", kind="name",
                default="icf37"),
    "params": _o("--params", "TOML parameter set for the model, or the name of a bundled set "
                 "(default: the model's default set)", kind="parameter_set"),
    "set": _o("--set", "override one parameter, e.g. 'conicity=0.2' or "
              "'primary_lateral_stiffness=5 MN/m' (repeatable)", kind="assignment",
              dest="overrides", action="append", default=[]),
    "scale": _o("--scale", "scale every parameter matching a name or pattern, e.g. "
                "'primary_lateral_damping=-25%%' or 'primary_*_stiffness=1.2' (repeatable; "
                "applied after every --set, whatever the order on the line)", kind="scale",
                action="append", default=[]),
    "backend": _o("--backend", "matrix assembly: compiled C (auto: when a compiler exists) or "
                  "NumPy", choices=("auto", "c", "numpy"), default="auto",
                  metavar="{auto,c,numpy}"),
    # the contact from profiles
    "wheel": _o("--wheel", "wheel profile: built-in name (S1002, EN15302-A, cone-1:40, ...) or "
                "file (CSV/two columns y z in mm, .prw)", kind="profile"),
    "rail": _o("--rail", "rail profile: built-in name (60E1, EN15302-rail-A) or file "
               "(CSV/two columns, .prr)", kind="profile"),
    "gauge": _o("--gauge", "track gauge with profiles: standard (1435 mm), indian-broad "
                "(1676), metre (1000) or mm; required with --wheel/--rail", kind="gauge"),
    "flange_back": _o("--flange-back", "flange-back distance [mm] (default: the gauge's "
                      "nominal one, 1360 at 1435 mm, 1600 at 1676 mm)", kind="flange_back"),
    "inclination": _o("--inclination", "rail inclination: 1:40 (default), 1:20, none or a "
                      "tangent", kind="inclination", default="1:40"),
    "wheel_right": _o("--wheel-right", "the right wheel's profile where it is not --wheel's "
                      "(EN 15302 Annex E9: A on one wheel, B on the other)", kind="profile"),
    "rolling_radius": _o("--rolling-radius", "the wheels' nominal rolling radius at the tape "
                         "circle [mm] (default 460, EN 15302's 920 mm wheels); the left "
                         "wheel's with --rolling-radius-right", kind="rolling_radius"),
    "rolling_radius_right": _o("--rolling-radius-right", "the right wheel's nominal rolling "
                               "radius [mm] where it is not the left one's (EN 15302 Annex "
                               "E5-E8: one wheel of 918 mm)", kind="rolling_radius"),
    "amplitude": _o("--amplitude", "amplitude of the wheelset's lateral oscillation for the "
                    "quasi-linear contact [mm] (default 3; 0: linearised at the centred "
                    "position)", kind="amplitude", default=3.0),
    "conicity_method": _o("--conicity-method", "equivalent conicity by EN 15302 Annex B "
                          "(Klingel, default) or Annex C (regression)",
                          choices=("klingel", "regression"), default="klingel",
                          metavar="{klingel,regression}"),
    "amplitudes": _o("--amplitudes", "amplitudes [mm] of the wheelset's lateral oscillation: "
                     "conicity: its table (default 1 2 3 4 6; a figure of every 0.1 mm up to "
                     "flange contact is written too); sweep (with --wheel and --rail, no "
                     "--parameter): the contact quasi-linearised at each", kind="amplitude",
                     nargs="+"),
    "roll": _flag("--roll", "the rigid wheelset touching both rails (default: the level "
                  "wheelset of EN 15302)"),
    "shifts": _o("--shifts", "lateral shifts [mm] at rail level of the profiles figure "
                 "(default: 80 %% of the way to each flange contact, and 0)", kind="shift",
                 nargs="+"),
    # the nonlinear contact
    "creep_law": _o("--creep-law", f"creep forces: {_LAW_WORDS} (default {CREEP_LAW}; the "
                    "laws declared in generator/creep_laws.py)", choices=_LAWS,
                    default=CREEP_LAW),
    "friction": _o("--friction", f"friction coefficient mu in (0, 1] (default {FRICTION:g}; "
                   "Polach: mu0 of its surface set unless given)", kind="friction"),
    "surface": _o("--surface", "Polach's parameter set (default dry)", choices=("dry", "wet")),
    "contact_smoothing": _o("--contact-smoothing", "half-width [mm] of the raised-cosine "
                            "kernel the contact table's functions are smoothed with, so that "
                            "a branch or Newton can pass a contact-point jump; 0 to 5 mm, 0 "
                            "the table as computed (default {default})", kind="smoothing",
                            default=BRANCH_SMOOTHING_MM, metavar="MM"),
    "linear": _flag("--linear", "the linear model's K(V) x = F xi"),
    "two_point": _flag("--two-point", "two contact points per wheel, tread and flange, the "
                       "load shared by each one's Hertz spring, the flange's forces in its "
                       "contact plane (needs profiles)"),
    # speeds
    "speed": _o("--speed", "speed [km/h] (or e.g. '22 m/s'; default {default})", kind="speed"),
    "speed_range": _o("--speed-range", "speed range [km/h] (default {default})", kind="speed",
                      nargs=2, metavar=("MIN", "MAX"), action=SpeedRange,
                      default=(5.0 * KMH, 400.0 * KMH)),
    "threshold": _o("--threshold", "damping ratio ZETA the least damping is reported (and "
                    "marked) below (default 0.05)", kind="damping_ratio", default=0.05,
                    metavar="ZETA"),
    # the nonlinear critical speed
    "nonlinear_verdict": _flag("--nonlinear", "also the nonlinear verdict: the kind of Hopf "
                               "point and the nonlinear critical speed from the branch of "
                               "limit cycles (the options of 'railsym bifurcation')"),
    "branch_points": _o("--points", f"orbits on the branch, 3 to {MAX_BRANCH_POINTS} (default "
                        "40)", type=count(3, MAX_BRANCH_POINTS, "--points"), default=40,
                        metavar="N"),
    "start_amplitude": _o("--start-amplitude", "leading lateral amplitude of the first orbit, "
                          "e.g. 0.05mm (default 0.05mm)", kind="kick", default=5e-5),
    "nonlinear_method": _o("--method", "with --nonlinear: the branch of limit cycles "
                           "(default), fold (a ramp, then the branch from its cycle down to "
                           "the fold: seconds), the ramp method (decelerate on a hunting "
                           "cycle) or the excitation method (a kick at each speed)",
                           choices=METHODS, default="branch",
                           metavar="{" + ",".join(METHODS) + "}"),
    "method_speeds": _o("--speeds", "ramp and fold: START END, decelerating from START to END "
                        "(fold without it: the ramp study --nonlinear chooses, from 0.8 of "
                        "the Hopf speed); excitation: the speeds, or FROM TO with --step",
                        kind="speed", nargs="+", metavar="KMH"),
    "excitation_step": _o("--step", "excitation: the step of --speeds FROM TO [km/h]",
                          kind="speed"),
    "kick": _o("--kick", "the lateral kick of the leading wheelset at t = 0, on its rails, "
               "e.g. 1mm (default {default}; a fold search's without it: "
               f"{_SEARCH.kick_fraction:g} of the flange clearance)", kind="kick",
               default=KICK_M),
    "ramp_rate": _o("--ramp-rate", "ramp and fold: the deceleration [km/h per s] (default "
                    "{default})", kind="ramp_rate", default=RAMP_RATE / KMH),
    "duration": _o("--duration", "simulated time [s] (excitation: of the run at each speed, "
                   "its last third judged; default {default})", kind="duration",
                   default=DURATION_S),
    # sweeps and sensitivities
    "locus_points": _o("--points", f"number of speeds, 2 to {MAX_POINTS} (default 120)",
                       type=count(2, MAX_POINTS, "--points"), default=120, metavar="N"),
    "parameters": _o("--parameters", "names or patterns of parameters (default: all)",
                     kind="pattern", nargs="+"),
    "sensitivity_method": _o("--method", "exact: from the eigenvalue derivatives at the "
                             "crossing (default); fd: central differences, a cross-check",
                             choices=("exact", "fd"), default="exact", metavar="{exact,fd}"),
    "fd_step": _o("--step", "relative step of --method fd, in (0, 0.5) (default 0.05)",
                  kind="relative_step", default=0.05),
    "parameter": _o("--parameter", "parameter to sweep", kind="name"),
    "values": _o("--values", "values (units allowed, e.g. '5 MN/m')", kind="value", nargs="+"),
    "percent": _o("--percent", "9 values from -X %% to +X %% of the current value",
                  kind="percent"),
    "map": _flag("--map", "stability map over parameter x speed"),
    "nonlinear_sweep": _flag("--nonlinear", "the nonlinear critical speed, the Hopf point and "
                             "its kind beside the linear critical speed at each value, from "
                             "the branch of limit cycles (the options of 'railsym "
                             "bifurcation'); --parameter may also be friction, inclination "
                             "or flange_back"),
    "workers": _o("--workers", "local worker processes (or Dask workers of a local cluster; "
                  "sweep: with --nonlinear)", type=count(1, 1024, "--workers"), default=1,
                  metavar="N"),
    "scheduler": _o("--scheduler", "run on a Dask cluster: its scheduler address, or 'local' "
                    "for a LocalCluster on this machine", kind="address"),
    # curves
    "curve": _o("--curve", f"a steady curve: {_CURVE} (repeatable: the worst over the curves; "
                "sensitivity: its elasticities there instead of the critical speed's; study: "
                "each row's curving in it as columns; report: with --tradeoff)", kind="curve",
                action="append", default=[]),
    "objective": _o("--objective", "the curving objective: the largest angle of attack, T "
                    "gamma, |Y/Q| or |sum Y| over the axles and wheels (default T_gamma)",
                    choices=tuple(OBJECTIVES), default="T_gamma"),
    "cant_base": _o("--cant-base", "distance between the rails' contact points the cant is "
                    "measured over [mm] (default by --gauge: 1500 standard, 1750 "
                    "indian-broad; a TOML layout gives its own)", kind="millimetres",
                    metavar="MM"),
    "radius": _o("--radius", "curve radius [m]", kind="radius", metavar="M"),
    "radii": _o("--radii", f"radii to sweep [m], at most {MAX_CURVES}", kind="radius",
                nargs="+", metavar="M"),
    "cant": _o("--cant", "cant (superelevation of the outer rail) [mm]", kind="cant",
               metavar="MM"),
    "cant_deficiency": _o("--cant-deficiency", "cant deficiency [mm] (negative: excess): the "
                          "cant is then the one that leaves it at each speed",
                          kind="cant_deficiency", metavar="MM"),
    "curve_speeds": _o("--speeds", f"speeds to sweep [km/h], at most {MAX_CURVES}",
                       kind="speed", nargs="+"),
    "direction": _o("--direction", "the curve's direction (default left)",
                    choices=("left", "right"), default="left"),
    "no_plots": _flag("--no-plots", "write no figures"),
    # tradeoff
    "factors": _o("--vary", "a parameter (or pattern) and the factors it is scaled between, "
                  "e.g. 'primary_longitudinal_stiffness=0.3:3x' (repeatable)",
                  kind="factor_range", action="append", default=[]),
    "designs": _o("--points", "designs: the sweep's points, or the Latin hypercube's "
                  "(default 9)", type=count(2, MAX_DESIGNS, "--points"), default=9,
                  metavar="N"),
    "seed": _o("--seed", "seed of the random draws: Monte Carlo, the Latin hypercube, the "
               "synthesised track (default 0)", kind="seed", default=0),
    "nonlinear_tradeoff": _flag("--nonlinear", "the nonlinear critical speed instead of the "
                                "linear one (needs --wheel, --rail, --gauge): the fold of the "
                                "large stable cycles found from a ramp's cycle, as study "
                                "--nonlinear states it, from the Hopf point in --speed-range, "
                                "on the profiles and creep law of the curves with the table "
                                f"smoothed over {BRANCH_SMOOTHING_MM:g} mm; seconds a design"),
    # study and calibrate
    "design": _o("--design", "Monte Carlo, grid or one-at-a-time",
                 choices=("monte-carlo", "grid", "oat"), default="monte-carlo",
                 metavar="{monte-carlo,grid,oat}"),
    "vary": _o("--vary", "parameters to vary: 'primary_*=20%%' (relative) or "
               "'conicity=0.05:0.4' (absolute, model units); repeatable", kind="variation",
               action="append", default=[]),
    "samples": _o("--samples", "Monte Carlo samples (default 100)",
                  type=count(1, MAX_SAMPLES, "--samples"), default=100, metavar="N"),
    "levels": _o("--levels", "grid / one-at-a-time levels (default 5)",
                 type=count(2, MAX_LEVELS, "--levels"), default=5, metavar="N"),
    "chunk": _o("--chunk", f"rows per written chunk (default {LINEAR_CHUNK}; with --nonlinear, "
                f"whose rows take seconds each, the workers but at least {NONLINEAR_CHUNK})",
                type=count(1, MAX_CHUNK, "--chunk"), metavar="N"),
    "format": _o("--format", "tables as CSV or Parquet (needs pyarrow: pip install "
                 "'railsym[parquet]'): study's DIR/study.parquet folder of typed columns, "
                 "simulate's time histories", choices=("csv", "parquet"), default="csv",
                 metavar="{csv,parquet}"),
    "nonlinear_rows": _flag("--nonlinear", "each row's nonlinear critical speed on the "
                            "profiles (--wheel, --rail, --gauge), beside its linear critical "
                            "speed and Hopf point: the fold of the large stable cycles, found "
                            "from a ramp's cycle (as critical-speed --nonlinear --method "
                            "fold); seconds a row"),
    "calibration": _o("--calibration", "calibration file or bundled name, e.g. sharma2013 (the "
                      "earlier bounds) or sharma2013_all (default: "
                      f"{DEFAULT_CALIBRATION})", kind="calibration"),
    "fit_samples": _o("--samples", "random points of the bounds box ranked before the local "
                      "fits (default 12)", type=count(0, MAX_FIT_SAMPLES, "--samples"),
                      default=12, metavar="N"),
    "starts": _o("--starts", "local fits: from the base and the best samples (default 2)",
                 type=count(1, MAX_STARTS, "--starts"), default=2, metavar="N"),
    "conflicts": _flag("--conflicts", "when targets stay unmet, search the smallest subsets "
                       "that fail together"),
    "conflict_size": _o("--conflict-size", "with --conflicts: the largest subset tried "
                        "(default 2; each size more multiplies the fits)",
                        type=count(1, MAX_CONFLICT_SIZE, "--conflict-size"), default=2,
                        metavar="K"),
    # ride
    "ride_speeds": _o("--speeds", "ride indices against speed from MIN to MAX [km/h] (with "
                      "--step)", kind="speed", nargs=2, metavar=("MIN", "MAX")),
    "ride_step": _o("--step", "speed step of --speeds [km/h] (10)", kind="speed",
                    default=10 * KMH),
    "track": _o("--track", "irregularity spectrum: fra-1 ... fra-6, erri-low, erri-high, or a "
                "spectrum CSV of wavenumber and PSD columns (railsym.ride_quality.spectra; "
                "ride and report: default fra-4, report 'none' for no ride section)",
                kind="track", default="fra-4"),
    "ride_points": _o("--points", "car-body points [m] (x forward of the vehicle centre, y "
                      "left, z above rail); default: floor centre and over each bogie centre",
                      kind="point", nargs="+", default=[]),
    "floor_height": _o("--floor-height", "height of the default points above rail [m] "
                       "(default: car-body c.g.)", kind="height"),
    "band": _o("--band", f"frequency band [Hz] (default {DEFAULT_BAND_HZ[0]:g} "
               f"{DEFAULT_BAND_HZ[1]:g})", kind="frequency", nargs=2,
               default=tuple(DEFAULT_BAND_HZ), metavar=("LOW", "HIGH")),
    "frequencies": _o("--frequencies", "frequencies in the band, log-spaced (default "
                      f"{DEFAULT_FREQUENCIES})", type=count(2, MAX_FREQUENCIES, "--frequencies"),
                      default=DEFAULT_FREQUENCIES, metavar="N"),
    # simulate
    "run_speeds": _o("--speed", f"speed [km/h] (default 80); several speeds (at most "
                     f"{MAX_RUNS}) run one after the other, each into its own folder "
                     "<speed>_km_h under --output, with one line each in the printed summary",
                     kind="speed", nargs="+"),
    "ramp": _o("--ramp", "speed changing linearly from START to END over the run [km/h]",
               kind="speed", nargs=2, metavar=("START", "END")),
    "track_record": _o("--track-record", "a measured record: CSV with distance and alignment, "
                       "cross_level, vertical, gauge columns, each with its unit (m or mm), "
                       "e.g. distance_m,alignment_mm,...", kind="file"),
    "layout": _o("--layout", "a track layout to run over (railsym.curving.layout: CSV points "
                 "with --cant-base, or TOML segments); the vehicle starts with its rearmost "
                 "axle on the first point", kind="file"),
    "curve_radius": _o("--curve", f"run through one curve of radius R [m]: {STRAIGHT_M:g} m "
                       "straight, transition, the curve (as long as the run needs), "
                       f"transition, {STRAIGHT_M:g} m straight; with --cant", kind="radius",
                       metavar="R"),
    "transition": _o("--transition", f"the curve's transitions [m] (default {TRANSITION_M:g})",
                     kind="transition", metavar="M"),
    "integrator": _o("--method", "integrator: the compiled Dormand-Prince loop, or scipy's "
                     "explicit RK45/DOP853 or stiff Radau/BDF with the exact Jacobian on the "
                     "NumPy right-hand side", choices=("dopri5", "RK45", "DOP853", "Radau",
                     "BDF"), default="dopri5"),
    "tolerance": _o("--tolerance", "relative tolerance (1e-6)", kind="tolerance", default=1e-6),
    "sample_rate": _o("--sample-rate", "samples per second of the time histories (200)",
                      kind="sample_rate", default=200.0),
    "window": _o("--window", "the last seconds over which lateral_amplitude_mm is taken (1)",
                 type=count(1, 3600, "--window"), default=1, metavar="S"),
    "instability_frequency": _o("--instability-frequency", "f0 [Hz] of the EN 14363 stability "
                                "assessment's band-pass f0 +/- 2 Hz (default: the dominant "
                                "frequency of the run's sum Y)", kind="frequency"),
    "nonlinear_critical_speed": _flag("--nonlinear-critical-speed", "also find the nonlinear "
                                      "critical speed on the profiles (the fold from a ramp's "
                                      "cycle, seconds to a minute) and say of each run whether "
                                      "a stable hunting cycle exists at its speed: a kick that "
                                      "dies out there is a verdict on that kick only"),
    "view_run": _flag("--view", "also write simulation.html: the run played back in the "
                      "vehicle viewer (one self-contained page: time slider, contact forces "
                      "as bars on each wheel)"),
    # modes, params
    "mode_sensitivity": _flag("--sensitivity", "also how each mode moves with every parameter "
                              "(exact derivatives)"),
    "shapes": _flag("--shapes", "with --json: each mode's shape (amplitude and phase of every "
                    "coordinate)"),
    "template": _flag("--template", "a skeleton of every parameter the model needs (TOML; "
                      "with --json, JSON)"),
    # view
    "view_speeds": _o("--speeds", f"speeds of the speed slider [km/h] (at most "
                      f"{MAX_VIEW_SPEEDS}; --speed is added)", kind="speed", nargs="+",
                      metavar="KMH"),
    "slider_range": _o("--speed-range", "speeds of the slider from MIN to MAX [km/h] "
                       "(--points of them; --speed is added)", kind="speed", nargs=2,
                       metavar=("MIN", "MAX"), action=SpeedRange),
    "view_points": _o("--points", "speeds in --speed-range (default 10)",
                      type=count(2, MAX_VIEW_SPEEDS, "--points"), default=10, metavar="N"),
    "page": _o("--output", "the page to write (default railsym-out/modes.html; its folder is "
               "created)", kind="page", default="railsym-out/modes.html"),
    # report
    "no_sensitivity": _flag("--no-sensitivity", "skip the sensitivity ranking (the slowest "
                            "part)"),
    "published": _o("--published", "calibration whose published figures the report compares "
                    "with (file or bundled name, e.g. sharma2013_all; default: the model's "
                    "first bundled one)", kind="calibration"),
    "simulate_section": _o("--simulate", "add a nonlinear simulation section: at each of these "
                           "speeds [km/h], railsym simulate's default run (a "
                           f"{KICK_M * 1e3:g} mm kick, {DURATION_S:g} s, {CREEP_LAW} creep at "
                           f"mu = {FRICTION:g}, the linear model's cone); at most {MAX_RUNS} "
                           "speeds", kind="speed", nargs="+", default=[], metavar="KMH"),
    "nonlinear_section": _flag("--nonlinear", "add a nonlinear critical speed section (with "
                               "--wheel/--rail): the Hopf point of the nonlinear vehicle and "
                               "its kind, a ramp, and the fold of the large stable cycles "
                               "from the ramp's cycle (Shen-Hedrick-Elkins at mu = 0.4 and "
                               "0.2, the table smoothed over 0.1 mm; about 30 s on icf37)"),
    "curving_section": _flag("--curving", "add a steady curving section (with --wheel/--rail): "
                             "the equilibrium on left curves of 3000-250 m with 100 mm cant at "
                             "80 km/h (railsym curving's defaults; a few seconds)"),
    "tradeoff_section": _o("--tradeoff", "add a stability-curving trade-off section (with "
                           "--wheel/--rail and --curve): the linear critical speed over "
                           "--speed-range against the largest T gamma in the curves over "
                           "designs scaling this parameter (or pattern) between the factors, "
                           "e.g. 'primary_longitudinal_stiffness=0.3:3x' (repeatable: a Latin "
                           "hypercube refined about its front), its Pareto front and where the "
                           "current set lies (railsym tradeoff's defaults: 9 designs and the "
                           "current set, railsym curving's contact; seconds with one "
                           "parameter)", kind="factor_range", action="append", default=[]),
    "output": _o("--output", "folder for the files written (default ./railsym-out; created "
                 "when the first file is written)", kind="folder", default="railsym-out"),
}  # fmt: skip

#: Options that go together, by name.
GROUPS = {
    "vehicle": "model params set scale backend",
    "profiles": "wheel rail gauge flange_back inclination wheel_right rolling_radius "
    "rolling_radius_right",
    "analysis": "vehicle profiles amplitude conicity_method",
    "creep": "creep_law friction surface",
    "branch": "creep branch_points start_amplitude contact_smoothing",
    "methods": "nonlinear_method method_speeds excitation_step kick ramp_rate duration",
    "curving_contact": "creep contact_smoothing linear two_point",
    "fold_search": "kick ramp_rate",
    "where_rows_run": "workers scheduler",
}

#: The defaults of a fold search's options (railsym.hunting.fold.Search).
FOLD_SEARCH_DEFAULTS = {"kick": None, "ramp_rate": _SEARCH.rate / KMH}

#: The defaults each use of an option may change (in km/h where a speed).
_SHOWN = {
    "speed_range": lambda v: f"{v[0] / KMH:g} {v[1] / KMH:g}",
    "speed": lambda v: "80" if v is None else f"{v / KMH:g}",
    "kick": lambda v: "none" if v is None else f"{v * 1e3:g}mm",
}


def declare(parser, names, **defaults):
    """Add the options `names` to `parser`: names of OPTIONS and GROUPS apart by spaces,
    'a|b' the options of which a command takes one, a trailing '!' one it needs;
    `defaults` by option name (a speed range in km/h: MIN, MAX)."""
    for name in names.split():
        required = name.endswith("!")
        name = name.removesuffix("!")
        if "|" in name:
            group = parser.add_mutually_exclusive_group(required=required)
            declare(group, name.replace("|", " "), **defaults)
        elif name in GROUPS:
            declare(parser, GROUPS[name], **defaults)
        else:
            _declare_one(parser, name, defaults, required=required)


def _declare_one(parser, name, defaults, *, required):
    option = OPTIONS[name]
    settings = dict(option.settings, **({"required": True} if required else {}))
    if name in defaults:
        value = defaults[name]
        settings["default"] = tuple(v * KMH for v in value) if name == "speed_range" else value
    shown = _SHOWN.get(name, lambda v: f"{v:g}")
    help_text = option.help
    if "{default}" in help_text:
        help_text = help_text.replace("{default}", shown(settings.get("default")))
    if settings.get("action") == "store_true":
        return parser.add_argument(option.flag, help=help_text, **settings)
    return add(parser, option.flag, help=help_text, **settings)


def namespace_with(args, **changes):
    """A copy of the parsed options with `changes`."""
    return argparse.Namespace(**{**vars(args), **changes})
