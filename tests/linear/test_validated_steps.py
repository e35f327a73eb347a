"""Validated speed steps (railsym.linear.steps): a stretch the bound proves stable holds no
unstable speed, the bound is exact where nothing couples, and the validated search finds
the narrow unstable windows a 20 km/h grid steps over, with every other verdict the
grid's."""

import numpy as np
import pytest
from conftest import PAPER_FIT, vehicle

from railsym.linear import stability
from railsym.linear.stability import critical_speed
from railsym.linear.steps import stable_reach
from railsym.units import KMH

#: The paper fit with its conicity raised until the first hunting mode only just goes
#: unstable: a 1 km/h scan of the growth rate finds its window at 192.8-198.4 km/h
#: (conicity 0.446) and 194.4-195.7 km/h (0.448), both inside what the 20 km/h grid
#: calls stable (it reports a critical speed of 236.0 and 235.3 km/h).
NARROW = {0.446: (192.8, 198.4), 0.448: (194.4, 195.7)}
#: Narrower than RESOLUTION (the search's guarantee): 194.7-195.3 km/h, peak growth 8e-5
#: 1/s. No proved stretch may pass over it.
NARROWER = 0.4481

MODELS = [
    ("icf37", None, {}),
    ("icf37", PAPER_FIT, {}),
    ("icf37", PAPER_FIT, {"conicity": 0.28}),  # a stable window inside unstable stretches
    ("icf37", None, {"contact_half_distance": 0}),  # divergence from the range start
    ("wheelset_restrained", None, {}),
    ("manchester1", None, {"primary_vertical_damping": 0, "secondary_vertical_damping": 0}),
]


def scan_windows(coach, low_kmh, high_kmh, step_kmh=0.1):
    """Independent reference: [(onset, end)] km/h of the unstable stretches of a plain
    scan of the growth rate (to `step_kmh`)."""
    speeds = np.arange(low_kmh, high_kmh + step_kmh / 2, step_kmh)
    unstable = np.array([coach.growth(v * KMH) > 0 for v in speeds])
    edges = np.flatnonzero(np.diff(unstable.astype(int))) + 1
    bounds = [speeds[0], *speeds[edges], speeds[-1]]
    flags = [unstable[0], *unstable[edges]]
    return [(a, b) for a, b, u in zip(bounds[:-1], bounds[1:], flags, strict=True) if u]


def test_the_bound_is_exact_where_nothing_couples():
    """A(V) = diag(-1 + V/100, -2): the first eigenvalue crosses at 100 m/s; from 50 m/s
    the proof reaches up to the crossing (within one trial step) and never past it."""
    parts = {0: np.diag([-1.0, -2.0]), 1: np.diag([0.01, 0.0])}
    speed = 50.0
    values, vectors = np.array([-0.5, -2.0], dtype=complex), np.eye(2, dtype=complex)
    reach = stable_reach(parts, speed, values, vectors, limit=200.0, guess=10.0)
    assert 50.0 / 1.6 < reach < 50.0
    assert stable_reach(parts, 99.0, values + [0.49, 0], vectors, limit=2.0, guess=2.0) < 1.0


@pytest.mark.parametrize(
    "model, params, changes", MODELS + [("icf37", PAPER_FIT, {"conicity": c}) for c in NARROW]
)
def test_proved_stretches_hold_no_unstable_speed(model, params, changes):
    """Every stretch the walk proves stable is stable at its ends and at 7 speeds between
    (a plain solve at each)."""
    coach = vehicle(model, params, **changes)
    _, proved = stability._walk(coach, 5 * KMH, 400 * KMH, 20 * KMH)
    for a, b in proved:
        inside = np.linspace(a, b, 9)
        assert max(coach.growth(v) for v in inside) <= 0, (a / KMH, b / KMH)


@pytest.mark.parametrize("conicity", [*NARROW, NARROWER])
def test_no_proved_stretch_overlaps_a_narrow_window(conicity):
    coach = vehicle("icf37", PAPER_FIT, conicity=conicity)
    ((onset, end),) = scan_windows(coach, 185, 205)
    _, proved = stability._walk(coach, 5 * KMH, 400 * KMH, 20 * KMH)
    assert all(b / KMH <= onset or a / KMH >= end for a, b in proved)


@pytest.mark.parametrize("conicity", sorted(NARROW))
def test_validated_search_finds_the_narrow_windows(conicity):
    coach = vehicle("icf37", PAPER_FIT, conicity=conicity)
    reference = scan_windows(coach, 185, 205)
    assert len(reference) == 1 and reference[0] == pytest.approx(NARROW[conicity], abs=0.11)
    result = critical_speed(coach, validated=True)
    unstable = [(i.low / KMH, i.high / KMH) for i in result.intervals if not i.stable]
    assert unstable[0] == pytest.approx(reference[0], abs=0.11)
    assert result.critical_speed / KMH == pytest.approx(reference[0][0], abs=0.11)
    assert unstable[1][1] == 400 and result.mode.instability == "hunting"


@pytest.mark.parametrize("model, params, changes", MODELS)
def test_validated_verdicts_are_the_grids(model, params, changes):
    """Where the grid misses nothing, the validated search says the same: intervals (to
    0.02 km/h), their modes, crossings, undamped modes, hunting kinds."""
    coach = vehicle(model, params, **changes)
    grid = critical_speed(coach, speed_range=(5 * KMH, 400 * KMH))
    ours = critical_speed(coach, speed_range=(5 * KMH, 400 * KMH), validated=True)
    assert [i.stable for i in ours.intervals] == [i.stable for i in grid.intervals]
    for a, b in zip(ours.intervals, grid.intervals, strict=True):
        assert (a.low, a.high) == pytest.approx((b.low, b.high), abs=0.02 * KMH)
        assert [m.name for m in a.modes] == [m.name for m in b.modes]
    assert [(c.onset, c.mode.name) for c in ours.crossings] == [
        (c.onset, c.mode.name) for c in grid.crossings
    ]
    assert [m.name for m in ours.undamped] == [m.name for m in grid.undamped]
    for kind in ("primary", "secondary"):
        a, b = getattr(ours, kind), getattr(grid, kind)
        assert (a is None) == (b is None)
        if a is not None:
            assert a.speed == pytest.approx(b.speed, abs=0.02 * KMH) and a.mode.name == b.mode.name
