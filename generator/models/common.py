"""Parameter groups and assemblies that several vehicle models share."""

from __future__ import annotations

from dataclasses import astuple, dataclass

from ..blocks import CreepCoefficients, TrackSupport
from ..model import parameter_table

TRACK_LAYERS = ("rail", "pad", "sleeper", "ballast", "subgrade")


@dataclass(frozen=True)
class WheelGeometry:
    rolling_radius: object
    contact_half_distance: object
    conicity: object
    creep: CreepCoefficients
    contact_angle_tangent: object  # the tangent the geometry uses (a derived quantity)
    contact_angle_slope: object
    rail_curvature_depth: object


ALL_DOFS = ("y", "z", "roll", "pitch", "yaw")
SIDES = ((1, "left"), (-1, "right"))
BOGIES = ((1, "front"), (-1, "rear"))
AXLES = ((1, "leading"), (-1, "trailing"))


WHEEL = parameter_table(
    r"""
    name                    unit  kind      symbol
    rolling_radius          m     radius    r_0
        wheel rolling radius at the centred position
    contact_half_distance   m     length    l_0
        half the lateral distance between the two wheel-rail contact points
    conicity                1     conicity  \lambda
        equivalent conicity of the wheel tread
    """
)

#: What wheel and rail profiles add to the conical tread on a knife-edge rail
#: (generator.contact_geometry); their cone-on-knife-edge values (switch 0, slope 0, depth 0)
#: give the cone's model exactly.
PROFILE = parameter_table(
    r"""
    name                   unit  kind               symbol
    profile_contact_angle  1     switch             s_{\delta}
        1: the tangent of the contact angle is contact_angle_tangent (wheel and rail
        profiles); 0: it is the conicity (a conical tread)
    contact_angle_tangent  1     contact_tangent    t_{\delta p}
        tangent of the contact angle at the nominal contact, used where
        profile_contact_angle = 1
    contact_angle_slope    1/m   contact_curvature  \kappa_{\delta}
        half the slope of the difference of the tangents of the contact angles (left
        minus right) against the lateral shift of the level wheelset; 0 for a cone
    rail_curvature_depth   m     length             d_{r}
        depth of the rail head's centre of curvature below the nominal contact point
        (the head's radius of curvature there times the cosine of the contact angle); 0 for
        a knife edge
    """
)

#: Kalker's linear creep coefficients per wheel, under the names Sharma (2013) and Garg &
#: Dukkipati (1984) give them.
CREEP = parameter_table(
    """
    name                unit   kind           symbol
    creep_longitudinal  N      creep_force    f_{33}
        longitudinal creep coefficient per wheel (Kalker f11; Sharma 2013 / Garg & Dukkipati
        f33)
    creep_lateral       N      creep_force    f_{11}
        lateral creep coefficient per wheel (Kalker f22; Sharma 2013 / Garg & Dukkipati f11)
    creep_lateral_spin  N*m    creep_moment   f_{12}
        lateral/spin creep coefficient per wheel (Kalker f23; Sharma 2013 / Garg & Dukkipati
        f12)
    creep_spin          N*m^2  creep_moment2  f_{22}
        spin creep coefficient per wheel (Kalker f33; Sharma 2013 / Garg & Dukkipati f22)
    """
)


def wheel_geometry(m, *, profiles=True) -> WheelGeometry:
    """Declare the wheel-rail contact parameters (per wheel) and return their symbols;
    profiles=False leaves out the profile terms (PROFILE), which act only through a
    wheelset's vertical and roll freedom: the contact is then the cone's."""
    w = m.declare(WHEEL)
    tangent, slope, depth = None, 0, 0
    if profiles:
        p = m.declare(PROFILE)
        tangent = m.derived_quantity(
            "contact_tangent",
            (1 - p.profile_contact_angle) * w.conicity
            + p.profile_contact_angle * p.contact_angle_tangent,
            "1",
            "tangent of the contact angle the contact geometry uses",
            r"t_{\delta}",
        )
        slope, depth = p.contact_angle_slope, p.rail_curvature_depth
    c = m.declare(CREEP)
    creep = CreepCoefficients(
        longitudinal=c.creep_longitudinal,
        lateral=c.creep_lateral,
        lateral_spin=c.creep_lateral_spin,
        spin=c.creep_spin,
    )
    return WheelGeometry(
        rolling_radius=w.rolling_radius,
        contact_half_distance=w.contact_half_distance,
        conicity=w.conicity,
        creep=creep,
        contact_angle_tangent=tangent,
        contact_angle_slope=slope,
        rail_curvature_depth=depth,
    )


def layered_track(m) -> TrackSupport:
    """Declare the track layers under one wheel and their series equivalents (named, so
    that the equations read k_tz rather than a sum of reciprocals)."""
    groups = {}
    for direction, axis in (("vertical", "z"), ("lateral", "y")):
        for quantity, unit, kind in (
            ("stiffness", "N/m", "track_stiffness"),
            ("damping", "N*s/m", "track_damping"),
        ):
            layers = [
                m.parameter(
                    f"track_{layer}_{direction}_{quantity}",
                    unit,
                    f"{direction} {quantity} of the track {layer} layer under one wheel",
                    kind,
                    f"{quantity[0]}_{{{layer[:2]}{axis}}}",
                )
                for layer in TRACK_LAYERS
            ]
            equivalent = m.derived_quantity(
                f"track_{direction}_{quantity}",
                TrackSupport.in_series(layers),
                unit,
                f"equivalent {direction} track {quantity} under one wheel (layers in series)",
                f"{quantity[0]}_{{t{axis}}}",
            )
            groups[f"{direction}_{quantity}"] = [equivalent]
    return TrackSupport(**groups)


def wheel_pair(
    m,
    body,
    *,
    axle_x,
    wheel: WheelGeometry,
    wheel_load=None,
    track=None,
    gravitational_stiffness=True,
    spin_creep=True,
    prefix=None,
):
    """Left and right wheel-rail contacts of one axle of `body`."""
    prefix = prefix or body.name
    for side, name in ((1, "left"), (-1, "right")):
        m.wheel_rail_contact(
            f"{prefix}.{name}_contact",
            body,
            side,
            axle_x=axle_x,
            conicity=wheel.conicity,
            contact_angle_tangent=wheel.contact_angle_tangent,
            contact_angle_slope=wheel.contact_angle_slope,
            rail_curvature_depth=wheel.rail_curvature_depth,
            rolling_radius=wheel.rolling_radius,
            contact_half_distance=wheel.contact_half_distance,
            wheel_load=wheel_load,
            creep=wheel.creep,
            track=track,
            gravitational_stiffness=gravitational_stiffness,
            spin_creep=spin_creep,
        )


@dataclass(frozen=True)
class CarOutline:
    """The car body's outline [m] and where its figures come from (it enters no equation:
    the runtime checks points on the body against it, and drawings show it)."""

    length: float
    width: float
    top_above_rail: float
    source: str


#: The parameters every two-bogie coach declares, `$car_body`, `$bogie_frame` and
#: `$wheelset` standing for the model's subscripts of each body group (TwoBogieCoach.tags).
COACH_PARAMETERS = r"""
    name                        unit     kind          symbol
    gravitational_acceleration  m/s^2    acceleration  g
        acceleration due to gravity
    preload_geometry            1        switch        \epsilon_{p}
        1: the stiffness the static loads create in the suspension (preload geometry) is in
        the model; 0: it is left out
    car_body_mass               kg       mass          m_{$car_body}
        $car_body_mass
    car_body_roll_inertia       kg*m^2   inertia       I_{${car_body}x}
        car body roll moment of inertia
    car_body_pitch_inertia      kg*m^2   inertia       I_{${car_body}y}
        car body pitch moment of inertia
    car_body_yaw_inertia        kg*m^2   inertia       I_{${car_body}z}
        car body yaw moment of inertia
    $bolster_rows
    bogie_frame_mass            kg       mass          m_{$bogie_frame}
        mass of one bogie frame
    bogie_frame_roll_inertia    kg*m^2   inertia       I_{${bogie_frame}x}
        bogie frame roll moment of inertia
    bogie_frame_pitch_inertia   kg*m^2   inertia       I_{${bogie_frame}y}
        bogie frame pitch moment of inertia
    bogie_frame_yaw_inertia     kg*m^2   inertia       I_{${bogie_frame}z}
        bogie frame yaw moment of inertia
    wheelset_mass               kg       mass          m_{$wheelset}
        mass of one wheelset
    wheelset_roll_inertia       kg*m^2   inertia       I_{${wheelset}x}
        wheelset roll moment of inertia
    wheelset_spin_inertia       kg*m^2   inertia       I_{${wheelset}y}
        wheelset spin moment of inertia
    wheelset_yaw_inertia        kg*m^2   inertia       I_{${wheelset}z}
        wheelset yaw moment of inertia
    semi_bogie_centre_distance  m        length        l_B
        half the distance between bogie centres
    semi_wheelbase              m        length        l_W
        half the bogie wheelbase
"""

#: A bolster's rows of COACH_PARAMETERS (`$bolster`: its subscript), for coaches with bolsters.
BOLSTER_PARAMETERS = """
    bolster_mass                kg       mass          m_{$bolster}
        mass of one bolster
    bolster_roll_inertia        kg*m^2   inertia       I_{${bolster}x}
        bolster roll moment of inertia
"""


@dataclass
class Coach:
    """The bodies of a two-bogie coach and where they are; the model adds its suspension."""

    car: object
    bolsters: dict  # bogie ('front', 'rear') -> body; empty for a coach without bolsters
    frames: dict  # bogie -> body
    wheelsets: list  # (bogie, x, body), in the paper's order
    bogie_x: dict  # bogie -> longitudinal position of its centre
    wheel: WheelGeometry
    axle_load: object  # symbol of the derived static axle load (both wheels)
    heights: dict  # name -> symbol of the `{name}_height` parameters

    def wheel_rail_contacts(self, m, *, track):
        """Each wheelset's two wheel-rail contacts, carrying half the axle load each, on
        `track` (a TrackSupport)."""
        for _, x, ws in self.wheelsets:
            wheel_pair(
                m, ws, axle_x=x, wheel=self.wheel, wheel_load=self.axle_load / 2, track=track
            )


@dataclass(frozen=True)
class TwoBogieCoach:
    """A two-bogie coach's bodies and their parameters: car body (5 DoF), optionally two
    bolsters (y, z, roll), two bogie frames (5 DoF) and four spinning wheelsets (y, z, roll,
    yaw), numbered in that order as Sharma (2013) numbers them; `declare` adds them to a
    model (the model adds its suspension)."""

    #: the paper's subscript of each body group: car_body, bogie_frame, wheelset (and
    #: bolster, with bolsters)
    tags: dict
    #: a parameter table (generator.model.parameter_table) of `{name}_height` parameters,
    #: heights above rail, which must include car_body_cg, bogie_frame_cg (and bolster_cg)
    heights: tuple
    car_outline: CarOutline
    bolsters: bool = False
    car_body_mass: str = "car body mass"  # the car body mass's description

    def declare(self, m) -> Coach:
        table = COACH_PARAMETERS.replace(
            "    $bolster_rows\n", BOLSTER_PARAMETERS if self.bolsters else ""
        )
        p = m.declare(parameter_table(table, car_body_mass=self.car_body_mass, **self.tags))
        m.gravity = p.gravitational_acceleration
        wheel = wheel_geometry(m)
        h = m.declare(self.heights)
        heights = {name.removesuffix("_height"): sym for name, sym in vars(h).items()}
        car = m.body(
            name="car_body",
            label="car body",
            group="car_body",
            mass=p.car_body_mass,
            inertia=(p.car_body_roll_inertia, p.car_body_pitch_inertia, p.car_body_yaw_inertia),
            position=(0, 0, heights["car_body_cg"]),
            dofs=ALL_DOFS,
            outline=astuple(self.car_outline),
        )
        xs = {bogie: sign * p.semi_bogie_centre_distance for sign, bogie in BOGIES}
        coach = Coach(car, {}, {}, [], xs, wheel, _axle_load(m, p, self.bolsters), heights)
        if self.bolsters:
            _bolsters(m, coach, p)
        _frames_and_wheelsets(m, coach, p)
        return coach


def _axle_load(m, p, bolsters):
    """Declare the static axle load: the share of the sprung bodies and the wheelset."""
    sprung = p.car_body_mass / 4 + p.bogie_frame_mass / 2
    sprung += p.bolster_mass / 2 if bolsters else 0
    return m.derived_quantity(
        "axle_load",
        p.gravitational_acceleration * (sprung + p.wheelset_mass),
        "N",
        "static axle load: a quarter of the car body, half a "
        + ("bolster and half a " if bolsters else "")
        + "bogie frame, and the wheelset",
        "W",
    )


def _bolsters(m, coach, p):
    for bogie, x in coach.bogie_x.items():
        coach.bolsters[bogie] = m.body(
            name=f"{bogie}_bolster",
            label=f"{bogie} bolster",
            group="bolster",
            mass=p.bolster_mass,
            inertia=(p.bolster_roll_inertia, 0, 0),
            position=(x, 0, coach.heights["bolster_cg"]),
            dofs=("y", "z", "roll"),
        )


def _frames_and_wheelsets(m, coach, p):
    """The bogie frames, then the wheelsets (front bogie first, leading axle first)."""
    for bogie, x in coach.bogie_x.items():
        coach.frames[bogie] = m.body(
            name=f"{bogie}_bogie_frame",
            label=f"{bogie} bogie frame",
            group="bogie_frame",
            mass=p.bogie_frame_mass,
            inertia=(
                p.bogie_frame_roll_inertia,
                p.bogie_frame_pitch_inertia,
                p.bogie_frame_yaw_inertia,
            ),
            position=(x, 0, coach.heights["bogie_frame_cg"]),
            dofs=ALL_DOFS,
        )
    r0 = coach.wheel.rolling_radius
    for bogie, xb in coach.bogie_x.items():
        for axle_sign, axle in AXLES:
            x = xb + axle_sign * p.semi_wheelbase
            ws = m.body(
                name=f"{bogie}_{axle}_wheelset",
                label=f"{bogie} bogie {axle} wheelset",
                group="wheelset",
                mass=p.wheelset_mass,
                inertia=(p.wheelset_roll_inertia, p.wheelset_spin_inertia, p.wheelset_yaw_inertia),
                position=(x, 0, r0),
                dofs=("y", "z", "roll", "yaw"),
                spin_radius=r0,
            )
            coach.wheelsets.append((bogie, x, ws))
