"""The tradeoff command: the critical speed on straight track (the linear one, or with
--nonlinear the nonlinear one) against a curving objective over designs that scale named
parameters, and its Pareto front (railsym.studies.tradeoff), as a table, JSON and a
figure.

With profiles (--wheel, --rail) the linear critical speed is the linear model's with
its contact from them (as `railsym critical-speed` takes them, at --amplitude) and the
curves are run on their contact tables (as `railsym curving`); without, both on the
model's cone. With --nonlinear the critical speed is the fold from a ramp's cycle as
`railsym study --nonlinear` states it (its table smoothed over its default 0.1 mm), and
both it and the curves take the vehicle with its typed contact values, as those commands
do. Every input, the curves and the varied parameters' scaled ends included, is checked
before anything runs or is written.
"""

from __future__ import annotations

import json
from dataclasses import replace

from ..errors import InputError
from .bifurcation import CONTACT_SMOOTHING_MM
from .common import (
    analysis_options,
    dry_run,
    load_vehicle,
    output_folder,
    output_option,
    range_option,
)
from .curving import cant_base_option, curving_contact_options, steady_curves
from .options import add, count, refuse_unused
from .simulate import base_vehicle, check_two_point, nonlinear_contact
from .studies import fold_search, fold_search_options, require_profiles

#: The curving objectives (railsym.studies.tradeoff.OBJECTIVES; a test holds them equal).
OBJECTIVE_NAMES = ("attack", "T_gamma", "Y_over_Q", "sum_Y")
#: The most designs one command runs (railsym.studies.tradeoff.MAX_DESIGNS).
MAX_POINTS = 2000


def register(command):
    p = command(
        "tradeoff",
        "the stability-curving trade-off: the linear critical speed, or with --nonlinear the "
        "nonlinear one (maximised), against a curving objective in the named curves "
        "(minimised) over designs scaling the --vary parameters (one: a geometric sweep; "
        "more: a Latin hypercube), the Pareto front, the current set marked; a table, JSON "
        "and a figure",
        cmd_tradeoff,
    )
    analysis_options(p)
    add(p, "--vary", kind="factor_range", action="append", default=[], help="a parameter "
        "(or pattern) and the factors it is scaled between, e.g. "
        "'primary_longitudinal_stiffness=0.3:3x' (repeatable)")  # fmt: skip
    add(p, "--curve", kind="curve", action="append", default=[], help="a steady curve: "
        "R=METRES,cant=MM,speed=KMH or R=METRES,deficiency=MM,speed=KMH (repeatable; the "
        "objective is the worst over the curves)")  # fmt: skip
    add(p, "--objective", choices=OBJECTIVE_NAMES, default="T_gamma", help="the curving "
        "objective: the largest angle of attack, T gamma, |Y/Q| or |sum Y| "
        "(default T_gamma)")  # fmt: skip
    add(p, "--points", type=count(2, MAX_POINTS, "--points"), default=9, metavar="N",
        help="designs: the sweep's points, or the Latin hypercube's (default 9)")  # fmt: skip
    add(p, "--seed", kind="seed", default=0, help="the Latin hypercube's seed (default 0)")
    add(p, "--workers", type=count(1, 1024, "--workers"), default=1, metavar="N",
        help="local worker processes (default 1)")  # fmt: skip
    range_option(p, default=(5.0, 600.0))
    cant_base_option(p)
    curving_contact_options(p)
    p.add_argument("--nonlinear", action="store_true", help="the nonlinear critical speed "
                   "instead of the linear one (needs --wheel, --rail, --gauge): the fold of the "
                   "large stable cycles found from a ramp's cycle, as study --nonlinear states "
                   "it, from the Hopf point in --speed-range, on the profiles and creep law of "
                   f"the curves with the table smoothed over {CONTACT_SMOOTHING_MM:g} mm; "
                   "seconds a design")  # fmt: skip
    fold_search_options(p)
    p.add_argument("--no-plots", action="store_true", help="write no figure")
    output_option(p)


def cmd_tradeoff(args):
    from ..studies.tradeoff import check_curving, check_inputs, tradeoff

    check_two_point(args)
    vehicle, fold = _stability(args)
    contact = nonlinear_contact(args)
    given = {
        "vary": vary_of(args.vary, vehicle),
        "points": args.points,
        "curves": steady_curves(args),
        "objective": args.objective,
    }
    check_inputs(vehicle, contact=contact, nonlinear=fold, **given)
    check_curving(vehicle, given["curves"], contact=contact, linear=args.linear)
    if dry_run(args):
        return 0
    found = tradeoff(vehicle, contact=contact, speed_range=tuple(args.speed_range),
                     seed=args.seed, linear=args.linear, workers=args.workers, nonlinear=fold,
                     search=fold and fold_search(args), **given)  # fmt: skip
    units = {n: vehicle.model.spec(n).unit for n in found.vary}
    files = _write(args, found, units, contact.words())
    if args.json:
        summary = {**found.as_dict(), "contact": contact.words(), "files": [str(f) for f in files]}
        print(json.dumps(summary, indent=1))
    else:
        print("\n".join([*_lines(found, units), *map(str, files)]))
    return 0


def _stability(args):
    """(the vehicle, the nonlinear critical speed's contact or None): with --nonlinear the
    vehicle with its typed contact values (the fold and the curving follow the tables at
    every shift, as study --nonlinear and curving take it) and the curves' profiles and
    creep law smoothed as study --nonlinear smooths them; else the linear one's vehicle."""
    if not args.nonlinear:
        for option in ("--kick", "--ramp-rate"):
            refuse_unused(args, option, "without --nonlinear")
        return load_vehicle(args), None
    vehicle = base_vehicle(args)
    contact = nonlinear_contact(args)
    require_profiles(contact, "tradeoff")
    return vehicle, replace(contact, smoothing=CONTACT_SMOOTHING_MM * 1e-3)


def vary_of(given, vehicle, option="--vary"):
    """{name: (low, high)} of the `option`s' (pattern, low, high), each parameter once."""
    from ..vehicle.parameters import select

    if not given:
        raise InputError(f"give at least one {option} NAME=LOW:HIGHx")
    out = {}
    for pattern, low, high in given:
        for name in select(vehicle.model, [pattern]):
            if name in out:
                raise InputError(f"{option}: {name} is varied twice")
            out[name] = (low, high)
    return out


def _write(args, found, units, contact_words):
    from ..present import tradeoff as drawn

    out = output_folder(args)
    files = [
        out.write_text("tradeoff.json", json.dumps(found.as_dict(), indent=1)),
        out.write_text("tradeoff.csv", drawn.table_csv(found)),
    ]
    if not args.no_plots:
        title = f"{args.model}: stability against curving\n{contact_words}"
        files.append(out.save_figure("tradeoff.png", drawn.figure(found, units=units,
                                                                  title=title)))  # fmt: skip
    return files


def _lines(found, units):
    """The text answer: the front, the current set and where it lies."""
    from ..present.tradeoff import value_text
    from ..studies.tradeoff import OBJECTIVES

    _, words, unit = OBJECTIVES[found.objective]
    lines = [f"{found.method} curving; objective: {words} [{unit}] (lower), "
             f"{found.critical_words} (higher); front: {len(found.front)} of {len(found.rows)} "
             "designs"]  # fmt: skip
    if found.fold is not None:
        lines.append(f"nonlinear critical speed on {found.fold['contact_words']}")
    for r in found.front:
        mark = "  <- current set" if r.current else ""
        lines.append(f"  {value_text(r, units)}: {r.critical_speed_km_h:.1f} km/h, "
                     f"{r.objective:.3g} {unit} ({_worst(r)}){mark}")  # fmt: skip
    current = found.current
    if current.missing:
        lines.append(f"current set: {current.missing}")
    elif current.dominated:
        better = found.dominating(current)
        lines.append(f"current set ({current.critical_speed_km_h:.1f} km/h, {current.objective:.3g}"
                     f" {unit}): dominated by {len(better)} designs")  # fmt: skip
    else:
        lines.append("current set: on the front")
    lines += [f"note: {n}" for n in found.notes]
    return lines


def _worst(row):
    """Each curving measure's worst over the curves, where every curve states it."""
    measures = (("attack_mrad", "attack", ".2f", " mrad"),
                ("t_gamma_n", "T gamma", ".0f", " N"), ("y_over_q", "|Y/Q|", ".2f", ""),
                ("sum_y_kn", "|sum Y|", ".1f", " kN"))  # fmt: skip
    words = []
    for field, name, digits, unit in measures:
        values = [getattr(c, field) for c in row.curves]
        if all(v is not None for v in values):
            words.append(f"{name} {max(values):{digits}}{unit}")
    if any(c.flange_contact for c in row.curves):
        words.append("flange contact")
    return ", ".join(words)
