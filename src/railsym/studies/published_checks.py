"""Published figures that are counts or statements (complex pairs, no primary hunting, the
onset mode, stability under parameter tolerances): checked, not fitted."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

from ..errors import ParameterError
from ..linear.modal import modes
from ..units import KMH
from .calibration_file import Published
from .targets import SEARCH_LIMIT_KMH, Probe


@dataclass
class Check:
    """A published statement or count, and what railsym finds for the same question."""

    figure: Published
    found: str
    met: bool

    def as_dict(self):
        f = self.figure
        return {
            "label": f.label,
            "published": f.text or f"{f.value:g}",
            "railsym": self.found,
            "met": self.met,
            "source": f.source,
        }


ROBUST_CORNERS_MAX = 6  # all 2^k corners for up to this many varied parameters


def check(vehicle, figure: Published, *, probe=None) -> Check:
    probe = probe or Probe(vehicle)
    if figure.kind == "complex_pairs":
        pairs = modes(probe.vehicle, figure.speed_km_h * KMH).complex_pairs
        return Check(figure, str(pairs), pairs == int(figure.value))
    if figure.kind == "primary_hunting":
        speed, _ = probe.onset("primary")
        if speed is None:
            return Check(figure, f"none up to {SEARCH_LIMIT_KMH:g} km/h", True)
        return Check(figure, f"from {speed / KMH:.1f} km/h", False)
    if figure.kind == "onset_mode":
        _, mode = probe.onset()
        if mode is None:
            return Check(figure, f"no onset up to {SEARCH_LIMIT_KMH:g} km/h", False)
        met = all(word in mode.name for word in figure.expect)
        return Check(figure, f"{mode.name} ({mode.frequency_hz:.1f} Hz)", met)
    if figure.kind == "robust_stability":
        return _robust(probe.vehicle, figure)
    raise ParameterError(f"unknown published figure kind '{figure.kind}'")


def _robust(vehicle, figure):
    """The lowest onset speed over the corners of the box p (1 +/- fraction)."""
    names = list(figure.parameters)
    if not names or len(names) > ROBUST_CORNERS_MAX:
        raise ParameterError(
            f"'{figure.label}': robust_stability varies 1 to {ROBUST_CORNERS_MAX} parameters"
        )
    worst, where = None, None
    for signs in itertools.product((-1, 1), repeat=len(names)):
        changes = {
            n: vehicle[n] * (1 + s * figure.fraction) for n, s in zip(names, signs, strict=True)
        }
        speed, _ = Probe(vehicle.with_values(changes, source="robustness corner")).onset()
        if speed is not None and (worst is None or speed < worst):
            worst, where = speed, signs
    if worst is None:
        return Check(figure, f"stable up to {SEARCH_LIMIT_KMH:g} km/h at every corner", True)
    corner = ", ".join(f"{n} {'+' if s > 0 else '-'}" for n, s in zip(names, where, strict=True))
    met = worst / KMH >= figure.value
    return Check(figure, f"lowest onset {worst / KMH:.1f} km/h ({corner})", met)


def checks(vehicle, published, *, probe=None):
    probe = probe or Probe(vehicle)
    return [check(probe.vehicle, f, probe=probe) for f in published]
