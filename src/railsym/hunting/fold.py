"""The nonlinear critical speed in seconds: the fold of the large stable cycles, found by
continuation from a cycle the ramp method caught, instead of along the whole branch from
the Hopf point.

A slow deceleration (ramp.py) follows the stable large cycles down to near their fold
and overshoots it by its lag (H. True, VSD 51 (2013) 443-459, sec. 3). A state of that run
a stated margin above where hunting stopped lies close to a stable cycle: Newton's method
on the shooting equations at that speed (continuation.py) puts it on the cycle, a second
cycle 1 % lower gives the branch's direction and the first step (their distance), and
pseudo-arclength steps follow it down until the speed turns: the fold, where the stable
cycles begin. On icf37 (S1002/60E1 at 1676 mm, mu 0.4) the branch from the Hopf point
reaches that fold after about 70 orbits; from the ramp it takes ten.

The verdict is the fold's speed where the cycles above it are stable (their multipliers
inside the unit circle beyond their accuracy): the lowest speed of a stable cycle on this
stretch of the branch. Like every branch it says nothing of cycles on other branches.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..nonlinear.envelope import half_cycle_peaks
from ..nonlinear.inputs import SPEED_BOUNDS
from ..nonlinear.simulate import leading_coordinate
from ..nonlinear.system import flange_clearance
from ..units import KMH
from .continuation import Branch, Continuation, Settings, arclength, find_events, tangent
from .hopf import ContinuationError
from .periodic import OrbitError
from .ramp import RampDiverged, ramp
from .trust import doubts

#: The cycle is taken from the ramp this fraction above the speed where hunting stopped.
MARGIN = 0.15
#: The second cycle's speed below the first, as a fraction.
SECOND = 0.01


#: At most this many orbits from the caught cycle to the fold.
SETTINGS = Settings(points=30)


def fold_from_ramp(vehicle, hopf, caught, *, margin=MARGIN, settings=SETTINGS):
    """The Branch from the cycle in `caught` (a RampResult with its run) down to the fold
    (its 'fold' event; `Branch.nonlinear_critical_speed`); ContinuationError where the
    ramp caught no cycle or Newton's method does not reach one."""
    if caught.speed is None or caught.run is None:
        raise ContinuationError("the ramp caught no hunting cycle to start from")
    system = Continuation(vehicle, hopf)
    w = _caught_cycle(system, caught, margin)
    speed_row = np.zeros(len(w))
    speed_row[-1] = 1.0
    branch = Branch(hopf, vehicle=vehicle)
    try:
        w1, its = system.correct(w, speed_row, w[-1], None)
        first, matrix = system.orbit(w1, its)
        w2, its = system.correct(w1, speed_row, w1[-1] * (1 - SECOND), matrix)
        second, matrix = system.orbit(w2, its)
    except (ContinuationError, OrbitError) as exc:
        raise ContinuationError(
            f"no cycle near the ramp's state at {w[-1] * hopf.speed * 3.6:.1f} km/h ({exc}): "
            "try a slower ramp or a larger margin"
        ) from exc
    direction = tangent(matrix, w2 - w1)
    branch.orbits += [first, second]
    branch.steps += [None, None]
    branch.tangents += [direction, direction]
    settings = replace(settings, until_fold=True, step=float(np.linalg.norm(w2 - w1)))
    arclength(system, branch, (w2, matrix, direction), settings)
    find_events(branch)
    branch.doubts = doubts(branch, first_step=settings.step)
    branch.complete = not branch.doubts and branch.reason == "passed a fold"
    return branch


def _caught_cycle(system, caught, margin):
    """Scaled unknowns (x0, T, V) at the last positive half-cycle peak of the leading
    lateral displacement at least `margin` above the speed where hunting stopped (the
    velocity there is about 0: the shooting's section), T from the positive peak
    before."""
    run = caught.run
    y = run.states[:, leading_coordinate(system.vehicle)]
    speeds = run.speed.at(run.time)
    peaks = half_cycle_peaks(y)
    peaks = peaks[(y[peaks] > 0) & (speeds[peaks] >= caught.speed * (1 + margin))]
    if len(peaks) < 2:
        raise ContinuationError(
            f"the ramp has no two peaks above {caught.speed * (1 + margin) * 3.6:.1f} km/h"
        )
    i, j = peaks[-2], peaks[-1]
    x0 = np.array(run.states[j], dtype=float)
    x0[system.n + system.k] = 0.0
    return np.r_[x0, run.time[j] - run.time[i], speeds[j]] / system.reference


@dataclass(frozen=True, kw_only=True)
class Search:
    """How a vehicle's fold is searched for without a start speed given: a ramp from the
    first of `start_fractions` of the Hopf speed where a kick of `kick_fraction` of the
    flange clearance (or `kick` [m]: without a flange, or `kick_fraction` None) hunts
    down to below 90 % of the start, at `rate` [m/s^2] down to `end_fraction` of the
    Hopf speed; then the fold from its cycle. icf37 at mu 0.2 does not hunt from 0.8 of
    its Hopf speed, where the kick falls outside the large cycles' basin, but does from
    0.95 (docs/nonlinear.md); the lower starts are for a vehicle whose hunting there climbs the
    flange (the restrained wheelset at 9.6 MN m/rad from 0.8 of 591 km/h)."""

    start_fractions: tuple = (0.8, 0.95, 1.1, 0.6, 0.45)
    end_fraction: float = 0.2
    kick_fraction: float | None = 0.8
    kick: float = 5e-3
    rate: float = 5 * KMH

    @classmethod
    def given(cls, *, rate=None, kick=None):
        """The default search with the caller's ramp `rate` [m/s^2] and `kick` [m] where
        given (a kick given replaces the fraction of the flange clearance)."""
        how = cls() if rate is None else cls(rate=rate)
        return how if kick is None else replace(how, kick=kick, kick_fraction=None)


@dataclass(frozen=True)
class Found:
    """The fold from a ramp's cycle: the ramp (RampResult) and its kick [m], the stretch
    to the fold (a Branch; None where none started), the nonlinear critical speed [m/s]
    (None: not stated, `reason` says why) and, for a search, the fraction of the Hopf
    speed its ramp started from (None: the caller gave the start)."""

    caught: object
    kick: float
    stretch: object
    speed: float | None
    reason: str
    start_fraction: float | None = None


def search(vehicle, hopf, *, how=Search()):
    """The fold of `vehicle`'s large stable cycles from its Hopf point (Search): Found."""
    clearance = flange_clearance(vehicle)
    by_clearance = clearance is not None and how.kick_fraction is not None
    kick = how.kick_fraction * clearance if by_clearance else how.kick
    caught, diverged, used = None, "", None
    low, high = SPEED_BOUNDS
    for fraction in how.start_fractions:
        if fraction * hopf.speed > high:  # faster than a run may go
            continue
        try:
            caught = ramp(
                vehicle,
                start_speed=fraction * hopf.speed,
                end_speed=max(how.end_fraction * hopf.speed, low),
                rate=how.rate,
                kick=kick,
            )
        except RampDiverged as exc:
            diverged = f"from {fraction:g} of the Hopf speed {exc}"
            continue
        used = fraction
        if caught.speed is not None and caught.speed < 0.9 * caught.start_speed:
            break
    if caught is None:
        why = (
            f"every ramp diverged (last: {diverged})"
            if diverged
            else (
                f"no ramp start at or below {high / KMH:g} km/h among "
                f"{', '.join(map(str, how.start_fractions))} of the Hopf speed"
            )
        )
        return Found(None, kick, None, None, why)
    return replace(found_from_ramp(vehicle, hopf, caught, kick), start_fraction=used)


def found_from_ramp(vehicle, hopf, caught, kick):
    """Found from the ramp `caught` (with its `kick` [m]): the fold from its cycle is the
    nonlinear critical speed where the stretch passed it with no doubt."""
    try:
        stretch = fold_from_ramp(vehicle, hopf, caught)
    except ContinuationError as exc:
        return Found(caught, kick, None, None, str(exc))
    speed = stretch.nonlinear_critical_speed()
    reason = stretch.reason
    if speed is None:
        why = [w for _, w in stretch.doubts] + [reason or "no fold bounds a stable cycle"]
        reason = "; ".join(why)
    return Found(caught, kick, stretch, speed, reason)
