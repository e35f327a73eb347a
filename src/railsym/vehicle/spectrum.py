"""The spectrum at one speed: eigenvalues of the state matrix, classified once.

Every verdict railsym gives (stable, unstable, undamped, hunting, divergence, primary or
secondary) is decided here, so that the modal table, the critical speed, the damping
criterion and the calibration never disagree about a mode.

Rounding makes the real part of an undamped eigenvalue come out as +-1e-12 rather than 0;
read naively, that is a stream of spurious crossings. Each eigenvalue therefore carries
its own error bound, the one LAPACK's Users' Guide gives for the nonsymmetric eigenproblem
(section 4.8): |d lambda_i| <= eps ||B||_1 / s_i, with B the balanced matrix (the
similarity a backward-stable solver works on) and s_i = |y_i^H x_i| / (|x_i| |y_i|) the
reciprocal condition number from the left and right eigenvectors. An eigenvalue is
*neutral* (undamped) only where its real part lies within SAFETY times that bound; a
slow but real growth is reported as unstable, however stiff the rest of the model. The
norm of the unbalanced matrix, which a 10^13 N/m rail support makes huge, never enters.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from functools import cached_property

import numpy as np
import scipy.linalg

from ..contract import Group
from ..errors import AnalysisError

#: Factor on the first-order error bound: the bound is approximate (first order in eps,
#: and the solver's backward error is a modest multiple of eps ||B||).
SAFETY = 100.0
#: Eigenvalues whose real part is within SUSPECT provisional bounds (those of a perfectly
#: conditioned eigenvalue) get their condition number computed; beyond it, an eigenvalue
#: would need s_i < 1/SUSPECT (numerically defective) for its sign to be in doubt.
SUSPECT = 1e8
#: |Im lambda| > OSCILLATORY |lambda| (and above its bound): an oscillation, else aperiodic.
OSCILLATORY = 1e-9
#: Stiffness matrices whose smallest singular value (mass-normalised) is below this
#: fraction of the largest leave a coordinate unrestrained: a zero eigenvalue at any speed.
SINGULAR_STIFFNESS = 1e-11


@dataclass(frozen=True)
class Solved:
    """Eigenvalues of one state matrix, the error bound of each, and (when asked for) the
    right eigenvectors of the original matrix."""

    values: np.ndarray
    bounds: np.ndarray
    vectors: np.ndarray | None = None


def solve(A, *, vectors=False, speed=None) -> Solved:
    """Eigenvalues of A with a per-eigenvalue error bound (see the module docstring). The
    condition numbers come from the right eigenvectors X of the balanced matrix (the left
    ones are the rows of X^-1: s_i = 1 / (|x_i| |(X^-1)_i|)); they are computed only where a
    sign is in doubt, or with `vectors`."""
    if not np.all(np.isfinite(A)):
        raise AnalysisError(
            f"the state matrix has non-finite entries{_at(speed)}: check the parameters for "
            "zeros in denominators (a radius, a mass)"
        )
    try:
        balanced, lo, hi, scaling, _ = scipy.linalg.lapack.dgebal(A, scale=1, permute=1)
        # the 1-norm as numpy.linalg.norm(balanced, 1) sums it (the largest column sum)
        unit = SAFETY * EPS * float(np.abs(balanced).sum(axis=0).max())
        if not vectors:
            values = scipy.linalg.eigvals(balanced, check_finite=False)
            if not np.any(np.abs(values.real) <= SUSPECT * unit):
                return Solved(values, np.full(len(values), unit))
        values, right = np.linalg.eig(balanced)
        values, right = values.astype(complex, copy=False), right.astype(complex, copy=False)
        conditioning = _conditioning(balanced, right)
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise AnalysisError(f"eigen-solver failed{_at(speed)}: {exc}") from None
    if not vectors:
        return Solved(values, unit / conditioning)
    if lo == 0 and hi == len(A) - 1:  # B = T^-1 A T with T = diag(scaling): A's vectors
        return Solved(values, unit / conditioning, scaling[:, None] * right)
    return Solved(values, unit / conditioning, _unpermuted(A, right))


EPS = float(np.finfo(float).eps)


def _at(speed):
    return "" if speed is None else f" at {speed * 3.6:.1f} km/h"


def _unpermuted(A, right):
    """A's eigenvectors from those of its balanced matrix B = T^-1 A T where the balancing
    also permuted (scipy's bookkeeping of LAPACK's): T = diag(scaling)[inverse]."""
    _, (scaling, permutation) = scipy.linalg.matrix_balance(
        A, permute=True, scale=True, separate=True
    )
    inverse = np.empty_like(permutation)
    inverse[permutation] = np.arange(len(permutation))
    return scaling[inverse, None] * right[inverse]


def _conditioning(balanced, right):
    """Reciprocal condition number s_i of each eigenvalue from the right eigenvectors
    (unit columns): the rows of X^-1 are the left eigenvectors scaled to y_i^H x_i = 1.
    A numerically singular X (a defective eigenvalue) falls back to LAPACK's left vectors
    (its inverse may overflow on the way: that is the test, not a warning for the user)."""
    try:
        with np.errstate(over="ignore", invalid="ignore"):
            inverse = np.linalg.inv(right)  # row norms as numpy.linalg.norm(axis=1) sums them
            rows = np.sqrt(np.add.reduce((inverse.conj() * inverse).real, axis=1))
        if np.all(np.isfinite(rows)):
            return np.maximum(1.0 / np.maximum(rows, 1e-300), 1e-300)
    except np.linalg.LinAlgError:
        pass
    _, left, right = scipy.linalg.eig(balanced, left=True, right=True, check_finite=False)
    overlap = np.abs(np.einsum("im,im->m", left.conj(), right))
    scale = np.linalg.norm(left, axis=0) * np.linalg.norm(right, axis=0)
    return np.maximum(overlap / np.maximum(scale, 1e-300), 1e-300)


class Kind(StrEnum):
    """What a mode's instability is called. Primary hunting: a car-body mode (more kinetic
    energy in the car body than in the running gear); secondary: a bogie/wheelset mode."""

    PRIMARY = "primary"
    SECONDARY = "secondary"


class Stability(StrEnum):
    STABLE = "stable"
    UNSTABLE = "unstable"
    UNDAMPED = "undamped"  # neutrally stable: no damping at all in this mode


_VERDICTS = np.array([Stability.STABLE, Stability.UNSTABLE, Stability.UNDAMPED], dtype=object)


@dataclass(frozen=True)
class Groups:
    """Masks of the coordinates by body group, from the model metadata."""

    car_body: np.ndarray
    running_gear: np.ndarray  # bogie frames and wheelsets
    lateral: np.ndarray  # y, roll and yaw coordinates

    @classmethod
    def of(cls, meta):
        groups = {b.name: b.group for b in meta.bodies}
        coords = meta.coordinates
        masks = (
            np.array([groups[c.body] is Group.CAR_BODY for c in coords]),
            np.array([groups[c.body] in (Group.BOGIE_FRAME, Group.WHEELSET) for c in coords]),
            np.array([c.dof in ("y", "roll", "yaw") for c in coords]),
        )
        for mask in masks:  # shared by every vehicle of the model
            mask.flags.writeable = False
        return cls(*masks)


def energy_shares(mass_diagonal, q_vectors):
    """Kinetic-energy share of each coordinate in each mode (columns sum to 1)."""
    energy = np.abs(q_vectors) ** 2 * mass_diagonal[:, None]
    return energy / np.maximum(energy.sum(axis=0), 1e-300)


@dataclass(frozen=True)
class Spectrum:
    """Eigenvalues at one speed [m/s], their classification and (when computed with
    eigenvectors) each mode's kinetic-energy shares."""

    speed: float
    values: np.ndarray
    floor: np.ndarray  # error bound of each eigenvalue [1/s] (see solve)
    shares: np.ndarray | None = None  # (coordinates, modes)
    vectors: np.ndarray | None = None  # displacement part of the eigenvectors
    groups: Groups | None = None

    @cached_property
    def tolerance(self):
        return np.broadcast_to(np.asarray(self.floor, dtype=float), self.values.shape)

    @cached_property
    def unstable(self):
        return self.values.real > self.tolerance

    @cached_property
    def neutral(self):
        return np.abs(self.values.real) <= self.tolerance

    @cached_property
    def oscillatory(self):
        imag = np.abs(self.values.imag)
        return imag > OSCILLATORY * np.abs(self.values) + self.tolerance

    @cached_property
    def damping_ratios(self):
        magnitude = np.maximum(np.abs(self.values), 1e-300)
        return np.where(self.neutral, 0.0, -self.values.real / magnitude)

    @cached_property
    def verdicts(self):
        """The Stability of each eigenvalue, in order."""
        return _VERDICTS.take(self.unstable + 2 * self.neutral).tolist()  # never both

    def growth(self, mask=None) -> float:
        """Largest real part that is not rounding (neutral modes count as just stable):
        > 0 exactly when some mode (in `mask`) is unstable; continuous through a crossing
        up to a jump of the tolerance, so root finders converge on it."""
        effective = np.where(self.neutral, -self.tolerance, self.values.real)
        if mask is not None:
            effective = effective[mask]
        return float(effective.max()) if effective.size else -np.inf

    def kind_mask(self, kind: Kind):
        """Modes of a hunting kind (needs eigenvectors)."""
        car = self.shares[self.groups.car_body].sum(axis=0)
        running = self.shares[self.groups.running_gear].sum(axis=0)
        primary = car > running
        return primary if kind is Kind.PRIMARY else ~primary

    def kind(self, k) -> Kind:
        return Kind.PRIMARY if self.kind_mask(Kind.PRIMARY)[k] else Kind.SECONDARY

    def lateral_mask(self):
        """Modes with most of their kinetic energy in lateral, roll and yaw coordinates."""
        return self.shares[self.groups.lateral].sum(axis=0) > 0.5


def classified(speed, values, floor, *, q_vectors=None, mass_diagonal=None, groups=None):
    """A Spectrum from eigenvalues (and the displacement part of their eigenvectors)
    computed elsewhere (see solve), e.g. block by block; `floor`: the error bound of each
    eigenvalue."""
    values = _finite(values, speed)
    if q_vectors is None:
        return Spectrum(float(speed), values, floor)
    return Spectrum(
        float(speed), values, floor, energy_shares(mass_diagonal, q_vectors), q_vectors, groups
    )


def _finite(values, speed):
    if not np.all(np.isfinite(values)):
        raise AnalysisError(
            f"non-finite eigenvalues at {speed * 3.6:.1f} km/h: check the "
            "parameters for zeros in denominators (a radius, a mass)"
        )
    return values


def check_restrained(M, K, names, *, blocks=None):
    """Refuse a stiffness matrix that leaves a displacement pattern unrestrained: it gives a
    zero eigenvalue at every speed, whose sign rounding decides, and no stability verdict.
    `blocks`: coordinate index arrays that K and M do not couple (the singular values are
    the blocks' together)."""
    scale = 1.0 / np.sqrt(np.diag(M))
    normalised = K * scale[:, None] * scale[None, :]
    parts = [normalised] if blocks is None else [normalised[np.ix_(b, b)] for b in blocks]
    if _clearly_restrained(parts):
        return
    sigma = np.concatenate([np.linalg.svd(part, compute_uv=False) for part in parts])
    if sigma.min() > SINGULAR_STIFFNESS * sigma.max():
        return
    _, sigma, vt = np.linalg.svd(normalised)
    null = vt[sigma <= SINGULAR_STIFFNESS * sigma[0]]
    if len(null):
        # how much of each coordinate lies in the free displacements (1: entirely free)
        free = (np.abs(null) ** 2).sum(axis=0)
        order = np.argsort(-free)
        top = [names[i] for i in order if free[i] > 0.25] or [names[order[0]]]
        verb = "is" if len(top) == 1 else "are"
        raise AnalysisError(
            f"{', '.join(top[:4])} {verb} not restrained: the stiffness matrix is "
            "singular, a zero eigenvalue at every speed and no stability "
            "verdict; check the stiffness of the elements acting on it"
        )


def _clearly_restrained(parts):
    """Whether the singular values' ratio is surely above SINGULAR_STIFFNESS, from bounds
    cheaper than the SVD: sigma_min >= 1 / |K^-1|_F and sigma_max <= |K|_F. The bound
    must clear the threshold by CLEAR_MARGIN, far beyond the rounding of either side (the
    inverse's relative error is at most about eps / ratio), so that where it answers, the
    singular values would have answered the same; elsewhere they decide."""
    try:
        with np.errstate(over="ignore", invalid="ignore"):
            inverse = max(float(np.square(np.linalg.inv(part)).sum()) for part in parts)
            squares = max(float(np.square(part).sum()) for part in parts)
            return bool(inverse * squares * (CLEAR_MARGIN * SINGULAR_STIFFNESS) ** 2 < 1.0)
    except np.linalg.LinAlgError:
        return False


#: How far the cheap bound of the stiffness's singular-value ratio must clear the
#: threshold for the SVD to be skipped (_clearly_restrained).
CLEAR_MARGIN = 100.0
MAX_MASS_CONDITION = 1e12


def state_matrix(M, C, K, *, names=None):
    """A = [[0, I], [-M^-1 K, -M^-1 C]], after checking that M is positive definite and
    not ill-conditioned (`names` of the coordinates make the message specific)."""
    n = M.shape[-1]
    solve = mass_solver(M, names=names)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -solve(K)
    A[n:, n:] = -solve(C)
    return A


def mass_solver(M, *, names=None):
    """X -> M^-1 X from one Cholesky factor of M (a diagonal one scales), once M is checked
    positive definite and well conditioned; X is refused where it has non-finite entries."""
    n = M.shape[-1]
    names = names or [f"coordinate {i}" for i in range(n)]
    if not np.all(np.isfinite(M)):
        raise AnalysisError(NON_FINITE)
    try:
        factor = np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        bad = int(np.argmin(np.diag(M)))
        raise AnalysisError(
            f"mass matrix is not positive definite: check the mass or inertia of {names[bad]}"
        ) from None
    pivots = np.diag(factor) ** 2
    if pivots.max() > MAX_MASS_CONDITION * pivots.min():
        bad = int(np.argmin(pivots))
        raise AnalysisError(
            f"mass matrix is ill-conditioned (pivot ratio "
            f"{pivots.max() / pivots.min():.1e}): check the mass or inertia "
            f"of {names[bad]}"
        )

    reciprocal = None
    if np.count_nonzero(M) == np.count_nonzero(np.diag(M)):  # coordinates at the c.g.s
        # the two triangular solves with a diagonal factor, as OpenBLAS's do them (times
        # the pivot's reciprocal, twice): the same bits without the n^2 work per column
        reciprocal = (1.0 / np.diag(factor))[:, None]

    def solve(X):
        if not np.all(np.isfinite(X)):
            raise AnalysisError(NON_FINITE)
        return _cho_solve(factor, X) if reciprocal is None else X * reciprocal * reciprocal

    return solve


NON_FINITE = (
    "the matrices have non-finite entries: check the parameters for "
    "zeros in denominators (a radius, a series track layer)"
)


def _cho_solve(factor, rhs):
    """M^-1 rhs from M's lower Cholesky factor L (C order, so its transpose is L^T in
    LAPACK's column order): L y = rhs, then L^T x = y, by LAPACK without scipy's checks
    (the factor's pivots are checked positive, rhs finite)."""
    upper = factor.T
    y, _ = scipy.linalg.lapack.dtrtrs(upper, rhs, lower=0, trans=1)
    x, _ = scipy.linalg.lapack.dtrtrs(upper, y, lower=0, trans=0)
    return x
