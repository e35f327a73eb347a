"""Exact derivatives of eigenvalues with respect to every parameter and to speed.

For a mode (lambda, x) of (lambda^2 M + lambda C + K) x = 0 with left eigenvector y,

    d lambda / dp = -y^H (lambda^2 dM/dp + lambda dC/dp + dK/dp) x / y^H (2 lambda M + C) x,

and the same with d/dV, where only the speed powers of C and K move. The parameter
derivatives of every entry come from the generator (symbolic, exact), so no finite
difference is taken: the sensitivity of the critical speed to every parameter costs one
eigen-decomposition at the crossing (dVc/dp = -Re(dlambda/dp) / Re(dlambda/dV)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..vehicle.spectrum import state_matrix


@dataclass
class EigenDerivatives:
    """At one speed: eigenvalues, d lambda / d p (modes x parameters), d lambda / d V."""

    values: np.ndarray
    by_parameter: np.ndarray | None  # None when only the speed derivative was asked for
    by_speed: np.ndarray
    parameter_names: tuple

    def nearest(self, eigenvalue) -> int:
        """Index of the eigenvalue nearest `eigenvalue` (one computed elsewhere)."""
        return int(np.argmin(np.abs(self.values - eigenvalue)))

    def damping_gradient(self, k) -> np.ndarray:
        """d zeta / d p of eigenvalue k, zeta = -Re / |lambda|."""
        lam, dlam = self.values[k], self.by_parameter[k]
        size = abs(lam)
        return -dlam.real / size + lam.real * (lam.conjugate() * dlam).real / size**3


def eigen_derivatives(vehicle, speed, *, parameters=True) -> EigenDerivatives:
    """Eigenvalues of the state matrix at `speed` and their exact derivatives, by speed and
    by every parameter: what the sensitivities and the critical speed's Newton steps use.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    speed : float
        The speed [m/s].
    parameters : bool
        Also the derivatives by every parameter (else by speed only).

    Returns
    -------
    EigenDerivatives
        ``.values`` the eigenvalues, ``.by_speed``, ``.by_parameter`` (eigenvalues x
        parameters, in ``.parameter_names`` order).

    Examples
    --------
    >>> import railsym
    >>> found = railsym.eigen_derivatives(railsym.load("wheelset_restrained"), 30.0)
    >>> found.by_parameter.shape == (len(found.values), len(found.parameter_names))
    True
    """
    model, p = vehicle.model, vehicle.vector
    M, C, K = vehicle.matrices(speed)
    n = M.shape[0]
    values, left, right = scipy.linalg.eig(
        state_matrix(M, C, K, names=list(model.coordinates)), left=True, right=True
    )
    lam = values
    x = right[:n]
    y = np.linalg.solve(M, left[n:])  # left eigenvectors of the quadratic pencil
    denominator = np.einsum("im,ij,jm->m", y.conj(), M, x) * 2 * lam + np.einsum(
        "im,ij,jm->m", y.conj(), C, x
    )
    by_speed = -_speed_numerator(vehicle, speed, lam, x, y) / denominator
    by_parameter = None
    if parameters:
        by_parameter = -_parameter_numerator(model, p, speed, lam, x, y) / denominator[:, None]
    return EigenDerivatives(lam, by_parameter, by_speed, model.parameter_names)


def _term_weights(model, speed, lam):
    """Weight of each coefficient term in the pencil at `speed`: (modes, terms)."""
    out = np.empty((len(lam), len(model.terms)), dtype=complex)
    for t, term in enumerate(model.terms):
        factor = {"M": lam**2, "C": lam, "K": np.ones_like(lam)}[term.matrix]
        out[:, t] = factor * speed**term.power
    return out


def _parameter_numerator(model, p, speed, lam, x, y):
    """y^H (lambda^2 dM + lambda dC + dK) x for every parameter: (modes, parameters)."""
    values, entry, parameter = model.entry_derivatives(p)
    m = model.module
    term, row, col = m.ENTRY_TERM[entry], m.ENTRY_ROW[entry], m.ENTRY_COL[entry]
    weights = _term_weights(model, speed, lam)[:, term]
    contribution = weights * y.conj()[row].T * x[col].T * values
    out = np.zeros((len(lam), len(model.parameter_names)), dtype=complex)
    for k in range(len(lam)):
        out[k] = np.bincount(
            parameter, contribution[k].real, len(model.parameter_names)
        ) + 1j * np.bincount(parameter, contribution[k].imag, len(model.parameter_names))
    return out


def _speed_numerator(vehicle, speed, lam, x, y):
    """y^H (lambda dC/dV + dK/dV) x: only terms with a power of V move."""
    terms = vehicle.matrices_by_source()
    out = np.zeros(len(lam), dtype=complex)
    for term in vehicle.model.terms:
        if term.power == 0 or term.matrix == "M":
            continue
        dV = term.power * speed ** (term.power - 1) * terms[(term.matrix, term.power, term.source)]
        form = np.einsum("im,ij,jm->m", y.conj(), dV, x)
        out += form * (lam if term.matrix == "C" else 1.0)
    return out


@dataclass
class Crossing:
    """A crossing polished by Newton steps on its eigenvalue: speed [m/s], the crossing
    eigenvalue's derivatives there, and its index among `derivatives.values`."""

    speed: float
    derivatives: EigenDerivatives
    index: int

    def speed_gradient(self):
        """dVc/dp for every parameter: -Re(dlambda/dp) / Re(dlambda/dV)."""
        k = self.index
        return -self.derivatives.by_parameter[k].real / self.derivatives.by_speed[k].real


def polish_crossing(vehicle, speed, eigenvalue, *, steps=6, tolerance=1e-10):
    """Newton's method on Re(lambda(V)) = 0 for the eigenvalue nearest `eigenvalue` near
    `speed` (a crossing bracketed to 0.01 km/h by the search): quadratic convergence, so a
    few eigen-decompositions give the crossing to rounding."""
    target = complex(eigenvalue)
    for _ in range(steps):
        found = eigen_derivatives(vehicle, speed, parameters=False)
        k = _nearest_upper(found.values, target)
        lam, slope = found.values[k], found.by_speed[k].real
        if slope == 0:
            break
        step = -lam.real / slope
        speed, target = speed + step, lam + step * found.by_speed[k]
        if abs(step) <= tolerance * max(speed, 1.0):
            break
    found = eigen_derivatives(vehicle, speed)
    return Crossing(float(speed), found, _nearest_upper(found.values, target))


def _nearest_upper(values, target):
    """Index of the eigenvalue with Im >= 0 nearest `target`."""
    upper = np.flatnonzero(values.imag >= 0)
    return int(upper[np.argmin(np.abs(values[upper] - target))])


@dataclass
class ModeSensitivity:
    """How one mode moves with each parameter p: the change of its damping ratio per
    relative change of p (p dzeta/dp), the elasticity of its frequency (p/f df/dp) and of
    its real part (p/Re dRe/dp). An aperiodic mode's damping ratio is 1 whatever p is
    (its derivative is 0): what moves it is its decay rate, ranked instead."""

    damping: np.ndarray  # per parameter
    frequency: np.ndarray  # per parameter (nan for a mode without frequency)
    rate: np.ndarray  # per parameter: elasticity of Re(lambda)
    oscillatory: bool = True

    @property
    def measure(self):
        return "damping ratio" if self.oscillatory else "decay-rate elasticity"

    def as_dict(self, names):
        def each(values):
            return dict(zip(names, values.tolist(), strict=True))

        return {"damping_ratio_per_relative_change": each(self.damping),
                "frequency_elasticity": each(self.frequency),
                "real_part_elasticity": each(self.rate)}  # fmt: skip

    def top(self, names, count=3):
        values = self.damping if self.oscillatory else self.rate
        order = np.argsort(-np.abs(values))[:count]
        return [(names[k], float(values[k])) for k in order]


def sensitivities_text(pairs, found, names) -> str:
    """What moves each of the modes `pairs` most ({id(mode): ModeSensitivity} `found`)."""
    lines = ["", "what moves each mode most, exact derivatives: an oscillatory mode's damping "
             "ratio (change of zeta for +100 % of the parameter), an aperiodic mode's decay "
             "rate (its elasticity: % change per % of the parameter):"]  # fmt: skip
    for k, m in enumerate(pairs, start=1):
        s = found[id(m)]
        top = ", ".join(f"{n} {v:+.3g}" for n, v in s.top(names))
        lines.append(f"{k:>3} {m.name} ({s.measure}): {top}")
    return "\n".join(lines)


@dataclass(frozen=True)
class SensitiveModes:
    """The modes at one speed (railsym.modes) with how each moves with every parameter:
    `moves` a ModeSensitivity per mode of `modal.modes`, over the parameters `names`."""

    modal: object  # ModalResult
    moves: tuple
    names: tuple

    def as_dict(self, *, shapes=False) -> dict:
        """The modes as ModalResult.as_dict gives them, each with its 'sensitivity'."""
        found = self.modal.as_dict(shapes=shapes)
        for entry, moves in zip(found["modes"], self.moves, strict=True):
            entry["sensitivity"] = moves.as_dict(self.names)
        return found

    def text(self, vehicle) -> str:
        """The table of modes, then what moves each most."""
        by_mode = {id(m): s for m, s in zip(self.modal.modes, self.moves, strict=True)}
        moved = sensitivities_text(self.modal.pairs, by_mode, self.names)
        return self.modal.text(vehicle) + "\n" + moved


def with_sensitivities(vehicle, modal) -> SensitiveModes:
    """The ModalResult `modal` of `vehicle` with each mode's exact sensitivities."""
    moves = mode_sensitivities(vehicle, modal.speed, modal.modes)
    return SensitiveModes(modal, tuple(moves), tuple(vehicle.model.parameter_names))


def mode_sensitivities(vehicle, speed, modes):
    """ModeSensitivity of each of `modes` (from railsym.modes at the same speed)."""
    found = eigen_derivatives(vehicle, speed)
    p = vehicle.vector
    out = []
    for mode in modes:
        k = found.nearest(mode.eigenvalue)
        lam, dlam = found.values[k], found.by_parameter[k]
        dzeta = found.damping_gradient(k)
        f = abs(lam.imag)
        dfreq = np.sign(lam.imag) * dlam.imag * p / f if f > 0 else np.full(len(p), np.nan)
        rate = dlam.real * p / lam.real if lam.real != 0 else np.full(len(p), np.nan)
        out.append(ModeSensitivity(dzeta * p, dfreq, rate, bool(mode.oscillatory)))
    return out
