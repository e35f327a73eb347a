"""Limit cycles by shooting and continuation (railsym.hunting.periodic, .continuation):
the monodromy by differences equals the variational one, the branch starts at the linear
critical speed, amplitude ~ sqrt(V - Vc) at a supercritical Hopf point, a subcritical
branch bends back, simulations started on computed cycles stay (stable) or leave
(unstable) with the computed amplitude and period. Expected numbers come from the linear
model (critical_speed) or from simulation, never from the code under test.

Which kind to expect: the restrained wheelset on S1002/60E1 at standard gauge has a
rolling-radius difference that rises with the amplitude (the contact jumps towards the
flange root at 0.23 mm), and an equivalent conicity rising with the amplitude makes the
Hopf bifurcation subcritical (O. Polach, Characteristic parameters of nonlinear
wheel/rail contact geometry, Vehicle System Dynamics 48 (2010) Suppl., 19-36; H. True &
C. Kaas-Petersen, Vehicle System Dynamics 12 (1983) Suppl., 208-221, for a wheelset whose
flange stiffens the contact). On the cone on a knife edge with Kalker's linear law the
only nonlinearity is the exact kinematics; no kind is claimed from the literature there,
only the square-root law every generic Hopf point has (Guckenheimer & Holmes 1983, 3.4).
"""

import numpy as np
import pytest
from conftest import (
    branch,
    broad_gauge_coach,
    linear_critical_speed,
    needs_compiler,
    vehicle,
    wheelset,
)

from railsym.contact import contact_table, track_setup
from railsym.hunting.continuation import Settings, follow
from railsym.hunting.hopf import hopf_point
from railsym.hunting.periodic import GRID_RTOL, Flow, floquet, variational_monodromy
from railsym.linear.stability import critical_speed
from railsym.nonlinear.simulate import leading_coordinate, simulate
from railsym.nonlinear.system import NonlinearVehicle
from railsym.units import KMH

pytestmark = needs_compiler


def test_the_monodromy_is_the_same_three_ways():
    """Phi' = J Phi carried by the compiled loop (the default), by differences of compiled
    runs, and by scipy on the NumPy Jacobian at rtol 1e-12 (the reference): the same
    matrix, to the loop's tolerance (measured 2e-10 of the largest entry) and to the
    differences' truncation (8e-8)."""
    nonlinear = wheelset(False)
    x0 = np.zeros(2 * nonlinear.n)
    x0[0] = 2e-3
    flow = Flow.of(nonlinear)
    assert flow.default_monodromy == "variational"
    reference = variational_monodromy(nonlinear, x0, 0.1, 100.0, rtol=1e-12)
    scale = np.abs(reference).max()
    by_difference = flow.monodromy(x0, 0.1, 100.0, method="difference")
    assert np.abs(flow.monodromy(x0, 0.1, 100.0) - reference).max() < 2e-9 * scale
    assert np.abs(by_difference - reference).max() < 1e-6 * scale


def test_on_a_grid_the_variational_monodromy_is_the_derivative_of_the_runs_on_it():
    """On a frozen grid the compiled variational equations take the runs' own steps: the
    end state is the grid run's, bit for bit, and Phi the differences of runs on that
    grid to their truncation."""
    flow = Flow.of(wheelset(False))
    x0 = np.zeros(2 * flow.vehicle.n)
    x0[0] = 2e-3
    grid = flow.grid(x0, 0.1, 100.0)
    end, phi = flow.linearised(x0, 0.1, 100.0, grid=grid)
    assert np.array_equal(end, flow.end(x0, 0.1, 100.0, grid=grid))
    by_difference = flow.monodromy(x0, 0.1, 100.0, method="difference", grid=grid)
    assert np.abs(phi - by_difference).max() < 1e-6 * np.abs(phi).max()


def test_a_run_on_the_grid_of_an_adaptive_run_ends_where_it_ended():
    """The compiled loop's fixed mode takes the step sizes an adaptive run logged: the
    same arithmetic, so the same end state to rounding (the steps pass as fractions of
    the period)."""
    flow = Flow.of(wheelset(False))
    x0 = np.zeros(2 * flow.vehicle.n)
    x0[0] = 2e-3
    grid = flow.grid(x0, 0.1, 100.0)
    assert len(grid) > 10 and grid.sum() == pytest.approx(1.0)
    adaptive = flow.run(x0, 0.1, 100.0, rtol=GRID_RTOL)[-1]
    on_grid = flow.end(x0, 0.1, 100.0, grid=grid)
    assert np.abs(on_grid - adaptive).max() < 1e-13 * np.abs(adaptive).max()
    assert not np.array_equal(flow.end(x0, 0.1, 100.0, grid=grid[::2] * 2), adaptive)


def test_on_a_smoothed_table_the_grid_monodromy_is_the_more_accurate():
    """Where the table is smoothed the runs share a grid (GRID_RTOL 1e-10). On a cycle
    over the smoothed contact jump (0.134 mm on the restrained wheelset, smoothed 0.1 mm)
    the difference monodromy's trivial multiplier lies within 7.6e-6 of 1 on the grid,
    against 1.5e-4 from runs choosing their own steps at 1e-12 (measured; on the branch's
    orbits at 0.133-0.137 mm the two are 3-8e-6 and 0.5-1.5e-4; at 0.11-0.13 mm, where
    the jump begins, both are 3e-6 to 2e-5; against the scipy variational matrix at
    1e-10, which took 8 s, their errors were 1.1e-5 and 1.1e-4 of the largest entry). The
    compiled variational monodromy has no step noise either way: 7.7e-6 on the grid,
    8.6e-7 along a run of its own at 1e-12. A table as computed gets no grid."""
    raw = wheelset(True)
    smoothed = NonlinearVehicle(raw.linear, table=raw.table, contact_smoothing=1e-4)
    hopf = hopf_point(smoothed, linear_critical_speed(smoothed))
    orbit = follow(smoothed, hopf, settings=Settings(points=8, start_amplitude=2e-5)).orbits[-1]
    assert orbit.amplitude > 1.3e-4  # on the smoothed jump (0.11-0.14 mm)
    flow = Flow.of(smoothed)
    args = (orbit.x0, orbit.period, orbit.speed)
    on_grid = abs(floquet(flow.monodromy(*args, method="difference"))[1] - 1)
    own = Flow(smoothed, flow.compiled, flow.scale, smooth=False)
    own = own.monodromy(*args, method="difference")
    assert on_grid < 5e-5 and on_grid < abs(floquet(own)[1] - 1) / 3
    assert Flow.of(raw).grid(*args) is None


@pytest.mark.parametrize("profiles", [False, True])
def test_the_branch_starts_at_the_linear_critical_speed(profiles):
    """The first two orbits (amplitudes a and 2a, V - V_H ~ a^2) extrapolate to the linear
    critical speed (the rigid-track wheelset's linearisation is the linear model with the
    table's slopes in every entry) to 0.1 %, and their period to 2 pi / omega there."""
    b = branch(profiles, amplitude=2e-5 if profiles else 1e-3, points=4)
    first, second = b.orbits[:2]
    start = (4 * first.speed - second.speed) / 3
    linear = critical_speed(wheelset(profiles).linear, speed_range=(5 * KMH, 700 * KMH))
    assert start == pytest.approx(linear.critical_speed, rel=1e-3)
    assert first.period == pytest.approx(1 / linear.mode.frequency_hz, rel=1e-3)


def _exponent(b, count):
    """Slope of log(amplitude) against log|V - V_H| over the first `count` orbits."""
    a = b.amplitudes[:count]
    dv = np.abs(b.speeds[:count] - b.hopf.speed)
    return np.polyfit(np.log(dv), np.log(a), 1)[0]


def test_a_supercritical_branch_grows_as_the_square_root_of_the_speed_excess():
    b = branch(False, amplitude=1e-3, points=6)
    assert b.kind == "supercritical"
    assert np.all(np.diff(b.speeds[:5]) > 0) and b.stable[:5].all()
    assert _exponent(b, 5) == pytest.approx(0.5, abs=0.03)


def test_a_subcritical_branch_bends_back():
    """On S1002/60E1 the small cycles lie below the Hopf speed and are unstable."""
    b = branch(True, amplitude=2e-5, points=6)
    assert b.kind == "subcritical"
    assert np.all(np.diff(b.speeds[:5]) < 0) and not b.stable[:5].any()
    assert b.speeds[4] < b.hopf.speed
    assert _exponent(b, 2) == pytest.approx(0.5, abs=0.03)


def _simulated(nonlinear, orbit, periods):
    """(amplitude, period) of the leading lateral coordinate over the last 5 periods of
    a run of `periods` periods started on the orbit, and its largest deviation (None,
    None, inf where the run diverged: flange climb, wheel lift)."""
    run = simulate(
        nonlinear,
        speed=orbit.speed,
        duration=periods * orbit.period,
        initial=orbit.x0,
        sample_rate=4000.0,
        rtol=1e-10,
    )
    if run.diverged:
        return None, None, np.inf
    y = run.states[:, leading_coordinate(nonlinear)]
    last = run.time > (periods - 5) * orbit.period
    rising = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0) & last[1:])
    t = run.time[rising] - y[rising] * np.diff(run.time)[rising] / (y[rising + 1] - y[rising])
    return 0.5 * np.ptp(y[last]), np.mean(np.diff(t)), np.max(np.abs(y[last])) - orbit.amplitude


@pytest.mark.parametrize("index", [2, 5])
def test_a_stable_cycle_stays_with_its_amplitude_and_period(index):
    b = branch(False, amplitude=1e-3, points=6)
    orbit = b.orbits[index]
    assert orbit.stable
    amplitude, period, _ = _simulated(wheelset(False), orbit, 100)
    assert amplitude is not None
    assert amplitude == pytest.approx(orbit.amplitude, rel=1e-2)
    assert period == pytest.approx(orbit.period, rel=1e-2)


def test_an_unstable_cycle_is_left():
    """The subcritical cycle (leading multiplier about 1.09): rounding grows by it each
    period, so 300 periods leave the cycle, towards rest or the flange."""
    b = branch(True, amplitude=2e-5, points=6)
    orbit = b.orbits[4]
    assert not orbit.stable and abs(orbit.leading) > 1.05
    amplitude, _, _ = _simulated(wheelset(True), orbit, 300)
    assert amplitude is None or abs(amplitude - orbit.amplitude) > 0.1 * orbit.amplitude


# -- what a branch may be said to show (railsym.hunting.trust) ---------------------


def _synthetic(speeds, amplitudes_mm, stable, *, table=None):
    """A Branch of hand-made orbits about a Hopf point at 100 m/s (multipliers 0.9 or
    1.1: far from the unit circle against their accuracy)."""
    from types import SimpleNamespace

    from railsym.hunting.continuation import Branch, Hopf
    from railsym.hunting.periodic import Orbit
    from railsym.hunting.trust import doubts

    orbits = [
        Orbit(np.zeros(2), 0.5, v, np.array([0.9 if s else 1.1]), a * 1e-3)
        for v, a, s in zip(speeds, amplitudes_mm, stable, strict=True)
    ]
    b = Branch(Hopf(100.0, 12.0, np.ones(2)), orbits=orbits, steps=[0.5] * len(orbits))
    b.vehicle = SimpleNamespace(table=table)
    b.doubts = doubts(b, first_step=0.5)
    return b


@pytest.mark.parametrize(
    "speeds, kind",
    [
        ([99.9, 99.6, 99.0, 98.0], "subcritical"),
        ([100.1, 100.4, 101.0, 102.0], "supercritical"),
        # up by 0.05 % at the first tiny step, then down: the band disagrees (icf37 on
        # S1002/60E1 at 1676 mm does this: +0.18 km/h at 0.05 mm, falling from 0.1 mm)
        ([100.05, 100.01, 99.6, 99.0], "undetermined"),
    ],
)
def test_the_kind_comes_from_the_branch_over_an_amplitude_band(speeds, kind):
    b = _synthetic(speeds, [0.05, 0.1, 0.2, 0.4], [False] * 4)
    assert b.kind == kind


def _folding(n, *, stall_from=None):
    """A subcritical branch falling 1 m/s per orbit from the Hopf point to a fold at
    orbit 10, rising after it, amplitude growing 0.1 mm per orbit; from `stall_from` on
    it creeps (1e-3 m/s, 1e-5 mm per orbit)."""
    v, a = [99.0], [0.1]
    for i in range(1, n):
        creep = stall_from is not None and i >= stall_from
        v.append(v[-1] + (1e-3 if creep else 1.0) * (-1 if i <= 10 else 1))
        a.append(a[-1] + (1e-5 if creep else 0.1))
    return v, a


def test_doubts_above_the_fold_keep_it_doubts_that_reach_below_leave_a_bound():
    from railsym.hunting.trust import doubts

    v, a = _folding(30)
    stable = [i >= 10 for i in range(30)]  # a loss of stability bounds the stable cycles
    clean = _synthetic(v, a, stable)
    clean.events.append({"kind": "fold", "index": 10, "speed": v[10], "amplitude": a[10]})
    assert clean.doubts == [] and clean.nonlinear_critical_speed() == pytest.approx(v[10])
    # the stall (orbits 14-29) lies above the fold: its cycles cannot be lower, the fold stands
    v, a = _folding(30, stall_from=15)
    stalled = _synthetic(v, a, stable)
    stalled.events.append({"kind": "fold", "index": 10, "speed": v[10], "amplitude": a[10]})
    assert [i for i, _ in stalled.doubts] == [14] and "stalls" in stalled.doubts[0][1]
    assert stalled.nonlinear_critical_speed() == pytest.approx(v[10])
    # a doubt (a collapsed step at orbit 20) after which the branch comes back below the
    # fold: no verdict, a bound only (a stable cycle exists at the fold)
    v, a = _folding(30)
    v = v[:20] + [v[19] - 1.0 - k for k in range(10)]  # down to 9 m/s under the fold
    doubtful = _synthetic(v, a, stable)
    doubtful.steps[20] = 1e-4
    doubtful.events.append({"kind": "fold", "index": 10, "speed": v[10], "amplitude": a[10]})
    doubtful.doubts = doubts(doubtful, first_step=0.5)
    assert [i for i, _ in doubtful.doubts] == [20] and min(v[20:]) < v[10]
    assert doubtful.nonlinear_critical_speed() is None
    assert doubtful.critical_speed_bound() == pytest.approx(v[10])


def test_a_stall_the_branch_leaves_is_no_doubt():
    """A sharp fold takes a dozen small steps and is then passed (icf37's at flange-root
    contact): the orbits after it leave the stall's box, so it is not a stall."""
    v, a = _folding(40, stall_from=15)
    a = a[:28] + [a[27] * (1 + 0.1 * k) for k in range(1, 13)]
    assert _synthetic(v, a, [False] * 40).doubts == []
    v, a = _folding(40, stall_from=15)
    assert "stalls" in _synthetic(v, a, [False] * 40).doubts[0][1]


def test_flickering_stability_and_a_jump_stepped_over_are_doubts():
    v, a = _folding(12)
    flicker = [False] * 5 + [True, False, True] + [False] * 4
    flickering = _synthetic(v, a, flicker).doubts
    assert "flickers" in flickering[0][1]
    assert all(type(i) is int for i, _ in flickering)  # into the JSON (numpy's int is not)
    setup = track_setup("indian-broad", flange_back_mm=1600, inclination="1:40")
    table = contact_table("S1002", "60E1", setup)
    jump = min(abs(j.shift_mm[0]) for j in table.jumps)  # 0.70-0.75 mm
    a = [0.13 * (i + 1) for i in range(12)]  # 0.65 to 0.78 mm: one step spans the jump
    assert jump < 1.0
    stepped = _synthetic(v, a, [False] * 12, table=table)
    assert any("contact jump" in why for _, why in stepped.doubts)
    fine = _synthetic(v, [0.001 * (i + 1) for i in range(12)], [False] * 12, table=table)
    assert fine.doubts == []


def test_the_subcritical_branch_on_s1002_reaches_its_fold_and_stable_cycles():
    """The restrained wheelset on S1002/60E1: the branch falls from the Hopf point along
    the contact jump at 0.2 mm, turns at a fold, and its large cycles are stable; the
    nonlinear critical speed is that fold, far below the Hopf speed."""
    b = branch(True, amplitude=2e-5, points=110)
    assert b.doubts == [] and b.complete
    folds = [e for e in b.events if e["kind"] == "fold"]
    assert len(folds) == 1 and folds[0]["speed"] < 0.5 * b.hopf.speed
    after = b.orbits[folds[0]["index"] + 2 :]
    assert after and all(o.stable for o in after)
    assert all(not o.stable for o in b.orbits[: folds[0]["index"] - 1])
    assert b.nonlinear_critical_speed() == pytest.approx(folds[0]["speed"])


def test_the_ramp_approaches_the_fold_as_the_rate_falls():
    """Decelerating from a 1 mm kick on the stable large cycles: hunting stops below the
    fold by a lag that shrinks with the rate (H. True, VSD 51 (2013) 443-459, sec. 3).
    A deceleration cannot stop hunting above the fold, where the large cycles are stable:
    the result lies between the fold less the lag and the Hopf speed."""
    from railsym.hunting.ramp import ramp

    fold = branch(True, amplitude=2e-5, points=110).nonlinear_critical_speed()
    hopf = branch(True, amplitude=2e-5, points=110).hopf.speed
    found = [
        ramp(
            wheelset(True), start_speed=250 * KMH, end_speed=100 * KMH, rate=r * KMH, kick=1e-3
        ).speed
        for r in (20.0, 5.0, 1.0)
    ]
    assert all(s is not None and 0.9 * fold < s < min(fold, hopf) for s in found)
    assert found[0] < found[1] < found[2]
    assert found[2] == pytest.approx(fold, rel=0.015)


def test_the_excitation_speed_lies_between_fold_and_hopf_and_falls_as_the_kick_grows():
    """A kick from rest at each speed (Polach 2006; True 2013): hunting is sustained only
    where a stable cycle exists (above the fold) and the kick lies in its basin; the
    restrained wheelset's unstable cycles lie at 0.2-0.3 mm (the contact jump), so a
    0.25 mm kick hunts only well above the fold, a 1 mm kick from the fold on: its
    lowest sustained speed and the speed below it in the list bracket the fold."""
    from railsym.hunting.excitation import excitation, speed_list

    b = branch(True, amplitude=2e-5, points=110)
    fold, hopf = b.nonlinear_critical_speed(), b.hopf.speed
    speeds = speed_list(150 * KMH, 250 * KMH, 2 * KMH)
    small, large = (
        excitation(wheelset(True), speeds, kick=k, duration=10.0) for k in (2.5e-4, 1e-3)
    )
    assert all(r.speed is not None and not r.partial for r in (small, large))
    assert fold < large.speed < small.speed < hopf
    assert large.below < fold  # the list's neighbour below died out: the fold between
    for r in (small, large):
        assert all(v.verdict == "died out" for v in r.runs if v.speed < r.speed)


def test_the_excitation_envelope_decays_at_the_linear_rate_and_holds_on_a_stable_cycle():
    """The envelope's growth rate of a small decaying oscillation is Re lambda of the
    exact Jacobian at rest; a kick that settles on a stable cycle of the branch keeps
    the branch's amplitude."""
    from railsym.hunting.excitation import excitation

    nonlinear = wheelset(True)
    speed = 480 * KMH  # 0.98 of the Hopf speed: a slow decay, far above the rounding
    decaying = excitation(nonlinear, [speed], kick=2e-4, duration=10.0).runs[0]
    lam = np.linalg.eigvals(nonlinear.jacobian(np.zeros(2 * nonlinear.n), speed))
    assert decaying.verdict == "died out"
    assert decaying.growth == pytest.approx(lam.real.max(), rel=1e-2)
    b = branch(True, amplitude=2e-5, points=110)
    fold = next(e for e in b.events if e["kind"] == "fold")
    orbit = b.orbits[fold["index"] + 10]
    assert orbit.stable
    held = excitation(nonlinear, [orbit.speed], kick=1e-3, duration=10.0).runs[0]
    assert held.verdict == "sustained" and abs(held.growth) < 1e-3
    assert held.amplitude == pytest.approx(orbit.amplitude, rel=1e-2)


def test_an_undecided_run_below_a_sustained_one_leaves_the_excitation_speed_unstated():
    """On the cone (supercritical), just below the Hopf point a 1 mm kick decays at
    Re lambda, too slowly to fall below the threshold in 10 s: undecided, and so no
    excitation speed is stated for the sustained run just above, only the reason."""
    from railsym.hunting.excitation import excitation

    nonlinear = wheelset(False)
    hopf = hopf_point(nonlinear, linear_critical_speed(nonlinear)).speed
    found = excitation(nonlinear, [0.998 * hopf, 1.01 * hopf], kick=1e-3, duration=10.0)
    below, above = found.runs
    lam = np.linalg.eigvals(nonlinear.jacobian(np.zeros(2 * nonlinear.n), below.speed))
    assert below.verdict == "undecided" and below.growth == pytest.approx(lam.real.max(), rel=1e-2)
    assert above.verdict == "sustained" and above.growth > 0
    assert found.speed is None and found.partial and "longer duration" in found.reason


# -- the contact table smoothed over a stated width (railsym.nonlinear.geometry) -------


def test_smoothing_keeps_straight_channels_and_makes_the_jump_continuous():
    from railsym.errors import ParameterError
    from railsym.nonlinear import geometry

    cone = wheelset(False).contacts.geometry  # straight channels (the cone on a knife edge)
    shifts = np.linspace(-0.015, 0.015, 301)[:, None] * np.ones(cone.values.shape[0])
    smooth = geometry.smoothed(cone, 0.5e-3)
    values_and_slopes = zip(cone.evaluate(shifts)[:2], smooth.evaluate(shifts)[:2], strict=True)
    for raw_part, smooth_part in values_and_slopes:
        assert np.allclose(raw_part, smooth_part, rtol=0, atol=1e-9)
    raw = broad_gauge_coach(0.0).contacts.geometry
    width = 0.1e-3
    smooth = geometry.smoothed(raw, width)
    y = np.linspace(0.4e-3, 1.1e-3, 1401)[:, None] * np.ones(raw.values.shape[0])
    (v0, _, _), (v1, d1, _) = raw.evaluate(y), smooth.evaluate(y)
    left, radius = 0, geometry.CHANNELS.index("R")  # contact 0 is a left wheel

    def rise_width(v):
        """Shift [m] over which R rises from 10 % to 90 % of its rise over 0.4-1.1 mm."""
        f = (v - v[0]) / (v[-1] - v[0])
        return y[np.argmax(f > 0.9), 0] - y[np.argmax(f > 0.1), 0]

    # the table's jump lies within one 0.05 mm interval; the raised cosine of half-width
    # w spreads a step's 10-90 % rise over 0.98 w (its integral (1 + u + sin(pi u) / pi)
    # / 2 reaches 0.9 at u = 0.49), here on top of the interval's own width
    assert rise_width(v0[:, left, radius]) < 0.05e-3
    assert width < rise_width(v1[:, left, radius]) < width + 0.05e-3
    # the slopes are the values' derivative (the convolution commutes with d/dY)
    numeric = np.gradient(v1[:, left], y[:, left], axis=0)
    scale = np.abs(d1[:, left]).max(axis=0)
    assert np.all(np.abs(numeric - d1[:, left])[2:-2].max(axis=0) < 0.02 * scale)
    for bad in (-1e-4, 0.01):
        with pytest.raises(ParameterError, match="contact smoothing"):
            geometry.smoothed(raw, bad)
    # a width below the quadrature's step is the identity (the fuzz's 2.2e-311 mm
    # overflowed the refinement's count)
    for tiny in (2.2e-314, 1e-12):
        assert geometry.smoothed(raw, tiny) is raw


def test_the_default_smoothing_moves_the_hopf_point_less_than_a_thousandth():
    from railsym.hunting.critical import BRANCH_SMOOTHING_MM

    raw, smooth = broad_gauge_coach(0.0), broad_gauge_coach(BRANCH_SMOOTHING_MM * 1e-3)
    linear = linear_critical_speed(raw)
    assert linear_critical_speed(smooth) == linear  # the linear model reads the table as is
    assert hopf_point(smooth, linear).speed == pytest.approx(
        hopf_point(raw, linear).speed, rel=1e-3
    )


def test_smoothing_keeps_rest_an_equilibrium():
    """The kernel's average of a curved channel would move the axle height and rolling
    radius at Y = 0 (R by 3.5e-8 m on icf37): shifted back, the field vanishes at rest on
    the smoothed table as on the raw one."""
    smooth = broad_gauge_coach(1e-4)
    rest = np.zeros(2 * smooth.n)
    assert np.abs(smooth.derivative(rest, 300 * KMH)).max() < 1e-12


def test_polachs_law_has_no_slope_at_zero_creepage():
    """Polach's coefficient follows the creepage's direction: the lateral force's slope
    is (kA + kS)/2 f22 at zero creepage, and (kA + kS)/2 f11 beside a longitudinal
    creepage of 1e-9 or 1e-6 (no derivative at zero). Shen-Hedrick-Elkins has f22 at
    both. (The dry set: kA 1, kS 0.4.)"""
    from railsym.contact.creep_laws import ContactPatch, creep_law

    patch = ContactPatch(
        creep_longitudinal=np.array([9e6]),
        creep_lateral=np.array([8e6]),
        creep_lateral_spin=np.array([1e4]),
        creep_spin=np.array([30.0]),
        semi_axis_rolling=np.array([6e-3]),
        semi_axis_lateral=np.array([4e-3]),
    )
    load, speed = np.array([5e4]), 30.0

    def lateral_slope(law, longitudinal):
        found = law(np.array([[longitudinal], [0.0], [0.0]]), load, patch, speed=speed)
        return -found.jacobian[1, 1, 0]

    polach = creep_law("polach", surface="dry")
    assert not polach.differentiable_at_zero
    assert lateral_slope(polach, 0.0) == pytest.approx(0.7 * 8e6, rel=1e-9)
    for beside in (1e-9, 1e-6):
        assert lateral_slope(polach, beside) == pytest.approx(0.7 * 9e6, rel=1e-3)
    smooth = creep_law("shen-hedrick-elkins", friction=0.4)
    assert smooth.differentiable_at_zero
    assert lateral_slope(smooth, 0.0) == pytest.approx(lateral_slope(smooth, 1e-9), rel=1e-6)


def test_the_fold_converges_as_the_smoothing_width_shrinks():
    """Two widths against the table as computed (the restrained wheelset on S1002/60E1,
    whose branch passes the jump unsmoothed): the fold moves towards the unsmoothed one as
    the width halves (160.5 and 163.0 km/h at 0.05 and 0.1 mm against 159.5 km/h,
    measured), and extrapolating the two as w^2 gives it to 0.5 %."""
    raw = wheelset(True)
    folds = []
    for width in (0.05e-3, 0.1e-3):
        smoothed = NonlinearVehicle(raw.linear, table=raw.table, contact_smoothing=width)
        hopf = hopf_point(smoothed, linear_critical_speed(smoothed))
        b = follow(smoothed, hopf, settings=Settings(points=110, start_amplitude=2e-5))
        folds.append(b.nonlinear_critical_speed())
    exact = branch(True, amplitude=2e-5, points=110).nonlinear_critical_speed()
    assert None not in folds and exact is not None
    assert abs(folds[0] - exact) < abs(folds[1] - exact) < 0.03 * exact
    assert (4 * folds[0] - folds[1]) / 3 == pytest.approx(exact, rel=5e-3)


def test_the_fold_from_a_ramps_cycle_is_the_branchs_fold():
    """The fast route to the nonlinear critical speed: a cycle the ramp caught 15 % above
    where hunting stopped, continued down until the speed turns, gives the fold of the
    branch from the Hopf point to 0.05 % in a few orbits (restrained wheelset, S1002)."""
    from railsym.hunting.fold import fold_from_ramp
    from railsym.hunting.ramp import ramp

    nonlinear = wheelset(True)
    full = branch(True, amplitude=2e-5, points=110)
    caught = ramp(nonlinear, start_speed=250 * KMH, end_speed=100 * KMH, rate=5 * KMH, kick=3e-3)
    fast = fold_from_ramp(nonlinear, full.hopf, caught)
    assert fast.complete and fast.reason == "passed a fold" and len(fast.orbits) < 15
    assert fast.orbits[0].stable and fast.orbits[0].speed > full.nonlinear_critical_speed()
    assert fast.nonlinear_critical_speed() == pytest.approx(
        full.nonlinear_critical_speed(), rel=5e-4
    )


def test_a_ramp_that_caught_no_cycle_gives_no_fold():
    from railsym.hunting.fold import fold_from_ramp
    from railsym.hunting.hopf import ContinuationError
    from railsym.hunting.ramp import ramp

    nonlinear = wheelset(True)
    hopf = branch(True, amplitude=2e-5, points=110).hopf
    quiet = ramp(nonlinear, start_speed=150 * KMH, end_speed=100 * KMH, rate=5 * KMH, kick=1e-4)
    assert quiet.speed is None
    with pytest.raises(ContinuationError, match="caught no hunting cycle"):
        fold_from_ramp(nonlinear, hopf, quiet)


# -- the nonlinear sweep (railsym.studies.nonlinear, railsym sweep --nonlinear) ---------


def test_the_nonlinear_sweep_runs_its_rows_on_the_study_workers():
    """The rows on 2 local worker processes (the case pickled to them), in order; values
    whose linear model has no Hopf point in the range say so in their row (fast rows:
    the branch never starts)."""
    from railsym.hunting.continuation import Settings
    from railsym.nonlinear.system import Contact, Profiles
    from railsym.studies.nonlinear import Case, nonlinear_sweep

    v = vehicle("wheelset_restrained")
    settings = Settings(points=5, speed_range=(5 * KMH, 300 * KMH))
    profiles = Profiles("S1002", "60E1", "standard")
    contact = Contact(profiles=profiles, creep="linear", friction=None, surface=None,
                      smoothing=1e-4)  # fmt: skip
    case = Case(model=v.name, params=v.params, contact=contact, settings=settings)
    values = [8e6, 1e7, 1.2e7]
    result = nonlinear_sweep(case, "restraint_yaw_stiffness", values, workers=2)
    assert [r["value"] for r in result.rows] == values
    assert all("no Hopf point" in r["error"] and r["nonlinear_critical_speed_km_h"] is None
               for r in result.rows)  # fmt: skip


def test_just_past_a_fold_the_unstable_orbits_below_the_last_stable_one_keep_it():
    """Stable cycles falling to a fold, then unstable ones rising from it: the orbits just
    past the fold lie below the last stable one but above the fold, so the fold stands
    (the section of the report ends its stretch there; this gave None once)."""
    b = _synthetic(
        [95.0, 93.0, 91.0, 90.2, 90.4], [0.5, 0.45, 0.4, 0.35, 0.3], [True] * 3 + [False] * 2
    )
    b.events.append({"kind": "fold", "index": 3, "speed": 90.0, "amplitude": 0.37e-3})
    assert b.nonlinear_critical_speed() == pytest.approx(90.0)
    b.orbits.append(b.orbits[-1].__class__(np.zeros(2), 0.5, 89.0, np.array([1.1]), 0.25e-3))
    assert b.nonlinear_critical_speed() is None  # on below the fold, unstable: may come lower
