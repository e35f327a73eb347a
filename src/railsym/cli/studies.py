"""Commands of studies: many parameter sets (study) and calibration to published figures."""

from __future__ import annotations

import json

from ..errors import InputError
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
from .options import (
    MAX_CHUNK,
    MAX_CONFLICT_SIZE,
    MAX_FIT_SAMPLES,
    MAX_LEVELS,
    MAX_SAMPLES,
    MAX_STARTS,
    add,
    count,
    given,
    refuse_unused,
)

#: The calibration that writes a model's default set (icf37: physically sourced bounds).
DEFAULT_CALIBRATION = "sharma2013_sourced"


def register(command):
    _study_command(command)
    p = command(
        "calibrate",
        "fit the declared uncertain parameters to target figures (default for icf37: "
        "Sharma 2013) and save the fitted parameter set",
        cmd_calibrate,
    )
    analysis_options(p)
    add(
        p,
        "--calibration",
        kind="calibration",
        help="calibration file or bundled name, e.g. sharma2013 (the earlier bounds) or "
        f"sharma2013_all (default: {DEFAULT_CALIBRATION})",
    )
    add(
        p,
        "--samples",
        type=count(0, MAX_FIT_SAMPLES, "--samples"),
        default=12,
        metavar="N",
        help="random points of the bounds box ranked before the local fits (default 12)",
    )
    add(
        p,
        "--starts",
        type=count(1, MAX_STARTS, "--starts"),
        default=2,
        metavar="N",
        help="local fits: from the base and the best samples (default 2)",
    )
    p.add_argument(
        "--conflicts",
        action="store_true",
        help="when targets stay unmet, search the smallest subsets that fail together",
    )
    add(
        p,
        "--conflict-size",
        type=count(1, MAX_CONFLICT_SIZE, "--conflict-size"),
        default=2,
        metavar="K",
        help="with --conflicts: the largest subset tried (default 2; each size more "
        "multiplies the fits)",
    )
    output_option(p)


def _study_command(command):
    p = command(
        "study",
        "linear critical speed of many parameter sets (Monte Carlo, grid or one-at-a-time), "
        "or with --nonlinear and profiles their nonlinear critical speed, written in chunks "
        "to DIR/study.csv (or DIR/study.parquet); rerun to resume, or with more --samples to "
        "extend",
        cmd_study,
    )
    analysis_options(p)
    range_option(p)
    add(
        p,
        "--design",
        choices=("monte-carlo", "grid", "oat"),
        default="monte-carlo",
        metavar="{monte-carlo,grid,oat}",
    )
    add(
        p,
        "--vary",
        kind="variation",
        action="append",
        default=[],
        help="parameters to vary: 'primary_*=20%%' (relative) or 'conicity=0.05:0.4' "
        "(absolute, model units); repeatable",
    )
    add(p, "--samples", type=count(1, MAX_SAMPLES, "--samples"), default=100, metavar="N",
        help="Monte Carlo samples (default 100)")  # fmt: skip
    add(p, "--levels", type=count(2, MAX_LEVELS, "--levels"), default=5, metavar="N",
        help="grid / one-at-a-time levels (default 5)")  # fmt: skip
    add(p, "--seed", kind="seed", default=0, help="random seed of Monte Carlo (default 0)")
    add(p, "--chunk", type=count(1, MAX_CHUNK, "--chunk"), metavar="N",
        help=f"rows per written chunk (default {LINEAR_CHUNK}; with --nonlinear, whose rows "
        f"take seconds each, the workers but at least {NONLINEAR_CHUNK})")  # fmt: skip
    add(
        p,
        "--format",
        choices=("csv", "parquet"),
        default="csv",
        metavar="{csv,parquet}",
        help="result table: DIR/study.csv, or a Parquet folder DIR/study.parquet with typed "
        "columns for large studies (needs pyarrow: pip install 'railsym[parquet]')",
    )
    nonlinear_study_options(p)
    _curving_study_options(p)
    worker_options(p)
    output_option(p)


def _curving_study_options(p):
    from .curving import cant_base_option

    add(p, "--curve", kind="curve", action="append", default=[], help="add each row's steady "
        "curving in this curve as columns (largest attack angle, T gamma, |Y/Q|, |sum Y|, "
        "flange contact): R=METRES,cant=MM,speed=KMH or R=METRES,deficiency=MM,speed=KMH "
        "(repeatable; on the profiles' contact with the creep options, the table smoothed "
        f"over {CURVING_SMOOTHING_MM:g} mm unless --contact-smoothing says)")  # fmt: skip
    cant_base_option(p)


#: The contact table's smoothing [mm] of a study's curving columns without --nonlinear
#: (railsym curving's default: Newton passes the tread-flange contact jump).
CURVING_SMOOTHING_MM = 0.5


#: Rows per written chunk of a study, and the least of a nonlinear one.
LINEAR_CHUNK, NONLINEAR_CHUNK = 50, 4
#: The options of study --nonlinear (refused without it).
NONLINEAR_STUDY_OPTIONS = (
    "--creep-law",
    "--friction",
    "--surface",
    "--contact-smoothing",
    "--kick",
    "--ramp-rate",
)


def nonlinear_study_options(p):
    """--nonlinear and its contact and search options (railsym.studies.nonlinear.FoldRows)."""
    from .bifurcation import CONTACT_SMOOTHING_MM
    from .simulate import _contact_options

    p.add_argument(
        "--nonlinear",
        action="store_true",
        help="each row's nonlinear critical speed on the profiles (--wheel, --rail, "
        "--gauge), beside its linear critical speed and Hopf point: the fold of the large "
        "stable cycles, found from a ramp's cycle (as critical-speed --nonlinear --method "
        "fold); seconds a row",
    )
    _contact_options(p, hopf=True)
    add(
        p,
        "--contact-smoothing",
        kind="smoothing",
        default=CONTACT_SMOOTHING_MM,
        metavar="MM",
        help="with --nonlinear: half-width [mm] the contact table is smoothed over, 0 to 5 "
        f"(default {CONTACT_SMOOTHING_MM:g}, as railsym bifurcation)",
    )
    fold_search_options(p)


def fold_search_options(p):
    """--kick and --ramp-rate: how the fold is searched for (railsym.hunting.fold.Search)."""
    from ..hunting.fold import Search
    from ..units import KMH

    search = Search()
    add(
        p,
        "--kick",
        kind="kick",
        help="with --nonlinear: the ramp's lateral kick of the leading wheelset (default "
        f"{search.kick_fraction:g} of the flange clearance)",
    )
    add(
        p,
        "--ramp-rate",
        kind="ramp_rate",
        default=search.rate / KMH,
        help="with --nonlinear: the ramp's deceleration [km/h per s] before the fold is "
        f"followed from its cycle (default {search.rate / KMH:g})",
    )


def fold_search(args):
    """The Search of --ramp-rate and --kick."""
    from ..hunting.fold import Search
    from ..units import KMH

    return Search.given(rate=args.ramp_rate * KMH, kick=args.kick)


def require_profiles(contact, command):
    """The nonlinear critical speed of a study's rows is the fold of the flange-bounded
    cycles: refused on the linear model's cone."""
    if contact.profiles is None:
        raise InputError(
            f"{command} --nonlinear needs the profiles (--wheel, --rail and --gauge): the speed "
            "it states is the fold of the flange-bounded cycles; on the linear model's cone use "
            "sweep --nonlinear or critical-speed --nonlinear"
        )


def worker_options(p, *, when=""):
    """Where a study's rows run (`when`: the options' condition, said first in the help):
    local worker processes or a Dask cluster (railsym.studies.study.executor)."""
    add(
        p,
        "--workers",
        type=count(1, 1024, "--workers"),
        default=1,
        metavar="N",
        help=when + "local worker processes (or Dask workers of a local cluster)",
    )
    add(
        p,
        "--scheduler",
        kind="address",
        help=when + "run on a Dask cluster: its scheduler address, or 'local' for a "
        "LocalCluster on this machine",
    )


def _refuse_unused_design_options(args):
    if args.design == "monte-carlo":
        refuse_unused(args, "--levels", "with --design monte-carlo (it takes --samples)")
    else:
        refuse_unused(args, "--samples", f"with --design {args.design} (it takes --levels)")
        refuse_unused(args, "--seed", f"with --design {args.design} (nothing is random)")


def cmd_study(args):
    from ..present.progress import bar
    from ..studies import study

    _refuse_unused_design_options(args)
    vehicle, evaluate = _rows(args)
    variation = study.parse_variation(args.vary, vehicle.model)
    if args.nonlinear:
        from ..studies.nonlinear import refuse_table_parameters

        refuse_table_parameters(evaluate.contact, variation, "--vary")
    plan = study.design(
        vehicle,
        args.design,
        variation,
        samples=args.samples,
        levels=args.levels,
        seed=args.seed,
    )
    study.check_table_format(args.format)
    if dry_run(args):
        return 0
    chunk = args.chunk
    if chunk is None:
        chunk = max(NONLINEAR_CHUNK, args.workers) if args.nonlinear else LINEAR_CHUNK
    with bar(len(plan.rows), "study", quiet=args.quiet) as advance:
        path, done = study.run(
            vehicle,
            plan,
            args.output,
            evaluate=evaluate,
            chunk=chunk,
            progress=advance,
            workers=args.workers,
            scheduler=args.scheduler,
            table=args.format,
        )
    least = study.lowest(path, evaluate)
    summary = {
        "file": str(path),
        "rows": len(plan.rows),
        "run_now": done,
        "resumed_from": len(plan.rows) - done,
        "lowest": least,
    }
    if args.json:
        print_json(summary, args)
        return 0
    print_contact(args)
    if args.nonlinear:
        print(evaluate.contact.words())
    print(f"{path}: {len(plan.rows)} rows ({done} run now, {len(plan.rows) - done} already there)")
    print(_lowest_text(least, args.nonlinear))
    return 0


def _rows(args):
    """(vehicle, what a row computes) of the options: FoldRows with --nonlinear, else
    LinearRows; with --curve the curving columns beside (CurvingRows)."""
    from ..studies import study

    if args.nonlinear:
        vehicle, evaluate = _fold_rows(args)
    else:
        curving = CURVING_OPTIONS if args.curve else ()
        for option in NONLINEAR_STUDY_OPTIONS:
            if option not in curving:
                also = " or --curve" if option in CURVING_OPTIONS else ""
                refuse_unused(args, option, "without --nonlinear" + also)
        vehicle, evaluate = load_vehicle(args), study.LinearRows(args.speed_range)
    return vehicle, _with_curves(args, vehicle, evaluate)


#: The nonlinear options a linear study's --curve columns take (their contact's).
CURVING_OPTIONS = ("--creep-law", "--friction", "--surface", "--contact-smoothing")


def _with_curves(args, vehicle, evaluate):
    """`evaluate` with the --curve columns (railsym.studies.curving.CurvingRows), the
    curves and their contact checked on the base set first; itself without --curve."""
    from ..studies.tradeoff import MAX_CURVES, check_curving

    if not args.curve:
        refuse_unused(args, "--cant-base", "without --curve")
        return evaluate
    from ..studies.curving import CurvingRows
    from .curving import steady_curves
    from .simulate import nonlinear_contact

    if len(args.curve) > MAX_CURVES:
        raise InputError(f"--curve takes at most {MAX_CURVES} curves, got {len(args.curve)}")
    curves = steady_curves(args)
    if not args.nonlinear and not given(args, "--contact-smoothing"):
        args.contact_smoothing = CURVING_SMOOTHING_MM
    contact = nonlinear_contact(args)
    contact = None if contact.profiles is None else contact
    check_curving(vehicle, curves, contact=contact)
    return CurvingRows(base=evaluate, curves=tuple(curves), contact=contact)


def _lowest_text(least, nonlinear):
    what = "nonlinear critical speed" if nonlinear else "linear critical speed"
    if least["lowest_km_h"] is None:
        return f"no row states a {what} (see each row's status)"
    return (
        f"lowest {what}: {least['lowest_km_h']:.1f} km/h, row {least['lowest_row']} "
        f"({least['rows_stating_it']} of {least['rows']} rows state one)"
    )


def _fold_rows(args):
    """(vehicle, FoldRows) of study --nonlinear's options, the base set's nonlinear
    vehicle built once so that what no row could run is refused before any row."""
    from ..hunting.hopf import ContinuationError, require_jacobian
    from ..studies.nonlinear import FoldRows
    from .simulate import base_vehicle, nonlinear_contact

    vehicle = base_vehicle(args)
    contact = nonlinear_contact(args)
    require_profiles(contact, "study")
    try:
        require_jacobian(contact.on(vehicle))
    except ContinuationError as exc:
        raise InputError(str(exc)) from None
    how = fold_search(args)
    return vehicle, FoldRows(contact=contact, speed_range=tuple(args.speed_range), how=how)


def _calibration(args, vehicle):
    from ..studies import calibration

    name = args.calibration or DEFAULT_CALIBRATION
    path = calibration.find(name, vehicle.name)
    if not path.exists():
        if args.calibration is None:
            raise InputError(
                f"no calibration is bundled for model '{vehicle.name}': give one with "
                "--calibration FILE (a TOML file of [calibration], [[target]] and [[free]] "
                "tables; see src/railsym/studies/calibrations/ for examples)"
            )
        raise InputError(f"calibration file not found: {name}")
    cal = calibration.load(path)
    if cal.model != vehicle.name:
        raise InputError(f"calibration {cal.path} is for model '{cal.model}', not '{vehicle.name}'")
    return cal


def cmd_calibrate(args):
    from ..present.progress import bar
    from ..present.report import CalibrationStudy
    from ..studies import calibration
    from ..vehicle.parameters import dumps

    if not args.conflicts:
        refuse_unused(args, "--conflict-size", "without --conflicts")
    vehicle = load_vehicle(args)
    cal = _calibration(args, vehicle)
    if not args.params and not args.overrides and not args.scale:
        vehicle = load_vehicle(_with(args, params=cal.base))
    out = output_folder(args)
    if dry_run(args):
        return 0
    with bar(args.starts, "calibration", quiet=args.quiet) as advance:
        result = calibration.calibrate(
            vehicle, cal, samples=args.samples, starts=args.starts, progress=advance
        )
    checks = calibration.checks(result.probe.vehicle, cal.published, probe=result.probe)
    found = CalibrationStudy(result, checks)
    if args.conflicts and not result.all_met:
        found.conflicts = calibration.conflicts(vehicle, cal, result, largest=args.conflict_size)
    if cal.tradeoff is not None:
        found.tradeoff = calibration.tradeoff(vehicle, cal, result)
    fitted, record = calibration.calibrated_set(result, vehicle.params)
    path = out.write_text(f"{cal.output}.toml", dumps(fitted, record))
    summary = out.write_text("calibration.md", found.markdown(path.name))
    if found.tradeoff:
        from ..present import plots

        out.save_figure("tradeoff.png", plots.tradeoff_figure(found.tradeoff, cal))
    out.write_text("calibration.json", json.dumps(found.as_dict(), indent=2) + "\n")
    if args.json:
        print_json(dict(found.as_dict(), file=str(path), summary=str(summary)), args)
        return 0
    print_contact(args)
    print(f"calibration {cal.name} of {vehicle.name} from {cal.base} -> {path}")
    print("\n".join(found.text_lines()))
    print(f"summary: {summary}")
    return 0


def _with(args, **changes):
    import argparse

    return argparse.Namespace(**{**vars(args), **changes})
