"""Validation: a wheelset with conical wheels on knife-edge rails (gravitational stiffness).

Lateral, vertical, roll and yaw, on very stiff vertical rail supports that stand in for
rigid knife-edge rails. Condensing out vertical and roll gives the lateral and yaw
gravitational stiffness of the closed forms (per unit axle load).
"""

from ..blocks import TrackSupport
from ..model import Model, parameter_table
from .common import wheel_geometry, wheel_pair

PARAMETERS = parameter_table(
    """
    name                    unit    kind             symbol
    wheelset_mass           kg      mass             m_w
        wheelset mass
    wheelset_roll_inertia   kg*m^2  inertia          I_{wx}
        wheelset roll moment of inertia
    wheelset_spin_inertia   kg*m^2  inertia          I_{wy}
        wheelset spin moment of inertia
    wheelset_yaw_inertia    kg*m^2  inertia          I_{wz}
        wheelset yaw moment of inertia
    axle_load               N       load             W
        total vertical load on the axle (both wheels)
    rail_support_stiffness  N/m     track_stiffness  k_r
        vertical stiffness under each rail head (large: rigid rails)
    """
)


def build() -> Model:
    m = Model(
        name="wheelset_knife_edge",
        title="Conical wheelset on knife-edge rails",
        description="A wheelset carrying an axle load on (almost) rigid knife-edge rails.",
        default_parameter_set="wheelset_knife_edge_textbook",
    )
    p = m.declare(PARAMETERS)
    wheel = wheel_geometry(m)
    ws = m.body(
        name="wheelset",
        label="wheelset",
        group="wheelset",
        mass=p.wheelset_mass,
        inertia=(p.wheelset_roll_inertia, p.wheelset_spin_inertia, p.wheelset_yaw_inertia),
        position=(0, 0, wheel.rolling_radius),
        dofs=("y", "z", "roll", "yaw"),
        spin_radius=wheel.rolling_radius,
    )
    wheel_pair(
        m,
        ws,
        axle_x=0,
        wheel=wheel,
        wheel_load=p.axle_load / 2,
        track=TrackSupport(vertical_stiffness=[p.rail_support_stiffness]),
    )
    return m
