"""Modal analysis at one speed: eigenvalues, damped frequencies, damping ratios, stability
and mode names from each eigenvector's kinetic-energy share per body and DoF.

A mode is named after the coordinate that holds the largest share of its kinetic
energy (M_ii |x_i|^2), e.g. "car body yaw" or "rear bogie leading wheelset lateral". An
oscillatory mode is a complex-conjugate pair of eigenvalues: it is listed once, with
Im >= 0. Whether it is stable, unstable or undamped is the spectrum's verdict.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import repeat

import numpy as np

from ..units import KMH
from ..vehicle.spectrum import Kind, Spectrum, Stability
from .naming import Namer, roll_centre, unique


@dataclass(frozen=True)
class Mode:
    eigenvalue: complex
    frequency_hz: float  # damped natural frequency |Im| / 2 pi
    damping_ratio: float  # -Re / |lambda|, 0 for an undamped mode
    name: str
    coordinate: str  # dominant coordinate
    car_body_share: float
    stability: Stability = Stability.STABLE
    oscillatory: bool = True
    kind: Kind = Kind.SECONDARY
    energy: object = field(default=None, repr=False, compare=False)  # share per coordinate
    coordinate_names: tuple = field(default=(), repr=False, compare=False)
    group_shares: dict = field(default_factory=dict, repr=False, compare=False)
    #: the displacement eigenvector over `coordinate_names`, scaled so that its largest
    #: component is 1 (real): amplitude and phase of every coordinate relative to it
    shape: object = field(default=None, repr=False, compare=False)

    def shape_of(self, coordinate) -> complex:
        """The shape's complex amplitude of one named coordinate."""
        return complex(self.shape[self.coordinate_names.index(coordinate)])

    @property
    def shares(self):
        """((coordinate, kinetic-energy share), ...) largest first, shares >= 1 %."""
        if self.energy is None:
            return ()
        big = np.flatnonzero(self.energy >= 0.01)
        big = big[np.argsort(-self.energy[big], kind="stable")]
        return tuple(
            (self.coordinate_names[i], round(float(self.energy[i]), 4)) for i in big.tolist()
        )

    @property
    def body_shares(self):
        """{body: kinetic-energy share} (shares >= 1 %)."""
        if self.energy is None:
            return {}
        out = {}
        for name, share in zip(self.coordinate_names, self.energy, strict=True):
            body = name.split(".")[0]
            out[body] = out.get(body, 0.0) + float(share)
        return {b: round(v, 4) for b, v in out.items() if v >= 0.01}

    @property
    def roll_centre_m(self) -> float | None:
        """A sway mode's roll centre: its height above the body's c.g. [m] (negative:
        below), which decides lower or upper sway (naming); None for other modes."""
        if "sway" not in self.name or self.shape is None:
            return None
        body = self.coordinate.split(".")[0]
        return roll_centre(self.shape_of(f"{body}.y"), self.shape_of(f"{body}.roll"))

    @property
    def described(self) -> str:
        """The name for a table: a sway with its roll centre, the word's evidence."""
        centre = self.roll_centre_m
        if centre is None:
            return self.name
        where = "above" if centre > 0 else "below"
        return f"{self.name} (roll centre {abs(centre):.2f} m {where} its c.g.)"

    @property
    def stable(self) -> bool:
        return self.stability is not Stability.UNSTABLE

    @property
    def instability(self) -> str:
        """What losing stability in this mode is: hunting (a Hopf point) or divergence."""
        return "hunting" if self.oscillatory else "divergence"

    @property
    def hunting_kind(self) -> str:
        return self.kind.value

    def verdict(self) -> str:
        if self.stability is Stability.UNSTABLE:
            return f"unstable ({self.instability})"
        return self.stability.value

    def as_dict(self):
        return {
            "eigenvalue": {"real": self.eigenvalue.real, "imag": self.eigenvalue.imag},
            "frequency_hz": self.frequency_hz,
            "damping_ratio": self.damping_ratio,
            "name": self.name,
            "roll_centre_above_cg_m": self.roll_centre_m,
            "dominant_coordinate": self.coordinate,
            "car_body_share": self.car_body_share,
            "stability": self.stability.value,
            "oscillatory": self.oscillatory,
            "kind": self.kind.value,
            "stable": self.stable,
            "energy_shares": dict(self.shares),
            "body_shares": self.body_shares,
            "group_shares": self.group_shares,
        }

    def shape_dict(self):
        """{coordinate: {"amplitude", "phase_deg"}} of the normalised shape (JSON)."""
        return {
            n: {"amplitude": float(abs(v)), "phase_deg": float(np.degrees(np.angle(v)))}
            for n, v in zip(self.coordinate_names, self.shape, strict=True)
        }


@dataclass(frozen=True)
class ModalResult:
    model: str
    parameter_set: str
    speed: float  # m/s
    modes: tuple  # every eigenvalue, pairs as two entries

    @property
    def pairs(self):
        """The modes, each conjugate pair once (Im >= 0) and every real eigenvalue."""
        return tuple(m for m in self.modes if not (m.oscillatory and m.eigenvalue.imag < 0))

    @property
    def complex_pairs(self) -> int:
        return sum(1 for m in self.pairs if m.oscillatory)

    @property
    def unstable(self):
        """Unstable modes (a pair counted once)."""
        return [m for m in self.pairs if m.stability is Stability.UNSTABLE]

    @property
    def undamped(self):
        return [m for m in self.pairs if m.stability is Stability.UNDAMPED]

    def as_dict(self, *, shapes=False):
        """The result as JSON; with `shapes` each mode's shape too (Mode.shape_dict)."""
        entries = [m.as_dict() | ({"shape": m.shape_dict()} if shapes else {}) for m in self.modes]
        return {
            "model": self.model,
            "parameter_set": self.parameter_set,
            "speed_m_s": self.speed,
            "speed_km_h": self.speed * 3.6,
            "n_eigenvalues": len(self.modes),
            "n_modes": len(self.pairs),
            "complex_pairs": self.complex_pairs,
            "unstable_modes": len(self.unstable),
            "undamped_modes": len(self.undamped),
            "modes": entries,
        }

    def text(self, vehicle) -> str:
        """The table of modes at this speed of `vehicle` (the one solved), a line a mode."""
        pairs, oscillatory = self.pairs, self.complex_pairs
        lines = [
            f"{vehicle.title}; parameter set {vehicle.parameter_set}; {self.speed / KMH:g} km/h "
            f"(linear model, {vehicle.model.backend} assembly)",
            f"{len(self.modes)} eigenvalues: {len(pairs)} modes ({oscillatory} oscillatory, "
            f"each a complex conjugate pair listed once with Im >= 0; "
            f"{len(pairs) - oscillatory} aperiodic), {len(self.unstable)} unstable, "
            f"{len(self.undamped)} undamped",
            f"{'#':>3} {'Re [1/s]':>12} {'Im [rad/s]':>12} {'f_d [Hz]':>9} {'zeta [-]':>9}"
            f" {'body %':>6}  mode",
        ]
        for k, m in enumerate(pairs, start=1):
            flag = "" if m.stability.value == "stable" else f"  {m.verdict().upper()}"
            lines.append(
                f"{k:>3} {m.eigenvalue.real:>12.4f} {m.eigenvalue.imag:>12.4f} "
                f"{m.frequency_hz:>9.4f} {m.damping_ratio:>9.4f} {100 * m.car_body_share:>6.1f}"
                f"  {m.described}{flag}"
            )
        if self.undamped:
            lines.append("undamped modes are neutrally stable (no damping acts on them): add "
                         "damping, or they are not a stability result")  # fmt: skip
        return "\n".join(lines)


def modes(vehicle, speed) -> ModalResult:
    """All eigenvalues of the state matrix at `speed`, classified, named and sorted.

    They come from the vehicle's spectrum (block by block), which the critical speed and
    the root locus share, so that a mode has one name and one verdict everywhere.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (``railsym.load``).
    speed : float
        The speed [m/s].

    Returns
    -------
    ModalResult
        ``.modes`` every eigenvalue, ``.pairs`` each complex pair once with the aperiodic
        modes first, ``.unstable``, ``.undamped``; each mode with its frequency, damping
        ratio, name and shape.

    Raises
    ------
    railsym.AnalysisError
        A coordinate that nothing restrains, naming it.

    Examples
    --------
    >>> import railsym
    >>> result = railsym.modes(railsym.load("wheelset_restrained"), 100 / 3.6)
    >>> [mode.name for mode in result.pairs], result.unstable
    (['wheelset lateral', 'wheelset lateral-yaw', 'wheelset lateral-yaw (2)'], [])
    """
    found = vehicle.spectrum(speed, vectors=True)
    vehicle.check_restrained(speed)  # after the mass checks of the vehicle
    return ModalResult(
        vehicle.name, vehicle.parameter_set, float(speed), name_modes(vehicle.meta, found)
    )


def name_modes(meta, found: Spectrum):
    """Mode objects of every eigenvalue of a spectrum computed with eigenvectors, each named
    by railsym.naming and unique among the modes at this speed (a conjugate pair shares
    its name)."""
    energy = found.shares
    namer = Namer.of(meta)
    dominant = namer.coordinate_names.take(np.argmax(energy, axis=0)).tolist()
    car = energy[found.groups.car_body].sum(axis=0)
    primary = car > energy[found.groups.running_gear].sum(axis=0)  # as Spectrum.kind_mask
    frequency = np.abs(found.values.imag) / (2 * np.pi)
    per_body, per_group = namer.shares(energy)
    labels = _labels(namer, found, frequency, per_body)
    hz = frequency.tolist()
    columns = (  # Mode's fields in its order, one entry per eigenvalue
        found.values.tolist(),
        hz,
        found.damping_ratios.tolist(),
        labels,
        dominant,
        car.tolist(),
        found.verdicts,
        found.oscillatory.tolist(),
        _KINDS.take(primary.view(np.int8)).tolist(),
        list(energy.T),
        repeat(namer.coordinate_tuple),
        [
            dict(zip(namer.group_words, row))  # noqa: B905 - a share per group; 74 zips
            for row in np.round(per_group, 4).T.tolist()
        ],
        list(_normalised(found.vectors).T),
    )
    made = _modes(zip(*columns, strict=False))
    # by frequency (Python's round: a pair's frequencies tie), then real part, Im > 0 first;
    # each distinct frequency rounded once (a pair shares one)
    distinct, where = np.unique(frequency, return_inverse=True)
    rounded = np.array([round(f, 9) for f in distinct.tolist()])[where]
    order = np.lexsort((-found.values.imag, found.values.real, rounded))
    return tuple(made[k] for k in order.tolist())


_KINDS = np.array([Kind.SECONDARY, Kind.PRIMARY], dtype=object)


def _modes(rows):
    """Mode objects from rows of all their fields in order, set as the frozen dataclass's
    __init__ would set them but without its object.__setattr__ per field (the cost of
    naming 74 modes would otherwise rival the eigen-solve's)."""
    made, new = [], object.__new__
    for row in rows:
        mode = new(Mode)
        f = mode.__dict__
        (f["eigenvalue"], f["frequency_hz"], f["damping_ratio"], f["name"], f["coordinate"],
         f["car_body_share"], f["stability"], f["oscillatory"], f["kind"], f["energy"],
         f["coordinate_names"], f["group_shares"], f["shape"]) = row  # fmt: skip
        made.append(mode)
    return made


def _normalised(vectors):
    """Each column divided by its largest component: that one becomes 1 (real)."""
    top = vectors[np.argmax(np.abs(vectors), axis=0), np.arange(vectors.shape[1])]
    return vectors / np.where(top == 0, 1.0, top)[None, :]


def mode_labels(meta, found: Spectrum):
    """The name of each eigenvalue of `found` (in its order), as `analyse` names it: the
    root locus names its points with this, so that a branch agrees with `modes`."""
    namer = Namer.of(meta)
    per_body, _ = namer.shares(found.shares)
    return _labels(namer, found, np.abs(found.values.imag) / (2 * np.pi), per_body)


def _labels(namer, found, frequency, per_body):
    """A name per eigenvalue: unique among the modes, shared by a conjugate pair (only one
    of each pair is named; its partner is the nearest conjugate)."""
    values = found.values
    lower = found.oscillatory & (values.imag < 0)
    representatives = np.flatnonzero(~lower)
    raw = namer.names(
        found.vectors[:, representatives],
        found.shares[:, representatives],
        per_body[:, representatives],
    )
    named = np.empty(len(values), dtype=object)
    named[representatives] = unique(raw, frequency[representatives].tolist())
    others = np.flatnonzero(lower)
    if len(others):
        distance = np.abs(values[representatives][None, :] - values[others].conj()[:, None])
        named[others] = named[representatives[np.argmin(distance, axis=1)]]
    return named.tolist()
