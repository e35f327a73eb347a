"""The wheel-rail forces of every contact from its axle's pose and rates: normal force
from the track spring under the wheel, creepages from the actual rolling radius and
contact position, creep forces by the chosen law, and their generalised forces conjugate
to the axle pose zeta = (X, Y, Z, roll, yaw) (generator/nonlinear_contact.py).

Per contact (side s = +1 left, -1 right; the channels of railsym.nonlinear.geometry at
the axle's lateral position Y):

- gap g (geometry module) and its gradient, the geometry read at the axle's lateral
  position relative to its wheel's rail, Y - xi_l (xi_l the rail's lateral irregularity:
  alignment and half the gauge deviation); the vertical wheel-rail force
  N = N0 - k_v (g - xi_v) - c_v (g' - xi_v'), the linear model's track spring and damper
  under the wheel (layers in series, the rail layer including the linearised Hertz
  stiffness; generator/contact.py) carrying the static wheel load N0 at rest, against
  the rail's vertical irregularity xi_v. A wheel lifts where N falls to 0 (no tension: N is
  clipped at 0, and the simulation stops there). Its generalised force N dg/dzeta is
  the normal force's work: dg/dY = -s tan(gamma) at rest gives its lateral component,
  tan(gamma) N, the flange force on a steep flange. A contact the linear model gives no
  gravitational stiffness (the rigid-track textbook wheelsets) has N = N0 and no work.
- the velocity of the wheel's material point at the contact,
  v = (V + X', Y', Z') + (w + Omega R e_y) x (R a), with R = Rz(yaw) Rx(roll), the axle's
  angular velocity w = (roll' cos(yaw), roll' sin(yaw), yaw'), the spin Omega = V / r0
  (r0 the nominal rolling radius) and the contact point a = (r sin(theta), s p,
  -r cos(theta)) in axle axes (geometry module: rolling radius r, lateral position p,
  lead theta).
- creepages as the linear model defines them (docs/physics.md), here exact:
  xi_x = v_x / V, xi_y = v_y / V along the track's x and y, spin = w . R e_z / V =
  yaw' cos(roll) / V (0 for a contact without spin creep); creep forces Fx, Fy (along the
  track's x, y) and the spin moment Mz (about the axle's z) from the creep law
  (railsym.contact.creep_laws) with the normal force N, Kalker's coefficients of the
  model at the static load following Hertz at other loads (ContactPatch with
  reference_load N0: f11, f22 ~ N^(2/3), f23 ~ N, f33 ~ N^(4/3)). The creep forces lie in
  the track plane as in the linear model: at flange contact the contact plane is steep,
  and the vertical component of the lateral creep force there is not represented.
- two-point contact (a geometry of two points per wheel, geometry.two_point): each wheel
  touches its rail at its tread point, as above, and at its flange point, resolved in
  its own contact plane: the creep law reads the load along its normal N / cos(gamma),
  its lateral creepage and force lie along the plane's lateral direction (the force's
  vertical part s sin(gamma) Fy is what Nadal's limit weighs) and its spin takes the
  rolling spin's part -s sin(gamma) / r. The wheel's load is shared by the penetration
  of each point into its own linearised Hertz spring (stiffness k_H along its normal,
  from Hertz at the static load), over the rail layers both press on together: the
  single point's track spring k_v is that Hertz spring in series with the rail layers,
  so a point carries load only within its Hertz approach (about 0.05 mm) of touching,
  and with the flange clear the tread point is the single point exactly. The formulas:
  generator/wheel_rail.py (two_point_contact).
- generalised forces: Q = (Fx, Fy, 0, (e_roll x R a) . F, (e_z x R a) . F + Mz cos(roll))
  + N (0, dg/dY, 1, dg/droll, dg/dyaw), e_roll = (cos(yaw), sin(yaw), 0), by virtual
  work with the partial velocities of v (Kane's method).

The formulas are written once, in the generator (generator/wheel_rail.py, the creep laws
in generator/creep_laws.py), and emitted with their exact Jacobian (symbolic, by pose,
rates and rail) to generated/wheel_rail.py, which this module calls, and to .c, which the
compiled right-hand side calls: this module only stacks the contacts' constants, reads
the geometry's channels (railsym.nonlinear.geometry) and names the outputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..contact.creep import kalker_c, shear_modulus
from ..contact.creep_laws import ContactPatch
from ..errors import ParameterError
from ..vehicle.generated import wheel_rail

#: Steel of wheel and rail: the values the bundled parameter sets' creep coefficients
#: were worked out with (icf_gs_loaded: Young's modulus 2.1e11 Pa, Poisson's ratio 0.3;
#: K. L. Johnson, Contact Mechanics 1985, ch. 4). Only Polach's spin terms use them,
#: through the contact ellipse implied by the coefficients (semi_axes).
YOUNGS_MODULUS = 2.1e11
POISSON_RATIO = 0.3
POSE = 5
#: A wheel's rail channels (generator/wheel_rail.py RAIL): its irregularity (vertical,
#: its rate, lateral, its rate) and the turn rate of its track frame (a curve).
RAIL = len(wheel_rail().RAIL)
#: Columns of a contact's Jacobian: pose, rates and the rail channels under the wheel.
INPUTS = 2 * POSE + RAIL


@dataclass(frozen=True)
class ContactState:
    """What the forces of every contact are, arrays (..., contacts): `load` the
    generalised forces conjugate to the pose (..., contacts, 5)."""

    load: np.ndarray
    normal: np.ndarray  # N [N], the vertical wheel force (clipped at 0)
    normal_unclipped: np.ndarray
    lateral: np.ndarray  # lateral force of the rail on the wheel along track y [N]
    creepage: np.ndarray  # (3, ..., contacts): xi_x, xi_y, spin [1, 1, 1/m]
    creep: np.ndarray  # (3, ..., contacts): Fx, Fy [N], Mz [N m]
    contact_angle: np.ndarray  # [rad]
    #: a wheel on two points: (tread, flange), each a ContactState without its own load
    #: (None); the wheel's then has the points' forces summed, normal their vertical
    #: forces, and the creepages and contact angle of its more loaded point
    points: tuple = ()

    @classmethod
    def of(cls, out, *, names=None, prefix=""):
        """From the generated outputs (..., contacts, OUTPUTS), or a point's (`prefix`)
        among a two-point contact's (`names` TWO_POINT_OUTPUTS)."""
        column = {name: k for k, name in enumerate(names or wheel_rail().OUTPUTS)}

        def at(name):
            return out[..., column[prefix + name]]

        three = ("longitudinal", "lateral", "spin")
        return cls(
            load=None if prefix else out[..., :POSE],
            normal=at("vertical" if prefix else "normal"),
            normal_unclipped=at("normal_unclipped"),
            lateral=at("lateral"),
            creepage=np.stack([at(f"creepage_{k}") for k in three]),
            creep=np.stack([at(f"creep_{k}") for k in three]),
            contact_angle=at("contact_angle"),
        )

    @classmethod
    def of_two_points(cls, out):
        """A wheel's state from a two-point contact's outputs (..., contacts,
        TWO_POINT_OUTPUTS)."""
        names = wheel_rail().TWO_POINT_OUTPUTS
        tread, flange = (cls.of(out, names=names, prefix=p) for p in ("tread_", "flange_"))
        heavier = flange.normal > tread.normal

        def pick(a, b):
            return np.where(heavier, b, a)

        return cls(
            load=out[..., :POSE],
            normal=tread.normal + flange.normal,
            normal_unclipped=out[..., names.index("normal_unclipped")],
            lateral=tread.lateral + flange.lateral,
            creepage=pick(tread.creepage, flange.creepage),
            creep=pick(tread.creep, flange.creep),
            contact_angle=pick(tread.contact_angle, flange.contact_angle),
            points=(tread, flange),
        )


def semi_axes(longitudinal, lateral, *, youngs_modulus=YOUNGS_MODULUS, poisson_ratio=POISSON_RATIO):
    """Semi-axes (a, b) [m] of the contact ellipse whose Kalker coefficients are f11 =
    G a b C11 and f22 = G a b C22 (Kalker 1990, Table E.3, bundled): C11/C22 falls
    monotonically with a/b, so f11/f22 gives a/b (bisection, ends of the table at most)
    and f22 / (G C22) gives a b."""
    f11, f22 = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (longitudinal, lateral))
    if np.any(~(f11 > 0)) or np.any(~(f22 > 0)):
        raise ParameterError("creep coefficients f11 and f22 must be > 0 for a contact ellipse")
    g = shear_modulus(youngs_modulus, poisson_ratio)
    out = []
    for x11, x22 in zip(f11, f22, strict=True):
        low, high = np.log(0.1), np.log(10.0)
        for _ in range(60):
            mid = 0.5 * (low + high)
            c11, c22, _ = kalker_c(np.exp(mid), 1.0, poisson_ratio)
            low, high = (mid, high) if c11 / c22 > x11 / x22 else (low, mid)
        ratio = np.exp(0.5 * (low + high))
        product = x22 / (g * kalker_c(ratio, 1.0, poisson_ratio)[1])
        out.append((np.sqrt(product * ratio), np.sqrt(product / ratio)))
    a, b = np.array(out).T
    return a, b


class Contacts:
    """The contacts of one vehicle: their constants, flags and geometry, and the law."""

    def __init__(self, constants, flags, geometry, law, *, hertz=None):
        """`hertz` (contacts, 2): each wheel's tread and flange Hertz stiffness [N/m]
        where `geometry` has two points per wheel (geometry.two_point), else None."""
        c = np.asarray(constants, dtype=float)
        self.hertz = None if hertz is None else np.asarray(hertz, dtype=float)
        self.side = np.asarray(flags["side"], dtype=float)
        self.gravitational = np.asarray(flags["gravitational"], dtype=bool)
        self.spin_creep = np.asarray(flags["spin_creep"], dtype=float)
        self.rolling_radius = c[:, 1]
        self.static_load = c[:, 4]
        self.track_stiffness, self.track_damping = c[:, 5], c[:, 6]
        self.geometry, self.law = geometry, law
        self.patch = _patch(c)
        self.constants = self._stacked()
        self.parameters = law.vector()
        family = wheel_rail().CONTACT if self.hertz is None else wheel_rail().TWO_POINT
        self._evaluate, self._jacobian = family[law.name]

    @property
    def range_m(self):
        """(low, high) shift [m] of each wheel's geometry, shape (contacts, 2): where all
        its points have channels."""
        per_point = self.geometry.range_m.reshape(self.points, len(self.side), 2)
        return np.stack([per_point[..., 0].max(axis=0), per_point[..., 1].min(axis=0)], axis=-1)

    def outside(self, shift):
        """Where a wheel's shift [m] (..., contacts) lies beyond its geometry."""
        return (shift < self.range_m[:, 0]) | (shift > self.range_m[:, 1])

    @property
    def points(self) -> int:
        """Contact points per wheel (1, or 2 with a tread and a flange point)."""
        return 1 if self.hertz is None else 2

    def _stacked(self):
        """Per contact the generated code's CONSTANTS, (contacts, k)."""
        p = self.patch
        columns = {
            "side": self.side,
            "gravitational": self.gravitational.astype(float),
            "spin_creep": self.spin_creep,
            "rolling_radius": self.rolling_radius,
            "static_load": self.static_load,
            "track_stiffness": self.track_stiffness,
            "track_damping": self.track_damping,
            "f11": p.creep_longitudinal,
            "f22": p.creep_lateral,
            "f23": p.creep_lateral_spin,
            "f33": p.creep_spin,
            "semi_a": p.semi_axis_rolling,
            "semi_b": p.semi_axis_lateral,
            "hertz": np.full(self.side.shape, float(p.reference_load is not None)),
        }
        names = wheel_rail().CONSTANTS
        if self.hertz is not None:
            names = wheel_rail().TWO_POINT_CONSTANTS
            columns["hertz_stiffness_tread"] = self.hertz[:, 0]
            columns["hertz_stiffness_flange"] = self.hertz[:, 1]
        return np.stack([columns[name] for name in names], axis=1)

    def _arguments(self, pose, rates, speed, rail):
        """The generated code's arguments; `rail` a tuple of up to RAIL channels (the
        irregularity's four, then the turn rate), the ones left out zero."""
        channels = np.zeros(pose.shape[:-1] + (RAIL,))
        for k, channel in enumerate(rail or ()):
            channels[..., k] = channel
        rail = channels
        shift = pose[..., 1] - rail[..., 2]
        if self.hertz is None:
            value, first, second = self.geometry.evaluate(shift)
        else:  # each wheel's tread channels, then its flange's
            count = shift.shape[-1]
            both = self.geometry.evaluate(np.concatenate([shift, shift], axis=-1))
            value, first, second = (
                np.concatenate([a[..., :count, :], a[..., count:, :]], axis=-1) for a in both
            )
        return (pose, rates, rail, value, first, second, self.constants, speed, self.parameters)

    def evaluate(self, pose, rates, speed, rail=None):
        """ContactState at poses and rates (..., contacts, 5), with each wheel's rail
        channels (vertical, its rate, lateral, its rate, the frame's turn rate; each
        (..., contacts)) or None (the nominal straight track)."""
        out = self._evaluate(*self._arguments(pose, rates, speed, rail))
        return ContactState.of(out) if self.hertz is None else ContactState.of_two_points(out)

    def gap(self, pose):
        """(g, (dg/dY, dg/droll, dg/dyaw)) of every wheel (its tread point) over its
        nominal rail at poses (..., contacts, 5): the gap the normal force N = N0 - k_v g
        reads at rest."""
        out = self._evaluate(*self._arguments(pose, np.zeros_like(pose), 1.0, None))
        names = wheel_rail().OUTPUTS if self.hertz is None else wheel_rail().TWO_POINT_OUTPUTS
        prefix = "" if self.hertz is None else "tread_"
        column = {name: k for k, name in enumerate(names)}
        gap, *grad = (out[..., column[prefix + n]] for n in ("gap", "gap_y", "gap_roll", "gap_yaw"))
        return gap, tuple(grad)

    def jacobian(self, pose, rates, speed, rail=None, *, with_rail=False):
        """d load / d (pose, rates): (..., contacts, 5, 10), exact (generated; every
        contact depends on its own pose, rates and rail only); with_rail, by the rail's
        channels too (..., contacts, 5, INPUTS)."""
        _, jacobian = self._jacobian(*self._arguments(pose, rates, speed, rail))
        return jacobian if with_rail else jacobian[..., : 2 * POSE]


def _patch(constants):
    """Kalker's coefficients of each contact at its static load (following Hertz with
    the load where the model declares one), with the ellipse they imply (unit semi-axes
    where the coefficients vanish: a creep-free test model; only Polach reads them)."""
    f11, f22, f23, f33 = constants[:, 7], constants[:, 8], constants[:, 9], constants[:, 10]
    load = constants[:, 4]
    creeping = (f11 > 0) & (f22 > 0)
    a, b = np.ones_like(f11), np.ones_like(f11)
    if creeping.any():
        a[creeping], b[creeping] = semi_axes(f11[creeping], f22[creeping])
    return ContactPatch(
        creep_longitudinal=np.maximum(f11, 1e-300),
        creep_lateral=np.maximum(f22, 1e-300),
        creep_lateral_spin=np.maximum(f23, 1e-300),
        creep_spin=f33,
        semi_axis_rolling=a,
        semi_axis_lateral=b,
        reference_load=load if np.all(load > 0) else None,
    )
