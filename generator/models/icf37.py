"""Sharma (2013): 37-DoF coupled vertical-lateral model of an ICF General Sleeper coach.

Car body (5 DoF), two bolsters (y, z, roll), two bogie frames (5 DoF), four wheelsets
(y, z, roll, yaw) on flexible track, linear Kalker creep. Body numbering follows the
paper: 1 car body, 2-3 bolsters, 4-5 bogie frames, 6-9 wheelsets (6 = leading wheelset of
the front bogie). Suspension values are per element: where the paper's table gives a
"1/2 part" or "1/4 part" value, the load path splits into two or four parallel elements
(two side bearers, four bolster springs and two of the other secondary elements per bogie;
four vertical and two of the other primary elements per wheelset).
"""

from functools import partial

from ..model import Model
from .common import (
    SIDES,
    element,
    layered_track,
    stiffness_and_damping,
    two_bogie_coach,
    wheel_pair,
)

FORE_AFT = ((1, "fore"), (-1, "aft"))


def build() -> Model:
    m = Model(
        name="icf37",
        title="ICF General Sleeper coach, 37 DoF (Sharma 2013)",
        description="Coupled vertical-lateral model of an Indian Railways ICF coach: car "
        "body, two bolsters, two bogie frames, four wheelsets on flexible track "
        "with linear Kalker creep (R. C. Sharma, IJVSS 5(1) 9-14, 2013).",
        default_parameter_set="icf_gs_loaded_calibrated_sourced",
    )
    coach = _coach(m)
    t_c, t_b, t_w, l_p, l_s = _spacings(m)
    lengths = {
        n: m.parameter(f"{n}_length", "m", text, "length", sym)
        for n, text, sym in (
            ("primary_spring", "installed (loaded) length of an axle-box coil spring", "L_p"),
            ("swing_link", "bolster hanger (swing link) length, pin to pin", "L_h"),
        )
    }
    suspension = _suspension_parameters(m)
    _bolster_suspension(m, coach, (t_c, t_b, l_s), lengths, suspension)
    _axle_box_suspension(m, coach, (t_w, l_p), lengths["primary_spring"], suspension["primary"])
    return m


def _coach(m):
    """The coach's bodies, with the paper's subscripts (1 car body, 2 bolster, 4 frame, 6
    wheelset) and its heights above rail."""
    return two_bogie_coach(
        m,
        tags={"car_body": "1", "bolster": "2", "bogie_frame": "4", "wheelset": "6"},
        heights=(
            ("car_body_cg", "car body centre of gravity", "1"),
            ("bolster_cg", "bolster centre of gravity", "2"),
            ("bogie_frame_cg", "bogie frame centre of gravity", "4"),
            ("side_bearer", "car body/bolster interface (side bearers, centre pivot)", "C"),
            ("secondary_suspension", "secondary (bolster spring, swing link) force", "B"),
            ("primary_suspension", "primary (axle box spring, guide) force", "W"),
        ),
        bolsters=True,
        car_mass_text="car body mass (loaded)",
        car_outline=(
            21.337,
            3.245,
            4.025,
            "ICF coach body: 21 337 mm long over the body (the figure Indian Railways "
            "publishes for ICF stock; 22.3 m over buffers), 3245 mm wide, 4025 mm above "
            "rail (public ICF data, high confidence for width and height)",
        ),
    )


def _spacings(m):
    """The suspension's lateral and longitudinal semi-spacings (t_C, t_B, t_W, l_A, l_S)."""
    return tuple(
        m.parameter(name, "m", text, "length", symbol)
        for name, text, symbol in (
            ("side_bearer_lateral_semi_spacing", "lateral semi-spacing of side bearers", "t_C"),
            (
                "secondary_lateral_semi_spacing",
                "lateral semi-spacing of bolster springs",
                "t_B",
            ),
            (
                "primary_lateral_semi_spacing",
                "lateral semi-spacing of axle-box springs",
                "t_W",
            ),
            (
                "primary_spring_longitudinal_semi_spacing",
                "fore/aft offset of each axle-box coil spring from the axle centre",
                "l_A",
            ),
            (
                "secondary_spring_longitudinal_semi_spacing",
                "fore/aft offset of each bolster spring (and its swing link) from the bogie centre",
                "l_S",
            ),
        )
    )


def _suspension_parameters(m):
    """{stage: [(stiffness, damping) per direction]} of the side bearers, the secondary
    and the primary suspension, per element."""
    kc = partial(stiffness_and_damping, m)
    return {
        "side_bearer": [
            kc("side_bearer", d, text="side bearer / centre pivot (2 per bogie)", tag="C")
            for d in ("vertical", "lateral")
        ],
        "secondary": [
            kc(
                "secondary",
                "vertical",
                text="secondary: bolster spring (4 per bogie), hydraulic damper (2 per bogie)",
                tag="2",
            ),
            kc(
                "secondary",
                "lateral",
                text="secondary, bolster springs' shear in parallel with the swing links "
                "(2 per bogie)",
                tag="2",
            ),
        ],
        "primary": [
            kc(
                "primary",
                "vertical",
                text="primary axle-box spring and dashpot (4 per wheelset)",
                tag="1",
            ),
            kc("primary", "lateral", text="primary, per axle box (2 per wheelset)", tag="1"),
            kc(
                "primary",
                "longitudinal",
                text="primary guide, per axle box (2 per wheelset; restrains wheelset yaw)",
                tag="1",
                damping=False,
            ),
        ],
    }


def _bolster_suspension(m, coach, geometry, lengths, suspension):
    """Side bearers and bolster springs as dead loads (vertical lines of action: the body
    rests on the side bearers, and the bolster springs stand on the lower spring beam, which
    hangs on the swing links and moves with the bolster, so they neither tilt nor shear
    against the frame), vertical dampers, lateral elements and the swing links that give
    the bolster its lateral stiffness from the load. Each spring hangs on its link, so its
    load enters the frame at the link's upper pin (the frame touches the load path only
    there: frame, link, lower spring beam, spring, bolster)."""
    t_c, t_b, l_s = geometry
    sec_vert, sec_lat = suspension["secondary"]
    h, car, add = coach.heights, coach.car, partial(element, m)
    for bogie, xb in coach.bogie_x.items():
        bol, fr = coach.bolsters[bogie], coach.frames[bogie]
        for s, side in SIDES:
            _side_bearer(
                m,
                f"{bogie}_side_bearer_{side}",
                (car, bol),
                (xb, s * t_c, h["side_bearer"]),
                suspension["side_bearer"],
            )
            for fs, fore in FORE_AFT:
                _hung_bolster_spring(
                    m,
                    bogie,
                    f"{side}_{fore}",
                    (bol, fr),
                    (xb + fs * l_s, s * t_b, h["secondary_suspension"]),
                    link=lengths["swing_link"],
                    stiffness=sec_vert[0],
                )
            at = (xb, s * t_b, h["secondary_suspension"])
            add(
                f"{bogie}_secondary_damper_{side}_vertical",
                bol,
                fr,
                at=at,
                direction="z",
                stiffness_damping=(None, sec_vert[1]),
                stage="secondary",
            )
            add(
                f"{bogie}_secondary_{side}_lateral",
                bol,
                fr,
                at=at,
                direction="y",
                stiffness_damping=sec_lat,
                stage="secondary",
            )


def _side_bearer(m, name, bodies, at, elements):
    """One side bearer: a vertical dead load (the body rests on it) and a lateral element."""
    (vertical, lateral), (car, bolster) = elements, bodies
    m.spring_damper(
        f"{name}_vertical",
        car,
        bolster,
        at=at,
        direction="z",
        stiffness=vertical[0],
        damping=vertical[1],
        stage="side bearer",
        line_of_action="ground",
    )
    element(
        m,
        f"{name}_lateral",
        car,
        bolster,
        at=at,
        direction="y",
        stiffness_damping=lateral,
        stage="side bearer",
    )


def _hung_bolster_spring(m, bogie, where, bodies, at, *, link, stiffness):
    """A bolster spring (a dead load at `at`) and the swing link it hangs on, the link's
    upper pin on the frame half a link above the spring."""
    bolster, frame = bodies
    spring = m.spring_damper(
        f"{bogie}_secondary_spring_{where}",
        bolster,
        frame,
        at=at,
        direction="z",
        stiffness=stiffness,
        damping=None,
        stage="secondary",
        line_of_action="ground",
    )
    m.swing_link(
        f"{bogie}_swing_link_{where}",
        frame,
        bolster,
        upper=(at[0], at[1], at[2] + link / 2),
        length=link,
        in_series_with=spring,
        stage="secondary",
    )


def _axle_box_suspension(m, coach, geometry, length, primary):
    """Axle-box coil springs (two per box, fore and aft of the axle) with their dashpots,
    lateral and longitudinal guides, and each wheelset's two wheel-rail contacts. The
    springs sit around the axle guides, and the primary lateral and longitudinal
    stiffnesses are the box's stiffness against the frame as installed under load, guides
    and loaded springs together: the springs are declared under load in x and y, so their
    load's -W/L across them is not counted again."""
    t_w, l_p = geometry
    pri_vert, pri_lat, (pri_long, _) = primary
    h, add = coach.heights, partial(element, m)
    mid = h["primary_suspension"]
    track = layered_track(m)
    for bogie, x, ws in coach.wheelsets:
        fr = coach.frames[bogie]
        for s, side in SIDES:
            for fs, fore in FORE_AFT:
                xs = x + fs * l_p
                m.coil_spring(
                    f"{ws.name}.primary_{side}_{fore}_vertical",
                    fr,
                    ws,
                    top=(xs, s * t_w, mid + length / 2),
                    bottom=(xs, s * t_w, mid - length / 2),
                    stiffness=pri_vert[0],
                    damping=pri_vert[1],
                    stage="primary",
                    under_load=("x", "y"),
                )
            at = (x, s * t_w, mid)
            add(
                f"{ws.name}.primary_{side}_lateral",
                fr,
                ws,
                at=at,
                direction="y",
                stiffness_damping=pri_lat,
                stage="primary",
            )
            add(
                f"{ws.name}.primary_{side}_longitudinal",
                fr,
                ws,
                at=at,
                direction="x",
                stiffness_damping=(pri_long, None),
                stage="primary",
            )
        wheel_pair(m, ws, axle_x=x, wheel=coach.wheel, wheel_load=coach.axle_load / 2, track=track)
