"""Validation: a wheelset with conical wheels on knife-edge rails (gravitational stiffness).

Lateral, vertical, roll and yaw, on very stiff vertical rail supports that stand in for
rigid knife-edge rails. Condensing out vertical and roll gives the lateral and yaw
gravitational stiffness of the closed forms (per unit axle load).
"""

from ..blocks import TrackSupport
from ..model import Model
from .common import wheel_geometry, wheel_pair


def build() -> Model:
    m = Model(
        "wheelset_knife_edge",
        "Conical wheelset on knife-edge rails",
        "A wheelset carrying an axle load on (almost) rigid knife-edge rails.",
        default_parameter_set="wheelset_knife_edge_textbook",
    )
    mass = m.parameter("wheelset_mass", "kg", "wheelset mass", "mass", "m_w")
    inertia = [
        m.parameter(
            f"wheelset_{a}_inertia",
            "kg*m^2",
            f"wheelset {a} moment of inertia",
            "inertia",
            f"I_{{w{x}}}",
        )
        for a, x in (("roll", "x"), ("spin", "y"), ("yaw", "z"))
    ]
    load = m.parameter(
        "axle_load", "N", "total vertical load on the axle (both wheels)", "load", "W"
    )
    rail = m.parameter(
        "rail_support_stiffness",
        "N/m",
        "vertical stiffness under each rail head (large: rigid rails)",
        "track_stiffness",
        "k_r",
    )
    wheel = wheel_geometry(m)
    ws = m.body(
        "wheelset",
        "wheelset",
        "wheelset",
        mass=mass,
        inertia=inertia,
        position=(0, 0, wheel.rolling_radius),
        dofs=("y", "z", "roll", "yaw"),
        spin_radius=wheel.rolling_radius,
    )
    wheel_pair(
        m,
        ws,
        axle_x=0,
        wheel=wheel,
        wheel_load=load / 2,
        track=TrackSupport(vertical_stiffness=[rail]),
    )
    return m
