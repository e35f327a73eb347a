"""The ride command: response to track irregularities and ride indices."""

from __future__ import annotations

import sys

from ..units import KMH
from .common import dry_run, load_vehicle, output_folder, refuse, show
from .options import MAX_SPEED_VALUES, refuse_unused


def register(command):
    command("ride", "ride on random track irregularities: acceleration PSDs at car-body floor "
            "points, rms, ISO 2631-1 weighted rms (Wk vertical, Wd lateral) and Sperling's Wz",
            cmd_ride, "analysis speed|ride_speeds ride_step track ride_points floor_height band "
            "frequencies output")  # fmt: skip


def _speeds(args):
    """The speeds [m/s] of a ride-against-speed run, MIN to MAX by --step."""
    from ..ride_quality.response import speed_steps

    low, high = args.speeds
    refuse(
        not low < high, f"--speeds: MIN must be below MAX, got {low / KMH:g} {high / KMH:g} km/h"
    )
    refuse((high - low) / args.step > MAX_SPEED_VALUES, f"--speeds with --step "
           f"{args.step / KMH:g} km/h gives more than {MAX_SPEED_VALUES} speeds: use a larger "
           "step")  # fmt: skip
    return speed_steps(low, high, args.step)


def _checked(args, vehicle):
    """Every ride input, checked before anything runs: (track, options)."""
    from ..ride_quality import response

    if not args.speeds:
        refuse_unused(args, "--step", "without --speeds")
    refuse(
        args.points and args.floor_height is not None,
        "--floor-height places the default points: it has no effect with --points",
    )
    track = response.spectrum(args.track)
    response.frequencies(band=args.band, count=args.frequencies)
    response.layout(vehicle)  # a model without track inputs or car body says so now
    points = args.points or None  # FloorPoints (the kind reads them)
    response.check_points(vehicle, points or response.default_points(
        vehicle, floor_height=args.floor_height))  # fmt: skip
    return track, dict(points=points, band=args.band, count=args.frequencies,
                       floor_height=args.floor_height)  # fmt: skip


def cmd_ride(args):
    from ..present import plots, tables
    from ..ride_quality.response import check_stable, ride, ride_against_speed

    vehicle = load_vehicle(args)
    track, options = _checked(args, vehicle)
    speeds = _speeds(args) if args.speeds else None
    out = output_folder(args)
    if dry_run(args):
        return 0
    if speeds is None:
        result = ride(vehicle, args.speed or 80 * KMH, track, **options)
        figure = plots.ride_psd_figure(result)
        files = [out.write_text("ride_psd.csv", tables.psd_csv(result)),
                 out.save_figure("ride_psd.png", figure)]  # fmt: skip
        return show(args, result.as_dict(), result.text(vehicle, track), files)
    found = ride_against_speed(vehicle, speeds, track, **options)
    if not found.results:
        check_stable(vehicle, speeds[0])  # none stable: the first refusal, nothing written
    files = [out.write_text("ride.csv", tables.ride_speed_csv(found.results)),
             out.save_figure("ride.png", plots.ride_speed_figure(found))]  # fmt: skip
    show(args, found.as_dict(), found.text(vehicle, track), files)
    if found.unstable:
        print(f"railsym: {found.refusal_text()}", file=sys.stderr)
        return 1
