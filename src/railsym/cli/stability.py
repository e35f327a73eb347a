"""Commands of stability over speed and parameters: critical-speed, locus, sensitivity
(of the critical speed, or with --curve of a curving objective), sweep."""

from __future__ import annotations

from ..errors import AnalysisError, InputError, ParameterError, RailsymError
from ..units import KMH
from .common import (
    analysis_options,
    dry_run,
    kmh,
    load_vehicle,
    options_named,
    output_folder,
    output_option,
    print_contact,
    print_files,
    print_json,
    range_option,
)
from .options import MAX_POINTS, add, given, refuse_unused


def register(command):
    p = command(
        "critical-speed",
        "linear stability over a speed range: stable and unstable intervals, the critical "
        "speed and mode, primary/secondary hunting, undamped modes and where the damping "
        "is below a threshold",
        cmd_critical_speed,
    )
    analysis_options(p)
    range_option(p)
    add(
        p,
        "--threshold",
        kind="damping_ratio",
        default=0.05,
        metavar="ZETA",
        help="also report where the least damping ratio is below ZETA (default 0.05)",
    )
    p.add_argument(
        "--nonlinear",
        action="store_true",
        help="also the nonlinear verdict: the kind of Hopf point and the nonlinear critical "
        "speed from the branch of limit cycles (the options of 'railsym bifurcation')",
    )
    from .bifurcation import branch_options, method_options

    branch_options(p)
    method_options(p)
    p = command(
        "locus",
        "root locus and damping/frequency against speed (CSV and PNG), modes tracked by "
        "eigenvector similarity",
        cmd_locus,
    )
    analysis_options(p)
    range_option(p)
    add(
        p,
        "--points",
        type=_points,
        default=120,
        metavar="N",
        help=f"number of speeds, 2 to {MAX_POINTS} (default 120)",
    )
    output_option(p)
    _sensitivity_command(command)
    _sweep_command(command)


def _points(text):
    from .options import count

    return count(2, MAX_POINTS, "--points")(text)


def _sensitivity_command(command):
    p = command(
        "sensitivity",
        "elasticity of the linear critical speed to each parameter (ranked table, CSV, "
        "tornado plot), or with --curve of a curving objective (exact, by the implicit-"
        "function theorem on the steady state)",
        cmd_sensitivity,
    )
    analysis_options(p)
    range_option(p)
    add(
        p,
        "--parameters",
        kind="pattern",
        nargs="+",
        help="names or patterns of parameters (default: all)",
    )
    add(
        p,
        "--method",
        choices=("exact", "fd"),
        default="exact",
        metavar="{exact,fd}",
        help="exact: from the eigenvalue derivatives at the crossing (default); fd: central "
        "differences, a cross-check",
    )
    add(
        p,
        "--step",
        kind="relative_step",
        default=0.05,
        help="relative step of --method fd, in (0, 0.5) (default 0.05)",
    )
    _curving_sensitivity_options(p)
    output_option(p)


#: The options of `sensitivity --curve` alone, and those of the critical speed's alone.
CURVING_OPTIONS = ("--objective", "--cant-base", "--creep-law", "--friction", "--surface",
                   "--contact-smoothing")  # fmt: skip
CRITICAL_SPEED_OPTIONS = ("--speed-range", "--method", "--step")


def _curving_sensitivity_options(p):
    from .curving import cant_base_option, smoothing_option
    from .simulate import _contact_options
    from .tradeoff import OBJECTIVE_NAMES

    add(p, "--curve", kind="curve", help="the elasticities of a curving objective in this "
        "steady curve instead of the critical speed's: R=METRES,cant=MM,speed=KMH or "
        "R=METRES,deficiency=MM,speed=KMH (the nonlinear equilibrium on the profiles' "
        "contact with the creep options, as railsym curving; exact, in milliseconds after "
        "the solve)")  # fmt: skip
    add(p, "--objective", choices=OBJECTIVE_NAMES, default="T_gamma", help="with --curve: "
        "the largest angle of attack, T gamma, |Y/Q| or |sum Y| over the axles and wheels "
        "(default T_gamma, as railsym tradeoff)")  # fmt: skip
    cant_base_option(p)
    _contact_options(p)
    smoothing_option(p)


def _curving_sensitivity(args):
    """sensitivity --curve: every input checked (the curve, the contact, the parameter
    names), then the steady state and its exact elasticities (railsym.studies
    .curving_sensitivity)."""
    from ..curving.derivatives import parameter_names
    from ..curving.steady import CurvingProblem
    from ..present import plots, tables
    from ..studies.curving_sensitivity import curving_sensitivity
    from .curving import steady_curves
    from .simulate import base_vehicle, nonlinear_contact

    for option in CRITICAL_SPEED_OPTIONS:
        refuse_unused(args, option, "with --curve (the critical speed's)")
    args.curve = [args.curve]
    (curve,) = steady_curves(args)
    vehicle = base_vehicle(args)
    contact = nonlinear_contact(args)
    nonlinear = contact.on(vehicle)
    names = _curving_names(args.parameters, parameter_names(nonlinear))
    try:  # each axle on its own body (the linear curving is not differentiated)
        CurvingProblem(nonlinear, curve, compiled=False)
    except ParameterError as exc:
        raise InputError(str(exc).partition("; use the linear curving")[0]) from None
    out = output_folder(args)
    if dry_run(args):
        return 0
    result = curving_sensitivity(nonlinear, curve, parameters=names, objectives=[args.objective])
    found = result.objectives[args.objective]
    if found.why:  # no number where the objective has none or no derivative
        what = "has no value" if found.value is None else "is not differentiable here"
        raise AnalysisError(f"the {found.words} {what}: {found.why}")
    figure = plots.tornado_figure(
        found.rows, vehicle.name, vehicle.parameter_set,
        quantity=f"the {found.words} on {_curve_short(curve)}",
    )  # fmt: skip
    files = [out.write_text("curving_sensitivity.csv", tables.curving_sensitivity_csv(found)),
             out.save_figure("curving_sensitivity.png", figure)]  # fmt: skip
    if args.json:
        summary = result.as_dict(args.objective)
        print_json({**summary, "contact": contact.words(), "files": [str(f) for f in files]})
        return 0
    print("\n".join([*_curving_lines(result, found, contact.words()), *map(str, files)]))
    return 0


def _curve_short(c):
    return f"R {c.radius_m:g} m, cant {c.cant_mm:.0f} mm, {c.speed / KMH:g} km/h"


def _curving_names(patterns, names):
    """The names among `names` (the model's parameters and the creep law's) matching any
    of the --parameters patterns, or None (all)."""
    import fnmatch

    from ..vehicle.parameters import suggest

    if not patterns:
        return None
    out = []
    for pattern in patterns:
        matched = [n for n in names if fnmatch.fnmatchcase(n, pattern)]
        if not matched:
            raise InputError(f"--parameters {pattern}: no parameter of the model or the creep "
                             f"law matches{suggest(pattern, names)}")  # fmt: skip
        out += [n for n in matched if n not in out]
    return out


def _curving_lines(result, found, contact_words):
    from ..studies.tradeoff import curve_words

    head = [f"{curve_words(result.curve)}; {contact_words}"]
    head.append(f"{found.words} {found.value:.4g} {found.unit} at {found.at}")
    if found.note:
        head.append(f"note: {found.note}")
    head.append(f"elasticity d ln({found.objective})/d ln(p), {result.method}; "
                f"{result.seconds * 1e3:.0f} ms after the solve:")  # fmt: skip
    head.append(f"{'parameter':<44} {'value':>12} {'unit':<8} {'elasticity [-]':>14}  note")
    for r in found.rows:
        e = "-" if r.elasticity is None else f"{r.elasticity:+.4f}"
        head.append(f"{r.parameter:<44} {r.value:>12.5g} {r.unit:<8} {e:>14}  {r.note}")
    return head


def _sweep_command(command):
    p = command(
        "sweep",
        "linear critical speed against one parameter, or with --map the least damping "
        "ratio over parameter and speed; with --amplitudes and profiles, the quasi-linear "
        "critical speed against the amplitude of the wheelset's oscillation; with "
        "--nonlinear, the nonlinear critical speed and the Hopf kind beside the linear one "
        "against friction, a profile option or a parameter",
        cmd_sweep,
    )
    analysis_options(p)
    range_option(p)
    add(p, "--parameter", kind="name", help="parameter to sweep")
    group = p.add_mutually_exclusive_group()
    add(group, "--values", kind="value", nargs="+", help="values (units allowed, e.g. '5 MN/m')")
    add(
        group,
        "--percent",
        kind="percent",
        help="9 values from -X %% to +X %% of the current value",
    )
    add(
        group,
        "--amplitudes",
        kind="amplitude",
        nargs="+",
        help="amplitudes [mm] of the wheelset's lateral oscillation (with --wheel and "
        "--rail, no --parameter): the contact quasi-linearised at each",
    )
    p.add_argument("--map", action="store_true", help="stability map over parameter x speed")
    p.add_argument(
        "--nonlinear",
        action="store_true",
        help="the nonlinear critical speed, the Hopf point and its kind beside the linear "
        "critical speed at each value, from the branch of limit cycles (the options of "
        "'railsym bifurcation'); --parameter may also be friction, inclination or "
        "flange_back",
    )
    from .bifurcation import branch_options
    from .studies import worker_options

    branch_options(p)
    worker_options(p, when="with --nonlinear, one branch each: ")
    output_option(p)


def cmd_critical_speed(args):
    from ..linear.stability import critical_speed

    if args.nonlinear:
        return _nonlinear_verdict(args)
    _refuse_branch_options(args)
    vehicle = load_vehicle(args)
    if dry_run(args):
        return 0
    result = critical_speed(vehicle, speed_range=args.speed_range, damping_threshold=args.threshold)
    if args.json:
        print_json(result.as_dict(), args)
        return 0
    low, high = (v / KMH for v in args.speed_range)
    print_contact(args)
    print(
        f"{vehicle.title}; parameter set {vehicle.parameter_set}; {low:g}-{high:g} km/h "
        "(linear model)"
    )
    print(f"status: {result.status}")
    print_verdict(result, contact=getattr(args, "contact", None))
    for i in result.intervals:
        print(f"  {i.text()}")
    for kind in ("primary", "secondary"):
        print(f"{kind} hunting: {result.kind_text(kind)}")
    spans = (
        ", ".join(
            f"{i.low / KMH:.1f}-{i.high / KMH:.1f} km/h"
            + (f" ({i.modes[0].name})" if i.modes else "")
            for i in result.threshold_intervals
        )
        or "nowhere in range"
    )
    print(f"least damping ratio (lateral modes below 20 Hz) below {args.threshold:g}: {spans}")
    if result.undamped:
        names = ", ".join(f"{m.name} ({m.frequency_hz:.2f} Hz)" for m in result.undamped)
        print(f"undamped modes: {names}: add damping, or these are not a stability result")
    for c in result.crossings:
        print(
            f"  crossing at {c.speed / KMH:.1f} km/h: {c.mode.name} ({c.instability}) "
            f"{'becomes unstable' if c.onset else 'becomes stable again'}"
        )
    return 0


#: Options of the branch and the nonlinear contact (critical-speed and sweep --nonlinear).
BRANCH_OPTIONS = (
    "--creep-law",
    "--friction",
    "--surface",
    "--points",
    "--start-amplitude",
    "--contact-smoothing",
)
#: Options of critical-speed --nonlinear's methods (cli/bifurcation.py).
METHOD_OPTIONS = ("--method", "--speeds", "--step", "--kick", "--ramp-rate", "--duration")
#: Options of sweep --nonlinear only.
NONLINEAR_SWEEP_OPTIONS = (*BRANCH_OPTIONS, "--workers", "--scheduler")


def _refuse_branch_options(args):
    for option in (*BRANCH_OPTIONS, *METHOD_OPTIONS):
        refuse_unused(args, option, "without --nonlinear")


def _nonlinear_verdict(args):
    """The nonlinear critical speed by --method beside the linear critical speed and the
    Hopf point (railsym.nonlinear_critical_speed; nothing written)."""
    from .bifurcation import answer, method_settings, refuse_unstated, setup

    refuse_unused(args, "--threshold", "with --nonlinear")
    settings = method_settings(args)
    made = setup(args, simulated=args.method in ("ramp", "excitation"))
    if made is None:
        return 0
    result = answer(args, *made, settings)
    if args.json:
        print_json(result.as_dict())
    else:
        print(result.text())
    return refuse_unstated(result)


def print_verdict(result, *, contact=None):
    """The linear critical speed and the mode that loses stability first, in words; on
    profiles, what the contact is linearised at (the nonlinear analyses' linear critical
    speed is another one, at zero amplitude)."""
    mode = result.mode
    label = "linear critical speed" + ("" if contact is None else f" ({contact.linearised()})")
    if result.unstable_at_start:
        print(
            f"{label}: none: unstable already at "
            f"{result.speed_range[0] / KMH:g} km/h (the lowest speed examined)"
        )
    else:
        print(f"{label}: {kmh(result.critical_speed)}")
    if mode is not None:
        what = (
            f"hunting, a Hopf point ({mode.hunting_kind} hunting)"
            if mode.oscillatory
            else "divergence, a static instability"
        )
        print(f"  mode: {mode.name}: {what}, {mode.frequency_hz:.2f} Hz")


def cmd_locus(args):
    import numpy as np

    from ..linear.locus import root_locus
    from ..linear.stability import critical_speed
    from ..present import plots, tables
    from ..present.progress import bar

    vehicle = load_vehicle(args)
    out = output_folder(args)
    if dry_run(args):
        return 0
    low, high = args.speed_range
    with bar(args.points, "root locus", quiet=args.quiet) as advance:
        locus = root_locus(vehicle, np.linspace(low, high, args.points), progress=advance)
    crit = critical_speed(vehicle, speed_range=args.speed_range)
    figures = {
        "locus.png": plots.locus_figure(locus, crit),
        "damping.png": plots.damping_figure(locus, critical=crit),
    }
    files = [out.write_text("locus.csv", tables.locus_csv(locus))]
    files += [out.save_figure(name, fig) for name, fig in figures.items()]
    print_files(args, files, least_stable_mode=locus.label(locus.least_stable_mode()))
    return 0


def cmd_sensitivity(args):
    from ..linear.sensitivity import sensitivity
    from ..present import plots, tables
    from ..present.progress import bar
    from ..vehicle.parameters import select

    if args.curve:
        return _curving_sensitivity(args)
    for option in CURVING_OPTIONS:
        refuse_unused(args, option, "without --curve")
    if args.method != "fd":
        refuse_unused(args, "--step", "without --method fd")
    vehicle = load_vehicle(args)
    names = select(vehicle.model, args.parameters) if args.parameters else None
    out = output_folder(args)
    if dry_run(args):
        return 0
    count = len(names or vehicle.model.parameter_names)
    with bar(count, "sensitivity", quiet=args.quiet) as advance:
        result = sensitivity(
            vehicle,
            names,
            method=args.method,
            step=args.step,
            speed_range=args.speed_range,
            progress=advance,
        )
    figure = plots.tornado_figure(result.rows, vehicle.name, vehicle.parameter_set)
    out.write_text("sensitivity.csv", tables.sensitivity_csv(result))
    out.save_figure("sensitivity.png", figure)
    if args.json:
        print_json(result.as_dict(), args)
        return 0
    print_contact(args)
    print(
        f"linear critical speed {result.critical_speed / KMH:.1f} km/h; elasticity "
        f"(dVc/Vc)/(dp/p), {result.method_text()}:"
    )
    print(f"{'parameter':<44} {'value':>12} {'unit':<8} {'elasticity [-]':>14}  note")
    for r in result.rows:
        e = "-" if r.elasticity is None else f"{r.elasticity:+.4f}"
        print(f"{r.parameter:<44} {r.value:>12.5g} {r.unit:<8} {e:>14}  {r.note}")
    return 0


def _sweep_values(args, vehicle):
    """The swept values in model units, each checked against the parameter's domain."""
    import numpy as np

    from ..vehicle.parameters import check_value

    spec = vehicle.model.spec(args.parameter)
    if args.percent is not None:
        base = vehicle[args.parameter]
        values = list(base * np.linspace(1 - args.percent / 100, 1 + args.percent / 100, 9))
    else:
        values = args.values
    return [check_value(spec, v, "sweep") for v in values]


def _check_sweep_options(args):
    if args.amplitudes is not None:
        refuse_unused(args, "--amplitude", "with --amplitudes")
        for option in ("--parameter", "--map"):
            if given(args, option) or (option == "--map" and args.map):
                raise InputError(f"{option} has no effect with --amplitudes")
        if args.wheel is None or args.rail is None:
            raise InputError("--amplitudes needs the profiles: give --wheel and --rail")
        return
    if args.parameter is None:
        raise InputError("give --parameter with --values or --percent (or --amplitudes)")
    if args.values is None and args.percent is None:
        raise InputError(f"give the values of {args.parameter}: --values or --percent")


def cmd_amplitude_sweep(args, vehicle):
    from ..present.progress import bar
    from ..studies.amplitude import amplitude_sweep

    out = output_folder(args)
    if dry_run(args):
        return 0
    with (
        bar(len(args.amplitudes), "sweep", quiet=args.quiet) as advance,
        options_named(amplitude_mm=("--amplitudes", "mm")),
    ):
        result = amplitude_sweep(vehicle, args.contact_table, args.amplitudes,
                                 method=args.conicity_method, speed_range=args.speed_range,
                                 progress=advance)  # fmt: skip
    return _write_sweep(args, out, result)
    print(result.note)
    print(f"{'amplitude [mm]':>14} {'conicity':>9}   linear critical speed [km/h]   mode")
    for r in result.rows:
        v = r["linear_critical_speed_km_h"]
        shown = "unstable at start" if r["unstable_at_start"] else (
            "none in range" if v is None else f"{v:.1f}")  # fmt: skip
        print(f"{r['value']:>14g} {r['equivalent_conicity']:>9.4f}   {shown:>26}   "
              f"{r['mode'] or ''}")  # fmt: skip
    return 0


def cmd_sweep(args):
    import numpy as np

    from ..linear.sensitivity import stability_map, sweep
    from ..present import plots, tables
    from ..present.progress import bar

    if args.nonlinear:
        return cmd_nonlinear_sweep(args)
    for option in NONLINEAR_SWEEP_OPTIONS:
        refuse_unused(args, option, "without --nonlinear")
    _check_sweep_options(args)
    vehicle = load_vehicle(args)
    if args.amplitudes is not None:
        return cmd_amplitude_sweep(args, vehicle)
    values = _sweep_values(args, vehicle)
    swept = [t for t in args.overrides + args.scale if t.partition("=")[0] == args.parameter]
    if swept:
        raise InputError(
            f"--set/--scale {swept[0]!r}: {args.parameter} is the swept parameter; its "
            "values come from --values or --percent"
        )
    if args.map and len(values) < 2:
        raise InputError(f"--map needs at least 2 values of {args.parameter}, got {len(values)}")
    out = output_folder(args)
    if dry_run(args):
        return 0
    if args.map:
        with bar(len(values), "stability map", quiet=args.quiet) as advance:
            speeds = np.linspace(*args.speed_range, 60)
            result = stability_map(vehicle, args.parameter, values, speeds, progress=advance)
        figure = plots.map_figure(result)  # before any file: a failure leaves none
        files = [
            out.write_text("map.csv", tables.map_csv(result)),
            out.save_figure("map.png", figure),
        ]
        print_files(args, files)
        return 0
    with bar(len(values), "sweep", quiet=args.quiet) as advance:
        result = sweep(
            vehicle, args.parameter, values, speed_range=args.speed_range, progress=advance
        )
    return _write_sweep(args, out, result)


def _write_sweep(args, out, result):
    """sweep.csv and sweep.png, then the rows (or the JSON) and the files written."""
    from ..present import plots, tables

    figure = plots.sweep_figure(result, args.speed_range[1])
    files = [
        out.write_text("sweep.csv", tables.sweep_csv(result)),
        out.save_figure("sweep.png", figure),
    ]
    if args.json:
        print_json({**result.as_dict(), "files": [str(f) for f in files]}, args)
        return 0
    print_contact(args)
    if result.note:
        print(result.note)
    _print_sweep(result)
    print("\n".join(map(str, files)))
    return 0


def _print_sweep(result):
    """One line a row: the value (with its equivalent conicity in an amplitude sweep), the
    linear critical speed, the mode and any stable window above it, as the CSV has them."""
    conicity = result.parameter == "amplitude"
    head = f"{result.parameter} [{result.unit}]"
    print(f"{head:>14} " + ("conicity " if conicity else "")
          + "  linear critical speed [km/h]   mode")  # fmt: skip
    for r in result.rows:
        v = r["linear_critical_speed_km_h"]
        shown = (
            "unstable at start"
            if r["unstable_at_start"]
            else ("none in range" if v is None else f"{v:.1f}")
        )
        value = f"{r['value']:>14.6g} " + (f"{r['equivalent_conicity']:>9.4f}" if conicity else "")
        windows = f"; {r['windows']}" if r["windows"] else ""
        print(f"{value}   {shown:>26}   {r['mode'] or ''}{windows}")


def cmd_nonlinear_sweep(args):
    """sweep --nonlinear: a branch per value (railsym.studies.nonlinear), the rows as CSV,
    JSON and a figure of both critical speeds against the value."""
    import json

    from ..present.bifurcation import nonlinear_sweep_csv, nonlinear_sweep_figure
    from ..present.progress import bar
    from ..studies.nonlinear import check, nonlinear_sweep

    case, values = _nonlinear_case(args)
    out = output_folder(args)
    named = options_named(flange_back_mm=("--values", "mm"), inclination=("--values", ""))
    if args.dry_run:  # checked before the dry run says every input was
        with named:
            check(case, args.parameter, values)
    if dry_run(args):
        return 0
    with bar(len(values), "nonlinear sweep", quiet=args.quiet) as advance, named:
        result = nonlinear_sweep(case, args.parameter, values, workers=args.workers,
                                 scheduler=args.scheduler, progress=advance)  # fmt: skip
    figure = nonlinear_sweep_figure(result)
    data = result.as_dict()
    files = [
        out.write_text("nonlinear_sweep.csv", nonlinear_sweep_csv(result)),
        out.write_text("nonlinear_sweep.json", json.dumps(data, indent=1) + "\n"),
        out.save_figure("nonlinear_sweep.png", figure),
    ]
    if args.json:
        print_json({**data, "files": [str(f) for f in files]})
        return 0
    print(result.note)
    print(f"{args.parameter} [{result.unit}]   linear   Hopf [km/h] (kind)   nonlinear [km/h]")
    for r in result.rows:
        print(_nonlinear_row_text(r))
    print_files(args, files)
    return 0


def _nonlinear_row_text(r):
    if r["error"]:
        return f"{r['value']:>12.6g}   {r['error']}"
    nonlinear = r["nonlinear_critical_speed_km_h"]
    if nonlinear is not None:
        shown = f"{nonlinear:.1f}"
    elif r["partial"]:
        bound = r["nonlinear_critical_speed_bound_km_h"]
        shown = "none (partial" + ("" if bound is None else f"; at most {bound:.1f}") + ")"
    else:
        shown = "none on the branch followed"
    return (
        f"{r['value']:>12.6g}   {r['linear_critical_speed_zero_amplitude_km_h']:6.1f}   "
        f"{r['hopf_speed_km_h']:6.1f} ({r['hopf']})   {shown}"
    )


def _nonlinear_case(args):
    """(Case, values) of sweep --nonlinear's options, every option checked."""
    from ..hunting.continuation import Settings
    from ..studies.nonlinear import Case
    from .simulate import base_vehicle, nonlinear_contact

    if args.map or args.amplitudes is not None:
        raise InputError(
            f"{'--map' if args.map else '--amplitudes'} has no effect with --nonlinear (the "
            "nonlinear contact follows the tables at every shift)"
        )
    if args.parameter is None or (args.values is None and args.percent is None):
        raise InputError("sweep --nonlinear needs --parameter and its --values (or --percent)")
    vehicle = base_vehicle(args)
    settings = Settings(
        points=args.points,
        speed_range=tuple(args.speed_range),
        start_amplitude=args.start_amplitude,
    )
    case = Case(
        model=vehicle.name,
        params=vehicle.params,
        contact=nonlinear_contact(args),
        settings=settings,
        backend=args.backend,
    )
    return case, _nonlinear_values(args, vehicle)


def _nonlinear_values(args, vehicle):
    """The swept values: of a contact quantity read by its option's kind, of a model
    parameter checked in its domain; the swept quantity's own option refused."""
    from ..studies.nonlinear import CONTACT_QUANTITIES
    from .options import KINDS

    name = args.parameter
    if name not in CONTACT_QUANTITIES:
        for text in args.overrides + args.scale:
            if text.partition("=")[0].strip() == name:
                raise InputError(f"--set/--scale {text!r}: {name} is the swept parameter")
        return _sweep_values(args, vehicle)
    refuse_unused(args, "--" + name.replace("_", "-"), f"when {name} is swept (--values)")
    if args.values is None:
        raise InputError(f"--percent works on a model parameter: give the values of {name}")
    try:
        return [KINDS[name].read(str(v)) for v in args.values]
    except (ValueError, RailsymError) as exc:
        raise InputError(f"--values of {name}: {exc}") from None
