"""Linear critical speed: where an eigenvalue of the linear model crosses into the right
half-plane. A complex pair crossing is hunting (a Hopf point of the linearised system); a
real eigenvalue crossing is divergence (a static instability). The non-linear critical
speed can be lower; every result here is labelled "linear".

The speed structure makes a sweep cheap: A(V) = sum_p V^p A_p with the A_p computed once,
so each speed costs a few matrix additions and one eigenvalue solve. Undamped modes
(neutrally stable, real part zero up to rounding) are reported as such and never counted
as crossings: see spectrum.solve for the error bound each eigenvalue carries.

The search steps by validated steps (the default): a 20 km/h grid with safeguards
alone (`validated=False`) can step over an unstable window narrower than the grid (the
paper fit at conicity 0.446 hunts at 192.8-198.4 km/h, which the grid calls stable:
tests/linear/test_validated_steps.py), and a verdict must not be wrong. Validated, it
steps from each stable speed as far as railsym.linear.steps proves no eigenvalue reaches
the axis (no window of any width there), at least RESOLUTION, and
samples every RESOLUTION where a mode is nearer the axis than that proof reaches: in a
stable stretch no unstable window wider than RESOLUTION is missed. Unstable stretches
keep the grid and its safeguards (no proof is made there).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ..errors import AnalysisError
from ..units import KMH, check_speed_range
from ..vehicle.spectrum import Kind, Stability
from ..vehicle.vehicle import HUNTING_MAX_HZ
from .modal import Mode, name_modes
from .steps import stable_reach

SPEED_TOLERANCE = 0.01 * KMH  # m/s; results are quoted to 0.1 km/h
#: Brent's relative tolerance on a crossing: far below SPEED_TOLERANCE, so that the crossing
#: is a smooth function of the parameters whatever bracket the steps gave it (central
#: differences of the critical speed; the same Hopf start from either search).
ROOT_TOLERANCE = 1e-10
#: The validated search's finest step [m/s]: where the proof reaches less, a mode is near
#: the axis, and the search samples every RESOLUTION (the dense scan's 1 km/h).
RESOLUTION = 1 * KMH
#: The default speed range [m/s] of a stability verdict.
SPEED_RANGE = (5 * KMH, 400 * KMH)


@dataclass(frozen=True)
class Crossing:
    """One crossing of the imaginary axis (onset: the mode becomes unstable)."""

    speed: float  # m/s
    onset: bool
    mode: Mode

    @property
    def kind(self):
        return self.mode.hunting_kind

    @property
    def instability(self):
        return self.mode.instability

    def as_dict(self):
        return {
            "speed_km_h": round(self.speed / KMH, 2),
            "onset": self.onset,
            "mode": self.mode.name,
            "instability": self.instability,
            "kind": self.kind if self.instability == "hunting" else None,
            "frequency_hz": self.mode.frequency_hz,
        }


@dataclass(frozen=True)
class Interval:
    """A stretch of speed [m/s] with one verdict; `modes` are the unstable modes just after
    its start (or, for a damping interval, the least damped one at its middle)."""

    low: float
    high: float
    stable: bool
    modes: tuple = ()

    def text(self):
        span = f"{self.low / KMH:.1f}-{self.high / KMH:.1f} km/h"
        if self.stable:
            return f"{span}: stable"
        return f"{span}: unstable ({', '.join(f'{m.name}, {m.instability}' for m in self.modes)})"

    def as_dict(self):
        return {
            "from_km_h": round(self.low / KMH, 2),
            "to_km_h": round(self.high / KMH, 2),
            "stable": self.stable,
            "modes": [
                {"name": m.name, "instability": m.instability, "frequency_hz": m.frequency_hz}
                for m in self.modes
            ],
        }


@dataclass
class CriticalSpeed:
    """Linear stability over a speed range: its stable and unstable intervals, every
    crossing between them, undamped modes, and the damping-threshold intervals."""

    model: str
    parameter_set: str
    speed_range: tuple  # m/s
    intervals: list
    crossings: list
    undamped: tuple = ()
    damping_threshold: float | None = None
    threshold_intervals: list = field(default_factory=list)  # least damping below threshold
    primary: Crossing | None = None
    secondary: Crossing | None = None
    notes: list = field(default_factory=list)

    @property
    def unstable_at_start(self) -> bool:
        return not self.intervals[0].stable

    @property
    def critical_speed(self) -> float | None:
        """The linear critical speed [m/s]: the first onset inside the range. None when the
        vehicle is stable over the range, or already unstable at its lowest speed."""
        if self.unstable_at_start:
            return None
        onsets = [c for c in self.crossings if c.onset]
        return onsets[0].speed if onsets else None

    @property
    def unstable_from(self) -> float | None:
        """Lowest speed [m/s] at which the vehicle is unstable (the range start if it is
        unstable there), None if it is stable over the whole range."""
        return self.speed_range[0] if self.unstable_at_start else self.critical_speed

    def onset_speed(self, kind: str = "") -> float | None:
        """Onset speed [m/s] of primary or secondary hunting, or (kind '') of any mode."""
        if not kind:
            return self.unstable_from
        crossing = getattr(self, Kind(kind).value)
        return crossing.speed if crossing is not None else None

    @property
    def mode(self) -> Mode | None:
        """The mode that loses stability first (at the range start if unstable there)."""
        if self.unstable_at_start:
            return self.intervals[0].modes[0]
        onsets = [c for c in self.crossings if c.onset]
        return onsets[0].mode if onsets else None

    def kind_text(self, kind: str) -> str:
        """Where hunting of a kind starts, in words that agree with the verdict: at the
        range start it is 'unstable already at ...', not an onset speed."""
        crossing = getattr(self, Kind(kind).value)
        if crossing is None:
            return "none in range"
        mode = f"{crossing.mode.name}, {crossing.mode.frequency_hz:.2f} Hz"
        if self.unstable_at_start and crossing.speed == self.speed_range[0]:
            return (
                f"unstable already at {crossing.speed / KMH:g} km/h, the lowest speed "
                f"examined ({mode})"
            )
        return f"{crossing.speed / KMH:.1f} km/h ({mode})"

    def stable_windows(self):
        """[(low, high)] m/s: stable stretches above the first unstable one (a vehicle
        can regain stability when another mode takes the lead)."""
        unstable = [i for i in self.intervals if not i.stable]
        if not unstable:
            return []
        return [(i.low, i.high) for i in self.intervals if i.stable and i.low >= unstable[0].high]

    def windows_text(self) -> str:
        """The stable windows for a one-line summary ('' when there are none)."""
        spans = [f"{a / KMH:.1f}-{b / KMH:.1f}" for a, b in self.stable_windows()]
        return f"stable again {', '.join(spans)} km/h" if spans else ""

    @property
    def threshold_speed(self) -> float | None:
        return self.threshold_intervals[0].low if self.threshold_intervals else None

    @property
    def status(self) -> str:
        low, high = (v / KMH for v in self.speed_range)
        unstable = [i for i in self.intervals if not i.stable]
        if not unstable:
            text = "stable over the whole range"
            if self.undamped:
                text += (
                    ", but with undamped (neutrally stable) modes: add damping, or this "
                    "is not a hunting result"
                )
            return text
        if len(self.intervals) == 1:
            return (
                f"unstable over the whole range, already at {low:g} km/h (the lowest "
                "speed examined)"
            )
        if len(self.intervals) == 2 and not self.unstable_at_start:
            return (
                f"stable up to {self.critical_speed / KMH:.1f} km/h, unstable from there "
                f"to the end of the range ({high:g} km/h)"
            )
        first = (
            f"unstable already at {low:g} km/h (the lowest speed examined); "
            if self.unstable_at_start
            else ""
        )
        return first + "; ".join(
            f"{'stable' if i.stable else 'unstable'} {i.low / KMH:.1f}-{i.high / KMH:.1f} km/h"
            for i in self.intervals
        )

    def verdict_text(self, *, contact=None) -> str:
        """The linear critical speed and the mode that loses stability first, in words; on
        profiles (a LinearContact), what the contact is linearised at (the nonlinear
        analyses' linear critical speed is another one, at zero amplitude)."""
        label = "linear critical speed" + ("" if contact is None else f" ({contact.linearised()})")
        if self.unstable_at_start:
            lines = [f"{label}: none: unstable already at {self.speed_range[0] / KMH:g} km/h "
                     "(the lowest speed examined)"]  # fmt: skip
        else:
            speed = self.critical_speed
            lines = [f"{label}: " + ("none" if speed is None else f"{speed / KMH:.1f} km/h")]
        mode = self.mode
        if mode is not None:
            what = (f"hunting, a Hopf point ({mode.hunting_kind} hunting)" if mode.oscillatory
                    else "divergence, a static instability")  # fmt: skip
            lines.append(f"  mode: {mode.name}: {what}, {mode.frequency_hz:.2f} Hz")
        return "\n".join(lines)

    def text(self, *, title=None, contact=None) -> str:
        """The verdict over the range as railsym critical-speed prints it (`title`: the
        vehicle's, default the model's name; `contact` as verdict_text)."""
        low, high = (v / KMH for v in self.speed_range)
        lines = [f"{title or self.model}; parameter set {self.parameter_set}; {low:g}-{high:g} "
                 "km/h (linear model)", f"status: {self.status}",
                 self.verdict_text(contact=contact)]  # fmt: skip
        lines += [f"  {i.text()}" for i in self.intervals]
        lines += [f"{kind} hunting: {self.kind_text(kind)}" for kind in ("primary", "secondary")]
        spans = ", ".join(f"{i.low / KMH:.1f}-{i.high / KMH:.1f} km/h"
                          + (f" ({i.modes[0].name})" if i.modes else "")
                          for i in self.threshold_intervals)  # fmt: skip
        if self.damping_threshold is not None:  # asked for: where the damping is below it
            lines.append("least damping ratio (lateral modes below 20 Hz) below "
                         f"{self.damping_threshold:g}: {spans or 'nowhere in range'}")  # fmt: skip
        if self.undamped:
            names = ", ".join(f"{m.name} ({m.frequency_hz:.2f} Hz)" for m in self.undamped)
            lines.append(f"undamped modes: {names}: add damping, or these are not a stability "
                         "result")  # fmt: skip
        lines += [f"  crossing at {c.speed / KMH:.1f} km/h: {c.mode.name} ({c.instability}) "
                  f"{'becomes unstable' if c.onset else 'becomes stable again'}"
                  for c in self.crossings]  # fmt: skip
        return "\n".join(lines)

    def as_dict(self):
        def kmh(v):
            return None if v is None else round(v / KMH, 2)

        mode = self.mode
        return {
            "model": self.model,
            "parameter_set": self.parameter_set,
            "label": "linear critical speed",
            "speed_range_km_h": [kmh(v) for v in self.speed_range],
            "status": self.status,
            "unstable_at_start": self.unstable_at_start,
            "linear_critical_speed_km_h": kmh(self.critical_speed),
            "unstable_from_km_h": kmh(self.unstable_from),
            "mode": mode.name if mode else None,
            "instability": mode.instability if mode else None,
            "kind": mode.hunting_kind if mode and mode.oscillatory else None,
            "frequency_hz": mode.frequency_hz if mode else None,
            "intervals": [i.as_dict() for i in self.intervals],
            "primary_hunting_speed_km_h": kmh(self.primary.speed) if self.primary else None,
            "secondary_hunting_speed_km_h": kmh(self.secondary.speed) if self.secondary else None,
            "undamped_modes": [
                {"name": m.name, "frequency_hz": m.frequency_hz} for m in self.undamped
            ],
            "damping_threshold": self.damping_threshold,
            "threshold_intervals": [
                {
                    "from_km_h": kmh(i.low),
                    "to_km_h": kmh(i.high),
                    "mode": i.modes[0].name if i.modes else None,
                }
                for i in self.threshold_intervals
            ],
            "threshold_speed_km_h": kmh(self.threshold_speed),
            "crossings": [c.as_dict() for c in self.crossings],
            "notes": self.notes,
        }


def _roots(fn, speeds, values):
    """Refined sign changes of fn sampled as `values` at `speeds`: [(speed, rising)]."""
    out = []
    for a, b, fa, fb in zip(speeds[:-1], speeds[1:], values[:-1], values[1:], strict=True):
        if (fa <= 0) != (fb <= 0):
            root = brentq(fn, a, b, xtol=ROOT_TOLERANCE * b) if np.isfinite(fa + fb) else b
            out.append((float(root), bool(fb > 0)))
    return out


def _modes(vehicle, speed):
    return name_modes(vehicle.meta, vehicle.spectrum(speed, vectors=True))


def _unstable_modes(vehicle, speed, kind=None):
    """The unstable modes at `speed`, most unstable first (of a kind, if given), one per
    conjugate pair."""
    modes = [
        m
        for m in _modes(vehicle, speed)
        if m.stability is Stability.UNSTABLE
        and not (m.oscillatory and m.eigenvalue.imag < 0)
        and (kind is None or (m.kind is kind and m.oscillatory))
    ]
    return tuple(sorted(modes, key=lambda m: -m.eigenvalue.real))


def _intervals(vehicle, low, high, boundaries, unstable_at_start):
    edges = [low] + [s for s, _ in boundaries] + [high]
    stable = not unstable_at_start
    out = []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        probe = a if a == low else min(a + SPEED_TOLERANCE, (a + b) / 2)
        modes = () if stable else _unstable_modes(vehicle, probe)
        out.append(Interval(a, b, stable, modes))
        stable = not stable
    return out


def _hunting_kinds(result, vehicle, speeds, growth):
    """First onset of primary (car body) and secondary (running gear) hunting.

    A kind's onset is either an overall onset crossing by a mode of that kind, or lies where
    some other mode is already unstable; only there are eigenvectors needed."""
    for c in result.crossings:
        if c.onset and c.mode.oscillatory and getattr(result, c.kind) is None:
            setattr(result, c.kind, c)
    if result.unstable_at_start:
        for m in result.intervals[0].modes:
            if m.oscillatory and getattr(result, m.hunting_kind) is None:
                setattr(result, m.hunting_kind, Crossing(speeds[0], True, m))
    unstable = growth > 0
    for kind in Kind:
        found = getattr(result, kind.value)
        limit = found.speed if found is not None else np.inf
        # grid points in unstable stretches, with their neighbours, below the known onset
        near = unstable.copy()
        near[1:] |= unstable[:-1]
        near[:-1] |= unstable[1:]
        idx = [i for i in np.flatnonzero(near) if speeds[i] < limit]
        values = {i: vehicle.growth(speeds[i], kind) for i in idx}
        for i in idx:
            if i == 0 and values[i] > 0:
                setattr(
                    result,
                    kind.value,
                    Crossing(speeds[0], True, _unstable_modes(vehicle, speeds[0], kind)[0]),
                )
                break
            if i + 1 in values and values[i] <= 0 < values[i + 1]:
                root = float(
                    brentq(
                        lambda v, k=kind: vehicle.growth(v, k),
                        speeds[i],
                        speeds[i + 1],
                        xtol=SPEED_TOLERANCE,
                    )
                )
                if root < limit:
                    mode = _unstable_modes(vehicle, root + SPEED_TOLERANCE, kind)[0]
                    setattr(result, kind.value, Crossing(root, True, mode))
                break


def _undamped(vehicle, speeds):
    """Undamped modes (one per pair), named at the first grid speed that has them."""
    for v in speeds:
        found = vehicle.spectrum(v)
        if (found.neutral & found.oscillatory).any():
            return tuple(
                m
                for m in _modes(vehicle, v)
                if m.stability is Stability.UNDAMPED and m.oscillatory and m.eigenvalue.imag > 0
            )
    return ()


def _threshold_intervals(vehicle, speeds, speed_range, threshold):
    """Where the least lateral damping ratio is below `threshold`, with the least damped
    lateral mode of each stretch."""

    def margin(v):
        return vehicle.least_damping(v) - threshold

    low, high = speed_range
    values = np.array([margin(v) for v in speeds])
    edges = [low] + [s for s, _ in _roots(lambda v: -margin(v), speeds, -values)] + [high]
    below = values[0] < 0
    out = []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        if below:
            middle = (a + b) / 2
            lateral = [
                m
                for m in _modes(vehicle, middle)
                if m.oscillatory
                and m.frequency_hz < HUNTING_MAX_HZ
                and m.eigenvalue.imag > 0
                and m.coordinate.split(".")[-1] in ("y", "roll", "yaw")
            ]
            least = min(lateral, key=lambda m: m.damping_ratio, default=None)
            out.append(Interval(a, b, False, (least,) if least else ()))
        below = not below
    return out


def check_range(speed_range):
    low, high = speed_range
    check_speed_range(low / KMH, high / KMH)


def critical_speed(
    vehicle,
    *,
    speed_range=SPEED_RANGE,
    step=20 * KMH,
    damping_threshold=None,
    kinds=True,
    validated=True,
) -> CriticalSpeed:
    """Stable and unstable speed intervals in `speed_range` and the crossings between them;
    the linear critical speed is the first onset.

    From each stable speed the search steps as far as railsym.linear.steps proves that no
    eigenvalue reaches the axis (at least RESOLUTION; where a mode is nearer, every
    RESOLUTION), from an unstable one by `step`; with `validated=False`, the growth rate
    (largest real part beyond rounding; eigenvalues only, of the blocks that depend on
    speed) is sampled on a grid of `step` alone. Either way a sample is added wherever a
    parabola through three neighbouring samples turns to the other side of zero between
    them (outside proved stretches), and sign changes are refined by Brent's method to
    SPEED_TOLERANCE. Inside an unstable stretch where the lead passes from one mode to
    another, both modes are followed across the interval and a stable window between
    them, predicted linearly, is sampled. Guarantee, validated: in a stable stretch no
    unstable window wider than RESOLUTION (1 km/h) is missed. On the grid alone: every
    crossing is found where the stretch it bounds is at least `step` wide, where the
    growth rate is well described by such a parabola, or where the modes handing over
    move linearly enough; a narrower window can be missed. Both checked against a 1 km/h
    scan on 100 random coaches (tests/linear/test_derivatives.py). With `kinds`, the
    first crossing of a car-body mode (primary hunting) and of a running-gear one
    (secondary).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    speed_range : tuple of float
        (low, high) [m/s]; default 5-400 km/h.
    step : float
        The sampling grid [m/s] (the guarantee above).
    damping_threshold : float, optional
        Also report the intervals where the least lateral damping ratio is below it.
    kinds : bool
        Also find the first crossing of a car-body mode (primary hunting) and of a
        running-gear mode (secondary).
    validated : bool
        Step from each stable speed as far as a proof allows that no eigenvalue reaches
        the axis (docs/validated-steps.md); False: the grid alone, about 3 times cheaper,
        which can miss an unstable window narrower than `step`.

    Returns
    -------
    CriticalSpeed
        ``.critical_speed`` [m/s] (None if stable throughout), ``.status`` in words,
        ``.intervals``, ``.crossings``, ``.undamped``.

    Raises
    ------
    railsym.AnalysisError
        A coordinate that nothing restrains.

    Examples
    --------
    >>> import railsym
    >>> verdict = railsym.critical_speed(railsym.load("wheelset_restrained"), speed_range=(1, 200))
    >>> round(verdict.critical_speed / railsym.KMH, 1)
    395.9
    """
    check_range(speed_range)
    low, high = (float(v) for v in speed_range)
    _check_restrained(vehicle, low, high)
    grid = np.unique(np.append(np.arange(low, high, step), high))

    def sample(v):
        """With a damping threshold, grid samples keep their eigenvectors: the least
        damping asks for them at these speeds (one solve each)."""
        return vehicle.spectrum(v, vectors=damping_threshold is not None).growth()

    speeds, proved = _walk(vehicle, low, high, step) if validated else (grid, [])
    growth = np.array([sample(v) for v in speeds])
    speeds, growth = _safeguard(sample, speeds, growth, proved)
    speeds, growth = _branch_safeguard(vehicle, speeds, growth, sample)
    boundaries = _roots(vehicle.growth, speeds, growth)
    intervals = _intervals(vehicle, low, high, boundaries, bool(growth[0] > 0))
    result = CriticalSpeed(
        vehicle.name,
        vehicle.parameter_set,
        (low, high),
        intervals,
        _crossings(vehicle, boundaries, intervals),
        _undamped(vehicle, speeds[[0, -1]]),
    )
    if kinds:
        _hunting_kinds(result, vehicle, speeds, growth)
    if damping_threshold is not None:
        result.damping_threshold = damping_threshold
        result.threshold_intervals = _threshold_intervals(
            vehicle, np.union1d(speeds, grid), (low, high), damping_threshold
        )
    return result


def _crossings(vehicle, boundaries, intervals):
    """A Crossing at each refined sign change, with the mode that turns there."""
    crossings = []
    for (root, rising), after in zip(boundaries, intervals[1:], strict=True):
        modes = after.modes if rising else _unstable_modes(vehicle, root - SPEED_TOLERANCE)
        if modes:
            crossings.append(Crossing(root, rising, modes[0]))
    return crossings


def _walk(vehicle, low, high, step):
    """Speeds from `low` to `high` [m/s]: from a stable speed, the step proved stable
    (railsym.linear.steps) where it is at least RESOLUTION, else RESOLUTION (a mode is
    near the axis: the grid shrinks); from an unstable one, `step`. Also the proved
    stretches [(a, b)]."""
    speeds, proved, v, guess = [low], [], low, step
    while v < high:
        stable = vehicle.spectrum(v, vectors=True).growth() <= 0
        reach = _reach(vehicle, v, high - v, guess) if stable else 0.0
        if reach >= min(RESOLUTION, high - v):
            proved.append((v, v + reach))
            guess, v = reach, v + reach
        else:
            guess, v = step, min(v + (RESOLUTION if stable else step), high)
        speeds.append(v)
    return np.array(speeds), proved


def _reach(vehicle, speed, limit, guess):
    """The step above `speed` proved stable for every speed-dependent block (the others
    do not move; the vehicle is stable at `speed`)."""
    reach = limit
    for k, block in enumerate(vehicle.blocks):
        if block.speed_dependent and reach > 0:
            values, vectors, _ = vehicle.block_spectrum(k, speed, vectors=True)
            reach = stable_reach(block.parts, speed, values, vectors, limit=reach, guess=guess)
    return reach


def _safeguard(fn, speeds, values, proved=(), rounds=3):
    """Add samples where the parabola through three neighbouring samples reaches the other
    side of zero between them (a window narrower than the grid), but in `proved`
    stretches (no crossing there)."""
    for _ in range(rounds):
        extra = []
        for i in range(1, len(speeds) - 1):
            v, g = speeds[i - 1 : i + 2], values[i - 1 : i + 2]
            if len({bool(x > 0) for x in g}) > 1:
                continue  # a sign change: the root finder sees it already
            # Newton form g0 + f01 (s - v0) + a (s - v0)(s - v1), turning where p' = 0
            f01, f12 = (g[1] - g[0]) / (v[1] - v[0]), (g[2] - g[1]) / (v[2] - v[1])
            a = (f12 - f01) / (v[2] - v[0])
            if a == 0:
                continue
            turn = (v[0] + v[1]) / 2 - f01 / (2 * a)
            peak = g[0] + f01 * (turn - v[0]) + a * (turn - v[0]) * (turn - v[1])
            inside = any(a <= turn <= b for a, b in proved)
            if v[0] < turn < v[2] and (peak > 0) != (g[1] > 0) and not inside:
                extra.append(turn)
        before = len(speeds)
        speeds, values = _insert(fn, speeds, values, extra)
        if len(speeds) == before:
            break
    return speeds, values


def _insert(fn, speeds, values, extra):
    """The samples with fn at the `extra` speeds added (those not already sampled), in
    order of speed."""
    extra = [s for s in extra if np.abs(speeds - s).min() > SPEED_TOLERANCE]
    if not extra:
        return speeds, values
    order = np.argsort(np.concatenate([speeds, extra]))
    return (
        np.concatenate([speeds, extra])[order],
        np.concatenate([values, [fn(s) for s in extra]])[order],
    )


def _branch_safeguard(vehicle, speeds, values, sample):
    """In an unstable stretch the growth rate is the largest of several smooth real parts,
    so it can dip below zero between two samples where the lead passes from one mode to
    another (a kink, which no parabola sees). Follow both modes across the interval
    (nearest eigenvalue at the other end); where the first is predicted to turn stable
    before the second turns unstable (linearly in speed), sample that window."""
    extra = []
    for i in np.flatnonzero((values[:-1] > 0) & (values[1:] > 0)):
        v1, v2 = speeds[i], speeds[i + 1]
        e1, e2 = vehicle.spectrum(v1).values, vehicle.spectrum(v2).values
        a1 = e1[np.argmax(e1.real)]
        a2 = e2[np.argmin(np.abs(e2 - a1))]
        b2 = e2[np.argmax(e2.real)]
        b1 = e1[np.argmin(np.abs(e1 - b2))]
        if a2 == b2 or a2.real >= 0 or b1.real >= 0:
            continue  # one mode leads throughout, or one of them stays unstable
        turn_stable = v1 + (v2 - v1) * a1.real / (a1.real - a2.real)
        turn_unstable = v1 + (v2 - v1) * -b1.real / (b2.real - b1.real)
        if turn_stable < turn_unstable:
            extra += [turn_stable, (turn_stable + turn_unstable) / 2, turn_unstable]
    return _insert(sample, speeds, values, extra)


def _check_restrained(vehicle, low, high):
    """A coordinate unrestrained at both ends of the range has no verdict (see
    spectrum.check_restrained); unrestrained at one speed only, it is a divergence."""
    try:
        vehicle.check_restrained(low)
    except AnalysisError:
        vehicle.check_restrained(high)
