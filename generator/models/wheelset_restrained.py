"""Validation: a wheelset held to ground by a lateral spring and a yaw spring.

Lateral and yaw only, no gravitational stiffness, no spin creep: the textbook model of
a wheelset in a rigid bogie (Wickens), stable up to a finite critical speed.
"""

from ..blocks import GROUND
from ..model import Model
from .common import wheel_geometry, wheel_pair


def build() -> Model:
    m = Model(
        "wheelset_restrained",
        "Wheelset restrained by lateral and yaw springs",
        "A single wheelset on rigid track, held to ground by a lateral and a yaw spring.",
        default_parameter_set="wheelset_restrained_textbook",
    )
    mass = m.parameter("wheelset_mass", "kg", "wheelset mass", "mass", "m_w")
    yaw = m.parameter(
        "wheelset_yaw_inertia", "kg*m^2", "wheelset yaw moment of inertia", "inertia", "I_{wz}"
    )
    k_y = m.parameter(
        "restraint_lateral_stiffness", "N/m", "lateral spring to ground", "stiffness", "k_y"
    )
    k_psi = m.parameter(
        "restraint_yaw_stiffness", "N*m/rad", "yaw spring to ground", "stiffness", r"k_\psi"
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
    m.spring_damper(
        "lateral_restraint",
        ws,
        GROUND,
        at=(0, 0, wheel.rolling_radius),
        direction="y",
        stiffness=k_y,
        stage="restraint",
    )
    m.torsion("yaw_restraint", ws, GROUND, dof="yaw", stiffness=k_psi, stage="restraint")
    wheel_pair(m, ws, axle_x=0, wheel=wheel, gravitational_stiffness=False, spin_creep=False)
    return m
