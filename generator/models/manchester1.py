"""Iwnicki (1998): Manchester benchmark vehicle 1, a passenger coach, 31 DoF.

Car body (5 DoF), two bogie frames (5 DoF), four wheelsets (y, z, roll, yaw), no
bolsters. Primary suspension per axle box (two per wheelset), secondary suspension per
bogie side (two per bogie), secondary yaw (bending) stiffness and anti-roll bar per bogie.
Every spring-damper keeps a fixed line of action (a dead load: the static loads the
vertical springs carry stay vertical). The benchmark runs on rigid track: a stiff vertical
support under each wheel stands in for it (as in wheelset_knife_edge), and there is no
lateral track element. Data: the parameter set manchester1_passenger (Iwnicki 1998). Front
bogie at +x, in the direction of travel.
"""

from ..blocks import TrackSupport
from ..model import Model, parameter_table
from .common import SIDES, CarOutline, TwoBogieCoach

COACH = TwoBogieCoach(
    tags={"car_body": "c", "bogie_frame": "b", "wheelset": "w"},
    heights=parameter_table(
        """
        name                         unit  kind    symbol
        car_body_cg_height           m     height  h_{c}
            height of the car body centre of gravity above rail
        secondary_suspension_height  m     height  h_{s}
            height of the secondary suspension above rail
        bogie_frame_cg_height        m     height  h_{b}
            height of the bogie frame centre of gravity above rail
        primary_suspension_height    m     height  h_{p}
            height of the primary suspension above rail
        """
    ),
    car_outline=CarOutline(
        length=23.0,
        width=2.8,
        top_above_rail=3.9,
        source="estimated: the benchmark publishes no body dimensions; a 19 m bogie-centre "
        "passenger coach of British Mk 3 size (23 m x 2.74 m, about 3.9 m above rail). "
        "The published inertias read as a uniform box give 27 m x 2.8 m, an upper "
        "bound, since a shell carries its mass at its walls",
    ),
)

#: Per axle box (primary) and per bogie side (secondary) one spring-damper in each
#: direction, `{stage}_{direction}_stiffness` and `_damping`; the secondary has no
#: longitudinal damper.
SUSPENSION = parameter_table(
    r"""
    name                            unit     kind       symbol
    secondary_lateral_semi_spacing  m        length     d_s
        lateral semi-spacing of the secondary springs and dampers
    primary_lateral_semi_spacing    m        length     d_p
        lateral semi-spacing of the primary springs and dampers (axle boxes)
    primary_longitudinal_stiffness  N/m      stiffness  k_{px}
        primary, per axle box (2 per wheelset): longitudinal stiffness
    primary_longitudinal_damping    N*s/m    damping    c_{px}
        primary, per axle box (2 per wheelset): longitudinal damping
    primary_lateral_stiffness       N/m      stiffness  k_{py}
        primary, per axle box (2 per wheelset): lateral stiffness
    primary_lateral_damping         N*s/m    damping    c_{py}
        primary, per axle box (2 per wheelset): lateral damping
    primary_vertical_stiffness      N/m      stiffness  k_{pz}
        primary, per axle box (2 per wheelset): vertical stiffness
    primary_vertical_damping        N*s/m    damping    c_{pz}
        primary, per axle box (2 per wheelset): vertical damping
    secondary_longitudinal_stiffness N/m     stiffness  k_{sx}
        secondary, per bogie side (2 per bogie): longitudinal stiffness
    secondary_lateral_stiffness     N/m      stiffness  k_{sy}
        secondary, per bogie side (2 per bogie): lateral stiffness
    secondary_lateral_damping       N*s/m    damping    c_{sy}
        secondary, per bogie side (2 per bogie): lateral damping
    secondary_vertical_stiffness    N/m      stiffness  k_{sz}
        secondary, per bogie side (2 per bogie): vertical stiffness
    secondary_vertical_damping      N*s/m    damping    c_{sz}
        secondary, per bogie side (2 per bogie): vertical damping
    secondary_yaw_stiffness         N*m/rad  stiffness  k_{s\psi}
        secondary yaw (bending) stiffness between car body and bogie frame, per bogie
    anti_roll_stiffness             N*m/rad  stiffness  k_{\phi}
        anti-roll bar roll stiffness between car body and bogie frame, per bogie
    rail_support_stiffness          N/m      track_stiffness  k_r
        vertical stiffness under each wheel's rail head (large: stands in for the
        benchmark's rigid track)
    """
)

DIRECTIONS = {"longitudinal": "x", "lateral": "y", "vertical": "z"}


def build() -> Model:
    m = Model(
        name="manchester1",
        title="Manchester benchmark vehicle 1 (passenger coach), 31 DoF",
        description="Linear model of the Manchester benchmark passenger vehicle 1: car body, "
        "two bogie frames and four wheelsets, no bolsters, primary and secondary "
        "suspension with secondary yaw stiffness and anti-roll bars, linear "
        "Kalker creep on (almost) rigid rails (S. Iwnicki, Manchester Benchmarks "
        "for Rail Vehicle Simulation, VSD 30 (1998) 295-313).",
        default_parameter_set="manchester1_passenger",
    )
    coach = COACH.declare(m)
    p = m.declare(SUSPENSION)
    _secondary_suspension(m, coach, p)
    _primary_suspension(m, coach, p)
    coach.wheel_rail_contacts(m, track=TrackSupport(vertical_stiffness=[p.rail_support_stiffness]))
    return m


def _secondary_suspension(m, coach, p):
    """Per bogie side a spring-damper in each direction between car body and frame, and
    per bogie the secondary yaw (bending) stiffness and the anti-roll bar."""
    for bogie, xb in coach.bogie_x.items():
        frame = coach.frames[bogie]
        for s, side in SIDES:
            at = (xb, s * p.secondary_lateral_semi_spacing, coach.heights["secondary_suspension"])
            _dead_loads(m, f"{bogie}_secondary_{side}", (coach.car, frame), at, p, "secondary")
        m.torsion(
            name=f"{bogie}_secondary_yaw",
            body_a=coach.car,
            body_b=frame,
            dof="yaw",
            stiffness=p.secondary_yaw_stiffness,
            stage="secondary",
        )
        m.torsion(
            name=f"{bogie}_anti_roll_bar",
            body_a=coach.car,
            body_b=frame,
            dof="roll",
            stiffness=p.anti_roll_stiffness,
            stage="secondary",
        )


def _primary_suspension(m, coach, p):
    """Per axle box a spring-damper in each direction between frame and wheelset."""
    for bogie, x, ws in coach.wheelsets:
        for s, side in SIDES:
            at = (x, s * p.primary_lateral_semi_spacing, coach.heights["primary_suspension"])
            _dead_loads(m, f"{ws.name}.primary_{side}", (coach.frames[bogie], ws), at, p, "primary")


def _dead_loads(m, name, bodies, at, p, stage):
    """One spring-damper `{name}_{direction}` per direction at `at`, each with a fixed line
    of action, its rates `{stage}_{direction}_stiffness` and `_damping` (where declared)."""
    for direction, axis in DIRECTIONS.items():
        m.spring_damper(
            name=f"{name}_{direction}",
            body_a=bodies[0],
            body_b=bodies[1],
            at=at,
            direction=axis,
            stiffness=getattr(p, f"{stage}_{direction}_stiffness"),
            damping=getattr(p, f"{stage}_{direction}_damping", None),
            stage=stage,
            line_of_action="ground",
        )
