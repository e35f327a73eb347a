"""The simulate command: the nonlinear vehicle in the time domain (railsym.nonlinear).

With the profile options every analysis has (--wheel, --rail, --gauge, --flange-back,
--inclination; one given, the others default to S1002, 60E1, standard gauge, 1:40) the
contact follows the tables at every shift; without them it is the linear model's cone on a
knife-edge rail, so that the two routes can be compared on the same vehicle.
"""

from __future__ import annotations

import json
import sys

from ..errors import InputError
from ..units import KMH
from .common import (
    ONE_WHEEL_OPTIONS,
    analysis_options,
    cant_base_of,
    dry_run,
    load_vehicle,
    output_folder,
    output_option,
    track_of,
)
from .options import add, count, given, refuse_unused

#: Defaults of a run (the report's simulation section takes them too): the saturating
#: law whose parameters need nothing but mu, 8 s (tens of hunting cycles at 1-10 Hz),
#: a 1 mm kick of the leading wheelset.
CREEP_LAW, DURATION_S, KICK_M = "shen-hedrick-elkins", 8.0, 1e-3
#: Default friction of the saturating laws: a dry rail's adhesion between Polach's wet
#: (0.30) and dry (0.55) sets (Wear 258 (2005) 992-1000; railsym.contact.creep_laws).
FRICTION = 0.4
#: Commands whose nonlinear analysis is an option (the others are nonlinear throughout).
NONLINEAR_FLAG = ("critical-speed", "sweep", "study", "report")


def refuse_one_wheel(args, command):
    """The nonlinear vehicle takes no wheel unlike the other (--wheel-right,
    --rolling-radius-right): it runs from, and its Hopf point and cycles are found about,
    the centred wheelset at rest, which is no steady state where delta_r(0) != 0."""
    for option in ONE_WHEEL_OPTIONS:
        if given(args, option):
            raise InputError(
                f"{option} is not taken by {command}: the nonlinear vehicle runs about the "
                "centred wheelset at rest, a steady state only where both wheels are alike "
                "(the linear analyses and conicity take it)"
            )


#: Default profiles where only one of wheel and rail is given.
WHEEL, RAIL = "S1002", "60E1"
#: A synthesised track is this much longer than the distance the leading axle runs, for
#: the trailing axles (a coach is about 25 m long).
TRACK_MARGIN_M = 100.0
#: The straights and transitions of --curve's layout [m] (the curve is as long as the run
#: needs, CURVE_M at least).
STRAIGHT_M, TRANSITION_M, CURVE_M = 50.0, 60.0, 50.0
#: At most this many speeds in one command (each a run with its files), as the report's
#: simulation section (cli/report.py MAX_KICK_RUNS).
MAX_SPEEDS = 8


def register(command):
    p = command(
        "simulate",
        "run the nonlinear vehicle in the time domain: profiles or the linear model's cone, "
        "saturating creep, a lateral kick or a track record; time histories, figures and a "
        "summary with the EN 14363 stability assessment (exit status 2 if the run diverges: "
        "flange climb, wheel lift)",
        cmd_simulate,
    )
    analysis_options(p)
    _speed_options(p)
    _run_options(p)
    tracks = p.add_mutually_exclusive_group()
    add(
        tracks,
        "--track",
        kind="track",
        help="irregularities synthesised from a spectrum: fra-1 ... fra-6, erri-low, erri-high, "
        "or a spectrum CSV (wavelengths 3-150 m, EN 13848-1 D1-D3)",
    )
    add(
        tracks,
        "--track-record",
        kind="file",
        help="a measured record: CSV with distance and alignment, cross_level, vertical, "
        "gauge columns, each with its unit (m or mm), e.g. distance_m,alignment_mm,...",
    )
    add(p, "--seed", kind="seed", default=0, help="seed of the synthesised track (default 0)")
    _layout_options(p)
    _contact_options(p)
    two_point_option(p)
    _integration_options(p)
    add(
        p,
        "--format",
        choices=("csv", "parquet"),
        default="csv",
        help="time histories as CSV or Parquet (Parquet needs pyarrow)",
    )
    p.add_argument(
        "--nonlinear-critical-speed",
        action="store_true",
        help="also find the nonlinear critical speed on the profiles (the fold from a ramp's "
        "cycle, seconds to a minute) and say of each run whether a stable hunting cycle "
        "exists at its speed: a kick that dies out there is a verdict on that kick only",
    )
    p.add_argument("--no-plots", action="store_true", help="write no figures")
    p.add_argument(
        "--view",
        action="store_true",
        help="also write simulation.html: the run played back in the vehicle viewer (one "
        "self-contained page: time slider, contact forces as bars on each wheel)",
    )
    output_option(p)


def _speed_options(p):
    speeds = p.add_mutually_exclusive_group()
    add(
        speeds,
        "--speed",
        kind="speed",
        nargs="+",
        help=f"speed [km/h] (default 80); several speeds (at most {MAX_SPEEDS}) run one after "
        "the other, each into its own folder <speed>_km_h under --output, with one line each "
        "in the printed summary",
    )
    add(
        speeds,
        "--ramp",
        kind="speed",
        nargs=2,
        metavar=("START", "END"),
        help="speed changing linearly from START to END over the run [km/h]",
    )


def _run_options(p):
    add(
        p,
        "--duration",
        kind="duration",
        default=DURATION_S,
        help=f"simulated time [s] (default {DURATION_S:g})",
    )
    add(
        p,
        "--kick",
        kind="kick",
        default=KICK_M,
        help="initial lateral displacement of the leading wheelset, e.g. 1mm "
        f"(default {KICK_M * 1e3:g}mm)",
    )


def _layout_options(p):
    """A curved track: a layout file, or one curve between straights (TrackLayout.curve)."""
    layouts = p.add_mutually_exclusive_group()
    add(layouts, "--layout", kind="file", help="a track layout to run over (railsym.curving"
        ".layout: CSV points with --cant-base, or TOML segments); the vehicle starts with its "
        "rearmost axle on the first point")  # fmt: skip
    add(layouts, "--curve", kind="radius", metavar="R", help="run through one curve of radius "
        f"R [m]: {STRAIGHT_M:g} m straight, transition, the curve (as long as the run needs), "
        f"transition, {STRAIGHT_M:g} m straight; with --cant")  # fmt: skip
    add(p, "--cant", kind="cant", help="the curve's cant [mm] (with --curve)")
    add(p, "--transition", kind="transition", metavar="M", help="the curve's transitions "
        f"[m] (default {TRANSITION_M:g})")  # fmt: skip
    add(p, "--direction", choices=("left", "right"), default="left", help="the curve's "
        "direction (default left)")  # fmt: skip
    add(p, "--cant-base", kind="millimetres", metavar="MM", help="distance between the rails' "
        "contact points the cant is measured over [mm] (default by --gauge: 1500 standard, "
        "1750 indian-broad; a TOML layout gives its own)")  # fmt: skip


def two_point_option(p):
    p.add_argument(
        "--two-point",
        action="store_true",
        help="two contact points per wheel, tread and flange, the load shared by each one's "
        "Hertz spring, the flange's forces in its contact plane (needs profiles)",
    )


def check_two_point(args):
    """--two-point needs the profiles' flange and the nonlinear contact."""
    if not getattr(args, "two_point", False):
        return
    if getattr(args, "linear", False):
        raise InputError("--two-point: the linear model (--linear) has one contact per wheel")
    if profiles_of(args) is None:
        raise InputError("--two-point needs wheel and rail profiles (--wheel, --rail, --gauge)")


def _contact_options(p, *, hopf=False):
    """The creep law's options; with `hopf` (a command that needs the steady state's Hopf
    point) the help says that only simulations take Polach's law."""
    refused = (
        " (it has no Hopf point: only simulations take it, railsym simulate and "
        "critical-speed --nonlinear --method ramp or excitation)"
        if hopf
        else ""
    )
    names, words = _declared_laws(refused)
    add(
        p,
        "--creep-law",
        choices=names,
        default=CREEP_LAW,
        help=f"creep forces: {words} (default {CREEP_LAW}; the laws declared in "
        "generator/creep_laws.py)",
    )
    add(
        p,
        "--friction",
        kind="friction",
        help=f"friction coefficient mu in (0, 1] (default {FRICTION:g}; Polach: mu0 of its "
        "surface set unless given)",
    )
    add(p, "--surface", choices=("dry", "wet"), help="Polach's parameter set (default dry)")


def _declared_laws(refused):
    """(names, words) of the declared creep laws for the option's choices and help; where
    the generated code cannot be read (stale), no choices: creep_law() says why on use."""
    from ..contact.creep_laws import declarations
    from ..errors import RailsymError

    try:
        laws = declarations()
    except RailsymError:
        return None, "a declared creep law"
    words = [d["label"] + ("" if d["differentiable_at_zero"] else refused) for d in laws]
    return tuple(d["name"] for d in laws), ", ".join(words)


def _integration_options(p):
    add(
        p,
        "--method",
        choices=("dopri5", "RK45", "DOP853", "Radau", "BDF"),
        default="dopri5",
        help="integrator: the compiled Dormand-Prince loop, or scipy's explicit RK45/DOP853 or "
        "stiff Radau/BDF with the exact Jacobian on the NumPy right-hand side",
    )
    add(p, "--tolerance", kind="tolerance", default=1e-6, help="relative tolerance (1e-6)")
    add(
        p,
        "--sample-rate",
        kind="sample_rate",
        default=200.0,
        help="samples per second of the time histories (200)",
    )
    add(
        p,
        "--window",
        type=count(1, 3600, "--window"),
        default=1,
        metavar="S",
        help="the last seconds over which lateral_amplitude_mm is taken (1)",
    )
    add(
        p,
        "--instability-frequency",
        kind="frequency",
        help="f0 [Hz] of the EN 14363 stability assessment's band-pass f0 +/- 2 Hz (default: "
        "the dominant frequency of the run's sum Y)",
    )


def profiles_of(args):
    """The Profiles of the profile options (one given, the others default to S1002, 60E1,
    standard gauge, 1:40), or None (none given)."""
    options = ("--wheel", "--rail", "--gauge", "--flange-back", "--inclination")
    refuse_one_wheel(args, f"{args.command} --nonlinear" if args.command in NONLINEAR_FLAG
                     else args.command)  # fmt: skip
    if given(args, "--rolling-radius"):
        raise InputError(
            "--rolling-radius: the nonlinear vehicle's wheels roll on the model's "
            "rolling_radius; set it with --set rolling_radius=0.46 (m)"
        )
    if not any(given(args, o) for o in options):
        return None
    from ..nonlinear.system import Profiles

    track_of(args)  # the track's values checked and named by their options before the run
    return Profiles(
        args.wheel or WHEEL,
        args.rail or RAIL,
        args.gauge or "standard",
        flange_back_mm=args.flange_back,
        inclination="1:40" if args.inclination is None else args.inclination,
    )


def nonlinear_contact(args):
    """The nonlinear contact (railsym.nonlinear.system.Contact) of the profile, creep and
    smoothing options (a command without --contact-smoothing: the table as computed)."""
    from ..nonlinear.system import Contact

    law, friction, surface = _law(args)
    return Contact(
        profiles=profiles_of(args),
        creep=law,
        friction=friction,
        surface=surface,
        smoothing=getattr(args, "contact_smoothing", 0.0) * 1e-3,
        two_point=getattr(args, "two_point", False),
    )


def _law(args):
    if args.creep_law != "polach":
        refuse_unused(args, "--surface", "without --creep-law polach")
    if args.creep_law == "linear":
        refuse_unused(args, "--friction", "with --creep-law linear (it does not saturate)")
        return "linear", None, None
    if args.creep_law == "polach":
        return "polach", args.friction, args.surface or "dry"
    return args.creep_law, args.friction or FRICTION, None


def _track(args, speeds):
    """The track record of the runs, checked to cover the longest, or None."""
    from ..nonlinear.inputs import read_record, synthesised

    distance = max(float(speed.distance(speed.duration)) for speed in speeds)
    if args.track_record:
        record = read_record(args.track_record)
        if record.length < distance:
            raise InputError(
                f"--track-record {args.track_record} covers {record.length:.0f} m, the run "
                f"{distance:.0f} m: shorten --duration or lower the speed"
            )
        return record
    refuse_unused(args, "--seed", "without --track")
    if not args.track:
        return None
    return synthesised(args.track, length_m=distance + TRACK_MARGIN_M, seed=args.seed)


def base_vehicle(args):
    """The vehicle of the options with its typed contact values: the nonlinear contact
    reads the profile tables at every shift, so nothing is linearised at an amplitude."""
    vehicle = load_vehicle(args, profiles=False)
    for option in ("--amplitude", "--conicity-method"):
        refuse_unused(
            args, option, f"on {args.command}: its contact follows the tables at every shift"
        )
    return vehicle


def _speeds(args):
    """The runs' speed profiles: each --speed (default 80 km/h), or the --ramp."""
    from ..nonlinear.inputs import SpeedProfile

    if args.ramp:
        return [SpeedProfile(*args.ramp, args.duration)]
    speeds = args.speed or [80 * KMH]
    if len(speeds) > MAX_SPEEDS:
        raise InputError(f"--speed takes at most {MAX_SPEEDS} speeds, got {len(speeds)}")
    kmh = [round(v / KMH, 9) for v in speeds]
    twice = sorted({k for k in kmh if kmh.count(k) > 1})
    if twice:
        raise InputError(f"--speed {twice[0]:g} km/h given twice: give each speed once")
    return [SpeedProfile(v, v, args.duration) for v in speeds]


def _setup(args):
    """Every input checked: (nonlinear vehicle, speed profiles, track)."""
    from ..nonlinear.simulate import initial_state

    check_two_point(args)
    vehicle = base_vehicle(args)
    speeds = _speeds(args)
    nonlinear = nonlinear_contact(args).on(vehicle)
    initial_state(nonlinear, args.kick)  # a kick past the flange is refused now
    if args.nonlinear_critical_speed:
        if nonlinear.table is None:
            raise InputError("--nonlinear-critical-speed needs the profiles (--wheel, --rail)")
        if args.creep_law == "polach":
            raise InputError(
                "--nonlinear-critical-speed: Polach's law has no Hopf point to start from"
            )
    return nonlinear, speeds, _track(args, speeds), _layout(args, nonlinear, speeds)


def _layout(args, nonlinear, speeds):
    """The track layout of --layout or --curve, checked to hold the longest run, or None."""
    from ..curving.dynamic import check_run, extent

    curved = ("--cant", "--transition", "--direction")
    if not (args.layout or args.curve):
        for option in (*curved, "--cant-base"):
            refuse_unused(args, option, "without --curve or --layout")
        return None
    distance = max(float(speed.distance(speed.duration)) for speed in speeds)
    if args.layout:
        for option in curved:
            refuse_unused(args, option, "with --layout (the file gives its curves)")
        layout = _read_layout(args)
    else:
        behind, ahead = extent(nonlinear)
        layout = _curve_layout(args, distance + ahead - behind)
    check_run(nonlinear, layout, distance_m=distance)
    return layout


def _read_layout(args):
    from ..curving.layout import read_layout

    csv = str(args.layout).lower().endswith(".csv")
    base = cant_base_of(args, cant_mm=args.cant) if csv else args.cant_base
    return read_layout(args.layout, cant_base_mm=base)


def _curve_layout(args, length_m):
    """--curve's layout, `length_m` long at least: straight, transition, the curve,
    transition, straight."""
    from ..curving.layout import MIN_RADIUS_M, TrackLayout

    if args.cant is None:
        raise InputError("--curve needs --cant MM (the outer rail's superelevation; 0: none)")
    if args.curve < MIN_RADIUS_M:
        raise InputError(
            f"--curve {args.curve:g} m is sharper than the {MIN_RADIUS_M:g} m radius the "
            "model takes"
        )
    transition = TRANSITION_M if args.transition is None else args.transition
    base = cant_base_of(args, cant_mm=args.cant)
    curve = max(CURVE_M, length_m - 2 * (STRAIGHT_M + transition))
    return TrackLayout.curve(radius_m=args.curve, cant_mm=args.cant, cant_base_mm=base,
                             direction=args.direction, transition_m=transition,
                             straight_m=STRAIGHT_M, curve_m=curve)  # fmt: skip


def _fold(args, nonlinear):
    """The nonlinear critical speed [m/s] where asked and found, else None (saying why)."""
    if not args.nonlinear_critical_speed:
        return None
    from ..hunting import ContinuationError, nonlinear_critical_speed

    try:
        found = nonlinear_critical_speed(nonlinear, method="fold")
    except ContinuationError as exc:
        print(f"railsym: no nonlinear critical speed: {exc}", file=sys.stderr)
        return None
    if found.speed is None:
        print(f"railsym: nonlinear critical speed not stated: {found.reason}", file=sys.stderr)
    return found.speed


def cmd_simulate(args):
    from ..nonlinear import results

    nonlinear, speeds, track, layout = _setup(args)
    out = output_folder(args)
    if dry_run(args):
        return 0
    fold = _fold(args, nonlinear)
    runs = []
    for speed in speeds:
        sim = _run(args, nonlinear, speed, track, layout)
        columns = results.histories(sim)
        folder = f"{speed.start / KMH:g}_km_h" if len(speeds) > 1 else ""
        runs.append((sim, _write(args, out, sim, columns, folder=folder, fold=fold)))
    if len(runs) > 1:
        _report_speeds(args, runs)
    else:
        _report(args, *runs[0])
    for sim, _ in runs:
        _say_divergence(sim)
    return 2 if any(sim.diverged for sim, _ in runs) else 0


def _run(args, nonlinear, speed, track, layout=None):
    """One run with a progress bar (over the layout, where given)."""
    from functools import partial

    from ..curving.dynamic import simulate_layout
    from ..nonlinear.simulate import simulate
    from ..present.progress import bar

    run = simulate if layout is None else partial(simulate_layout, layout=layout)

    label = f"simulating {speed.start / KMH:g} km/h"
    with bar(100, label, quiet=args.quiet) as advance:
        done = [0]

        def progress(fraction):
            step = int(100 * fraction) - done[0]
            done[0] += step
            advance(step)

        return run(
            nonlinear,
            speed=speed.start,
            end_speed=speed.end,
            duration=speed.duration,
            kick=args.kick,
            track=track,
            method=args.method,
            rtol=args.tolerance,
            sample_rate=args.sample_rate,
            progress=progress,
        )


def _assessment(args, sim, columns):
    """The run's EN 14363 stability assessment as a dict; where it cannot be made (a run
    shorter than one window, a model without static wheel loads), why not."""
    from ..errors import RailsymError
    from ..nonlinear.assessment import assess

    try:
        found = assess(sim, columns=columns, frequency_hz=args.instability_frequency)
    except RailsymError as exc:
        return {"assessed": False, "reason": str(exc)}
    return found.as_dict()


def _write(args, out, sim, columns, *, folder="", fold=None):
    """Every file made in memory first, then each written atomically (under `folder` of
    the output, if given); the summary."""
    from ..nonlinear import results
    from ..present import simulation

    if args.format == "parquet":
        made = {"histories.parquet": simulation.histories_parquet(columns)}
    else:
        made = {"histories.csv": simulation.histories_csv(columns).encode()}
    if args.view:
        from ..present.viewer import page_html, simulation_data

        made["simulation.html"] = page_html(simulation_data(sim, columns=columns)).encode()
    figures = {}
    if not args.no_plots:
        for name, figure in (
            ("displacements.png", simulation.displacement_figure),
            ("forces.png", simulation.forces_figure),
            ("phase_plane.png", simulation.phase_figure),
        ):
            figures[name] = figure(sim, columns)
        if sim.curve is not None:
            figures["curving.png"] = simulation.curving_figure(sim, columns)
    names = [f"{folder}/{n}" if folder else n for n in (*made, *figures, "summary.json")]
    summary = results.summary(
        sim,
        files=[out.path / n for n in names],
        window=args.window,
        columns=columns,
        nonlinear_critical_speed=fold,
    )
    summary["en14363"] = _assessment(args, sim, columns)
    text = json.dumps(summary, indent=1) + "\n"
    for name, data in zip(names, made.values(), strict=False):
        out.write_bytes(name, data)
    for name, figure in zip(names[len(made) :], figures.values(), strict=False):
        out.save_figure(name, figure)
    out.write_text(names[-1], text)
    return summary


def _report(args, sim, summary):
    if args.json:
        print(json.dumps(summary, indent=1))
        return
    law = summary["creep_law"]
    kmh = summary["speed_km_h"]
    speed = f"{kmh[0]:g} km/h" if kmh[0] == kmh[1] else f"{kmh[0]:g} to {kmh[1]:g} km/h"
    print(
        f"{sim.vehicle.name} at {speed}, {summary['contact']}, {law} creep, "
        f"{summary['duration_s']:.2f} s simulated in {sim.stats['seconds']:.2f} s"
    )
    print(f"{'axle':<28} lateral amplitude [mm] (last {args.window} s)")
    for w in summary["wheelsets"]:
        print(f"{w['axle']:<28} {w['lateral_amplitude_mm']:.3g}")
    print(_kick_text(summary["kick"]))
    _print_assessment(summary["en14363"])
    print("\n".join(summary["files"]))


def _kick_text(kick):
    """One line: the kick, what its motion did, what that says."""
    size = "" if kick["kick_mm"] is None else f"{kick['kick_mm']:g} mm "
    outcome = "" if kick["outcome"] is None else f"{kick['outcome']}: "
    return f"{size}kick: {outcome}{kick['meaning']}"


def _print_assessment(found):
    """The EN 14363 block of the printed summary: a line per wheelset and bogie frame."""
    if not found["assessed"]:
        print(f"EN 14363 stability: not assessed ({found['reason']})")
        return
    band = found["filter"]
    print(
        f"EN 14363 stability of this run: rms over {found['window_m']:g} m windows every "
        f"{found['step_m']:g} m, band-pass {band['low_hz']:.2f}-{band['high_hz']:.2f} Hz "
        f"about f0 = {band['f0_hz']:.2f} Hz: {'passes' if found['passes'] else 'FAILS'}"
    )
    print(
        f"{'':<28} {'rms max':>8} {'':<5} {'limit':>8} {'':<5} {'ratio':>6} verdict  worst window"
    )
    rows = [(w["axle"], w["sum_Y_rms_max_kN"], w["limit_kN"], "kN", w) for w in found["wheelsets"]]
    rows += [
        (b["frame"], b["acceleration_rms_max_m_s2"], b["limit_m_s2"], "m/s^2", b)
        for b in found["bogie_frames"]
    ]
    for name, value, limit, unit, row in rows:
        verdict = "passes" if row["passes"] else "FAILS"
        value_text, limit_text, ratio_text = deciding_digits(value, limit)
        print(
            f"{name:<28} {value_text:>8} {unit:<5} {limit_text:>8} {unit:<5} "
            f"{ratio_text:>6} {verdict:<8} from {row['worst_window_start_m']:g} m "
            f"({row['worst_window_speed_km_h']:.4g} km/h)"
        )


def deciding_digits(value, limit):
    """(value, limit, value / limit) as text with the digits that tell them apart: three
    significant digits, more where those would print a value over its limit as equal."""
    for digits in range(3, 10):
        shown = f"{value:.{digits}g}", f"{limit:.{digits}g}"
        if value == limit or shown[0] != shown[1]:
            break
    ratio = value / limit
    for places in range(3, 10):
        if value == limit or f"{ratio:.{places}f}" != f"{1:.{places}f}":
            break
    return (*shown, f"{ratio:.{places}f}")


def _report_speeds(args, runs):
    """Several speeds: with --json every run's summary; else one line per speed."""
    if args.json:
        print(json.dumps({"runs": [summary for _, summary in runs]}, indent=1))
        return
    sim = runs[0][0]
    print(
        f"{sim.vehicle.name}, {runs[0][1]['contact']}, {runs[0][1]['creep_law']} creep, "
        f"EN 14363 stability (the largest rms of any wheelset's sum Y and any bogie frame's "
        "lateral acceleration, over its limit)"
    )
    print(
        f"{'speed [km/h]':>12} {'amplitude [mm]':>14} {'sum Y rms/limit [kN]':>21} "
        f"{'bogie acc rms/limit [m/s^2]':>28}  verdict"
    )
    for _, summary in runs:
        amplitude = max(w["lateral_amplitude_mm"] for w in summary["wheelsets"])
        print(f"{summary['speed_km_h'][0]:>12g} {amplitude:>14.3g} {_worst(summary['en14363'])}")
    for _, summary in runs:
        print("\n".join(summary["files"]))


def _worst(found):
    """'rms/limit rms/limit verdict' of the worst wheelset and bogie frame of a run."""
    if not found["assessed"]:
        return f"not assessed ({found['reason']})"
    cells = []
    for rows, key, limit in (
        (found["wheelsets"], "sum_Y_rms_max_kN", "limit_kN"),
        (found["bogie_frames"], "acceleration_rms_max_m_s2", "limit_m_s2"),
    ):
        worst = max(rows, key=lambda r: r["ratio"], default=None)
        cells.append("-" if worst is None else f"{worst[key]:.3g}/{worst[limit]:.3g}")
    verdict = "passes" if found["passes"] else "FAILS"
    return f"{cells[0]:>21} {cells[1]:>28}  {verdict}"


def _say_divergence(sim):
    if sim.event is not None:
        e = sim.event
        print(
            f"railsym: diverged at t = {e.time:.3f} s ({sim.speed.at(e.time) / KMH:.4g} km/h): "
            f"{e.kind} of {e.contact} ({e.detail})",
            file=sys.stderr,
        )
