"""Validated speed steps: how far above a speed every eigenvalue of a speed-dependent block
is proved to stay in the open left half-plane, from one eigen-decomposition there.

The block's state matrix is A(V) = sum_p V^p A_p (p = -1: creep damping, 0, 1:
gyroscopic). With A(V0) X = X Lambda + R (the computed eigenvectors X, eigenvalues
Lambda and residual R), for a speed V above V0

    X^-1 A(V) X = Lambda + D(V) + E(V),   c_p = V^p - V0^p,
    D(V) = sum_p c_p diag(T_p),  E(V) = sum_p c_p offdiag(T_p) + X^-1 R,  T_p = X^-1 A_p X.

The diagonal of T_p is the exact first-order motion d lambda / d V of each eigenvalue (the
derivative railsym.linear.derivatives computes), kept with its sign: the centre of
eigenvalue i moves along lambda_i + sum_p c_p (T_p)_ii, inside the box its endpoints
(c_p = 0 and c_p at the step's end; each c_p is monotone in V) span. The rest is bounded:
|E(V)| <= N entrywise, N = sum_p |c_p(V1)| |offdiag(T_p)| + |X^-1 R|, for every V in
[V0, V1].

If z = i omega is an eigenvalue of A(V), it is one of Lambda + D + t E for t = 1. For
every t in [0, 1] that needs rho(|(z - Lambda - D)^-1| t N) >= 1; so if, for every omega,

    rho(diag(1 / L_i) N) < 1,    L_i: the distance from centre i's box to i omega,

no eigenvalue of Lambda + D + t E is on the imaginary axis for any t, and since those of
Lambda + D (t = 0) are all in the left half-plane (every box is), so are those of A(V):
no crossing, and no unstable window of any width, in [V0, V1]. The imaginary axis is cut
into segments between the centres' frequencies (L_i taken to the nearest point of the
segment); rho is bounded above by Collatz-Wielandt, max_i (W d)_i / d_i for any positive
d (here a few power iterations' vector), so the test is one-sided: it may fail to certify
a stable step, never certify an unstable one. Off-diagonal couplings enter at second
order (two modes i, j pass the test while N_ij N_ji < L_i L_j), which is why steps grow
where the modes are far from the axis and shrink where one approaches it.

Assumptions: X is invertible and its computed inverse exact to the rounding of
||I - X^-1 X|| (checked below INVERSE_TOLERANCE, else no certificate), and the rounding of
the few products T_p is neglected against N, as the spectrum's own first-order error
bounds (vehicle/spectrum.py) are; the eigenpairs' own error is in R.
"""

from __future__ import annotations

import numpy as np

#: ||I - Y X||_inf above which the computed inverse Y of the eigenvectors is not trusted.
INVERSE_TOLERANCE = 1e-8
#: Power iterations for the Collatz-Wielandt vector (any positive vector is a valid bound).
POWER_ITERATIONS = 6
#: Ratio between trial steps when the reach is sought.
GROWTH = 1.6


def stable_reach(parts, speed, values, vectors, *, limit, guess):
    """The longest step h <= `limit` [m/s] above `speed` over which every eigenvalue of
    A(V) = sum_p V^p parts[p] is proved stable (module docstring), tried from `guess`
    up or down by GROWTH; 0.0 where nothing is proved (an eigenvalue not stable at
    `speed`, defective eigenvectors, or a step below `limit` / 2^10)."""
    bound = _Bound.of(parts, speed, values, vectors)
    if bound is None:
        return 0.0
    h = min(guess, limit)
    if bound.holds(h):
        while h < limit and bound.holds(min(h * GROWTH, limit)):
            h = min(h * GROWTH, limit)
        return h
    floor = limit / 1024
    while h > floor:
        h /= GROWTH
        if bound.holds(h):
            return h
    return 0.0


class _Bound:
    """The pieces of the test at one speed, computed once for all trial steps."""

    def __init__(self, speed, values, diagonals, offdiagonals, residual):
        self.speed, self.values = speed, values
        self.diagonals, self.offdiagonals, self.residual = diagonals, offdiagonals, residual
        frequencies = np.unique(values.imag)
        middles = (frequencies[:-1] + frequencies[1:]) / 2
        edges = np.concatenate([[-np.inf], middles, [np.inf]])
        self.segments = np.stack([edges[:-1], edges[1:]], axis=1)  # (segments, 2)

    @classmethod
    def of(cls, parts, speed, values, vectors):
        if vectors is None or not np.all(values.real < 0):
            return None
        X = vectors / np.linalg.norm(vectors, axis=0)
        try:
            Y = np.linalg.inv(X)
        except np.linalg.LinAlgError:
            return None
        if not np.linalg.norm(np.eye(len(X)) - Y @ X, np.inf) < INVERSE_TOLERANCE:
            return None
        A = sum(speed**p * a for p, a in parts.items())
        residual = np.abs(Y @ (A @ X - X * values))
        diagonals, offdiagonals = {}, {}
        for p, a in parts.items():
            if p == 0:
                continue
            T = Y @ a @ X
            diagonals[p] = np.diag(T).copy()
            np.fill_diagonal(T, 0)
            offdiagonals[p] = np.abs(T)
        return cls(speed, values, diagonals, offdiagonals, residual)

    def holds(self, h):
        """Every eigenvalue proved stable over [speed, speed + h]."""
        end = self.speed + h
        re_high, im_low, im_high = self.values.real.copy(), self.values.imag, self.values.imag
        N = self.residual.copy()
        for p, diagonal in self.diagonals.items():
            shift = (end**p - self.speed**p) * diagonal
            re_high = re_high + np.maximum(shift.real, 0)
            im_low = im_low + np.minimum(shift.imag, 0)
            im_high = im_high + np.maximum(shift.imag, 0)
            N += abs(end**p - self.speed**p) * self.offdiagonals[p]
        if not np.all(re_high < 0):
            return False
        low, high = self.segments[:, :1], self.segments[:, 1:]
        gap = np.maximum(0.0, np.maximum(low - im_high, im_low - high))  # (segments, modes)
        scale = 1.0 / np.hypot(re_high, gap).T  # (modes, segments): 1 / L_i per segment
        # W_s = diag(scale[:, s]) N, one nonnegative matrix a segment, all in one product
        d = np.ones(scale.shape)
        for _ in range(POWER_ITERATIONS):
            d = scale * (N @ d)
            top = d.max(axis=0)
            d = np.maximum(d / np.where(top > 0, top, 1.0), 1e-12)  # kept positive
        return bool((scale * (N @ d) / d).max() < 1.0)  # Collatz-Wielandt: rho <= max (W d)_i / d_i
