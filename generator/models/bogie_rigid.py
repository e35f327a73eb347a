"""Validation: a rigid two-axle bogie (two wheelsets held rigidly in one frame).

Lateral and yaw of the whole bogie, no gravitational stiffness, no spin creep: its
kinematic wavelength is 2 pi sqrt((r0 l0 / lambda)(1 + a^2 / l0^2)) for equal creep
coefficients (Wickens).
"""

from ..model import Model
from .common import wheel_geometry, wheel_pair


def build() -> Model:
    m = Model(
        "bogie_rigid",
        "Rigid two-axle bogie (lateral, yaw)",
        "Two wheelsets held rigidly in one frame on rigid track.",
        default_parameter_set="bogie_rigid_textbook",
    )
    mass = m.parameter("bogie_mass", "kg", "mass of frame and both wheelsets", "mass", "m_b")
    yaw = m.parameter(
        "bogie_yaw_inertia",
        "kg*m^2",
        "yaw moment of inertia of frame and both wheelsets",
        "inertia",
        "I_{bz}",
    )
    a = m.parameter("semi_wheelbase", "m", "half the wheelbase", "length", "a")
    wheel = wheel_geometry(m, profiles=False)
    bogie = m.body(
        "bogie",
        "bogie",
        "bogie_frame",
        mass=mass,
        inertia=(0, 0, yaw),
        position=(0, 0, wheel.rolling_radius),
        dofs=("y", "yaw"),
    )
    for sign, axle in ((1, "leading_axle"), (-1, "trailing_axle")):
        wheel_pair(
            m,
            bogie,
            axle_x=sign * a,
            wheel=wheel,
            gravitational_stiffness=False,
            spin_creep=False,
            prefix=axle,
        )
    return m
