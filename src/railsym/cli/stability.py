"""Commands of stability over speed and parameters: critical-speed, locus, sensitivity
(of the critical speed, or with --curve of a curving objective), sweep."""

from __future__ import annotations

from ..curving.steady import CONTACT_SMOOTHING_MM as CURVING_SMOOTHING_MM
from ..errors import InputError, RailsymError
from ..hunting.excitation import EXCITATION_DURATION_S
from .common import (
    dry_run,
    load_vehicle,
    options_named,
    output_folder,
    refuse,
    show,
    steady_curves,
)
from .nonlinear import (
    answer,
    base_vehicle,
    method_settings,
    nonlinear_contact,
    refuse_unstated,
    setup,
)
from .options import KINDS, refuse_unused
from .registry import flags


def register(command):
    command(
        "critical-speed",
        "linear stability over a speed range: stable and unstable "
        "intervals, the critical speed and mode, primary/secondary hunting, undamped "
        "modes and where the damping is below a threshold",
        cmd_critical_speed,
        "analysis speed_range threshold nonlinear_verdict branch methods",
        duration=EXCITATION_DURATION_S,
    )
    command(
        "locus",
        "root locus and damping/frequency against speed: CSV and PNG, modes "
        "tracked by eigenvector similarity",
        cmd_locus,
        "analysis speed_range locus_points output",
    )
    command(
        "sensitivity",
        "elasticity of the linear critical speed to each parameter, or with --curve of a "
        "curving objective: a ranked table, CSV and tornado plot (exact, by the "
        "implicit-function theorem on the steady state)",
        cmd_sensitivity,
        "analysis speed_range parameters sensitivity_method fd_step curve curving_objective output",
        contact_smoothing=CURVING_SMOOTHING_MM,
    )
    command(
        "sweep",
        "linear critical speed against one parameter, or with --map the least "
        "damping ratio over parameter and speed; with --amplitudes and profiles, the "
        "quasi-linear critical speed against the amplitude of the wheelset's "
        "oscillation; with --nonlinear, the nonlinear critical speed and the Hopf kind "
        "beside the linear one against friction, a profile option or a parameter",
        cmd_sweep,
        "analysis speed_range parameter values|percent|amplitudes map nonlinear_sweep branch "
        "where_rows_run output",
    )


#: Options of the branch and the nonlinear contact (critical-speed and sweep --nonlinear),
#: of critical-speed --nonlinear's methods, and of a curving sensitivity's.
BRANCH_OPTIONS, METHOD_OPTIONS = flags("branch"), flags("methods")
CURVING_OPTIONS = flags("curving_objective")


def cmd_critical_speed(args):
    from ..linear.stability import critical_speed

    if args.nonlinear:
        return _nonlinear_verdict(args)
    refuse_unused(args, (*BRANCH_OPTIONS, *METHOD_OPTIONS), "without --nonlinear")
    vehicle = load_vehicle(args)
    if dry_run(args):
        return 0
    result = critical_speed(vehicle, speed_range=args.speed_range, damping_threshold=args.threshold)
    show(args, result.as_dict(), result.text(title=vehicle.title, contact=args.contact))


def _nonlinear_verdict(args):
    """The nonlinear critical speed by --method beside the linear critical speed and the
    Hopf point (railsym.nonlinear_critical_speed; nothing written)."""
    refuse_unused(args, "--threshold", "with --nonlinear")
    settings = method_settings(args)
    made = setup(args, simulated=args.method in ("ramp", "excitation"))
    if made is None:
        return 0
    result = answer(args, *made, settings)
    show(args, result.as_dict(), result.text())
    return refuse_unstated(result)


def cmd_locus(args):
    import numpy as np

    from ..linear.locus import root_locus
    from ..present import plots, tables
    from ..present.progress import bar

    vehicle = load_vehicle(args)
    out = output_folder(args)
    if dry_run(args):
        return 0
    with bar(args.points, "root locus", quiet=args.quiet) as advance:
        locus = root_locus(vehicle, np.linspace(*args.speed_range, args.points), progress=advance)
    figures = plots.locus_figures(vehicle, locus)
    files = [out.write_text("locus.csv", tables.locus_csv(locus))]
    files += [out.save_figure(name, fig) for name, fig in figures.items()]
    data = {"files": [], "least_stable_mode": locus.label(locus.least_stable_mode())}
    show(args, data, "", files)  # the files first, as they were


def cmd_sensitivity(args):
    from ..linear.sensitivity import sensitivity
    from ..present import plots, tables
    from ..present.progress import bar
    from ..vehicle.parameters import select

    if args.curve:
        return _curving_sensitivity(args)
    refuse_unused(args, CURVING_OPTIONS, "without --curve")
    if args.method != "fd":
        refuse_unused(args, "--step", "without --method fd")
    vehicle = load_vehicle(args)
    names = select(vehicle.model, args.parameters) if args.parameters else None
    out = output_folder(args)
    if dry_run(args):
        return 0
    with bar(len(names or vehicle.model.parameter_names), "sensitivity", quiet=args.quiet) as step:
        result = sensitivity(vehicle, names, method=args.method, step=args.step,
                             speed_range=args.speed_range, progress=step)  # fmt: skip
    figure = plots.tornado_figure(result.rows, vehicle.name, vehicle.parameter_set)
    out.write_text("sensitivity.csv", tables.sensitivity_csv(result))
    out.save_figure("sensitivity.png", figure)
    show(args, result.as_dict(), result.text())


def _curving_sensitivity(args):
    """sensitivity --curve: every input checked (the curve, the contact, the parameter
    names), then the steady state and its exact elasticities (railsym.studies
    .curving_sensitivity)."""
    from ..curving.derivatives import matching_parameters
    from ..present import plots, tables
    from ..studies.curving_sensitivity import check, curving_sensitivity
    from ..studies.tradeoff import curve_short

    refuse_unused(
        args, ("--speed-range", "--method", "--step"), "with --curve (the critical speed's)"
    )
    refuse(len(args.curve) > 1, "--curve given twice: give it once")
    (curve,) = steady_curves(args)
    vehicle = base_vehicle(args)
    contact = nonlinear_contact(args)
    nonlinear = contact.on(vehicle)
    names = matching_parameters(nonlinear, args.parameters)
    check(nonlinear, curve)
    out = output_folder(args)
    if dry_run(args):
        return 0
    result = curving_sensitivity(nonlinear, curve, parameters=names, objectives=[args.objective])
    found = result.objectives[args.objective].answered()
    figure = plots.tornado_figure(
        found.rows,
        vehicle.name,
        vehicle.parameter_set,
        quantity=f"the {found.words} on {curve_short(curve)}",
    )
    files = [out.write_text("curving_sensitivity.csv", tables.curving_sensitivity_csv(found)),
             out.save_figure("curving_sensitivity.png", figure)]  # fmt: skip
    data = {**result.as_dict(args.objective), "contact": contact.words()}
    show(args, data, result.text(args.objective, contact_words=contact.words()), files)


def _check_sweep_options(args):
    if args.amplitudes is not None:
        refuse_unused(args, ("--amplitude", "--parameter"), "with --amplitudes")
        refuse(args.map, "--map has no effect with --amplitudes")
        refuse(args.wheel is None or args.rail is None,
               "--amplitudes needs the profiles: give --wheel and --rail")  # fmt: skip
        return
    refuse(args.parameter is None, "give --parameter with --values or --percent (or --amplitudes)")
    refuse(args.values is None and args.percent is None,
           f"give the values of {args.parameter}: --values or --percent")  # fmt: skip


def cmd_sweep(args):
    from ..linear.sensitivity import sweep, swept_values
    from ..present.progress import bar
    from ..studies.amplitude import amplitude_sweep

    if args.nonlinear:
        return cmd_nonlinear_sweep(args)
    refuse_unused(args, (*BRANCH_OPTIONS, "--workers", "--scheduler"), "without --nonlinear")
    _check_sweep_options(args)
    vehicle = load_vehicle(args)
    if args.amplitudes is None:
        values = swept_values(vehicle, args.parameter, args.values, percent=args.percent)
        swept = [t for t in args.overrides + args.scale if t.partition("=")[0] == args.parameter]
        if swept:
            raise InputError(
                f"--set/--scale {swept[0]!r}: {args.parameter} is the swept "
                "parameter; its values come from --values or --percent"
            )
        refuse(
            args.map and len(values) < 2,
            f"--map needs at least 2 values of {args.parameter}, got {len(values)}",
        )
    out = output_folder(args)
    if dry_run(args):
        return 0
    if args.amplitudes is not None:
        with (
            bar(len(args.amplitudes), "sweep", quiet=args.quiet) as advance,
            options_named(amplitude_mm=("--amplitudes", "mm")),
        ):
            result = amplitude_sweep(
                vehicle,
                args.contact_table,
                args.amplitudes,
                method=args.conicity_method,
                speed_range=args.speed_range,
                progress=advance,
            )
        return _write_sweep(args, out, result)
    if args.map:
        return _write_map(args, out, vehicle, values)
    with bar(len(values), "sweep", quiet=args.quiet) as advance:
        result = sweep(
            vehicle, args.parameter, values, speed_range=args.speed_range, progress=advance
        )
    return _write_sweep(args, out, result)


def _write_map(args, out, vehicle, values):
    import numpy as np

    from ..linear.sensitivity import stability_map
    from ..present import plots, tables
    from ..present.progress import bar

    with bar(len(values), "stability map", quiet=args.quiet) as advance:
        speeds = np.linspace(*args.speed_range, 60)
        result = stability_map(vehicle, args.parameter, values, speeds, progress=advance)
    figure = plots.map_figure(result)  # before any file: a failure leaves none
    show(
        args,
        {},
        "",
        [out.write_text("map.csv", tables.map_csv(result)), out.save_figure("map.png", figure)],
    )


def _write_sweep(args, out, result):
    """sweep.csv and sweep.png, then the rows (or the JSON) and the files written."""
    from ..present import plots, tables

    figure = plots.sweep_figure(result, args.speed_range[1])
    files = [out.write_text("sweep.csv", tables.sweep_csv(result)),
             out.save_figure("sweep.png", figure)]  # fmt: skip
    show(args, result.as_dict(), result.text(), files)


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
    files = [out.write_text("nonlinear_sweep.csv", nonlinear_sweep_csv(result)),
             out.write_text("nonlinear_sweep.json", json.dumps(data, indent=1) + "\n"),
             out.save_figure("nonlinear_sweep.png", figure)]  # fmt: skip
    show(args, data, result.text(), files)


def _nonlinear_case(args):
    """(Case, values) of sweep --nonlinear's options, every option checked."""
    from ..hunting.continuation import Settings
    from ..studies.nonlinear import Case

    if args.map or args.amplitudes is not None:
        raise InputError(
            f"{'--map' if args.map else '--amplitudes'} has no effect with "
            "--nonlinear (the nonlinear contact follows the tables at every shift)"
        )
    refuse(
        args.parameter is None or (args.values is None and args.percent is None),
        "sweep --nonlinear needs --parameter and its --values (or --percent)",
    )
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
    from ..linear.sensitivity import swept_values
    from ..studies.nonlinear import CONTACT_QUANTITIES

    name = args.parameter
    if name not in CONTACT_QUANTITIES:
        for text in args.overrides + args.scale:
            refuse(text.partition("=")[0].strip() == name,
                   f"--set/--scale {text!r}: {name} is the swept parameter")  # fmt: skip
        return swept_values(vehicle, args.parameter, args.values, percent=args.percent)
    refuse_unused(args, "--" + name.replace("_", "-"), f"when {name} is swept (--values)")
    refuse(args.values is None, f"--percent works on a model parameter: give the values of {name}")
    try:
        return [KINDS[name].read(str(v)) for v in args.values]
    except (ValueError, RailsymError) as exc:
        raise InputError(f"--values of {name}: {exc}") from None
