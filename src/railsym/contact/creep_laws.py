"""Creep-force laws: the tangential forces of n wheel-rail contacts from their creepages.

The laws are declared once, in generator/creep_laws.py: each law's formula, its
parameters with their domains, its published parameter sets and sources. `make generate`
emits them with their exact derivatives to generated/wheel_rail.py and .c; this module
offers every declared law by name (`creep_law`), as a class per law (KalkerLinear,
ShenHedrickElkins, Polach: made from the declaration, not written again), and calls the
same generated code the nonlinear vehicle runs. Kalker's FASTSIM (railsym.contact.fastsim)
is offered beside them as `Fastsim` (creep_law("fastsim", friction=...)): an algorithm,
not a declared formula, with no generated code, for contact studies and the flange
contact's spin, not for the nonlinear vehicle. Every law is called the same way,

    law(creepage, normal_force, patch, *, speed, jacobian=True) -> CreepForces

with `creepage` of shape (3, ...) holding the longitudinal and lateral creepages ξx, ξy [1]
and the spin φ [1/m], the normal forces N [N] of shape (...), a ContactPatch of Kalker's
coefficients, and the speed V [m/s] (used by Polach's slip-velocity-dependent friction). The
result holds Fx, Fy [N] and the spin moment Mz [N m] of shape (3, ...) and their partial
derivatives with respect to (ξx, ξy, φ, N), shape (3, 4, ...) (None with jacobian=False).

Signs are those of railsym's linear model (generator/contact.py, docs/physics.md "Physics
conventions"): forces on the wheel oppose the creepage, Fx = -f11 ξx, Fy = -f22 ξy - f23 φ,
Mz = f23 ξy - f33 φ, Kalker's f11, f22, f23, f33 being railsym's creep_longitudinal,
creep_lateral, creep_lateral_spin and creep_spin.

Derivatives are exact: symbolic, of the declared formula (generator/tape.py). Where a law
has a kink (zero creepage) the derivative is the one-sided partial derivative along +ξ.

What the declarations say of their sources (kept here, where a reader of the API looks):
Shen-Hedrick-Elkins scale the spin moment by the force's saturation as railsym's choice.
Polach (1999, 2005): the papers were not at hand; two open-source codes, a Cython
translation of Polach's 1999 FORTRAN listing (L. Baruffaldi, 2024) and a Python code of the
2005 model (2025), agree on F, F_yS, K_M and k_s and on ε but for its creepage (the
listing's s_C, used here; the 2005 code's s). They differ on the s_yC test: the 2005
code's (spin enlarges the lateral creepage only when it adds to it) is used. The adhesion
term kA ε / (1 + (kA ε)²) is the 2005 code's; Open Rails (Axle.cs, which cites Polach 2005)
writes kA ε / (1 + kA ε²), a different function, and its parameters linear in μ0 are the
straight lines through Polach's dry and wet sets, not used. With spin F_yS can carry the
resultant past μN; railsym then scales (Fx, Fy) down to μN (its addition). Polach's force
is not differentiable at zero creepage (c_jj follows the creepage's direction): the steady
state has no Jacobian and no Hopf point (manchester1's small cycles stand at 293.5 km/h at
every amplitude to 0.02 mm, where the crossing of the slopes along the axes lies at 280.2
km/h, docs/nonlinear.md).
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ..errors import ParameterError
from ..vehicle.generated import wheel_rail
from . import creep, fastsim

#: Names of the creepages and of the four variables the Jacobian differentiates by
CREEPAGES = ("longitudinal", "lateral", "spin")
VARIABLES = (*CREEPAGES, "normal_force")


def _checked(name, value, *, positive=False):
    """A float array, finite and >= 0 (> 0 with positive=True)."""
    out = np.asarray(value, dtype=float)
    bad = ~np.isfinite(out) | ((out <= 0) if positive else (out < 0))
    if np.any(bad):
        rule = "> 0" if positive else ">= 0"
        raise ParameterError(f"{name} must be finite and {rule}, got {np.ravel(out[bad])[0]!r}")
    return out


def _checked_inputs(creepage, normal_force, speed, patch):
    """(creepage (3, ...), normal force, speed) as float arrays; one cheap test each, the
    message worked out only when one fails."""
    xi = np.asarray(creepage, dtype=float)
    load = np.asarray(normal_force, dtype=float)
    v = np.asarray(speed, dtype=float)
    if xi.ndim == 0 or xi.shape[0] != 3 or not np.isfinite(xi).all():
        raise ParameterError(
            f"creepage must be finite, of shape (3, ...) (ξx, ξy, φ), got shape {xi.shape}"
        )
    if not (load.min(initial=0.0) >= 0.0 and np.isfinite(load).all()):
        _checked("normal_force", load)
    if not (v.min(initial=0.0) >= 0.0 and np.isfinite(v).all()):
        _checked("speed", v)
    try:
        np.broadcast_shapes(xi.shape[1:], load.shape, v.shape, patch.semi_axis_rolling.shape)
    except ValueError:
        raise ParameterError(
            f"creepage {xi.shape}, normal_force {load.shape}, speed {v.shape} and contact "
            f"patch {patch.semi_axis_rolling.shape} do not match in their numbers of contacts"
        ) from None
    return xi, load, v


@dataclass(frozen=True)
class ContactPatch:
    """Kalker's linear creep coefficients and the contact ellipse of n contacts.

    creep_longitudinal f11 = G a b C11 [N], creep_lateral f22 = G a b C22 [N],
    creep_lateral_spin f23 = G (a b)^1.5 C23 [N m], creep_spin f33 = G (a b)² C33 [N m²]
    (J. J. Kalker, Three-dimensional elastic bodies in rolling contact, 1990), semi-axes a
    (rolling) and b (lateral) [m]. With a reference_load [N] the values hold at that load
    and follow Hertz at any other: a, b ∝ N^(1/3) at fixed curvatures (Johnson 1985, §4.2),
    and C_ij depend on a/b only, so f11, f22 ∝ N^(2/3), f23 ∝ N, f33 ∝ N^(4/3). Without one
    they are fixed, as in the linear model."""

    creep_longitudinal: np.ndarray
    creep_lateral: np.ndarray
    creep_lateral_spin: np.ndarray
    creep_spin: np.ndarray
    semi_axis_rolling: np.ndarray
    semi_axis_lateral: np.ndarray
    reference_load: np.ndarray | None = None

    def __post_init__(self):
        for item in fields(self):
            value = getattr(self, item.name)
            if value is None:
                continue
            positive = item.name != "creep_spin"  # f33 = 0 leaves the spin moment out
            object.__setattr__(self, item.name, _checked(item.name, value, positive=positive))

    @classmethod
    def from_ellipse(
        cls,
        semi_axis_rolling,
        semi_axis_lateral,
        *,
        youngs_modulus,
        poisson_ratio,
        creep_spin,
        reference_load=None,
    ):
        """f11, f22, f23 from Kalker's bundled table (railsym.contact.creep.creep_coefficients) for
        the semi-axes; the table has no C33, so creep_spin [N m²] is given."""
        a, b = np.broadcast_arrays(
            _checked("semi_axis_rolling", semi_axis_rolling, positive=True),
            _checked("semi_axis_lateral", semi_axis_lateral, positive=True),
        )
        if a.size == 0:
            raise ParameterError("a contact patch needs at least one contact")
        rows = [
            creep.creep_coefficients(x, y, youngs_modulus, poisson_ratio)
            for x, y in zip(a.ravel(), b.ravel(), strict=True)
        ]
        table = {k: np.reshape([r[k] for r in rows], a.shape) for k in rows[0]}
        return cls(
            **table,
            creep_spin=creep_spin,
            semi_axis_rolling=a,
            semi_axis_lateral=b,
            reference_load=reference_load,
        )

    def stacked(self) -> np.ndarray:
        """The patch as the generated code reads it (PATCH: f11, f22, f23, f33, a, b, the
        reference load and whether it is one), (8, n)."""
        values = (
            self.creep_longitudinal,
            self.creep_lateral,
            self.creep_lateral_spin,
            self.creep_spin,
            self.semi_axis_rolling,
            self.semi_axis_lateral,
        )
        hertz = self.reference_load is not None
        reference = self.reference_load if hertz else np.ones_like(values[0])
        return np.stack(np.broadcast_arrays(*values, reference, np.full_like(values[0], hertz)))

    def at_load(self, normal_force):
        """(f11, f22, f23, f33, a, b) at the given normal forces."""
        return tuple(wheel_rail().patch_at_load(self.stacked(), np.asarray(normal_force, float)))


@dataclass(frozen=True)
class CreepForces:
    """force: (Fx [N], Fy [N], Mz [N m]) along axis 0; jacobian[i, j]: d force[i] / d
    VARIABLES[j] (ξx, ξy, φ, N), or None when not asked for."""

    force: np.ndarray
    jacobian: np.ndarray | None = None


def declarations():
    """The declared laws (generated/wheel_rail.py LAWS), in the command line's order."""
    return wheel_rail().LAWS


def declaration(name):
    for law in declarations():
        if law["name"] == name:
            return law
    names = ", ".join(d["name"] for d in declarations())
    raise ParameterError(f"unknown creep law {name!r}; choose from {names}")


class _ByValues:
    """A law known by its parameters' values (self.values): read as attributes, equal and
    hashed by them, shown with them."""

    def __getattr__(self, name):
        values = self.__dict__.get("values", {})
        if name in values:
            return values[name]
        raise AttributeError(name)

    def __eq__(self, other):
        return type(other) is type(self) and other.values == self.values

    def __hash__(self):
        return hash((self.name, tuple(self.values.items())))

    def __repr__(self):
        inside = ", ".join(f"{k}={v!r}" for k, v in self.values.items())
        return f"{type(self).__name__}({inside})"


class CreepLaw(_ByValues):
    """A declared law with its parameters' values (generator/creep_laws.py): the shared
    call checks the inputs and runs the generated law."""

    #: The declaration's name, label and whether the forces have a derivative at zero
    #: creepage (a Jacobian at rest, and so a Hopf point of the steady state).
    name = label = ""
    differentiable_at_zero = True
    _declared: dict = {}

    def __init__(self, *values, **named):
        parameters = self._declared["parameters"]
        if len(values) > len(parameters):
            raise ParameterError(f"creep law {self.name!r} takes {len(parameters)} parameters")
        given = dict(zip((p["name"] for p in parameters), values, strict=False)) | named
        unknown = sorted(set(given) - {p["name"] for p in parameters})
        if unknown:
            raise ParameterError(f"creep law {self.name!r} has no parameter {unknown[0]!r}")
        self.values = {}
        for p in parameters:
            if p["name"] not in given:
                if p["name"] in DEFAULTS:
                    given[p["name"]] = DEFAULTS[p["name"]]
                else:
                    raise ParameterError(f"the {self.name} creep law needs {p['name']}=")
            self.values[p["name"]] = _in_domain(p, given[p["name"]])
        for check, message in CHECKS.get(self.name, ()):
            if not check(self.values):
                raise ParameterError(message.format(**self.values))

    def vector(self) -> np.ndarray:
        """The parameters' values in the declared order (the generated code's)."""
        return np.array(list(self.values.values()), dtype=float)

    @classmethod
    def for_surface(cls, surface, *, friction=None):
        """A published parameter set ("dry", "wet" for Polach); friction replaces its μ0."""
        presets = cls._declared["presets"]
        if surface not in presets:
            raise ParameterError(
                f"unknown surface {surface!r} for the {cls.label} law; choose "
                f"{' or '.join(presets) or 'none: it has no published sets'}"
            )
        values = dict(presets[surface])
        if friction is not None:
            values["friction"] = friction
        return cls(**values)

    def __call__(self, creepage, normal_force, patch, *, speed, jacobian=True):
        xi, load, speed = _checked_inputs(creepage, normal_force, speed, patch)
        forces, derivative = wheel_rail().CREEP[self.name](
            xi, load, patch.stacked(), speed, self.vector()
        )
        forces = np.broadcast_to(forces, (3, *np.broadcast_shapes(xi.shape[1:], load.shape)))
        return CreepForces(np.array(forces), np.array(derivative) if jacobian else None)


#: Defaults a declared parameter takes where a law's caller leaves it out: Polach's 1999
#: law has kA = kS = A = 1, B = 0 (no reductions, constant friction).
DEFAULTS = {
    "adhesion_reduction": 1.0,
    "slip_reduction": 1.0,
    "friction_ratio": 1.0,
    "friction_decay": 0.0,
}
#: Checks across a law's parameters, with their messages.
CHECKS = {
    "polach": (
        (
            lambda v: v["slip_reduction"] <= v["adhesion_reduction"],
            "Polach needs 0 < slip_reduction kS <= adhesion_reduction kA <= 1, got "
            "kS={slip_reduction!r}, kA={adhesion_reduction!r}",
        ),
    ),
}


def _in_domain(parameter, value):
    name = parameter["name"]
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = float("nan")
    low, high, low_ok = parameter["domain"]
    inside = low <= number <= high if low_ok else low < number <= high
    if not (np.isfinite(number) and inside):
        what = "friction coefficient" if name == "friction" else name
        bound = f"[{low:g}, {high:g}]" if low_ok else f"({low:g}, {high:g}]"
        raise ParameterError(f"{what} must be in {bound}, got {value!r}")
    return number


def _law_class(declared):
    """The class of one declared law (KalkerLinear, ShenHedrickElkins, Polach, ...)."""
    words = declared["label"].replace("-", " ").split()
    return type(
        "".join(w[:1].upper() + w[1:] for w in words),
        (CreepLaw,),
        {
            "name": declared["name"],
            "label": declared["label"],
            "differentiable_at_zero": declared["differentiable_at_zero"],
            "_declared": declared,
            "__doc__": declared["source"],
        },
    )


LAWS = {d["name"]: _law_class(d) for d in declarations()}
KalkerLinear = LAWS["linear"]
ShenHedrickElkins = LAWS["shen-hedrick-elkins"]
Polach = LAWS["polach"]
#: Polach's recommended parameters for dry and wet rail (O. Polach, Wear 258 (2005)
#: 992-1000; the declaration's preset_source says how they were checked).
POLACH_SURFACES = Polach._declared["presets"]


def creep_law(name, **options):
    """The creep law called `name` (every declared one: linear, shen-hedrick-elkins,
    polach) with its options: its parameters by name (friction= for the saturating laws;
    the linear law checks a friction given and does not use it) and, where it has
    published sets, surface= (Polach: "dry" or "wet"; default dry). "fastsim" is Kalker's
    algorithm (Fastsim: friction=, strips=, cells=), which has no generated code: the
    nonlinear vehicle refuses it."""
    if name == Fastsim.name:
        unknown = sorted(set(options) - {"friction", "strips", "cells"})
        if unknown:
            raise ParameterError(
                f"creep law 'fastsim' takes cells, friction, strips, not {', '.join(unknown)}"
            )
        return Fastsim(**options)
    cls = LAWS.get(name)
    if cls is None:
        names = ", ".join([*LAWS, Fastsim.name])
        raise ParameterError(f"unknown creep law {name!r}; choose from {names}")
    allowed = {p["name"] for p in cls._declared["parameters"]} | {"friction"}
    if cls._declared["presets"]:
        allowed.add("surface")
    unknown = sorted(set(options) - allowed)
    if unknown:
        raise ParameterError(
            f"creep law {name!r} takes {', '.join(sorted(allowed))}, not {', '.join(unknown)}"
        )
    if not cls._declared["parameters"]:
        if options.get("friction") is not None:
            _in_domain(FRICTION_DOMAIN, options["friction"])
        return cls()
    if cls._declared["presets"]:
        return cls.for_surface(options.get("surface") or "dry", friction=options.get("friction"))
    return cls(**{k: v for k, v in options.items() if v is not None})


FRICTION_DOMAIN = {"name": "friction", "domain": (0.0, 1.0, False)}


_DIAGONAL = np.arange(4)


#: FASTSIM's grid: the fewest and most strips (and cells along a strip) it takes.
GRID_BOUNDS = (2, 400)


def _grid_count(what, value):
    low, high = GRID_BOUNDS
    if (
        isinstance(value, bool)
        or not isinstance(value, int | np.integer)
        or not (low <= value <= high)
    ):
        raise ParameterError(f"FASTSIM {what} must be an integer in {low}..{high}, got {value!r}")
    return int(value)


class Fastsim(_ByValues):
    """Kalker's FASTSIM (railsym.contact.fastsim) as a creep law: Coulomb's `friction` μ,
    the ellipse cut into `strips` lateral strips of `cells` cells (2..400 each).

    Called like the declared laws, law(creepage, normal_force, patch, *, speed,
    jacobian=True) -> CreepForces, with f11, f22, f23 and the semi-axes of the patch at the
    normal force (Hertz's scaling where the patch has a reference load); the speed is
    checked and not used (friction is constant). The spin moment is FASTSIM's own (the
    patch's creep_spin is not read). The Jacobian is by central differences (steps 1e-7 in
    ξx, ξy, 1e-7 / sqrt(a b) in φ, 1e-6 × N in N): the discrete forces are piecewise smooth
    (a kink where a cell passes between adhesion and slip), and where a kink falls within
    a step the difference averages the slopes on its two sides.

    FASTSIM has no generated code: it is offered for contact studies and the post-
    processing of flange forces (where the spin creepage is large), not for the
    nonlinear vehicle's time integration, which runs the declared laws' generated code
    and refuses this one (railsym.nonlinear.system.law_of)."""

    name = "fastsim"
    label = "FASTSIM"
    differentiable_at_zero = True

    def __init__(self, friction=None, *, strips=20, cells=20):
        if friction is None:
            raise ParameterError("the fastsim creep law needs friction=")
        self.values = {
            "friction": _in_domain(FRICTION_DOMAIN, friction),
            "strips": _grid_count("strips", strips),
            "cells": _grid_count("cells", cells),
        }

    def __call__(self, creepage, normal_force, patch, *, speed, jacobian=True):
        xi, load, _ = _checked_inputs(creepage, normal_force, speed, patch)
        shape = np.broadcast_shapes(xi.shape[1:], load.shape, patch.semi_axis_rolling.shape)
        xi = xi.reshape(3, *(1,) * (len(shape) + 1 - xi.ndim), *xi.shape[1:])
        xi = np.broadcast_to(xi, (3, *shape)).reshape(3, -1)
        load = np.broadcast_to(load, shape)
        forces = self._forces(xi, load, patch)
        derivative = self._jacobian(xi, load, patch) if jacobian else None
        return CreepForces(
            forces.reshape(3, *shape),
            None if derivative is None else derivative.reshape(3, 4, *shape),
        )

    def _forces(self, xi, load, patch):
        """FASTSIM's (Fx, Fy, Mz) (3, n) of the flattened creepages xi (3, n) at the loads
        (the patch's shape); zero where N = 0 (no ellipse)."""
        at_load = [np.broadcast_to(v, load.shape).ravel() for v in patch.at_load(load)]
        f11, f22, f23, _, a, b = at_load
        loaded = load.ravel() > 0
        safe = [np.where(loaded, v, 1.0) for v in (f11, f22, f23, a, b)]
        forces = fastsim.tangential_forces(
            xi,
            load.ravel(),
            safe[3:],
            fastsim.flexibilities(*safe),
            friction=self.friction,
            grid=(self.strips, self.cells),
        )
        return np.where(loaded, forces, 0.0)

    def _jacobian(self, xi, load, patch):
        """d(Fx, Fy, Mz) / d(ξx, ξy, φ, N) (3, 4, n) by central differences."""
        a, b = (np.broadcast_to(v, load.shape).ravel() for v in patch.at_load(load)[4:])
        columns = []
        for j, step in enumerate((1e-7, 1e-7, 1e-7 / np.sqrt(np.where(a > 0, a * b, 1.0)))):
            up, down = xi.copy(), xi.copy()
            up[j] += step
            down[j] -= step
            difference = self._forces(up, load, patch) - self._forces(down, load, patch)
            columns.append(difference / (2.0 * step))
        step = 1e-6 * np.maximum(load, 1.0)
        low = np.maximum(load - step, 0.0)
        difference = self._forces(xi, load + step, patch) - self._forces(xi, low, patch)
        columns.append(difference / (load + step - low).ravel())
        return np.stack(columns, axis=1)
