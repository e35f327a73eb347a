"""Validation: a wheelset held to ground by a lateral spring and a yaw spring.

Lateral and yaw only, no gravitational stiffness, no spin creep: the textbook model of
a wheelset in a rigid bogie (Wickens), stable up to a finite critical speed.
"""

from ..blocks import GROUND
from ..model import Model, parameter_table
from .common import wheel_geometry, wheel_pair

PARAMETERS = parameter_table(
    r"""
    name                         unit     kind       symbol
    wheelset_mass                kg       mass       m_w
        wheelset mass
    wheelset_yaw_inertia         kg*m^2   inertia    I_{wz}
        wheelset yaw moment of inertia
    restraint_lateral_stiffness  N/m      stiffness  k_y
        lateral spring to ground
    restraint_yaw_stiffness      N*m/rad  stiffness  k_\psi
        yaw spring to ground
    """
)


def build() -> Model:
    m = Model(
        name="wheelset_restrained",
        title="Wheelset restrained by lateral and yaw springs",
        description="A single wheelset on rigid track, held to ground by a lateral and a yaw "
        "spring.",
        default_parameter_set="wheelset_restrained_textbook",
    )
    p = m.declare(PARAMETERS)
    wheel = wheel_geometry(m, profiles=False)
    ws = m.body(
        name="wheelset",
        label="wheelset",
        group="wheelset",
        mass=p.wheelset_mass,
        inertia=(0, 0, p.wheelset_yaw_inertia),
        position=(0, 0, wheel.rolling_radius),
        dofs=("y", "yaw"),
    )
    m.spring_damper(
        name="lateral_restraint",
        body_a=ws,
        body_b=GROUND,
        at=(0, 0, wheel.rolling_radius),
        direction="y",
        stiffness=p.restraint_lateral_stiffness,
        stage="restraint",
    )
    m.torsion(
        name="yaw_restraint",
        body_a=ws,
        body_b=GROUND,
        dof="yaw",
        stiffness=p.restraint_yaw_stiffness,
        stage="restraint",
    )
    wheel_pair(m, ws, axle_x=0, wheel=wheel, gravitational_stiffness=False, spin_creep=False)
    return m
