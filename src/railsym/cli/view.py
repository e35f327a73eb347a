"""The view command: an animated mode-shape page in the browser (one HTML file)."""

from __future__ import annotations

import sys

from ..units import KMH
from .common import dry_run, load_vehicle, refuse, show
from .options import MAX_VIEW_SPEEDS, given, refuse_unused


def register(command):
    command("view", "an animated mode-shape page: one self-contained HTML file (no network) "
            "that draws the vehicle from its generated geometry and animates each mode, at one "
            "speed or along several", cmd_view,
            "analysis speed view_speeds|slider_range view_points page")  # fmt: skip


def view_speeds(args):
    """(speeds [m/s], the one the page opens at): the listed ones and --speed."""
    import numpy as np

    from ..present.viewer import page_speeds

    if not args.speed_range:
        refuse_unused(args, "--points", "without --speed-range")
    listed = list(args.speeds or [])
    if args.speed_range:
        listed = list(np.linspace(*args.speed_range, args.points))
    speeds, opening = page_speeds(listed, args.speed if given(args, "--speed") else None)
    if listed and not min(listed) <= opening <= max(listed):
        given_as = "--speed-range" if args.speed_range else "--speeds"
        print(
            f"railsym: note: --speed {opening / KMH:g} km/h lies outside {given_as} "
            f"{min(listed) / KMH:g}-{max(listed) / KMH:g} km/h: the page's speeds reach it "
            f"({speeds[0] / KMH:g}-{speeds[-1] / KMH:g} km/h)",
            file=sys.stderr,
        )
    refuse(
        len(speeds) > MAX_VIEW_SPEEDS,
        f"--speeds: {len(speeds)} speeds, at most {MAX_VIEW_SPEEDS} (each adds to the page)",
    )
    return speeds, opening


def cmd_view(args):
    from pathlib import Path

    from ..present.output import OutputFolder
    from ..present.viewer import write_page

    vehicle = load_vehicle(args)
    speeds, opening = view_speeds(args)
    target = Path(args.output)
    args._folder = out = OutputFolder(target.parent)
    if dry_run(args):
        return 0
    page = write_page(vehicle, out, target.name, speeds=speeds, initial=opening)
    show(args, page.as_dict(), page.text(), contact=False)
