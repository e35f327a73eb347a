"""Validation: a rigid two-axle bogie (two wheelsets held rigidly in one frame).

Lateral and yaw of the whole bogie, no gravitational stiffness, no spin creep: its
kinematic wavelength is 2 pi sqrt((r0 l0 / lambda)(1 + a^2 / l0^2)) for equal creep
coefficients (Wickens).
"""

from ..model import Model, parameter_table
from .common import wheel_geometry, wheel_pair

PARAMETERS = parameter_table(
    """
    name               unit    kind     symbol
    bogie_mass         kg      mass     m_b
        mass of frame and both wheelsets
    bogie_yaw_inertia  kg*m^2  inertia  I_{bz}
        yaw moment of inertia of frame and both wheelsets
    semi_wheelbase     m       length   a
        half the wheelbase
    """
)


def build() -> Model:
    m = Model(
        name="bogie_rigid",
        title="Rigid two-axle bogie (lateral, yaw)",
        description="Two wheelsets held rigidly in one frame on rigid track.",
        default_parameter_set="bogie_rigid_textbook",
    )
    p = m.declare(PARAMETERS)
    wheel = wheel_geometry(m, profiles=False)
    bogie = m.body(
        name="bogie",
        label="bogie",
        group="bogie_frame",
        mass=p.bogie_mass,
        inertia=(0, 0, p.bogie_yaw_inertia),
        position=(0, 0, wheel.rolling_radius),
        dofs=("y", "yaw"),
    )
    for sign, axle in ((1, "leading_axle"), (-1, "trailing_axle")):
        wheel_pair(
            m,
            bogie,
            axle_x=sign * p.semi_wheelbase,
            wheel=wheel,
            gravitational_stiffness=False,
            spin_creep=False,
            prefix=axle,
        )
    return m
