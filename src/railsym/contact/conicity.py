"""Equivalent conicity from a contact table, EN 15302 (formerly UIC 519).

Annex B (the reference method): the wheelset's kinematic (pure rolling) oscillation on its
track obeys Klingel's equation y'' = -delta_r(y) / (2 e r0) along the track x. Multiplied
by y' and integrated, psi^2 = (S(b) - S(y)) / (e r0) with S the integral of delta_r and
psi = dy/dx; the oscillation runs between the turning points a < b with S(a) = S(b) and
b - a = 2 A (A the amplitude), and its wavelength is

    L = 2 sqrt(e r0) T,    T = integral from a to b of dy / sqrt(S(b) - S(y)).

The equivalent conicity is the cone slope whose wavelength by Klingel's formula
L = 2 pi sqrt(e r0 / tan gamma_e) is the same: tan gamma_e = pi^2 / T^2, independent of e
and r0 (a cone, delta_r = 2 lambda y, gives T = pi / sqrt(lambda)). T is computed with
y = c + A sin(theta), which removes the inverse square-root ends, by Gauss-Legendre
quadrature in theta; S is the exact integral of the table's interpolant.

Annex C (linear regression): half the slope of the least-squares line through delta_r(y)
over the amplitude's interval [c - A, c + A] (c the oscillation's centre, 0 for a
symmetric pair): slope = integral of (y - c) delta_r dy / (2 A^3 / 3), evaluated exactly
by parts on the interpolant. The two differ where delta_r is not linear.

A pair that is not its own mirror image (another profile or rolling radius on one wheel,
EN 15302 Annex E5-E9) has delta_r != 0 at y = 0: its oscillations run about the kinematic
equilibrium, the shift where delta_r = 0 and S is least (equilibrium_shift_mm), their
centres c moving from it as the amplitude grows (ConicityCurve.centre_mm).

Amplitudes whose oscillation would leave the table (beyond flange contact) are refused.
Where delta_r is zero over a whole oscillation there is no kinematic restoring and the
conicity is 0 (EN 15302 case E4 below 1.7 mm); where S(b) - S(y) turns negative inside
(delta_r changing sign more than once, as on an unsmoothed measured profile) no such
oscillation exists and the conicity is NaN.
"""

from __future__ import annotations

import dataclasses
from functools import cache

import numpy as np
from scipy.optimize import brentq

from .errors import AmplitudeError
from .table import ContactTable, as_table

#: Gauss-Legendre nodes of the wavelength integral; with the sine substitution the
#: integrand is smooth but for the kinks contact jumps put in delta_r: 256 nodes give the
#: EN 15302 reference conicities from their own delta_r to 0.001 (tests).
QUADRATURE_NODES = 256
ANNEX_B = "EN 15302 Annex B: integration of the kinematic oscillation, Klingel's formula"
ANNEX_C = "EN 15302 Annex C: linear regression of delta_r over +-amplitude"
MAX_AMPLITUDES = 10_000
#: Least amplitude [mm]: a micrometre, below any measured profile's resolution; smaller
#: ones only make the regression's A^3 underflow (1e-300 mm divided by zero).
MIN_AMPLITUDE_MM = 1e-3


@dataclasses.dataclass(frozen=True)
class ConicityCurve:
    """Equivalent conicity against amplitude by both methods of EN 15302.

    Parameters
    ----------
    amplitude_mm : ndarray
        The amplitudes [mm].
    klingel : ndarray
        Annex B (Klingel) at each amplitude.
    regression : ndarray
        Annex C (regression).
    wavelength_m : ndarray
        Klingel's kinematic wavelength [m].
    centre_mm : ndarray
        The centre each oscillation runs about [mm] (0 for a symmetric pair).
    equilibrium_mm : float
        The kinematic equilibrium (`equilibrium_shift_mm`).

    Examples
    --------
    >>> import numpy as np
    >>> from railsym.contact import conicity_of_delta_r
    >>> y = np.linspace(-8, 8, 161)
    >>> conicity_of_delta_r(y, 2 * 0.05 * y, [2.0]).klingel  # a cone of 1:20
    array([0.05])
    """

    amplitude_mm: np.ndarray
    klingel: np.ndarray  # Annex B
    regression: np.ndarray  # Annex C
    wavelength_m: np.ndarray  # Annex B wavelength with the table's nominal e and r0
    centre_mm: np.ndarray  # each oscillation's centre, (a + b) / 2
    equilibrium_mm: float = 0.0  # where delta_r = 0: the centre as the amplitude -> 0

    def at(self, amplitude_mm, *, method="klingel") -> float:
        """The conicity at one amplitude (interpolated between the computed ones)."""
        values = {"klingel": self.klingel, "regression": self.regression}[method]
        return float(np.interp(amplitude_mm, self.amplitude_mm, values))

    def as_dict(self) -> dict:
        return {
            "amplitude_mm": self.amplitude_mm,
            "equivalent_conicity": self.klingel,
            "method": ANNEX_B,
            "equivalent_conicity_regression": self.regression,
            "regression_method": ANNEX_C,
            "wavelength_m": self.wavelength_m,
            "centre_mm": self.centre_mm,
            "equilibrium_shift_mm": self.equilibrium_mm,
        }

    def text(self) -> str:
        """The conicity table; where the wheels differ, the equilibrium shift the
        oscillations run about and each one's centre (a symmetric pair's are 0)."""
        head = f"{'amplitude [mm]':>14} {'Annex B (Klingel)':>18} {'Annex C (regression)':>21}"
        rows = zip(self.amplitude_mm, self.klingel, self.regression, self.centre_mm, strict=True)
        if self.equilibrium_mm == 0.0:
            return "\n".join([head] + [f"{a:>14g} {b:>18.4f} {c:>21.4f}" for a, b, c, _ in rows])
        return "\n".join([
            f"equilibrium shift {self.equilibrium_mm:.3f} mm (delta_r = 0; positive towards the "
            "left rail): each oscillation runs about its centre", f"{head} {'centre [mm]':>12}",
        ] + [f"{a:>14g} {b:>18.4f} {c:>21.4f} {m:>12.3f}" for a, b, c, m in rows])  # fmt: skip


def equivalent_conicity(table: ContactTable, amplitudes_mm=None) -> ConicityCurve:
    """The equivalent conicity of the table's pair against amplitude by EN 15302's Annex B
    (Klingel) and Annex C (regression).

    Parameters
    ----------
    table : ContactTable
        The pair's table.
    amplitudes_mm : sequence of float, optional
        The amplitudes [mm]; default every 0.1 mm from 0.1 mm to the largest amplitude the
        table reaches.

    Returns
    -------
    ConicityCurve
        ``.klingel`` and ``.regression`` at ``.amplitude_mm``.

    Raises
    ------
    railsym.contact.AmplitudeError
        An amplitude beyond flange contact.

    Examples
    --------
    >>> from railsym.contact import contact_table, track_setup
    >>> table = contact_table("S1002", "60E1", track_setup("standard"))
    >>> from railsym.contact import equivalent_conicity
    >>> curve = equivalent_conicity(table, [1, 3])
    >>> curve.klingel.round(4), curve.regression.round(4)
    (array([0.3672, 0.1804]), array([0.4152, 0.1986]))
    """
    nominal = as_table(table, "equivalent_conicity").nominal
    return _curve(
        table, amplitudes_mm, nominal.contact_half_distance_mm * nominal.rolling_radius_mm
    )


def conicity_of_delta_r(shift_mm, delta_r_mm, amplitudes_mm=None, *, e_r0_mm2=np.nan):
    """The equivalent conicity of a Δr function given as values on a grid (measured, or
    another program's): a shape-preserving cubic through them.

    Parameters
    ----------
    shift_mm : array_like
        The shifts [mm], increasing.
    delta_r_mm : array_like
        Δr at each shift [mm].
    amplitudes_mm : sequence of float, optional
        The amplitudes [mm]; default every 0.1 mm the grid allows.
    e_r0_mm2 : float
        Contact half-distance times rolling radius [mm²]; it sets only the wavelength.

    Returns
    -------
    ConicityCurve
        Both methods at the amplitudes.

    Raises
    ------
    railsym.contact.AmplitudeError
        An amplitude beyond the grid.

    Examples
    --------
    >>> import numpy as np
    >>> from railsym.contact import conicity_of_delta_r
    >>> y = np.linspace(-8, 8, 161)
    >>> conicity_of_delta_r(y, 2 * 0.05 * y, [2.0]).regression
    array([0.05])
    """
    y = np.asarray(shift_mm, dtype=float)
    delta_r = np.asarray(delta_r_mm, dtype=float)
    if y.ndim != 1 or y.shape != delta_r.shape or y.size < 4 or np.any(np.diff(y) <= 0):
        raise AmplitudeError("delta_r needs increasing shifts and as many values (4 or more)")
    table = ContactTable(
        shift_mm=y,
        values={"delta_r_mm": delta_r},
        slopes={},
        jumps=(),
        flange_contact_mm=(None, None),
        setup={},
    )
    return _curve(table, amplitudes_mm, e_r0_mm2)


def _curve(table, amplitudes_mm, e_r0_mm2):
    if amplitudes_mm is None:
        top = max_amplitude_mm(table)
        amplitudes_mm = 0.1 * np.arange(1, int(np.floor(top / 0.1 + 1e-9)) + 1)
    amplitude = _checked_amplitudes(table, amplitudes_mm)
    integral = _integral(table)
    lower = _lower_turning_point(table, integral, amplitude)
    centre = lower + amplitude
    klingel = _klingel(integral, lower, amplitude)
    with np.errstate(divide="ignore"):
        wavelength = 2.0 * np.pi * np.sqrt(e_r0_mm2 * 1e-6 / klingel)
    return ConicityCurve(
        amplitude_mm=amplitude,
        klingel=klingel,
        regression=_regression(integral, centre, amplitude),
        wavelength_m=wavelength,
        centre_mm=centre,
        equilibrium_mm=equilibrium_shift_mm(table),
    )


def _integral(table):
    """S, the integral of the table's delta_r interpolant (a piecewise quartic)."""
    key = "delta_r_mm integral"
    if key not in table._cache:
        table._cache[key] = table.interpolant("delta_r_mm").antiderivative()
    return table._cache[key]


def _checked_amplitudes(table, amplitudes_mm):
    amplitude = np.atleast_1d(np.asarray(amplitudes_mm, dtype=float))
    if amplitude.size > MAX_AMPLITUDES or amplitude.ndim != 1:
        raise AmplitudeError(f"give at most {MAX_AMPLITUDES} amplitudes as a list")
    bad = amplitude[~(np.isfinite(amplitude) & (amplitude > 0))]
    if bad.size:
        raise AmplitudeError(
            argument="amplitudes_mm", value=bad[0], reason="must be a finite length > 0 (mm)"
        )
    if amplitude.min() < MIN_AMPLITUDE_MM:
        raise AmplitudeError(
            argument="amplitudes_mm",
            value=amplitude.min(),
            reason=f"is below {MIN_AMPLITUDE_MM:g} mm (a micrometre): no profile is known "
            "that finely",
        )
    top = max_amplitude_mm(table)
    _check_equilibrium(top)
    if amplitude.max() > top + 1e-9:
        raise AmplitudeError(
            argument="amplitudes_mm",
            value=amplitude.max(),
            reason="is beyond flange contact: the oscillation would leave the contact table "
            f"({table.range_mm[0]:g} to {table.range_mm[1]:g} mm); the largest amplitude "
            f"here is {top:.2f} mm",
        )
    return amplitude


def _check_equilibrium(top):
    if top <= 0.0:
        raise AmplitudeError(
            "delta_r does not change sign within the contact table: the wheelset has no "
            "centred running position to oscillate about (wheel radii too different?)"
        )


def equilibrium_shift_mm(table: ContactTable) -> float:
    """The wheelset's kinematic equilibrium: the shift where Δr = 0, rising through it,
    about which small oscillations run.

    0 for a pair that is its own mirror image (Δr exactly 0 at y = 0, by the symmetry of
    the geometry).

    Parameters
    ----------
    table : ContactTable
        The pair's table.

    Returns
    -------
    float
        The shift [mm].

    Examples
    --------
    >>> from railsym.contact import contact_table, track_setup
    >>> table = contact_table("S1002", "60E1", track_setup("standard"))
    >>> from railsym.contact import equilibrium_shift_mm
    >>> equilibrium_shift_mm(table)
    0.0
    """
    key = "equilibrium"
    if key not in as_table(table, "equilibrium_shift_mm")._cache:
        y, delta_r = table.shift_mm, table["delta_r_mm"]
        centred = np.flatnonzero(np.abs(y) < 1e-9)
        if centred.size and delta_r[centred[0]] == 0.0:
            table._cache[key] = 0.0
        else:
            _check_equilibrium(max_amplitude_mm(table))
            table._cache[key] = _zero_of_delta_r(table, int(np.argmin(_integral(table)(y))))
    return table._cache[key]


def _zero_of_delta_r(table, row):
    """The zero of the delta_r interpolant next to `row` (the least S of the rows); the row
    itself where delta_r vanishes over an interval there."""
    y, spline = table.shift_mm, table.interpolant("delta_r_mm")
    for lo, hi in ((row - 1, row), (row, row + 1)):
        if lo >= 0 and hi < y.size and spline(y[lo]) <= 0.0 <= spline(y[hi]):
            if spline(y[lo]) == spline(y[hi]):
                break
            return float(brentq(spline, y[lo], y[hi], xtol=1e-12))
    return float(y[row])


def _balance(integral, a, amplitude):
    """S(a + 2A) - S(a): zero at the lower turning point of amplitude A."""
    return integral(a + 2.0 * amplitude) - integral(a)


def max_amplitude_mm(table: ContactTable) -> float:
    """The largest amplitude whose oscillation stays inside the table: the oscillation that
    turns at one end of the table, whichever end is nearer.

    Parameters
    ----------
    table : ContactTable
        The pair's table.

    Returns
    -------
    float
        The amplitude [mm].

    Examples
    --------
    >>> from railsym.contact import contact_table, track_setup
    >>> table = contact_table("S1002", "60E1", track_setup("standard"))
    >>> from railsym.contact import max_amplitude_mm
    >>> round(max_amplitude_mm(table), 2)
    6.7
    """
    key = "max amplitude"
    if key not in as_table(table, "max_amplitude_mm")._cache:
        integral, y = _integral(table), table.shift_mm
        values = integral(y)
        bottom = int(np.argmin(values))
        low, high = table.range_mm
        from_low = _crossing(integral, y[bottom:], values[bottom:], values[0])
        from_high = _crossing(integral, y[: bottom + 1][::-1], values[: bottom + 1][::-1],
                              values[-1])  # fmt: skip
        table._cache[key] = 0.5 * min(from_low - low, high - from_high)
    return table._cache[key]


def _crossing(integral, y, values, target):
    """Where S first reaches `target` along the rows y (S rising from values[0]); the
    last row if it never does. Linear between rows, then Newton on the interpolant."""
    above = np.flatnonzero(values >= target)
    if not above.size or above[0] == 0:
        return float(y[-1] if not above.size else y[0])
    k = above[0]
    x = y[k - 1] + (target - values[k - 1]) * (y[k] - y[k - 1]) / (values[k] - values[k - 1])
    delta_r = integral.derivative()
    for _ in range(3):
        slope = float(delta_r(x))
        if slope == 0.0:
            break
        x = float(np.clip(x - (integral(x) - target) / slope, min(y[k - 1], y[k]),
                          max(y[k - 1], y[k])))  # fmt: skip
    return float(x)


def _lower_turning_point(table, integral, amplitude):
    """a with S(a + 2A) = S(a), vectorised over the amplitudes: Newton's method from the
    symmetric guess, bisection where a step leaves the bracket [low end, high end - 2A]
    (over which the balance changes sign, as _checked_amplitudes ensured)."""
    low, high = table.range_mm
    lo = np.full(amplitude.shape, low)
    hi = np.maximum(high - 2.0 * amplitude, low)
    a = np.clip(-amplitude, lo, hi)
    delta_r = integral.derivative()
    for _ in range(60):
        balance = _balance(integral, a, amplitude)
        lo, hi = np.where(balance < 0, a, lo), np.where(balance > 0, a, hi)
        slope = delta_r(a + 2.0 * amplitude) - delta_r(a)
        with np.errstate(divide="ignore", invalid="ignore"):
            newton = a - balance / slope
        new = np.where((newton > lo) & (newton < hi), newton, 0.5 * (lo + hi))
        new = np.where(balance == 0, a, new)
        if np.all(np.abs(new - a) <= 4e-16 * (1.0 + np.abs(a))):
            return new
        a = new
    return a


@cache
def _nodes():
    x, w = np.polynomial.legendre.leggauss(QUADRATURE_NODES)
    return 0.5 * np.pi * x, 0.5 * np.pi * w


def _klingel(integral, lower, amplitude):
    """tan gamma_e = pi^2 / T^2 (module docstring); 0 where delta_r vanishes over the
    whole oscillation (no kinematic restoring), NaN where S(b) - S(y) turns clearly
    negative inside (delta_r not of one sign on each side: no such oscillation)."""
    theta, weight = _nodes()
    centre = lower + amplitude
    upper = lower + 2.0 * amplitude
    y = centre[:, None] + amplitude[:, None] * np.sin(theta)[None, :]
    height = integral(upper)[:, None] - integral(y)
    scale = np.abs(integral(upper) - integral(centre))
    broken = np.any(height < -1e-9 * scale[:, None] - 1e-12, axis=1)
    with np.errstate(divide="ignore"):
        integrand = amplitude[:, None] * np.cos(theta)[None, :] / np.sqrt(np.maximum(height, 0))
    period = integrand @ weight
    with np.errstate(divide="ignore"):
        conicity = np.pi**2 / period**2
    return np.where(broken, np.nan, conicity)


def _regression(integral, centre, amplitude):
    """Half the least-squares slope of delta_r over [c - A, c + A], exactly: the moment
    integral of (y - c) delta_r is A (S(b) + S(a)) - (S2(b) - S2(a)), S2 = integral of S."""
    twice = integral.antiderivative()
    a, b = centre - amplitude, centre + amplitude
    moment = amplitude * (integral(b) + integral(a)) - (twice(b) - twice(a))
    return 0.5 * moment / (2.0 * amplitude**3 / 3.0)
