"""The curving command: the vehicle's steady state on a circular curve (railsym.curving),
one curve or a sweep in radius or speed, with the wheel forces and their assessment.

Profile and creep options are those of `simulate` (cli/simulate.py): with profiles the
contact follows the tables at every shift (flange contact included), without them the
linear model's cone on a knife-edge rail. Exit status 1 where a curve has no converged
equilibrium (flange climb, wheel lift, a contact jump Newton cannot pass): it is said
where and why, and that curve's numbers are not given as an answer.
"""

from __future__ import annotations

import json

import numpy as np

from ..errors import AnalysisError, InputError
from ..units import KMH
from .common import analysis_options, cant_base_of, dry_run, output_folder, output_option
from .options import add
from .simulate import (
    _contact_options,
    base_vehicle,
    check_two_point,
    nonlinear_contact,
    two_point_option,
)

#: At most this many curves in one sweep (each a Newton continuation: ~0.05-1 s).
MAX_CURVES = 50
#: Default width [mm] the contact table is smoothed over in curving: it lets Newton pass
#: S1002/60E1's contact-point jump between tread and flange root (at 0.1 mm the 700 m
#: point of the README's sweep stops at that jump; 0.5 mm moves the 600 m results by
#: under 1 %: docs/curving.md).
CONTACT_SMOOTHING_MM = 0.5


def register(command):
    p = command(
        "curving",
        "steady curving: the vehicle's equilibrium on a circular curve with cant at a speed "
        "(nonlinear contact from the profiles, Newton with continuation in the curve, or "
        "--linear), per axle its shift and angle of attack, per wheel Y, Q, Y/Q, T gamma and "
        "flange contact, and the EN 14363 / Nadal criteria (exit status 1 where a curve has "
        "no converged equilibrium)",
        cmd_curving,
    )
    analysis_options(p)
    _curve_options(p)
    curving_contact_options(p)
    p.add_argument("--no-plots", action="store_true", help="write no figure")
    output_option(p)


def curving_contact_options(p):
    """The creep law's options, the contact table's smoothing, --linear and --two-point."""
    _contact_options(p)
    smoothing_option(p)
    p.add_argument("--linear", action="store_true", help="the linear model's K(V) x = F xi")
    two_point_option(p)


def smoothing_option(p):
    """--contact-smoothing, at curving's default."""
    add(
        p,
        "--contact-smoothing",
        kind="smoothing",
        default=CONTACT_SMOOTHING_MM,
        metavar="MM",
        help="half-width [mm] of the kernel the contact table is smoothed with (0 to 5 mm; "
        f"default {CONTACT_SMOOTHING_MM:g}: lets Newton pass a contact-point jump)",
    )


def _curve_options(p):
    radii = p.add_mutually_exclusive_group(required=True)
    add(radii, "--radius", kind="radius", metavar="M", help="curve radius [m]")
    add(radii, "--radii", kind="radius", nargs="+", metavar="M",
        help=f"radii to sweep [m], at most {MAX_CURVES}")  # fmt: skip
    cants = p.add_mutually_exclusive_group(required=True)
    add(
        cants,
        "--cant",
        kind="cant",
        metavar="MM",
        help="cant (superelevation of the outer rail) [mm]",
    )
    add(cants, "--cant-deficiency", kind="cant_deficiency", metavar="MM",
        help="cant deficiency [mm] (negative: excess): the cant is then the one that leaves "
        "it at each speed")  # fmt: skip
    speeds = p.add_mutually_exclusive_group(required=True)
    add(speeds, "--speed", kind="speed", help="speed [km/h]")
    add(speeds, "--speeds", kind="speed", nargs="+", help=f"speeds to sweep [km/h], at most "
        f"{MAX_CURVES}")  # fmt: skip
    add(p, "--direction", choices=("left", "right"), default="left", help="curve direction")
    cant_base_option(p)


def cant_base_option(p):
    add(p, "--cant-base", kind="millimetres", metavar="MM", help="distance between the rails' "
        "contact points the cant is measured over [mm] (default by --gauge: 1500 standard, "
        "1750 indian-broad)")  # fmt: skip


def cmd_curving(args):
    curves, against = _curves(args)
    check_two_point(args)
    vehicle = base_vehicle(args)
    contact = nonlinear_contact(args)
    nonlinear = contact.on(vehicle)
    if dry_run(args):
        return 0
    from ..curving.results import curving_result
    from ..curving.steady import curving_sweep

    solutions = curving_sweep(nonlinear, curves, linear=args.linear)
    results = [curving_result(s) for s in solutions]
    out = output_folder(args)
    files = _write(args, out, results, against, contact.words())
    summary = {
        "model": vehicle.name,
        "parameter_set": vehicle.parameter_set,
        "contact": contact.words(),
        "curves": [r.as_dict() for r in results],
        "files": [str(f) for f in files],
    }
    if args.json:
        print(json.dumps(summary, indent=1))
    else:
        print("\n".join(_lines(results)))
        print("\n".join(summary["files"]))
    failed = [r for r in results if not r.converged]
    if failed:
        first = failed[0].solution
        raise AnalysisError(
            f"{len(failed)} of {len(results)} curves have no converged equilibrium; the first, "
            f"R = {first.curve.radius_m:g} m at {first.curve.speed / KMH:g} km/h: {first.reason}"
        )
    return 0


def _curves(args):
    """The SteadyCurves of the options (checked), and what a sweep varies."""
    from ..curving.curve import SteadyCurve

    radii = args.radii or [args.radius]
    speeds = args.speeds or [args.speed]
    if len(radii) > 1 and len(speeds) > 1:
        raise InputError("sweep either --radii or --speeds, not both")
    for name, values in (("--radii", radii), ("--speeds", speeds)):
        if len(values) > MAX_CURVES:
            raise InputError(f"{name} takes at most {MAX_CURVES} values, got {len(values)}")
        if len(set(values)) < len(values):
            raise InputError(f"{name}: each value once")
    base = cant_base_of(args, cant_mm=args.cant, deficiency=args.cant_deficiency)
    curves = []
    for radius in radii:
        for speed in speeds:
            if args.cant_deficiency is not None:
                curves.append(SteadyCurve.with_deficiency(
                    radius_m=radius, deficiency_mm=args.cant_deficiency, speed=speed,
                    direction=args.direction, cant_base_mm=base))  # fmt: skip
            else:
                curves.append(SteadyCurve(radius, args.cant, speed, args.direction, base))
    return curves, ("speed" if len(speeds) > 1 else "radius")


def _write(args, out, results, against, contact_words):
    files = [out.write_text("curving.json", json.dumps([r.as_dict() for r in results], indent=1))]
    from ..present import curving as drawn

    files.append(out.write_text("curving.csv", drawn.table_csv(results)))
    if not args.no_plots and len(results) > 1:
        title = f"{args.model}: steady curving ({contact_words})"
        files.append(out.save_figure("curving.png", drawn.figure(results, against=against,
                                                                  title=title)))  # fmt: skip
    return files


def _lines(results):
    """The text answer: per curve a heading and per axle one line."""
    lines = []
    for r in results:
        c = r.solution.curve
        head = (f"R {c.radius_m:g} m {c.direction}, cant {c.cant_mm:.0f} mm, "
                f"{c.speed / KMH:.1f} km/h (deficiency {c.cant_deficiency_mm:.0f} mm), "
                f"{r.solution.method}")  # fmt: skip
        if not r.converged:
            lines.append(f"{head}: NOT CONVERGED: {r.solution.reason}")
            continue
        lines.append(head)
        for a in r.axles:
            text = (f"  {a.name}: shift {a.lateral_shift_mm:+.2f} mm, attack "
                    f"{a.angle_of_attack_mrad:+.2f} mrad")  # fmt: skip
            if a.wheels:
                o, i = a.wheels["outer"], a.wheels["inner"]
                text += (f", outer Y {o.lateral_force_kn:.1f} kN Q {o.vertical_force_kn:.1f} kN "
                         f"Y/Q {o.y_over_q:.2f}{' flange' if o.flange_contact else ''}"
                         f"{_flange_point(o)}, inner Y/Q {i.y_over_q:.2f}, sum Y "
                         f"{a.sum_y_kn:.1f} kN")  # fmt: skip
            lines.append(text)
        for crit in r.criteria:
            mark = "" if crit.checked else " (limit unchecked)"
            unit = "" if crit.unit == "1" else f" {crit.unit}"
            lines.append(f"  {crit.name}: {crit.value:.3g}{unit} against {crit.limit:.3g}: "
                         f"{'pass' if crit.passed else 'FAIL'}{mark}")  # fmt: skip
        lines += [f"  note: {n}" for n in r.notes]
    return lines


def _flange_point(wheel):
    """' (flange point Y .. Q ..)' of a two-point wheel whose flange carries load."""
    flange = wheel.points.get("flange")
    if flange is None or not flange.vertical_force_kn > 0:
        return ""
    angle = np.degrees(flange.contact_angle_rad)
    return (f" (flange point Y {flange.lateral_force_kn:.1f} kN Q "
            f"{flange.vertical_force_kn:.1f} kN at {angle:.0f} deg)")  # fmt: skip


def steady_curves(args):
    """The SteadyCurves of the --curve options (the cant base of --cant-base or --gauge):
    tradeoff's and study's."""
    from ..curving.curve import SteadyCurve

    if not args.curve:
        raise InputError("give at least one --curve R=METRES,cant=MM,speed=KMH")
    deficiencies = [c["deficiency"] for c in args.curve if "deficiency" in c]
    cant = max((c["cant"] for c in args.curve if "cant" in c), default=0.0)
    base = cant_base_of(args, cant_mm=cant, deficiency=deficiencies[0] if deficiencies else None)
    curves = []
    for c in args.curve:
        if "deficiency" in c:
            curves.append(SteadyCurve.with_deficiency(radius_m=c["R"], speed=c["speed"],
                          deficiency_mm=c["deficiency"], cant_base_mm=base))  # fmt: skip
        else:
            curves.append(SteadyCurve(c["R"], c["cant"], c["speed"], "left", base))
    return curves
