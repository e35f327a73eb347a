"""Periodic orbits of the nonlinear vehicle on smooth track by shooting: the flow over a
time T at a constant speed, its monodromy matrix, and Newton's method on (x0, T, V).

The flow is the compiled Dormand-Prince loop (rhs.c) where a C compiler exists, or
scipy's DOP853 on the NumPy right-hand side. The monodromy matrix Phi = d x(T) / d x0
is computed two ways:

- "variational": x' = f(x), Phi' = J(x) Phi, Phi(0) = I, with the exact Jacobian (R.
  Seydel, Practical Bifurcation and Stability Analysis, 3rd ed. 2010, sec. 7.1-7.3). The
  compiled loop carries Phi along the state on the state's own steps, J assembled in C
  from the generated contact Jacobians (rhs.c, jacobian_times); on a frozen grid (below)
  each step's stages are applied to Phi too, so that Phi is the exact derivative of the
  map Newton's method solves, with no difference step. On icf37 at its fold: 80 ms a
  period against 360 ms by differences, the same matrix to the differences' truncation
  (9e-7 of its largest entry). Without a compiler it is scipy's DOP853 on the NumPy
  Jacobian, a test's reference (about a thousand times slower);
- "difference": each column by a forward difference of two runs, (x(T; x0 + h e_j) -
  x(T; x0)) / h, with h the relative step times the state's scale (1 mm, 0.1 m/s).
  Compiled, all runs take the step sizes an adaptive run from x0 chose (a `grid`,
  fractions of the period): the difference is then the derivative of one smooth map, the
  Runge-Kutta steps composed, with none of the noise that each run's own step choice
  puts into it ("internal numerical differentiation", H. G. Bock, in Modelling of
  Chemical Reaction Systems, Springer 1981, 102-125).

The default (Flow.default_monodromy) is the variational one where the compiled runs share
a grid (a smooth field: the cone, or a smoothed table); the differences on the NumPy path
and on a table as computed, whose runs choose their own steps at SHOOTING_RTOL: there Phi
carried by the variational equations has no error control through the table's steep
contact jumps, and the restrained wheelset's branch collapsed its steps at 5 mm with it,
where differences pass (tests/hunting/test_bifurcation.py).

Newton's method on the shooting equations freezes the grid the same way (continuation.py),
so that its residual too is one smooth function of (x0, T, V).

The Floquet multipliers are the eigenvalues of Phi; the trivial one (1, along the flow)
is left out of the stability verdict (Seydel, sec. 7.4).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import AnalysisError
from ..nonlinear.inputs import SpeedProfile
from ..nonlinear.simulate import (
    POSITION_SCALE,
    RATE_SCALE,
    Drive,
    absolute_tolerance,
    leading_coordinate,
)

#: Tolerance of the adaptive run that chooses a grid. Before the grids, each run chose its
#: own steps and 1e-12 was needed where an orbit reaches a smoothed contact jump (icf37 on
#: S1002/60E1 at 0.66 mm: the trivial multiplier 5e-3 off 1 at 1e-10 from that noise);
#: on a frozen grid 1e-10 resolves the residual x(T) - x0 to about 1e-10 of the motions'
#: scale, below the 1e-7 Newton stops at, at 145 steps a period against 357.
GRID_RTOL = 1e-10
#: Tolerance of runs that choose their own steps: where the right-hand side has a kink or
#: jump (a contact table as computed, whose contact point jumps between two rows), a frozen
#: grid steps across it with an error that depends on where in a step it falls, and the
#: branch of the restrained wheelset on S1002/60E1 collapses its steps at the jump (0.2 mm)
#: even at 1e-12; runs of their own at 1e-12 pass it (tests/hunting/test_bifurcation.py).
SHOOTING_RTOL = 1e-12
#: Most steps a grid may have.
MAX_GRID = 200_000
#: Relative step of the difference monodromy. Measured on icf37 at the smoothed jump
#: (rtol 1e-12): the trivial multiplier off 1 by 5e-6 at 1e-5, 2e-4 at 1e-6, 5e-3 at
#: 1e-7; but 1e-5 makes the restrained wheelset's branch on the table as computed
#: collapse its steps at the jump (0.21 mm), which 1e-6 passes: 1e-6.
DIFFERENCE_STEP = 1e-6
MONODROMY = ("variational", "difference")
#: Most steps of one shooting run: a period of hunting takes a few hundred to a few
#: thousand; a hundred thousand means an iterate off in stiff flange contact.
MAX_STEPS = 100_000
#: Least error credited to a computed multiplier: the difference monodromy's truncation
#: (DIFFERENCE_STEP) times the largest entry's growth over a period, about 1e-5 on the
#: vehicles here.
MULTIPLIER_FLOOR = 1e-5


class OrbitError(AnalysisError):
    """A shooting run left the contact geometry or stopped (the orbit is not there)."""


@dataclass(frozen=True)
class Flow:
    """The vehicle's flow at constant speeds on smooth track."""

    vehicle: object
    compiled: object
    scale: np.ndarray  # the states' scale (positions, rates)
    smooth: bool = True  # whether runs may share a grid (SHOOTING_RTOL)

    @classmethod
    def of(cls, vehicle, *, compiled=True):
        from ..nonlinear.compiled import CompiledVehicle, available

        n = vehicle.n
        scale = np.r_[np.full(n, POSITION_SCALE), np.full(n, RATE_SCALE)]
        runner = None
        if compiled and available(vehicle):
            runner = CompiledVehicle(vehicle)
            runner.drive(Drive(vehicle, SpeedProfile(10.0, 10.0, 1.0)))
        smooth = getattr(vehicle, "table", None) is None or vehicle.contact_smoothing > 0
        return cls(vehicle, runner, scale, smooth)

    def run(self, x0, period, speed, *, samples=2, rtol=SHOOTING_RTOL):
        """States at `samples` equally spaced times over [0, period] from x0 at `speed`
        [m/s]; OrbitError where the run stops (wheel lift, flange climb)."""
        times = np.linspace(0.0, float(period), samples)
        if self.compiled is None:
            return self._scipy(x0, times, speed, rtol)
        out, result = self._compiled(x0, times, speed, rtol)
        _stopped(result)
        return out

    def _compiled(self, x0, times, speed, rtol):
        """The compiled loop with at most MAX_STEPS steps (a Newton iterate far off the
        orbit can make a run stiff beyond use: it fails fast instead)."""
        model = self.compiled.model
        model.speed_start, model.speed_slope = float(speed), 0.0
        atol = absolute_tolerance(self.vehicle.n, rtol)
        out, _, result = self.compiled.integrate(
            x0, times, rtol=rtol, atol=atol, first_step=1e-5, max_steps=MAX_STEPS
        )
        return out, result

    def _scipy(self, x0, times, speed, rtol):
        from scipy.integrate import solve_ivp

        vehicle = self.vehicle
        solution = solve_ivp(
            lambda t, x: vehicle.derivative(x, speed),
            (0.0, times[-1]),
            np.asarray(x0, dtype=float),
            method="DOP853",
            t_eval=times,
            rtol=rtol,
            atol=absolute_tolerance(vehicle.n, rtol),
        )
        if solution.status != 0 or not np.all(np.isfinite(solution.y)):
            raise OrbitError(f"a shooting run failed: {solution.message}")
        return solution.y.T

    def grid(self, x0, period, speed):
        """The step sizes, as fractions of the period, of an adaptive run from x0 (module
        docstring); None without a compiler (scipy's runs choose their own) or where the
        right-hand side is not smooth (SHOOTING_RTOL)."""
        if self.compiled is None or not self.smooth:
            return None
        model = self.compiled.model
        model.speed_start, model.speed_slope = float(speed), 0.0
        steps = np.zeros(MAX_GRID)
        _, _, result = self.compiled.integrate(
            x0,
            np.array([0.0, float(period)]),
            rtol=GRID_RTOL,
            atol=absolute_tolerance(self.vehicle.n, GRID_RTOL),
            first_step=1e-5,
            max_steps=MAX_STEPS,
            steps=steps,
        )
        _stopped(result)
        return steps[: result.steps] / float(period)

    def end(self, x0, period, speed, *, grid=None):
        """x(T; x0) at `speed`: on `grid` (Flow.grid) or by an adaptive run."""
        if grid is None:
            return self.run(x0, period, speed)[-1]
        return self._on_grid(x0, period, speed, grid)

    def _on_grid(self, x0, period, speed, grid, sensitivity=None):
        """x(T; x0) on `grid` (with `sensitivity`, Phi(0), carried to Phi(T) in place)."""
        model = self.compiled.model
        model.speed_start, model.speed_slope = float(speed), 0.0
        _, x, result = self.compiled.integrate(
            x0,
            np.array([0.0, float(period)]),
            rtol=GRID_RTOL,
            atol=absolute_tolerance(self.vehicle.n, GRID_RTOL),
            max_steps=len(grid) + 1,
            steps=np.ascontiguousarray(grid * float(period)),
            fixed=True,
            sensitivity=sensitivity,
        )
        _stopped(result)
        return x

    @property
    def default_monodromy(self):
        """'variational' where the compiled runs share a grid, else 'difference' (module
        docstring)."""
        return "variational" if self.compiled is not None and self.smooth else "difference"

    def monodromy(self, x0, period, speed, *, method=None, grid=None):
        """Phi = d x(T) / d x0 by `method` (module docstring; None: default_monodromy), on
        `grid` where given."""
        return self.linearised(x0, period, speed, method=method, grid=grid)[1]

    def linearised(self, x0, period, speed, *, method=None, end=None, grid=None):
        """(x(T; x0), Phi) by `method` (monodromy); `end`, x(T; x0) on `grid`, where
        known (the differences' base; the variational run finds it itself)."""
        method = method or self.default_monodromy
        if method not in MONODROMY:
            raise ValueError(f"unknown monodromy method {method!r}")
        if method == "variational" and self.compiled is not None:
            return self.sensitivity(x0, period, speed, grid=grid)
        if grid is None:
            grid = self.grid(x0, period, speed)
            end = None if grid is not None else end
        base = self.end(x0, period, speed, grid=grid) if end is None else end
        if method == "variational":
            return base, variational_monodromy(self.vehicle, x0, period, speed)
        columns = []
        for j in range(len(x0)):
            h = DIFFERENCE_STEP * self.scale[j]
            moved = np.array(x0, dtype=float)
            moved[j] += h
            columns.append((self.end(moved, period, speed, grid=grid) - base) / h)
        return base, np.array(columns).T

    def sensitivity(self, x0, period, speed, *, grid=None):
        """(x(T; x0), Phi) by the compiled variational equations: on `grid`, or without
        one along an adaptive run (at GRID_RTOL where runs may share a grid: the steps a
        grid would take; else at SHOOTING_RTOL)."""
        phi = np.eye(len(x0))
        if grid is not None:
            return self._on_grid(x0, period, speed, grid, phi), phi
        rtol = GRID_RTOL if self.smooth else SHOOTING_RTOL
        model = self.compiled.model
        model.speed_start, model.speed_slope = float(speed), 0.0
        _, x, result = self.compiled.integrate(
            x0,
            np.array([0.0, float(period)]),
            rtol=rtol,
            atol=absolute_tolerance(self.vehicle.n, rtol),
            first_step=1e-5,
            max_steps=MAX_STEPS,
            sensitivity=phi,
        )
        _stopped(result)
        return x, phi


def _stopped(result):
    if result.status:
        raise OrbitError(
            f"a shooting run stopped at t = {result.time:.3f} s (status "
            f"{result.status}: wheel lift, flange climb, not finite or too many steps)"
        )


def variational_monodromy(vehicle, x0, period, speed, *, rtol=1e-10):
    """Phi(T) from the variational equations with the exact Jacobian (module docstring)."""
    from scipy.integrate import solve_ivp

    m = 2 * vehicle.n

    def rhs(t, z):
        x = z[:m]
        phi = z[m:].reshape(m, m)
        return np.r_[vehicle.derivative(x, speed), (vehicle.jacobian(x, speed) @ phi).ravel()]

    start = np.r_[np.asarray(x0, dtype=float), np.eye(m).ravel()]
    atol = np.r_[absolute_tolerance(vehicle.n, rtol), np.full(m * m, rtol)]
    solution = solve_ivp(rhs, (0.0, period), start, method="DOP853", rtol=rtol, atol=atol)
    if solution.status != 0:
        raise OrbitError(f"the variational equations failed: {solution.message}")
    return solution.y[m:, -1].reshape(m, m)


def floquet(monodromy):
    """(nontrivial multipliers sorted by modulus, descending; the trivial one): the
    multiplier nearest 1 is the flow's own direction."""
    mu = np.linalg.eigvals(monodromy)
    trivial = int(np.argmin(np.abs(mu - 1.0)))
    rest = np.delete(mu, trivial)
    return rest[np.argsort(-np.abs(rest))], mu[trivial]


@dataclass(frozen=True)
class Orbit:
    """One periodic orbit: its start x0 (on the section where the leading lateral
    velocity vanishes), period [s], speed [m/s], Floquet multipliers and amplitude."""

    x0: np.ndarray
    period: float
    speed: float
    multipliers: np.ndarray
    amplitude: float  # half the peak-to-peak of the leading lateral coordinate [m]
    iterations: int = 0
    trivial: complex = 1.0  # the multiplier along the flow: 1 exactly, off by Phi's error

    @property
    def multiplier_error(self) -> float:
        """How far the multipliers can be trusted: the trivial one's distance from 1
        (Seydel 2010, sec. 7.4: an accuracy check of the monodromy matrix), at least
        MULTIPLIER_FLOOR."""
        return max(float(abs(self.trivial - 1.0)), MULTIPLIER_FLOOR)

    @property
    def stable(self) -> bool:
        return bool(np.all(np.abs(self.multipliers) < 1.0))

    @property
    def leading(self):
        """The multiplier of largest modulus (after the trivial one)."""
        return self.multipliers[0]


def amplitude(flow, x0, period, speed, *, samples=400):
    """Half the peak-to-peak of the leading lateral coordinate over one period [m]."""
    k = leading_coordinate(flow.vehicle)
    y = flow.run(x0, period, speed, samples=samples)[:, k]
    return 0.5 * float(y.max() - y.min())
