"""Root loci: eigenvalues against speed, with modes tracked by eigenvector similarity.

Sorting eigenvalues by size makes lines jump between modes where two cross; instead each
mode at one speed is matched to the mode at the next speed whose eigenvector is most
alike (modal assurance criterion, MAC), with the eigenvalue distance as a tie-break,
solved as an assignment problem.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from ..units import KMH
from .modal import mode_labels


def mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """MAC matrix between the columns of a and b: |a_i^H b_j|^2 / (|a_i|^2 |b_j|^2)."""
    num = np.abs(a.conj().T @ b) ** 2
    den = np.outer(np.sum(np.abs(a) ** 2, axis=0), np.sum(np.abs(b) ** 2, axis=0))
    return num / np.maximum(den, 1e-300)


@dataclass
class RootLocus:
    model: str
    parameter_set: str
    speeds: np.ndarray  # m/s, shape (S,)
    eigenvalues: np.ndarray  # shape (S, N): column j is one tracked mode
    point_names: np.ndarray  # shape (S, N): each point's name, as `modes` names it there

    def reference(self, j) -> int:
        """The speed index a branch is labelled at: where it is least damped."""
        return int(np.argmin(self.damping_ratios[:, j]))

    def label(self, j) -> str:
        """A branch's name, stated with the speed it was taken at: a branch can change
        character along the range (a kinematic wheelset branch rising from 0 Hz meets
        a car-body mode), and `modes` at another speed may call it otherwise."""
        k = self.reference(j)
        return f"{self.point_names[k, j]} (at {self.speeds[k] / KMH:.0f} km/h)"

    @property
    def damping_ratios(self):
        lam = self.eigenvalues
        return -lam.real / np.maximum(np.abs(lam), 1e-300)

    @property
    def frequencies_hz(self):
        return np.abs(self.eigenvalues.imag) / (2 * np.pi)

    def upper_modes(self):
        """Indices of tracked modes with Im >= 0 over most of the range (one per pair)."""
        return [
            j
            for j in range(self.eigenvalues.shape[1])
            if np.mean(self.eigenvalues[:, j].imag >= 0) > 0.5
            and np.abs(self.eigenvalues[:, j].imag).max() > 1e-9
        ]

    def least_stable_mode(self) -> int:
        return int(np.argmax(self.eigenvalues.real.max(axis=0)))

    def csv_text(self) -> str:
        """One row per speed and tracked mode: `mode_name` is the point's name (what
        `railsym modes` calls it at that speed), `branch` the branch's label."""
        f = io.StringIO()
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(
            [
                "speed_km_h",
                "mode_index",
                "mode_name",
                "branch",
                "real_1_s",
                "imag_rad_s",
                "frequency_hz",
                "damping_ratio",
            ]
        )
        zeta, freq = self.damping_ratios, self.frequencies_hz
        for j in range(self.eigenvalues.shape[1]):
            branch = self.label(j)
            for k, v in enumerate(self.speeds):
                lam = self.eigenvalues[k, j]
                writer.writerow(
                    [
                        f"{v / KMH:.3f}",
                        j,
                        self.point_names[k, j],
                        branch,
                        f"{lam.real:.6g}",
                        f"{lam.imag:.6g}",
                        f"{freq[k, j]:.6g}",
                        f"{zeta[k, j]:.6g}",
                    ]
                )
        return f.getvalue()


def root_locus(vehicle, speeds, *, progress=None) -> RootLocus:
    """Eigenvalues against speed, each column one mode tracked by MAC, so that a mode keeps
    its column where frequencies cross.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    speeds : sequence of float
        The speeds [m/s], increasing.
    progress : callable, optional
        Called as speeds are done (the command line's progress bar).

    Returns
    -------
    RootLocus
        ``.eigenvalues`` (speeds x modes), ``.frequencies_hz``, ``.damping_ratios``,
        ``.csv_text()``.

    Examples
    --------
    >>> import railsym
    >>> locus = railsym.root_locus(railsym.load("wheelset_restrained"), [10.0, 20.0, 30.0])
    >>> locus.eigenvalues.shape
    (3, 4)
    """
    speeds = np.asarray(speeds, dtype=float)
    n_states = 2 * vehicle.n
    tracked = np.zeros((len(speeds), n_states), dtype=complex)
    names_at = np.empty((len(speeds), n_states), dtype=object)
    previous = None
    for k, speed in enumerate(speeds):
        found = vehicle.spectrum(speed, vectors=True)  # displacement part: enough for MAC
        values, vectors = found.values, found.vectors
        here = mode_labels(vehicle.meta, found)
        if previous is None:
            order = np.arange(n_states)
        else:
            prev_values, prev_vectors = previous
            scale = np.abs(prev_values)[:, None] + np.abs(values)[None, :] + 1.0
            cost = (1 - mac(prev_vectors, vectors)) + np.abs(
                prev_values[:, None] - values[None, :]
            ) / scale
            _, order = linear_sum_assignment(cost)
        values, vectors = values[order], vectors[:, order]
        tracked[k] = values
        names_at[k] = [here[i] for i in order]
        previous = (values, vectors)
        if progress is not None:
            progress(1)
    return RootLocus(vehicle.name, vehicle.parameter_set, speeds, tracked, names_at)
