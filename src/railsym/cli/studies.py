"""Commands of studies: many parameter sets (study) and calibration to published figures."""

from __future__ import annotations

from ..curving.steady import CONTACT_SMOOTHING_MM
from .common import dry_run, load_vehicle, output_folder, refuse, show, steady_curves
from .nonlinear import base_vehicle, fold_search, nonlinear_contact, require_profiles
from .options import given, refuse_unused
from .registry import FOLD_SEARCH_DEFAULTS, flags, namespace_with


def register(command):
    command(
        "study",
        "linear critical speed of many parameter sets, or with --nonlinear and profiles "
        "their nonlinear critical speed: Monte Carlo, grid or one-at-a-time, written in "
        "chunks to DIR/study.csv (or DIR/study.parquet); rerun to resume, or with more "
        "--samples to extend",
        cmd_study,
        "analysis speed_range design vary samples levels seed chunk format nonlinear_rows "
        "creep contact_smoothing fold_search curve cant_base where_rows_run output",
        **FOLD_SEARCH_DEFAULTS,
    )
    command(
        "calibrate",
        "fit the declared uncertain parameters to target figures and save the fitted "
        "parameter set (by default for icf37, Sharma 2013's figures)",
        cmd_calibrate,
        "analysis calibration fit_samples starts conflicts conflict_size output",
    )


#: The options of study --nonlinear (refused without it), and those of them a linear
#: study's --curve columns take (their contact's).
NONLINEAR_STUDY_OPTIONS = flags("creep contact_smoothing fold_search")
CURVING_OPTIONS = flags("creep contact_smoothing")


def cmd_study(args):
    from ..present.progress import bar
    from ..studies import study

    if args.design == "monte-carlo":
        refuse_unused(args, "--levels", "with --design monte-carlo (it takes --samples)")
    else:
        refuse_unused(args, "--samples", f"with --design {args.design} (it takes --levels)")
        refuse_unused(args, "--seed", f"with --design {args.design} (nothing is random)")
    vehicle, evaluate = _rows(args)
    variation = study.parse_variation(args.vary, vehicle.model)
    if args.nonlinear:
        from ..studies.nonlinear import refuse_table_parameters

        refuse_table_parameters(evaluate.contact, variation, "--vary")
    plan = study.design(vehicle, args.design, variation, samples=args.samples,
                        levels=args.levels, seed=args.seed)  # fmt: skip
    study.check_table_format(args.format)
    if dry_run(args):
        return 0
    with bar(len(plan.rows), "study", quiet=args.quiet) as advance:
        path, done = study.run(vehicle, plan, args.output, evaluate=evaluate, chunk=args.chunk,
                               progress=advance, workers=args.workers, scheduler=args.scheduler,
                               table=args.format)  # fmt: skip
    least = study.lowest(path, evaluate)
    rows = len(plan.rows)
    summary = {"file": str(path), "rows": rows, "run_now": done, "resumed_from": rows - done,
               "lowest": least}  # fmt: skip
    text = study.run_text(path, rows, done, least, nonlinear=args.nonlinear)
    show(args, summary, f"{evaluate.contact.words()}\n{text}" if args.nonlinear else text)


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


def _with_curves(args, vehicle, evaluate):
    """`evaluate` with the --curve columns (railsym.studies.curving.CurvingRows), the
    curves and their contact checked on the base set first; itself without --curve."""
    from ..studies.curving import CurvingRows
    from ..studies.tradeoff import MAX_CURVES, check_curving

    if not args.curve:
        refuse_unused(args, "--cant-base", "without --curve")
        return evaluate
    refuse(len(args.curve) > MAX_CURVES,
           f"--curve takes at most {MAX_CURVES} curves, got {len(args.curve)}")  # fmt: skip
    curves = steady_curves(args)
    smoothing = None
    if not args.nonlinear and not given(args, "--contact-smoothing"):
        smoothing = CONTACT_SMOOTHING_MM  # railsym curving's: Newton passes the contact jump
    contact = nonlinear_contact(args, smoothing_mm=smoothing)
    contact = None if contact.profiles is None else contact
    check_curving(vehicle, curves, contact=contact)
    return CurvingRows(base=evaluate, curves=tuple(curves), contact=contact)


def _fold_rows(args):
    """(vehicle, FoldRows) of study --nonlinear's options, the base set's nonlinear
    vehicle built once so that what no row could run is refused before any row."""
    from ..errors import InputError
    from ..hunting.hopf import ContinuationError, require_jacobian
    from ..studies.nonlinear import FoldRows

    vehicle = base_vehicle(args)
    contact = nonlinear_contact(args)
    require_profiles(contact, "study")
    try:
        require_jacobian(contact.on(vehicle))
    except ContinuationError as exc:
        raise InputError(str(exc)) from None
    rows = FoldRows(contact=contact, speed_range=tuple(args.speed_range), how=fold_search(args))
    return vehicle, rows


def cmd_calibrate(args):
    from ..present.calibration_study import study_of, write_study
    from ..present.progress import bar
    from ..studies import calibration

    if not args.conflicts:
        refuse_unused(args, "--conflict-size", "without --conflicts")
    vehicle = load_vehicle(args)
    cal = calibration.for_model(args.calibration, vehicle.name)
    if not args.params and not args.overrides and not args.scale:
        vehicle = load_vehicle(namespace_with(args, params=cal.base))
    out = output_folder(args)
    if dry_run(args):
        return 0
    with bar(args.starts, "calibration", quiet=args.quiet) as advance:
        result = calibration.calibrate(vehicle, cal, samples=args.samples, starts=args.starts,
                                       progress=advance)  # fmt: skip
    found = study_of(vehicle, cal, result, conflicts=args.conflict_size if args.conflicts else None)
    show(args, *write_study(out, found, vehicle=vehicle, cal=cal))
