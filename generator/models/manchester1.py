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

from functools import partial

from ..blocks import TrackSupport
from ..model import Model
from .common import DIRECTION_AXIS, SIDES, stiffness_and_damping, two_bogie_coach, wheel_pair

DIRECTIONS = ("longitudinal", "lateral", "vertical")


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
    coach = _coach(m)
    P = m.parameter
    t_s = P(
        "secondary_lateral_semi_spacing",
        "m",
        "lateral semi-spacing of the secondary springs and dampers",
        "length",
        "d_s",
    )
    t_p = P(
        "primary_lateral_semi_spacing",
        "m",
        "lateral semi-spacing of the primary springs and dampers (axle boxes)",
        "length",
        "d_p",
    )
    kc = partial(stiffness_and_damping, m)
    primary = {
        d: kc("primary", d, text="primary, per axle box (2 per wheelset):", tag="p")
        for d in DIRECTIONS
    }
    secondary = {
        d: kc(
            "secondary",
            d,
            text="secondary, per bogie side (2 per bogie):",
            tag="s",
            damping=(d != "longitudinal"),
        )
        for d in DIRECTIONS
    }
    _secondary_suspension(m, coach, t_s, secondary)
    _primary_suspension(m, coach, t_p, primary)
    return m


def _coach(m):
    """The coach's bodies (no bolsters), with the benchmark's subscripts and heights."""
    return two_bogie_coach(
        m,
        tags={"car_body": "c", "bogie_frame": "b", "wheelset": "w"},
        heights=(
            ("car_body_cg", "car body centre of gravity", "c"),
            ("secondary_suspension", "secondary suspension", "s"),
            ("bogie_frame_cg", "bogie frame centre of gravity", "b"),
            ("primary_suspension", "primary suspension", "p"),
        ),
        car_outline=(
            23.0,
            2.8,
            3.9,
            "estimated: the benchmark publishes no body dimensions; a 19 m bogie-centre "
            "passenger coach of British Mk 3 size (23 m x 2.74 m, about 3.9 m above rail). "
            "The published inertias read as a uniform box give 27 m x 2.8 m, an upper "
            "bound, since a shell carries its mass at its walls",
        ),
    )


def _secondary_suspension(m, coach, semi_spacing, secondary):
    """Per bogie side a spring-damper in each direction between car body and frame, and
    per bogie the secondary yaw (bending) stiffness and the anti-roll bar."""
    P = m.parameter
    yaw_stiffness = P(
        "secondary_yaw_stiffness",
        "N*m/rad",
        "secondary yaw (bending) stiffness between car body and bogie frame, per bogie",
        "stiffness",
        r"k_{s\psi}",
    )
    anti_roll = P(
        "anti_roll_stiffness",
        "N*m/rad",
        "anti-roll bar roll stiffness between car body and bogie frame, per bogie",
        "stiffness",
        r"k_{\phi}",
    )
    car = coach.car
    for bogie, xb in coach.bogie_x.items():
        fr = coach.frames[bogie]
        for s, side in SIDES:
            at = (xb, s * semi_spacing, coach.heights["secondary_suspension"])
            _dead_loads(m, f"{bogie}_secondary_{side}", (car, fr), at, secondary, stage="secondary")
        m.torsion(
            f"{bogie}_secondary_yaw",
            car,
            fr,
            dof="yaw",
            stiffness=yaw_stiffness,
            stage="secondary",
        )
        m.torsion(
            f"{bogie}_anti_roll_bar", car, fr, dof="roll", stiffness=anti_roll, stage="secondary"
        )


def _primary_suspension(m, coach, semi_spacing, primary):
    """Per axle box a spring-damper in each direction between frame and wheelset, and each
    wheelset's two wheel-rail contacts on a stiff vertical support (the rigid track)."""
    rail = m.parameter(
        "rail_support_stiffness",
        "N/m",
        "vertical stiffness under each wheel's rail head "
        "(large: stands in for the benchmark's rigid track)",
        "track_stiffness",
        "k_r",
    )
    track = TrackSupport(vertical_stiffness=[rail])
    for bogie, x, ws in coach.wheelsets:
        fr = coach.frames[bogie]
        for s, side in SIDES:
            at = (x, s * semi_spacing, coach.heights["primary_suspension"])
            _dead_loads(m, f"{ws.name}.primary_{side}", (fr, ws), at, primary, stage="primary")
        wheel_pair(m, ws, axle_x=x, wheel=coach.wheel, wheel_load=coach.axle_load / 2, track=track)


def _dead_loads(m, name, bodies, at, elements, *, stage):
    """One spring-damper `{name}_{direction}` per direction of `elements` at `at`, each
    with a fixed line of action."""
    for direction, (k, c) in elements.items():
        m.spring_damper(
            f"{name}_{direction}",
            *bodies,
            at=at,
            direction=DIRECTION_AXIS[direction],
            stiffness=k,
            damping=c,
            stage=stage,
            line_of_action="ground",
        )
