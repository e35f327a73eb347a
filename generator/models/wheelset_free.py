"""Validation: a free wheelset, lateral and yaw only (Klingel's kinematic oscillation).

No suspension, no gravitational stiffness, no spin creep: the textbook simplification
whose low-speed eigenvalue tends to V sqrt(lambda / (r0 l0)) (Klingel wavelength). The
axle load does not enter the linear model (no gravitational stiffness); the nonlinear
vehicle's saturating creep laws take their friction limit mu N from it.
"""

from ..model import Model, parameter_table
from .common import wheel_geometry, wheel_pair

PARAMETERS = parameter_table(
    """
    name                  unit    kind     symbol
    wheelset_mass         kg      mass     m_w
        wheelset mass
    wheelset_yaw_inertia  kg*m^2  inertia  I_{wz}
        wheelset yaw moment of inertia
    axle_load             N       load     W
        total vertical load on the axle (both wheels)
    """
)


def build() -> Model:
    m = Model(
        name="wheelset_free",
        title="Free wheelset (lateral, yaw)",
        description="A single wheelset on rigid track, no restraint: Klingel's kinematic "
        "oscillation.",
        default_parameter_set="wheelset_textbook",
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
    wheel_pair(
        m,
        ws,
        axle_x=0,
        wheel=wheel,
        wheel_load=p.axle_load / 2,
        gravitational_stiffness=False,
        spin_creep=False,
    )
    return m
