"""The vehicle: a generated model at one parameter set, built once, that every analysis
asks (the way python-control's system objects are asked for poles or a step response).

    >>> import railsym
    >>> coach = railsym.load("icf37")                 # the default parameter set
    >>> spectrum = coach.spectrum(80 / 3.6)            # eigenvalues at 80 km/h, classified
    >>> railsym.critical_speed(coach).critical_speed   # m/s
    >>> stiffer = coach.with_values({"primary_lateral_stiffness": 5e6})

It owns the parameter vector, the speed structure A(V) = sum_p V^p A_p of the state matrix
(computed once), the generator's decoupled blocks (speed-independent ones solved once) and
a bounded cache of spectra by speed, so that a report's modal table, critical speed, root
locus and calibration probes share their eigen-solves. Speeds are in m/s.
"""

from __future__ import annotations

from collections import Counter, OrderedDict
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..errors import ParameterError
from . import parameters
from .generated import GeneratedModel, load_model
from .spectrum import Groups, Kind, Spectrum, check_restrained, classified, mass_solver, solve

#: Spectra kept per vehicle (least recently used dropped first): a report asks for a few
#: hundred speeds, a root locus for its points; each entry is one block at one speed.
CACHE_SIZE = 1024
#: The damping-threshold criterion looks at lateral modes below this frequency [Hz].
HUNTING_MAX_HZ = 20.0


@dataclass(frozen=True)
class Block:
    """One of the generator's decoupled coordinate blocks: its state indices, whether it
    depends on speed, and its part of each A_p."""

    states: np.ndarray
    speed_dependent: bool
    parts: dict


class Vehicle:
    """A generated model at one parameter set, built once: it keeps the matrices' speed
    structure and its recent spectra, so that the analyses asking it share their
    eigen-solves.

    Its methods: ``matrices(V)`` (M, C, K), ``state_matrix(V)``, ``state_space(V)``,
    ``spectrum(V)``, ``with_values({...})`` and ``scaled({...})`` (another vehicle),
    ``geometry()``, ``attachments()`` and ``preloads()``.

    Parameters
    ----------
    model : GeneratedModel
        The generated model (``railsym.load_model``).
    params : ParameterSet, optional
        Its values; None takes the model's default set.

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.load("wheelset_restrained")  # the usual way to make one
    >>> M, C, K = wheelset.matrices(30.0)  # speeds in m/s
    >>> M.shape, wheelset.with_values({"conicity": 0.3}).params.values["conicity"].value
    ((2, 2), 0.3)
    """

    def __init__(self, model: GeneratedModel, params=None):
        self.model = model
        self.params = model.parameters() if params is None else params
        self.vector = model.vector(self.params)
        self.terms = model.coefficient_terms(self.vector)
        self._stamp()
        self.groups = _groups(model)
        self.blocks = self._split(model.meta.blocks or ())
        self._cache = OrderedDict()  # (block, speed) -> (values, full vectors or None, bounds)
        self.solves = Counter()  # (block, speed) -> eigen-solves done (tests count them)
        self._restrained = False  # stiffness checked and independent of speed

    @classmethod
    def load(cls, name, params=None, *, overrides=None, scale=None, backend="auto"):
        """A vehicle of a generated model by name: `params` a TOML file, a bundled set name
        or None (the model's default set); `overrides` NAME=VALUE strings or a dict;
        `scale` PATTERN=FACTOR strings or a dict of factors, applied after `overrides`."""
        model = load_model(name, backend=backend)
        params = model.parameters(params, overrides=overrides)
        factors = scale if isinstance(scale, dict) else parameters.parse_scale(scale, model)
        if factors:
            params = parameters.scaled(model, params, factors)
        return cls(model, params)

    # -- identity ----------------------------------------------------------------------
    @property
    def name(self):
        return self.model.name

    @property
    def title(self):
        return self.model.title

    @property
    def meta(self):
        return self.model.meta

    @property
    def coordinates(self):
        return self.model.coordinates

    @property
    def parameter_set(self) -> str:
        return getattr(self.params, "name", "custom")

    def __getitem__(self, name):
        return self.params[name]

    def __repr__(self):
        return f"<Vehicle {self.name} with {self.parameter_set}>"

    def with_values(self, updates: dict, *, source="set by the caller", basis="user"):
        """Another vehicle: this parameter set with some values replaced (checked)."""
        checked = {
            n: parameters.check_value(self.model.spec(n), v, source) for n, v in updates.items()
        }
        return Vehicle(self.model, self.params.with_values(checked, source, basis))

    def scaled(self, factors: dict):
        """Another vehicle with the named parameters multiplied by their factors."""
        return Vehicle(self.model, parameters.scaled(self.model, self.params, factors))

    # -- matrices ------------------------------------------------------------------------
    def matrices(self, speed):
        """Mass, damping and stiffness matrices at `speed` [m/s]."""
        return self.model.matrices(self.vector, speed)

    def matrices_by_source(self):
        """{(matrix, power, source): array}: the speed structure, one term each."""
        return {
            (t.matrix, t.power, t.source): self.terms[k] for k, t in enumerate(self.model.terms)
        }

    def input_matrices(self):
        """F_k, F_c: generalised force = F_k xi + F_c dxi/dt for track irregularities xi."""
        return self.model.input_matrices(self.vector)

    def curve_matrices(self, speed, *, leave_out=()):
        """F_k, F_c of the curve inputs at `speed` [m/s] (GeneratedModel.curve_matrices)."""
        return self.model.curve_matrices(self.vector, speed, leave_out=leave_out)

    def stations(self):
        """Distance along the track [m] of each curve input's station, ahead of x = 0."""
        return self.model.stations(self.vector)

    def geometry(self):
        """({body: nominal c.g. (x, y, z)}, (inputs, 3) rail point of each input) [m]."""
        return self.model.geometry(self.vector)

    def attachments(self):
        """(elements, wheels): each suspension element's end points and each wheel's centre
        and contact point, at rest [m] (what railsym view draws)."""
        return self.model.attachments(self.vector)

    def preloads(self) -> dict:
        """{element: force at rest [N], tension positive} in static equilibrium."""
        return self.model.preloads(self.vector)

    def state_matrix(self, speed):
        """A of dX/dt = A X with X = (q, dq/dt), from the speed structure."""
        if not speed > 0:
            raise ParameterError(f"speed must be > 0, got {speed:g} m/s")
        return sum(speed**p * a for p, a in self.powers.items())

    def state_space(self, speed, *, library="scipy"):
        """The vehicle with its track inputs as a linear system at `speed` [m/s]: a
        scipy.signal.StateSpace (library 'control': python-control's, with the signals
        named). State (q, q' - M^-1 F_v xi), inputs xi (the model's inputs), outputs
        (q, q')."""
        A, B, C, D = self.state_space_matrices(speed)
        if library == "control":
            try:
                import control
            except ImportError:
                raise ParameterError(
                    "library 'control' needs the python-control package (pip install control)"
                ) from None
            names = list(self.coordinates)
            velocities = [f"{n}'" for n in names]
            return control.ss(
                A, B, C, D, states=names + velocities, inputs=list(self.model.inputs),
                outputs=names + velocities,
            )  # fmt: skip
        if library != "scipy":
            raise ParameterError(f"unknown library '{library}' (scipy, control)")
        from scipy.signal import StateSpace

        return StateSpace(A, B, C, D)

    def state_space_matrices(self, speed):
        """(A, B, C, D) with the track inputs: state x = (q, q' - M^-1 F_v xi), so that
        x' = A x + B xi needs no input derivative; outputs (q, q') = C x + D xi."""
        A = self.state_matrix(speed)
        n = self.n
        Fd, Fv = self.input_matrices()
        G = _solve_mass(self.mass, Fv)
        B = np.vstack([G, _solve_mass(self.mass, Fd) + A[n:, n:] @ G])
        C = np.eye(2 * n)
        D = np.vstack([np.zeros((n, Fd.shape[1])), G])
        return A, B, C, D

    # -- the speed structure -------------------------------------------------------------
    def _stamp(self):
        """A(V) = sum_p V^p A_p: -M^-1 K_p and -M^-1 C_p stamped into the lower blocks, every
        term solved against one factor of M in one call."""
        terms, names = self.terms, list(self.coordinates)
        kinds = [t.matrix for t in self.model.terms]
        M = terms[[k for k, t in enumerate(kinds) if t == "M"]].sum(axis=0)
        n = M.shape[0]
        self.mass, self.mass_diagonal, self.n = M, np.diag(M).copy(), n
        solve = mass_solver(M, names=names)
        others = [k for k, t in enumerate(kinds) if t != "M"]
        solved = -solve(np.concatenate([terms[k] for k in others], axis=1)) if others else None
        self.powers = {0: np.eye(2 * n, k=n)}  # dq/dt = q'
        self.stiffness = {}
        for j, k in enumerate(others):
            term = self.model.terms[k]
            if term.power not in self.powers:
                self.powers[term.power] = np.zeros((2 * n, 2 * n))
            block = self.powers[term.power]
            if term.matrix == "K":
                block[n:, :n] += solved[:, j * n : (j + 1) * n]
                self.stiffness[term.power] = self.stiffness.get(term.power, 0.0) + terms[k]
            else:
                block[n:, n:] += solved[:, j * n : (j + 1) * n]

    def _split(self, blocks):
        """The generator's decoupled blocks (the whole model when it declares none)."""
        n = self.n
        declared = [(np.asarray(b.coordinates), b.speed_dependent) for b in blocks]
        out = []
        for q, depends in declared or [(np.arange(n), True)]:
            states = np.concatenate([q, q + n])
            parts = {p: a.take(states, 0).take(states, 1) for p, a in self.powers.items()}
            out.append(Block(states, depends, parts))
        return out

    def check_restrained(self, speed):
        """Refuse a stiffness matrix that leaves a coordinate unrestrained at `speed`; one
        that does not depend on speed is checked once."""
        if self._restrained:
            return
        K = sum(speed**p * k for p, k in self.stiffness.items())
        coordinates = [block.states[: len(block.states) // 2] for block in self.blocks]
        check_restrained(self.mass, K, list(self.coordinates), blocks=coordinates)
        self._restrained = set(self.stiffness) <= {0}

    # -- spectra -------------------------------------------------------------------------
    def block_spectrum(self, k, speed, *, vectors=False):
        """(eigenvalues, full right eigenvectors or None, error bounds) of block k at
        `speed`; a solve with vectors serves a later request without them."""
        block = self.blocks[k]
        key = (k, speed if block.speed_dependent else None)
        hit = self._cache.get(key)
        if hit is not None and (hit[1] is not None or not vectors):
            self._cache.move_to_end(key)
            return hit
        A = sum(speed**p * a for p, a in block.parts.items())
        found = solve(A, vectors=vectors, speed=speed)
        self.solves[key] += 1
        result = (found.values, found.vectors, found.bounds)
        self._cache[key] = result
        if len(self._cache) > CACHE_SIZE:
            self._cache.popitem(last=False)
        return result

    def spectrum(self, speed, *, vectors=False) -> Spectrum:
        """The classified spectrum at `speed` [m/s], solved block by block; with
        `vectors`, also each mode's displacement eigenvector and kinetic-energy shares."""
        if not speed > 0:
            raise ParameterError(f"speed must be > 0, got {speed:g} m/s")
        values, bounds, columns = [], [], []
        for k, block in enumerate(self.blocks):
            lam, vec, bound = self.block_spectrum(k, speed, vectors=vectors)
            values.append(lam)
            bounds.append(bound)
            if vectors:
                full = np.zeros((self.n, len(lam)), dtype=complex)
                half = len(block.states) // 2
                full[block.states[:half]] = vec[:half]
                columns.append(full)
        q = np.concatenate(columns, axis=1) if vectors else None
        return classified(
            speed,
            np.concatenate(values),
            np.concatenate(bounds),
            q_vectors=q,
            mass_diagonal=self.mass_diagonal,
            groups=self.groups,
        )

    def growth(self, speed, kind: Kind | None = None) -> float:
        """Largest real part beyond rounding at `speed` (> 0: unstable); with a kind, among
        the oscillatory modes of that hunting kind only. A mode's kind needs its own
        eigenvector only: where the speed was solved without vectors, the candidates'
        vectors come from one inverse-iteration step each (their eigenvalues are known),
        most unstable first, instead of a second full eigen-solve."""
        if kind is None:
            return self.spectrum(speed).growth()
        found = self.spectrum(speed)
        effective = np.where(found.neutral, -found.tolerance, found.values.real)
        for k in np.argsort(-effective, kind="stable"):
            if found.oscillatory[k] and self.mode_kind(speed, int(k)) is kind:
                return float(effective[k])
        return -np.inf

    def mode_kind(self, speed, k) -> Kind:
        """Primary (car body) or secondary (running gear) by the kinetic energy of mode k
        of the spectrum at `speed` (in block order)."""
        for b, block in enumerate(self.blocks):
            lam, vectors, _ = self.block_spectrum(b, speed)
            if k >= len(lam):
                k -= len(lam)
                continue
            if vectors is not None:
                x = vectors[:, k]
            else:  # one step of inverse iteration at the (known) eigenvalue
                A = sum(speed**p * a for p, a in block.parts.items())
                shift = lam[k] + 1e-10 * (1.0 + abs(lam[k])) * (1 + 1j)
                x = np.linalg.solve(A - shift * np.eye(len(A)), np.ones(len(A)))
            half = len(block.states) // 2
            coords = block.states[:half]
            energy = np.abs(x[:half]) ** 2 * self.mass_diagonal[coords]
            car = energy[self.groups.car_body[coords]].sum()
            running = energy[self.groups.running_gear[coords]].sum()
            return Kind.PRIMARY if car > running else Kind.SECONDARY
        raise IndexError(f"mode {k} beyond the spectrum")

    def least_damping(self, speed) -> float:
        """Least damping ratio among oscillatory lateral-plane modes below HUNTING_MAX_HZ:
        hunting is a lateral oscillation of a few hertz, and a lightly damped wheelset-on-
        track mode at 100 Hz is not a stability margin. Undamped modes count as 0."""
        found = self.spectrum(speed, vectors=True)
        keep = (
            found.oscillatory
            & found.lateral_mask()
            & (np.abs(found.values.imag) < 2 * np.pi * HUNTING_MAX_HZ)
        )
        return float(found.damping_ratios[keep].min()) if keep.any() else 1.0


@lru_cache(maxsize=16)
def _groups(model):
    """A model's coordinate masks by body group, built once per model."""
    return Groups.of(model.meta)


def _solve_mass(M, rhs):
    return np.linalg.solve(M, rhs)


def load(name, params=None, *, overrides=None, scale=None, backend="auto") -> Vehicle:
    """A vehicle of a generated model: the one object every analysis asks.

    Parameters
    ----------
    name : str
        A generated model (``railsym.available_models()``).
    params : str or path, optional
        A TOML parameter file or a bundled set's name; None takes the model's default set.
    overrides : dict or list of str, optional
        Values to set, ``{"conicity": 0.2}`` or ``["conicity=0.2"]`` (units allowed).
    scale : dict or list of str, optional
        Factors by name pattern, ``["primary_*=-25%"]``, applied after `overrides`.
    backend : {"auto", "c", "numpy"}
        The matrix assembly: compiled C where a compiler is found, else NumPy.

    Returns
    -------
    Vehicle
        The model at that parameter set, built once.

    Raises
    ------
    railsym.InputError
        An unknown model, set, parameter name or value, naming it.

    Examples
    --------
    >>> import railsym
    >>> wheelset = railsym.load("wheelset_restrained", overrides={"conicity": 0.2})
    >>> wheelset.coordinates
    ('wheelset.y', 'wheelset.yaw')
    """
    return Vehicle.load(name, params, overrides=overrides, scale=scale, backend=backend)


def state_space(vehicle, speed, *, library="scipy"):
    """The vehicle with its track inputs as a linear system, for control design and
    frequency responses outside railsym.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    speed : float
        The speed [m/s].
    library : {"scipy", "control"}
        ``scipy.signal.StateSpace`` or a python-control ``StateSpace``.

    Returns
    -------
    StateSpace
        x' = A x + B u, y = C x + D u with the track irregularities as inputs u.

    Examples
    --------
    >>> import railsym
    >>> system = railsym.state_space(railsym.load("wheelset_restrained"), 30.0)
    >>> system.A.shape
    (4, 4)
    """
    return vehicle.state_space(speed, library=library)
