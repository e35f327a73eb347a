"""The nonlinear vehicle of the options, shared by the commands that run it (simulate,
curving, bifurcation, tradeoff, study, sweep and critical-speed --nonlinear): its contact
from the profile and creep options, and the nonlinear critical speed of --method
(railsym.nonlinear_critical_speed, whose answer this module only asks for and says)."""

from __future__ import annotations

import sys

from ..errors import InputError
from ..units import KMH
from .common import ONE_WHEEL_OPTIONS, dry_run, load_vehicle, refuse, track_of
from .options import given, refuse_unused

#: Commands whose nonlinear analysis is an option (the others are nonlinear throughout).
NONLINEAR_FLAG = ("critical-speed", "sweep", "study", "report")


def refuse_one_wheel(args, command):
    """The nonlinear vehicle takes no wheel unlike the other (--wheel-right,
    --rolling-radius-right): it runs from, and its Hopf point and cycles are found about,
    the centred wheelset at rest, which is no steady state where delta_r(0) != 0."""
    for option in ONE_WHEEL_OPTIONS:
        refuse(given(args, option), f"{option} is not taken by {command}: the nonlinear "
               "vehicle runs about the centred wheelset at rest, a steady state only where "
               "both wheels are alike (the linear analyses and conicity take it)")  # fmt: skip


def check_two_point(args):
    """--two-point needs the profiles' flange and the nonlinear contact."""
    if not getattr(args, "two_point", False):
        return
    refuse(getattr(args, "linear", False),
           "--two-point: the linear model (--linear) has one contact per wheel")  # fmt: skip
    refuse(profiles_of(args) is None,
           "--two-point needs wheel and rail profiles (--wheel, --rail, --gauge)")  # fmt: skip


def profiles_of(args):
    """The Profiles of the profile options (one given, the others default to S1002, 60E1,
    standard gauge, 1:40), or None (none given)."""
    from ..nonlinear.system import RAIL, WHEEL, Profiles

    refuse_one_wheel(args, f"{args.command} --nonlinear" if args.command in NONLINEAR_FLAG
                     else args.command)  # fmt: skip
    refuse(
        given(args, "--rolling-radius"),
        "--rolling-radius: the nonlinear vehicle's wheels "
        "roll on the model's rolling_radius; set it with --set rolling_radius=0.46 (m)",
    )
    options = ("--wheel", "--rail", "--gauge", "--flange-back", "--inclination")
    if not any(given(args, o) for o in options):
        return None
    track_of(args)  # the track's values checked and named by their options before the run
    return Profiles(
        args.wheel or WHEEL,
        args.rail or RAIL,
        args.gauge or "standard",
        flange_back_mm=args.flange_back,
        inclination="1:40" if args.inclination is None else args.inclination,
    )


def nonlinear_contact(args, *, smoothing_mm=None):
    """The nonlinear contact (railsym.nonlinear.system.Contact) of the profile, creep and
    smoothing options (`smoothing_mm` where the command fixes it; without
    --contact-smoothing: the table as computed)."""
    from ..nonlinear.system import Contact, creep_settings

    if args.creep_law != "polach":
        refuse_unused(args, "--surface", "without --creep-law polach")
    if args.creep_law == "linear":
        refuse_unused(args, "--friction", "with --creep-law linear (it does not saturate)")
    law, friction, surface = creep_settings(args.creep_law, args.friction, args.surface)
    if smoothing_mm is None:
        smoothing_mm = getattr(args, "contact_smoothing", 0.0)
    return Contact(
        profiles=profiles_of(args),
        creep=law,
        friction=friction,
        surface=surface,
        smoothing=smoothing_mm * 1e-3,
        two_point=getattr(args, "two_point", False),
    )


def base_vehicle(args):
    """The vehicle of the options with its typed contact values: the nonlinear contact
    reads the profile tables at every shift, so nothing is linearised at an amplitude."""
    vehicle = load_vehicle(args, profiles=False)
    refuse_unused(args, ("--amplitude", "--conicity-method"), f"on {args.command}: its "
                  "contact follows the tables at every shift")  # fmt: skip
    return vehicle


def require_profiles(contact, command):
    """The nonlinear critical speed of a study's rows is the fold of the flange-bounded
    cycles: refused on the linear model's cone."""
    refuse(contact.profiles is None, f"{command} --nonlinear needs the profiles (--wheel, "
           "--rail and --gauge): the speed it states is the fold of the flange-bounded "
           "cycles; on the linear model's cone use sweep --nonlinear or critical-speed "
           "--nonlinear")  # fmt: skip


def fold_search(args):
    """The Search of --ramp-rate and --kick."""
    from ..hunting.fold import Search
    from ..units import KMH

    return Search.given(rate=args.ramp_rate * KMH, kick=args.kick)


def setup(args, *, simulated=False):
    """(nonlinear vehicle, its start point: (Hopf point, linear CriticalSpeed)) of the
    options, every input checked; None after a dry run. `simulated`: for a method that
    only simulates (ramp, excitation), which a creep law without a Hopf point (Polach's)
    may use: its Hopf point is then None (railsym.hunting.hopf.start_point)."""
    from ..hunting import ContinuationError, start_point

    nonlinear = nonlinear_contact(args).on(base_vehicle(args))
    refuse(not args.start_amplitude > 0, "--start-amplitude must be > 0")
    if dry_run(args):
        return None
    try:
        return nonlinear, start_point(nonlinear, args.speed_range, without_jacobian=simulated)
    except ContinuationError as exc:
        raise InputError(str(exc)) from exc


def answer(args, nonlinear, start, settings):
    """The NonlinearCriticalSpeed of the options (railsym.nonlinear_critical_speed), a
    branch's progress on stderr (present.progress.steps: a bar on a terminal, off one an
    estimate and a line every few orbits)."""
    from ..hunting import ContinuationError, nonlinear_critical_speed
    from ..present.progress import orbit_text, steps

    common = dict(speed_range=tuple(args.speed_range), start=start)
    if settings.get("method", "branch") != "branch":
        return nonlinear_critical_speed(nonlinear, **common, **settings)
    try:
        with steps(settings["points"], "branch", describe=orbit_text, unit="orbits",
                   quiet=args.quiet) as seen:  # fmt: skip
            return nonlinear_critical_speed(nonlinear, **common, **settings, progress=seen)
    except ContinuationError as exc:
        raise InputError(str(exc)) from exc


#: What to try on a branch in doubt (railsym.hunting.trust).
PARTIAL_ADVICE = ("try a smaller --start-amplitude, more --points, or a contact table without "
                  "the jump (another --inclination or --gauge) and compare")  # fmt: skip


def refuse_unstated(result):
    """Exit 0 for an answer to be believed (a branch whose doubts lie above its verdict
    included: Branch.nonlinear_critical_speed); where the evidence is in doubt and no
    speed is stated, the reason (and for a branch what to try), one line on stderr, exit
    2 (a diagram, marked PARTIAL, stays written)."""
    if not result.partial or result.stated:
        return 0
    if result.method == "branch":
        said = f"partial branch, no nonlinear critical speed: {result.reason}; {PARTIAL_ADVICE}"
    else:
        said = f"{result.method} method, no nonlinear critical speed: {result.reason}"
    print(f"railsym: {said}", file=sys.stderr)
    return 2


#: The options each --method takes (any other method refuses them).
METHOD_OPTIONS = {
    "branch": ("--points", "--start-amplitude"),
    "fold": ("--speeds", "--kick", "--ramp-rate"),
    "ramp": ("--speeds", "--kick", "--ramp-rate"),
    "excitation": ("--speeds", "--step", "--kick", "--duration"),
}
_SPEEDS = {
    "ramp": "START END [km/h], START above END",
    "fold": "START END [km/h] of its ramp, START above END",
    "excitation": "the speeds [km/h], or FROM TO with --step",
}


def method_settings(args):
    """railsym.nonlinear_critical_speed's settings of --method and its options, the
    options of the other methods refused; speeds in m/s."""
    used = set(METHOD_OPTIONS[args.method])
    others = sorted({o for opts in METHOD_OPTIONS.values() for o in opts} - used)
    refuse_unused(args, others, f"with --method {args.method}")
    if args.method == "branch":
        return dict(method="branch", points=args.points, start_amplitude=args.start_amplitude)
    settings = dict(method=args.method, speeds=_method_speeds(args), kick=args.kick)
    if args.method == "excitation":
        return settings | dict(duration=args.duration)
    if settings["speeds"] is None and not given(args, "--kick"):
        settings["kick"] = None  # the search's: a fraction of the flange clearance
    if given(args, "--ramp-rate"):
        settings["rate"] = args.ramp_rate * KMH
    return settings


def _method_speeds(args):
    """--speeds (and --step) of a time-domain method in m/s; None for a fold without."""
    from ..hunting.excitation import speed_list

    speeds, method = args.speeds, args.method
    if speeds is None:
        refuse(method != "fold", f"--method {method} needs --speeds ({_SPEEDS[method]})")
        return None
    if method in ("ramp", "fold"):
        refuse(len(speeds) != 2 or not speeds[0] > speeds[1],
               f"--method {method}: --speeds takes {_SPEEDS['ramp']}")  # fmt: skip
        return tuple(speeds)
    if args.step is None:
        return sorted(speeds)
    refuse(len(speeds) != 2 or not speeds[0] < speeds[1],
           "--step needs --speeds FROM TO: two speeds, FROM below TO")  # fmt: skip
    return speed_list(speeds[0], speeds[1], args.step)
