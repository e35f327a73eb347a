"""Creep-force laws: the tangential forces of n wheel-rail contacts from their creepages.

Every law is one small frozen object called the same way,

    law(creepage, normal_force, patch, *, speed, jacobian=True) -> CreepForces

with `creepage` of shape (3, ...) holding the longitudinal and lateral creepages ξx, ξy [1]
and the spin φ [1/m], the normal forces N [N] of shape (...), a ContactPatch of Kalker's
coefficients, and the speed V [m/s] (used by Polach's slip-velocity-dependent friction). The
result holds Fx, Fy [N] and the spin moment Mz [N m] of shape (3, ...) and their partial
derivatives with respect to (ξx, ξy, φ, N), shape (3, 4, ...) (None with jacobian=False).

Signs are those of railsym's linear model (generator/contact.py, README "Physics
conventions"): forces on the wheel oppose the creepage, Fx = -f11 ξx, Fy = -f22 ξy - f23 φ,
Mz = f23 ξy - f33 φ, Kalker's f11, f22, f23, f33 being railsym's creep_longitudinal,
creep_lateral, creep_lateral_spin and creep_spin.

Derivatives are exact to rounding: each law is written once, in operations that are
analytic in their arguments, and evaluated with a complex step in each of the four
variables at once (W. Squire & G. Trapp, SIAM Review 40 (1998) 110-112; J. R. R. A. Martins,
P. Sturdza & J. J. Alonso, ACM TOMS 29 (2003) 245-262): no subtraction, so no truncation or
cancellation error. Where a law has a kink (zero creepage, a switch of branch) the result is
the derivative of the branch taken, or at zero the one-sided partial derivative along +ξ.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np

from ..errors import ParameterError
from . import creep

#: Names of the creepages and of the four variables the Jacobian differentiates by
CREEPAGES = ("longitudinal", "lateral", "spin")
VARIABLES = (*CREEPAGES, "normal_force")
#: Imaginary step of the complex-step derivative; any tiny value is exact (no subtraction)
_STEP = 1e-30


def _checked(name, value, *, positive=False):
    """A float array, finite and >= 0 (> 0 with positive=True)."""
    out = np.asarray(value, dtype=float)
    bad = ~np.isfinite(out) | ((out <= 0) if positive else (out < 0))
    if np.any(bad):
        rule = "> 0" if positive else ">= 0"
        raise ParameterError(f"{name} must be finite and {rule}, got {np.ravel(out[bad])[0]!r}")
    return out


def _friction(value):
    try:
        mu = float(value)
    except (TypeError, ValueError):
        mu = float("nan")
    if not 0.0 < mu <= 1.0:
        raise ParameterError(f"friction coefficient must be in (0, 1], got {value!r}")
    return mu


def _ratio(numerator, denominator):
    """numerator/denominator, 0 where the denominator is exactly 0 (a zero creepage)."""
    zero = denominator == 0
    return np.where(zero, 0.0, numerator / np.where(zero, 1.0, denominator))


def _magnitude(x):
    """|x| written analytically (x times its sign) so that a complex step passes through;
    at x = 0 the sign of the step is taken: the derivative along +x."""
    if not np.iscomplexobj(x):
        return np.abs(x)
    return x * np.where(x.real != 0, np.sign(x.real), np.sign(x.imag))


def _exceeds(x, y):
    """x > y, and where the values tie, whether the step takes x past y (so a branch is
    chosen as the derivative along +step needs it)."""
    if not np.iscomplexobj(x):
        return x > y
    return (x.real > y.real) | ((x.real == y.real) & (x.imag > y.imag))


def _arctan_over(x):
    """arctan(x)/x, 1 at x = 0."""
    zero = x == 0
    return np.where(zero, 1.0, np.arctan(x) / np.where(zero, 1.0, x))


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

    def at_load(self, normal_force):
        """(f11, f22, f23, f33, a, b) at the given normal forces (complex-step safe)."""
        values = (
            self.creep_longitudinal,
            self.creep_lateral,
            self.creep_lateral_spin,
            self.creep_spin,
            self.semi_axis_rolling,
            self.semi_axis_lateral,
        )
        if self.reference_load is None:
            return values
        scale = normal_force / self.reference_load
        exponents = (2.0, 2.0, 3.0, 4.0, 1.0, 1.0)
        return tuple(v * scale ** (e / 3.0) for v, e in zip(values, exponents, strict=True))


@dataclass(frozen=True)
class CreepForces:
    """force: (Fx [N], Fy [N], Mz [N m]) along axis 0; jacobian[i, j]: d force[i] / d
    VARIABLES[j] (ξx, ξy, φ, N), or None when not asked for."""

    force: np.ndarray
    jacobian: np.ndarray | None = None


class CreepLaw:
    """The shared call: checks the inputs and differentiates the law's _forces."""

    #: The law's name as the command line spells it (creep_law(name)) and as a reader reads it.
    name = ""
    label = ""

    #: Whether the forces have a derivative at zero creepage (a Jacobian at rest, and so
    #: a Hopf point of the steady state): not Polach's (its docstring).
    differentiable_at_zero = True

    def __call__(self, creepage, normal_force, patch, *, speed, jacobian=True):
        xi, load, speed = _checked_inputs(creepage, normal_force, speed, patch)
        if not jacobian:
            return CreepForces(np.array(self._forces(xi[0], xi[1], xi[2], load, patch, speed)))
        batch = np.broadcast_shapes(xi.shape[1:], load.shape)
        stepped = np.empty((4, 4, *batch), dtype=complex)  # (variable, direction, ...)
        stepped[:3] = xi[:, None]
        stepped[3] = load
        stepped[_DIAGONAL, _DIAGONAL] += 1j * _STEP
        out = np.array(self._forces(*stepped, patch, speed))  # (output, direction, ...)
        return CreepForces(out[:, 0].real, out.imag / _STEP)

    def forces(self, creepage, normal_force, patch, *, speed):
        """(Fx, Fy, Mz) without input checks or derivatives, complex-step safe: for callers
        that differentiate through the law themselves (railsym.nonlinear) and have checked
        their inputs (normal forces >= 0)."""
        return self._forces(creepage[0], creepage[1], creepage[2], normal_force, patch, speed)

    def _forces(self, longitudinal, lateral, spin, load, patch, speed):
        raise NotImplementedError


_DIAGONAL = np.arange(4)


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


def _linear(creepage, coefficients):
    """Kalker's linear law in railsym's signs (generator/contact.py): F = -f ξ, for the
    creepages (longitudinal, lateral, spin) and coefficients (f11, f22, f23, f33)."""
    longitudinal, lateral, spin = creepage
    f11, f22, f23, f33 = coefficients
    return (
        -f11 * longitudinal,
        -f22 * lateral - f23 * spin,
        f23 * lateral - f33 * spin,
    )


@dataclass(frozen=True)
class KalkerLinear(CreepLaw):
    """Kalker's linear theory, the small-creepage limit without saturation (J. J. Kalker,
    On the rolling contact of two elastic bodies in the presence of dry friction, thesis,
    Delft 1967; coefficients of Kalker 1990, Table E.3). Equal to the linear model's creep
    terms; the normal force enters only through a patch with a reference_load."""

    name, label = "linear", "Kalker linear"

    def _forces(self, longitudinal, lateral, spin, load, patch, speed):
        f11, f22, f23, f33, _, _ = patch.at_load(load)
        return _linear((longitudinal, lateral, spin), (f11, f22, f23, f33))


@dataclass(frozen=True)
class ShenHedrickElkins(CreepLaw):
    """Z. Y. Shen, J. K. Hedrick & J. A. Elkins, A comparison of alternative creep force
    models for rail vehicle dynamic analysis, Proc. 8th IAVSD Symposium, Cambridge MA 1983
    (Swets & Zeitlinger 1984), 591-605: the linear force vector is scaled so that its
    magnitude follows the cubic of K. L. Johnson & P. J. Vermeulen (J. Appl. Mech. 31 (1964)
    338-340) and saturates at μN,

        F'/(μN) = u - u²/3 + u³/27 for u = |F_lin|/(μN) <= 3,   1 beyond,

    every component of the force multiplied by ε = F'/|F_lin|. The spin moment is scaled by
    the same ε here (railsym's choice: the saturation is stated for the force).
    friction: μ in (0, 1]."""

    name, label = "shen-hedrick-elkins", "Shen-Hedrick-Elkins"

    friction: float

    def __post_init__(self):
        object.__setattr__(self, "friction", _friction(self.friction))

    def _forces(self, longitudinal, lateral, spin, load, patch, speed):
        f11, f22, f23, f33, _, _ = patch.at_load(load)
        fx, fy, mz = _linear((longitudinal, lateral, spin), (f11, f22, f23, f33))
        loaded = load.real > 0
        u = np.sqrt(fx * fx + fy * fy) / (self.friction * np.where(loaded, load, 1.0))
        saturated = 1.0 / np.where(u.real <= 3.0, 1.0, u)  # used beyond u = 3 only
        scale = np.where(u.real <= 3.0, 1.0 - u / 3.0 + u * u / 27.0, saturated)
        scale = np.where(loaded, scale, 0.0)
        return scale * fx, scale * fy, scale * mz


#: Polach's recommended parameters for dry and wet rail (O. Polach, Wear 258 (2005)
#: 992-1000, table of parameters for typical wheel-rail contact conditions): μ0, kA, kS,
#: A = μ∞/μ0 and B [s/m]. The paper was not at hand here: the values are the table's as
#: quoted from memory, and Open Rails' lines (see Polach) pass exactly through both sets.
POLACH_SURFACES = {
    "dry": {
        "friction": 0.55,
        "adhesion_reduction": 1.00,
        "slip_reduction": 0.40,
        "friction_ratio": 0.40,
        "friction_decay": 0.60,
    },
    "wet": {
        "friction": 0.30,
        "adhesion_reduction": 0.30,
        "slip_reduction": 0.10,
        "friction_ratio": 0.40,
        "friction_decay": 0.20,
    },
}


@dataclass(frozen=True)
class Polach(CreepLaw):
    """O. Polach's creep forces: A fast wheel-rail forces calculation computer code, Vehicle
    System Dynamics 33 suppl. (1999) 728-739, extended in Creep forces in simulations of
    traction vehicles running on adhesion limit, Wear 258 (2005) 992-1000.

    With the creepage s = |(ξx, ξy)|, the spin-corrected lateral creepage s_yC = ξy + φ a
    where that is larger in magnitude than ξy (else ξy), s_C = |(ξx, s_yC)| and friction
    falling with the slip velocity w = V s_C, μ = μ0 [(1 - A) exp(-B w) + A] (2005):

        ε = G π a b c_jj s_C / (4 N μ),  c_jj = |(c11 ξx, c22 ξy)| / s     (1999)
        F = (2 N μ / π) [kA ε / (1 + (kA ε)²) + arctan(kS ε)]              (2005)
        Fx = -F ξx / s_C,  Fy = -F ξy / s_C - F_yS

    and the lateral force of spin (1999) F_yS = (9/16) a N μ (-K_M) k_s φ / s_C,
    k_s = 1 + 6.3 (1 - exp(-a/b)), ε_M = (8/3) G b sqrt(a b) c23 |s_yC| / (N μ k_s), with
    -K_M = -|ε_M| (δ³/3 - δ²/2 + 1/6) + sqrt((1 - δ²)³)/3, δ = (ε_M² - 1)/(ε_M² + 1) (Polach's
    K_M, in his signs, where forces point along the creepage), which is identically
    (2/3) ε_M / (1 + ε_M²)², the form used here (no cancellation near δ = ±1).
    G a b c11 = f11, G a b c22 = f22 and G b sqrt(a b) c23 = f23 / a, so the patch's
    coefficients suffice. Polach gives no spin moment: Mz is the linear one scaled by the
    reduction F / (G a b c_jj s_C) of the force (railsym's choice, as for Shen et al.).

    What was checked (the papers themselves were not at hand): two open-source codes, a
    Cython translation of Polach's 1999 FORTRAN listing (L. Baruffaldi, 2024) and a Python
    code of the 2005 model (2025), agree on F, F_yS, K_M and k_s and on ε but for its
    creepage (the listing's s_C, used here; the 2005 code's s). They differ on the s_yC
    test: the 2005 code's (spin enlarges the lateral creepage only when it adds to it) is
    used; the translation's reversed test would let spin shrink it, taken for a slip. The
    adhesion term kA ε / (1 + (kA ε)²) is the 2005 code's, the 1999 term ε / (1 + ε²) with
    the stress gradient ε reduced to kA ε; Open Rails (Axle.cs, which cites Polach 2005)
    writes kA ε / (1 + kA ε²), a different function. Open Rails' parameters linear in μ0
    (A = 0.4, B = 1.6 μ0 - 0.28, kA = 2.8 μ0 - 0.54, kS = 1.2 μ0 - 0.26, floored at the wet
    values) are the straight lines through Polach's dry (μ0 = 0.55) and wet (μ0 = 0.30)
    sets, an interpolation of Open Rails', not the paper's; they are not used.

    At small creepage F = (kA + kS)/2 G a b c_jj s: Kalker's linear law for kA = kS = 1 along
    ξx or ξy, reduced by (kA + kS)/2 with the published sets (Polach's reduction of Kalker's
    coefficient), and with c_jj between c11 and c22 for combined creepage. Polach requires
    kS <= kA <= 1; then |F| <= μN without spin. With spin, F_yS can carry the resultant past
    μN (found up to 1.17 μN for a/b = 8 on the wet set); railsym then scales (Fx, Fy) down
    to μN, Coulomb's bound on the tangential force (its addition, not Polach's).

    Not differentiable at zero creepage: c_jj follows the creepage's direction, so the
    lateral force's slope is (kA + kS)/2 f22 at zero creepage and (kA + kS)/2 f11 beside
    a longitudinal creepage however small (1e-9 and 1e-6: tested). The steady state has no
    Jacobian, and no Hopf point: manchester1's small cycles stand at 293.5 km/h at every
    amplitude to 0.02 mm, where the crossing of the slopes along the axes lies at 280.2
    km/h (README)."""

    name, label = "polach", "Polach"
    differentiable_at_zero = False

    friction: float
    adhesion_reduction: float = 1.0
    slip_reduction: float = 1.0
    friction_ratio: float = 1.0
    friction_decay: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "friction", _friction(self.friction))
        ka, ks = self.adhesion_reduction, self.slip_reduction
        if not (0.0 < ks <= ka <= 1.0):
            raise ParameterError(
                f"Polach needs 0 < slip_reduction kS <= adhesion_reduction kA <= 1, got "
                f"kS={ks!r}, kA={ka!r}"
            )
        if not (0.0 < self.friction_ratio <= 1.0):
            raise ParameterError(
                f"friction_ratio A = mu_inf/mu0 must be in (0, 1], got {self.friction_ratio!r}"
            )
        if not (np.isfinite(self.friction_decay) and self.friction_decay >= 0.0):
            raise ParameterError(f"friction_decay B must be >= 0 s/m, got {self.friction_decay!r}")

    @classmethod
    def for_surface(cls, surface, *, friction=None):
        """Polach's published set for "dry" or "wet" rail; friction replaces its μ0."""
        if surface not in POLACH_SURFACES:
            raise ParameterError(
                f"unknown surface {surface!r} for the Polach law; choose dry or wet"
            )
        values = dict(POLACH_SURFACES[surface])
        if friction is not None:
            values["friction"] = friction
        return cls(**values)

    def _forces(self, longitudinal, lateral, spin, load, patch, speed):
        # an unloaded contact (a lifted wheel) has no ellipse: its forces are 0 below, and
        # a unit load keeps a/b finite on the way (a patch following Hertz has a = b = 0)
        loaded = load.real > 0
        f11, f22, f23, f33, a, b = patch.at_load(np.where(loaded, load, 1.0))
        with_spin = lateral + spin * a
        corrected = np.where(
            _exceeds(_magnitude(with_spin), _magnitude(lateral)), with_spin, lateral
        )
        s = np.sqrt(longitudinal * longitudinal + lateral * lateral)
        s_c = np.sqrt(longitudinal * longitudinal + corrected * corrected)
        mu = self.friction * (
            (1.0 - self.friction_ratio) * np.exp(-self.friction_decay * speed * s_c)
            + self.friction_ratio
        )
        coulomb = mu * np.where(loaded, load, 1.0)  # μN
        stiffness = np.sqrt((f11 * _ratio(longitudinal, s)) ** 2 + (f22 * _ratio(lateral, s)) ** 2)
        eps = np.pi * stiffness * s_c / (4.0 * coulomb)
        ka, ks = self.adhesion_reduction, self.slip_reduction
        reduction = 0.5 * (
            ka / (1.0 + (ka * eps) ** 2) + ks * _arctan_over(ks * eps)
        )  # F/(Gab c_jj s_C)
        spin_factor = 1.0 + 6.3 * (1.0 - np.exp(-a / b))
        eps_m = 8.0 / 3.0 * f23 * _magnitude(corrected) / (a * spin_factor * coulomb)
        k_m = 2.0 / 3.0 * eps_m / (1.0 + eps_m * eps_m) ** 2
        spin_force = 9.0 / 16.0 * a * coulomb * k_m * spin_factor * _ratio(spin, s_c)
        fx = -reduction * stiffness * longitudinal
        fy = -(reduction * stiffness * lateral + spin_force)
        # Coulomb: |(Fx, Fy)| <= μN; only the spin force can carry Polach's sum past it
        magnitude = np.sqrt(fx * fx + fy * fy)
        limit = np.where(magnitude.real > coulomb.real, _ratio(coulomb, magnitude), 1.0)
        limit = np.where(loaded, limit, 0.0)
        return (
            limit * fx,
            limit * fy,
            np.where(loaded, reduction, 0.0) * (f23 * lateral - f33 * spin),
        )


def _linear_law(friction=None):
    if friction is not None:
        _friction(friction)  # checked, but the linear law does not saturate
    return KalkerLinear()


def _shen_hedrick_elkins(friction=None):
    if friction is None:
        raise ParameterError("the shen-hedrick-elkins creep law needs friction=")
    return ShenHedrickElkins(friction=friction)


def _polach(surface="dry", friction=None):
    return Polach.for_surface(surface, friction=friction)


_LAWS = {
    "linear": (_linear_law, {"friction"}),
    "shen-hedrick-elkins": (_shen_hedrick_elkins, {"friction"}),
    "polach": (_polach, {"friction", "surface"}),
}


def creep_law(name, **options):
    """The creep law called `name` (linear, shen-hedrick-elkins, polach) with its options:
    friction= (μ, or μ0 of Polach, in (0, 1]; the linear law checks it and does not use it)
    and, for polach, surface="dry" or "wet" (Polach 2005's sets; default dry)."""
    if name not in _LAWS:
        raise ParameterError(f"unknown creep law {name!r}; choose from {', '.join(_LAWS)}")
    build, allowed = _LAWS[name]
    unknown = sorted(set(options) - allowed)
    if unknown:
        raise ParameterError(
            f"creep law {name!r} takes {', '.join(sorted(allowed))}, not {', '.join(unknown)}"
        )
    return build(**options)
