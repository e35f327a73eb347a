"""Sharma (2013): 37-DoF coupled vertical-lateral model of an ICF General Sleeper coach.

Car body (5 DoF), two bolsters (y, z, roll), two bogie frames (5 DoF), four wheelsets
(y, z, roll, yaw) on flexible track, linear Kalker creep. Body numbering follows the
paper: 1 car body, 2-3 bolsters, 4-5 bogie frames, 6-9 wheelsets (6 = leading wheelset of
the front bogie). Suspension values are per element: where the paper's table gives a
"1/2 part" or "1/4 part" value, the load path splits into two or four parallel elements
(two side bearers, four bolster springs and two of the other secondary elements per bogie;
four vertical and two of the other primary elements per wheelset). The values, each with
its source or the reason for its estimate, are the parameter sets' (icf_gs_*).
"""

from ..model import Model, parameter_table
from .common import SIDES, CarOutline, TwoBogieCoach, layered_track

FORE_AFT = ((1, "fore"), (-1, "aft"))

COACH = TwoBogieCoach(
    tags={"car_body": "1", "bolster": "2", "bogie_frame": "4", "wheelset": "6"},
    bolsters=True,
    car_body_mass="car body mass (loaded)",
    heights=parameter_table(
        """
        name                         unit  kind    symbol
        car_body_cg_height           m     height  h_{1}
            height of the car body centre of gravity above rail
        bolster_cg_height            m     height  h_{2}
            height of the bolster centre of gravity above rail
        bogie_frame_cg_height        m     height  h_{4}
            height of the bogie frame centre of gravity above rail
        side_bearer_height           m     height  h_{C}
            height of the car body/bolster interface (side bearers, centre pivot) above rail
        secondary_suspension_height  m     height  h_{B}
            height of the secondary (bolster spring, swing link) force above rail
        primary_suspension_height    m     height  h_{W}
            height of the primary (axle box spring, guide) force above rail
        """
    ),
    car_outline=CarOutline(
        length=21.337,
        width=3.245,
        top_above_rail=4.025,
        source="ICF coach body: 21 337 mm long over the body (the figure Indian Railways "
        "publishes for ICF stock; 22.3 m over buffers), 3245 mm wide, 4025 mm above "
        "rail (public ICF data, high confidence for width and height)",
    ),
)

#: The suspension's geometry and its elements' rates, per element (the counts say how many
#: elements share the paper's value).
SUSPENSION = parameter_table(
    """
    name                                        unit   kind       symbol
    side_bearer_lateral_semi_spacing            m      length     t_C
        lateral semi-spacing of side bearers
    secondary_lateral_semi_spacing              m      length     t_B
        lateral semi-spacing of bolster springs
    primary_lateral_semi_spacing                m      length     t_W
        lateral semi-spacing of axle-box springs
    primary_spring_longitudinal_semi_spacing    m      length     l_A
        fore/aft offset of each axle-box coil spring from the axle centre
    secondary_spring_longitudinal_semi_spacing  m      length     l_S
        fore/aft offset of each bolster spring (and its swing link) from the bogie centre
    primary_spring_length                       m      length     L_p
        installed (loaded) length of an axle-box coil spring
    swing_link_length                           m      length     L_h
        bolster hanger (swing link) length, pin to pin
    side_bearer_vertical_stiffness              N/m    stiffness  k_{Cz}
        side bearer / centre pivot (2 per bogie) vertical stiffness
    side_bearer_vertical_damping                N*s/m  damping    c_{Cz}
        side bearer / centre pivot (2 per bogie) vertical damping
    side_bearer_lateral_stiffness               N/m    stiffness  k_{Cy}
        side bearer / centre pivot (2 per bogie) lateral stiffness
    side_bearer_lateral_damping                 N*s/m  damping    c_{Cy}
        side bearer / centre pivot (2 per bogie) lateral damping
    secondary_vertical_stiffness                N/m    stiffness  k_{2z}
        secondary: bolster spring (4 per bogie), hydraulic damper (2 per bogie) vertical
        stiffness
    secondary_vertical_damping                  N*s/m  damping    c_{2z}
        secondary: bolster spring (4 per bogie), hydraulic damper (2 per bogie) vertical
        damping
    secondary_lateral_stiffness                 N/m    stiffness  k_{2y}
        secondary, bolster springs' shear in parallel with the swing links (2 per bogie)
        lateral stiffness
    secondary_lateral_damping                   N*s/m  damping    c_{2y}
        secondary, bolster springs' shear in parallel with the swing links (2 per bogie)
        lateral damping
    primary_vertical_stiffness                  N/m    stiffness  k_{1z}
        primary axle-box spring and dashpot (4 per wheelset) vertical stiffness
    primary_vertical_damping                    N*s/m  damping    c_{1z}
        primary axle-box spring and dashpot (4 per wheelset) vertical damping
    primary_lateral_stiffness                   N/m    stiffness  k_{1y}
        primary, per axle box (2 per wheelset) lateral stiffness
    primary_lateral_damping                     N*s/m  damping    c_{1y}
        primary, per axle box (2 per wheelset) lateral damping
    primary_longitudinal_stiffness              N/m    stiffness  k_{1x}
        primary guide, per axle box (2 per wheelset; restrains wheelset yaw) longitudinal
        stiffness
    """
)


def build() -> Model:
    m = Model(
        name="icf37",
        title="ICF General Sleeper coach, 37 DoF (Sharma 2013)",
        description="Coupled vertical-lateral model of an Indian Railways ICF coach: car "
        "body, two bolsters, two bogie frames, four wheelsets on flexible track "
        "with linear Kalker creep (R. C. Sharma, IJVSS 5(1) 9-14, 2013).",
        default_parameter_set="icf_gs_loaded_calibrated_sourced",
    )
    coach = COACH.declare(m)
    p = m.declare(SUSPENSION)
    _bolster_suspension(m, coach, p)
    _axle_box_suspension(m, coach, p)
    coach.wheel_rail_contacts(m, track=layered_track(m))
    return m


def _bolster_suspension(m, coach, p):
    """Side bearers and bolster springs as dead loads (vertical lines of action: the body
    rests on the side bearers, and the bolster springs stand on the lower spring beam, which
    hangs on the swing links and moves with the bolster, so they neither tilt nor shear
    against the frame), vertical dampers, lateral elements and the swing links that give
    the bolster its lateral stiffness from the load. Each spring hangs on its link, so its
    load enters the frame at the link's upper pin (the frame touches the load path only
    there: frame, link, lower spring beam, spring, bolster)."""
    h = coach.heights
    for bogie, xb in coach.bogie_x.items():
        bolster, frame = coach.bolsters[bogie], coach.frames[bogie]
        for s, side in SIDES:
            _side_bearer(
                m,
                f"{bogie}_side_bearer_{side}",
                between=(coach.car, bolster),
                at=(xb, s * p.side_bearer_lateral_semi_spacing, h["side_bearer"]),
                p=p,
            )
            y = s * p.secondary_lateral_semi_spacing
            for fs, fore in FORE_AFT:
                x = xb + fs * p.secondary_spring_longitudinal_semi_spacing
                _hung_bolster_spring(
                    m,
                    f"{bogie}_secondary_spring_{side}_{fore}",
                    f"{bogie}_swing_link_{side}_{fore}",
                    between=(bolster, frame),
                    at=(x, y, h["secondary_suspension"]),
                    p=p,
                )
            at = (xb, y, h["secondary_suspension"])
            m.spring_damper(
                name=f"{bogie}_secondary_damper_{side}_vertical",
                body_a=bolster,
                body_b=frame,
                at=at,
                direction="z",
                damping=p.secondary_vertical_damping,
                stage="secondary",
            )
            m.spring_damper(
                name=f"{bogie}_secondary_{side}_lateral",
                body_a=bolster,
                body_b=frame,
                at=at,
                direction="y",
                stiffness=p.secondary_lateral_stiffness,
                damping=p.secondary_lateral_damping,
                stage="secondary",
            )


def _side_bearer(m, name, *, between, at, p):
    """One side bearer: a vertical dead load (the body rests on it) and a lateral element."""
    car, bolster = between
    m.spring_damper(
        name=f"{name}_vertical",
        body_a=car,
        body_b=bolster,
        at=at,
        direction="z",
        stiffness=p.side_bearer_vertical_stiffness,
        damping=p.side_bearer_vertical_damping,
        stage="side bearer",
        line_of_action="ground",
    )
    m.spring_damper(
        name=f"{name}_lateral",
        body_a=car,
        body_b=bolster,
        at=at,
        direction="y",
        stiffness=p.side_bearer_lateral_stiffness,
        damping=p.side_bearer_lateral_damping,
        stage="side bearer",
    )


def _hung_bolster_spring(m, spring_name, link_name, *, between, at, p):
    """A bolster spring (a dead load at `at`) and the swing link it hangs on, the link's
    upper pin on the frame half a link above the spring."""
    bolster, frame = between
    link = p.swing_link_length
    spring = m.spring_damper(
        name=spring_name,
        body_a=bolster,
        body_b=frame,
        at=at,
        direction="z",
        stiffness=p.secondary_vertical_stiffness,
        stage="secondary",
        line_of_action="ground",
    )
    m.swing_link(
        name=link_name,
        body_a=frame,
        body_b=bolster,
        upper=(at[0], at[1], at[2] + link / 2),
        length=link,
        in_series_with=spring,
        stage="secondary",
    )


def _axle_box_suspension(m, coach, p):
    """Axle-box coil springs (two per box, fore and aft of the axle) with their dashpots,
    and lateral and longitudinal guides. The springs sit around the axle guides, and the
    primary lateral and longitudinal stiffnesses are the box's stiffness against the frame
    as installed under load, guides and loaded springs together: the springs are declared
    under load in x and y, so their load's -W/L across them is not counted again."""
    mid, length = coach.heights["primary_suspension"], p.primary_spring_length
    for bogie, x, ws in coach.wheelsets:
        frame = coach.frames[bogie]
        for s, side in SIDES:
            y = s * p.primary_lateral_semi_spacing
            for fs, fore in FORE_AFT:
                xs = x + fs * p.primary_spring_longitudinal_semi_spacing
                m.coil_spring(
                    name=f"{ws.name}.primary_{side}_{fore}_vertical",
                    body_a=frame,
                    body_b=ws,
                    top=(xs, y, mid + length / 2),
                    bottom=(xs, y, mid - length / 2),
                    stiffness=p.primary_vertical_stiffness,
                    damping=p.primary_vertical_damping,
                    stage="primary",
                    under_load=("x", "y"),
                )
            m.spring_damper(
                name=f"{ws.name}.primary_{side}_lateral",
                body_a=frame,
                body_b=ws,
                at=(x, y, mid),
                direction="y",
                stiffness=p.primary_lateral_stiffness,
                damping=p.primary_lateral_damping,
                stage="primary",
            )
            m.spring_damper(
                name=f"{ws.name}.primary_{side}_longitudinal",
                body_a=frame,
                body_b=ws,
                at=(x, y, mid),
                direction="x",
                stiffness=p.primary_longitudinal_stiffness,
                stage="primary",
            )
