"""The report command: one folder with a Markdown report and its figures."""

from __future__ import annotations

from ..errors import InputError
from ..units import KMH
from . import simulate
from .common import (
    analysis_options,
    dry_run,
    load_vehicle,
    output_folder,
    output_option,
    print_contact,
    print_json,
    range_option,
)
from .options import add, count, refuse_unused

#: At most this many speeds in the simulation section: each is a run and a figure.
MAX_KICK_RUNS = 8


def register(command):
    p = command("report", "write a Markdown report with figures into the output folder", cmd_report)
    analysis_options(p)
    range_option(p)
    add(
        p,
        "--speed",
        kind="speed",
        default=80 * KMH,
        help="speed of the eigenvalue table [km/h] (80)",
    )
    add(p, "--points", type=count(2, 2000, "--points"), default=120, metavar="N",
        help="speeds of the root locus (default 120)")  # fmt: skip
    add(p, "--threshold", kind="damping_ratio", default=0.05, metavar="ZETA",
        help="damping ratio the report marks (default 0.05)")  # fmt: skip
    p.add_argument(
        "--no-sensitivity",
        action="store_true",
        help="skip the sensitivity ranking (the slowest part)",
    )
    add(
        p,
        "--published",
        kind="calibration",
        help="calibration whose published figures the report compares with (file or bundled "
        "name, e.g. sharma2013_all; default: the model's first bundled one)",
    )
    add(
        p,
        "--track",
        kind="track",
        default="fra-4",
        help="irregularity spectrum of the ride section (default fra-4; 'none' for no section)",
    )
    add(
        p,
        "--simulate",
        kind="speed",
        nargs="+",
        default=[],
        metavar="KMH",
        help="add a nonlinear simulation section: at each of these speeds [km/h], railsym "
        f"simulate's default run (a {simulate.KICK_M * 1e3:g} mm kick, "
        f"{simulate.DURATION_S:g} s, {simulate.CREEP_LAW} creep at mu = "
        f"{simulate.FRICTION:g}, the linear model's cone); at most {MAX_KICK_RUNS} speeds",
    )
    p.add_argument(
        "--nonlinear",
        action="store_true",
        help="add a nonlinear critical speed section (with --wheel/--rail): the Hopf point "
        "of the nonlinear vehicle and its kind, a ramp, and the fold of the large stable "
        "cycles from the ramp's cycle (Shen-Hedrick-Elkins at mu = 0.4 and 0.2, the table "
        "smoothed over 0.1 mm; about 30 s on icf37)",
    )
    _curving_options(p)
    output_option(p)


def _curving_options(p):
    p.add_argument(
        "--curving",
        action="store_true",
        help="add a steady curving section (with --wheel/--rail): the equilibrium on left "
        "curves of 3000-250 m with 100 mm cant at 80 km/h (railsym curving's defaults; a few "
        "seconds)",
    )
    add(p, "--tradeoff", kind="factor_range", action="append", default=[], help="add a "
        "stability-curving trade-off section (with --wheel/--rail and --curve): the linear "
        "critical speed over --speed-range against the largest T gamma in the curves over "
        "designs scaling this parameter (or pattern) between the factors, e.g. "
        "'primary_longitudinal_stiffness=0.3:3x' (repeatable: a Latin hypercube refined "
        "about its front), its Pareto front and where the current set lies (railsym "
        "tradeoff's defaults: 9 designs and the current set, railsym curving's contact; "
        "seconds with one parameter)")  # fmt: skip
    add(p, "--curve", kind="curve", action="append", default=[], help="with --tradeoff: a "
        "steady curve R=METRES,cant=MM,speed=KMH or R=METRES,deficiency=MM,speed=KMH "
        "(repeatable; the worst over the curves)")  # fmt: skip
    add(p, "--cant-base", kind="millimetres", metavar="MM", help="the curving and trade-off "
        "sections' cant base [mm] (default by --gauge: 1500 standard, 1750 "
        "indian-broad)")  # fmt: skip


def cmd_report(args):
    from ..linear.stability import critical_speed
    from ..present import report
    from ..present.progress import bar
    from ..ride_quality.response import spectrum

    vehicle = load_vehicle(args)
    track = None if args.track == "none" else args.track
    if track is not None:
        spectrum(track)  # a bad track is refused before the report starts
    if args.published:
        report.published_calibration(vehicle.name, args.published)
    runs = _kick_runs(args, vehicle)
    hunting = None
    if args.nonlinear:
        from ..present.hunting import HuntingOptions

        if args.contact_table is None:
            raise InputError("report --nonlinear needs profiles: give --wheel, --rail and --gauge")
        simulate.refuse_one_wheel(args, "report --nonlinear")
        hunting = HuntingOptions(speed_range=tuple(args.speed_range))
    curving, cant_base = _curving(args)
    tradeoff = _tradeoff(args, vehicle)
    out = output_folder(args)
    if dry_run(args):
        return 0
    options = report.ReportOptions(
        speed=args.speed,
        speed_range=args.speed_range,
        points=args.points,
        threshold=args.threshold,
        with_sensitivity=not args.no_sensitivity,
        published=args.published,
        track=track,
        contact_table=args.contact_table,
        simulation=runs,
        hunting=hunting,
        curving=curving,
        cant_base_mm=cant_base,
        tradeoff=tradeoff,
    )
    steps = 1 + (0 if args.no_sensitivity else len(vehicle.model.parameter_names))
    with bar(steps, "report", quiet=args.quiet) as advance:
        path = report.build(vehicle, out, options=options, progress=advance)
    crit = critical_speed(vehicle, speed_range=args.speed_range)  # the report's, cached
    if args.json:
        print_json({"report": str(path), "linear_critical_speed_km_h": _km_h(crit)}, args)
        return 0
    print_contact(args)
    print(f"{vehicle.title}, parameter set {vehicle.parameter_set}:")
    print(f"  {crit.status} (linear model)")
    if crit.mode is not None:
        print(f"  mode losing stability first: {crit.mode.name} ({crit.mode.frequency_hz:.2f} Hz)")
    print(f"report written: {path}")
    return 0


def _curving(args):
    """(the curving section's options or None, its cant base [mm]), checked first."""
    from .common import cant_base_of

    if not args.curving:
        if not args.tradeoff:
            refuse_unused(args, "--cant-base", "without --curving or --tradeoff")
        return None, 1500.0
    if args.contact_table is None:
        raise InputError("report --curving needs profiles: give --wheel, --rail and --gauge")
    from ..present.curving import CurvingOptions

    options = CurvingOptions()
    return options, cant_base_of(args, cant_mm=options.cant_mm)


def _tradeoff(args, vehicle):
    """The trade-off section's options, every input checked (None: no section)."""
    if not args.tradeoff:
        if args.curve:
            raise InputError("--curve has no effect without --tradeoff")
        return None
    if args.contact_table is None:
        raise InputError("report --tradeoff needs profiles: give --wheel, --rail and --gauge")
    from ..nonlinear.system import Contact
    from ..present.curving import CurvingOptions
    from ..present.tradeoff import TradeoffOptions
    from ..studies.tradeoff import check_curving, check_inputs
    from .curving import steady_curves
    from .simulate import profiles_of
    from .tradeoff import vary_of

    curving = CurvingOptions()
    contact = Contact(profiles=profiles_of(args), creep=curving.creep, friction=curving.friction,
                      surface=None, smoothing=curving.smoothing)  # fmt: skip
    options = TradeoffOptions(vary=vary_of(args.tradeoff, vehicle, "--tradeoff"),
                              curves=tuple(steady_curves(args)), contact=contact)  # fmt: skip
    check_inputs(vehicle, vary=options.vary, points=options.points, curves=options.curves,
                 objective=options.objective, contact=contact)  # fmt: skip
    check_curving(vehicle, options.curves, contact=contact)
    return options


def _kick_runs(args, vehicle):
    """The simulation section's runs, checked before the report starts (None: none)."""
    from ..present.report import KickRuns, kick_vehicle

    if not args.simulate:
        return None
    if len(args.simulate) > MAX_KICK_RUNS:
        raise InputError(
            f"--simulate takes at most {MAX_KICK_RUNS} speeds, got {len(args.simulate)}"
        )
    runs = KickRuns(
        speeds=tuple(args.simulate),
        kick=simulate.KICK_M,
        duration=simulate.DURATION_S,
        creep=simulate.CREEP_LAW,
        friction=simulate.FRICTION,
    )
    kick_vehicle(vehicle, runs)  # a model without wheel-rail contacts is refused here
    return runs


def _km_h(crit):
    return None if crit.critical_speed is None else round(crit.critical_speed / KMH, 2)
