"""Validation: a free wheelset, lateral and yaw only (Klingel's kinematic oscillation).

No suspension, no gravitational stiffness, no spin creep: the textbook simplification
whose low-speed eigenvalue tends to V sqrt(lambda / (r0 l0)) (Klingel wavelength). The
axle load does not enter the linear model (no gravitational stiffness); the nonlinear
vehicle's saturating creep laws take their friction limit mu N from it.
"""

from ..model import Model
from .common import wheel_geometry, wheel_pair


def build() -> Model:
    m = Model(
        "wheelset_free",
        "Free wheelset (lateral, yaw)",
        "A single wheelset on rigid track, no restraint: Klingel's kinematic oscillation.",
        default_parameter_set="wheelset_textbook",
    )
    mass = m.parameter("wheelset_mass", "kg", "wheelset mass", "mass", "m_w")
    yaw = m.parameter(
        "wheelset_yaw_inertia", "kg*m^2", "wheelset yaw moment of inertia", "inertia", "I_{wz}"
    )
    load = m.parameter(
        "axle_load", "N", "total vertical load on the axle (both wheels)", "load", "W"
    )
    wheel = wheel_geometry(m, profiles=False)
    ws = m.body(
        "wheelset",
        "wheelset",
        "wheelset",
        mass=mass,
        inertia=(0, 0, yaw),
        position=(0, 0, wheel.rolling_radius),
        dofs=("y", "yaw"),
    )
    wheel_pair(
        m,
        ws,
        axle_x=0,
        wheel=wheel,
        wheel_load=load / 2,
        gravitational_stiffness=False,
        spin_creep=False,
    )
    return m
