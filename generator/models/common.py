"""Parameter groups and assemblies that several vehicle models share."""

from __future__ import annotations

from dataclasses import dataclass

from ..blocks import CreepCoefficients, TrackSupport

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


AXIS = {"roll": "x", "pitch": "y", "spin": "y", "yaw": "z"}
DIRECTION_AXIS = {"longitudinal": "x", "lateral": "y", "vertical": "z"}
ALL_DOFS = ("y", "z", "roll", "pitch", "yaw")
SIDES = ((1, "left"), (-1, "right"))
BOGIES = ((1, "front"), (-1, "rear"))
AXLES = ((1, "leading"), (-1, "trailing"))


def stiffness_and_damping(m, stage, direction, *, text, tag, stiffness=True, damping=True):
    """Declare `{stage}_{direction}_stiffness` and `_damping` (either may be left out)."""
    axis = DIRECTION_AXIS[direction]
    k = (
        m.parameter(
            f"{stage}_{direction}_stiffness",
            "N/m",
            f"{text} {direction} stiffness",
            "stiffness",
            f"k_{{{tag}{axis}}}",
        )
        if stiffness
        else None
    )
    c = (
        m.parameter(
            f"{stage}_{direction}_damping",
            "N*s/m",
            f"{text} {direction} damping",
            "damping",
            f"c_{{{tag}{axis}}}",
        )
        if damping
        else None
    )
    return k, c


def mass_and_inertia(m, stem, label, tag, *, axes=("roll", "pitch", "yaw"), mass_text=None):
    """Declare `{stem}_mass` and `{stem}_{axis}_inertia` parameters of one body."""
    mass = m.parameter(
        f"{stem}_mass", "kg", mass_text or f"mass of one {label}", "mass", f"m_{{{tag}}}"
    )
    inertia = [
        m.parameter(
            f"{stem}_{a}_inertia",
            "kg*m^2",
            f"{label} {a} moment of inertia",
            "inertia",
            f"I_{{{tag}{AXIS[a]}}}",
        )
        for a in axes
    ]
    return mass, inertia


def heights_above_rail(m, entries):
    """{name: symbol} of `{name}_height` parameters from (name, text, tag) entries."""
    return {
        name: m.parameter(
            f"{name}_height", "m", f"height of the {text} above rail", "height", f"h_{{{tag}}}"
        )
        for name, text, tag in entries
    }


def wheel_geometry(m, *, profiles=True) -> WheelGeometry:
    """Declare the wheel-rail contact parameters (per wheel) and return their symbols;
    profiles=False leaves out the profile terms (contact_profile_terms), which act only
    through a wheelset's vertical and roll freedom: the contact is then the cone's."""
    P = m.parameter
    r0 = P("rolling_radius", "m", "wheel rolling radius at the centred position", "radius", "r_0")
    l0 = P(
        "contact_half_distance",
        "m",
        "half the lateral distance between the two wheel-rail contact points",
        "length",
        "l_0",
    )
    lam = P("conicity", "1", "equivalent conicity of the wheel tread", "conicity", r"\lambda")
    tangent, slope, radius = contact_profile_terms(m, lam) if profiles else (None, 0, 0)
    creep = CreepCoefficients(
        longitudinal=P(
            "creep_longitudinal",
            "N",
            "longitudinal creep coefficient per wheel (Kalker f11; "
            "Sharma 2013 / Garg & Dukkipati f33)",
            "creep_force",
            "f_{33}",
        ),
        lateral=P(
            "creep_lateral",
            "N",
            "lateral creep coefficient per wheel (Kalker f22; Sharma 2013 / Garg & Dukkipati f11)",
            "creep_force",
            "f_{11}",
        ),
        lateral_spin=P(
            "creep_lateral_spin",
            "N*m",
            "lateral/spin creep coefficient per wheel (Kalker f23; "
            "Sharma 2013 / Garg & Dukkipati f12)",
            "creep_moment",
            "f_{12}",
        ),
        spin=P(
            "creep_spin",
            "N*m^2",
            "spin creep coefficient per wheel (Kalker f33; Sharma 2013 / Garg & Dukkipati f22)",
            "creep_moment2",
            "f_{22}",
        ),
    )
    return WheelGeometry(r0, l0, lam, creep, tangent, slope, radius)


def contact_profile_terms(m, conicity):
    """Declare what wheel and rail profiles add to the conical tread on a knife-edge rail
    (generator.contact_geometry); their cone-on-knife-edge values (switch 0, slope 0,
    depth 0) give the cone's model exactly. Returns the tangent of the contact angle the
    geometry uses, the contact-angle slope and the rail head radius."""
    P = m.parameter
    switch = P(
        "profile_contact_angle",
        "1",
        "1: the tangent of the contact angle is contact_angle_tangent (wheel and rail "
        "profiles); 0: it is the conicity (a conical tread)",
        "switch",
        r"s_{\delta}",
    )
    tangent = P(
        "contact_angle_tangent",
        "1",
        "tangent of the contact angle at the nominal contact, used where profile_contact_angle = 1",
        "contact_tangent",
        r"t_{\delta p}",
    )
    used = m.derived_quantity(
        "contact_tangent",
        (1 - switch) * conicity + switch * tangent,
        "1",
        "tangent of the contact angle the contact geometry uses",
        r"t_{\delta}",
    )
    slope = P(
        "contact_angle_slope",
        "1/m",
        "half the slope of the difference of the tangents of the contact angles (left "
        "minus right) against the lateral shift of the level wheelset; 0 for a cone",
        "contact_curvature",
        r"\kappa_{\delta}",
    )
    depth = P(
        "rail_curvature_depth",
        "m",
        "depth of the rail head's centre of curvature below the nominal contact point "
        "(the head's radius of curvature there times the cosine of the contact angle); "
        "0 for a knife edge",
        "length",
        "d_{r}",
    )
    return used, slope, depth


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


def two_bogie_coach(
    m, *, tags, heights, bolsters=False, car_mass_text="car body mass", car_outline=()
):
    """Declare the bodies of a two-bogie coach and their parameters: car body (5 DoF),
    optionally two bolsters (y, z, roll), two bogie frames (5 DoF) and four spinning
    wheelsets (y, z, roll, yaw), numbered in that order as Sharma (2013) numbers them.
    `tags` are the paper's subscripts per group; `heights` are (name, text, tag) entries
    of heights above rail, which must include the c.g. of every body group. `car_outline`
    is the car body's (length, width, top above rail [m], source), for the runtime's
    checks of points on it and for drawings."""
    g = _gravity_and_preload(m)
    masses = _body_masses(m, tags, bolsters=bolsters, car_mass_text=car_mass_text)
    half_distance = m.parameter(
        "semi_bogie_centre_distance",
        "m",
        "half the distance between bogie centres",
        "length",
        "l_B",
    )
    semi_wheelbase = m.parameter("semi_wheelbase", "m", "half the bogie wheelbase", "length", "l_W")
    wheel = wheel_geometry(m)
    h = heights_above_rail(m, heights)
    axle_load = _axle_load(m, g, masses)
    car_mass, car_inertia = masses["car_body"]
    car = m.body(
        "car_body",
        "car body",
        "car_body",
        mass=car_mass,
        inertia=car_inertia,
        position=(0, 0, h["car_body_cg"]),
        dofs=ALL_DOFS,
        outline=tuple(car_outline),
    )
    xs = {bogie: sign * half_distance for sign, bogie in BOGIES}
    coach = Coach(car, {}, {}, [], xs, wheel, axle_load, h)
    _bogie_bodies(m, coach, masses, semi_wheelbase)
    return coach


def _gravity_and_preload(m):
    """Declare g (the model's gravity) and the switch of the preload geometry; returns g."""
    g = m.parameter(
        "gravitational_acceleration", "m/s^2", "acceleration due to gravity", "acceleration", "g"
    )
    m.gravity = g
    m.parameter(
        "preload_geometry",
        "1",
        "1: the stiffness the static loads create in the "
        "suspension (preload geometry) is in the model; 0: it is left out",
        "switch",
        r"\epsilon_{p}",
    )
    return g


def _body_masses(m, tags, *, bolsters, car_mass_text):
    """{group: (mass, inertias)} of the coach's body groups ('bolster' only with
    bolsters, its inertia the roll one alone)."""
    masses = {
        "car_body": mass_and_inertia(
            m, "car_body", "car body", tags["car_body"], mass_text=car_mass_text
        )
    }
    if bolsters:
        masses["bolster"] = mass_and_inertia(
            m, "bolster", "bolster", tags["bolster"], axes=("roll",)
        )
    masses["bogie_frame"] = mass_and_inertia(m, "bogie_frame", "bogie frame", tags["bogie_frame"])
    masses["wheelset"] = mass_and_inertia(
        m, "wheelset", "wheelset", tags["wheelset"], axes=("roll", "spin", "yaw")
    )
    return masses


def _axle_load(m, g, masses):
    """Declare the static axle load: the share of the sprung bodies and the wheelset."""
    bolsters = "bolster" in masses
    sprung = masses["car_body"][0] / 4 + masses["bogie_frame"][0] / 2
    sprung += masses["bolster"][0] / 2 if bolsters else 0
    return m.derived_quantity(
        "axle_load",
        g * (sprung + masses["wheelset"][0]),
        "N",
        "static axle load: a quarter of the car body, half a "
        + ("bolster and half a " if bolsters else "")
        + "bogie frame, and the wheelset",
        "W",
    )


def _bogie_bodies(m, coach, masses, semi_wheelbase):
    """Declare the bolsters (if any), then the bogie frames, then the wheelsets."""
    h, wheel = coach.heights, coach.wheel
    if "bolster" in masses:
        bolster_mass, (bolster_roll,) = masses["bolster"]
        for bogie, x in coach.bogie_x.items():
            coach.bolsters[bogie] = m.body(
                f"{bogie}_bolster",
                f"{bogie} bolster",
                "bolster",
                mass=bolster_mass,
                inertia=(bolster_roll, 0, 0),
                position=(x, 0, h["bolster_cg"]),
                dofs=("y", "z", "roll"),
            )
    frame_mass, frame_inertia = masses["bogie_frame"]
    for bogie, x in coach.bogie_x.items():
        coach.frames[bogie] = m.body(
            f"{bogie}_bogie_frame",
            f"{bogie} bogie frame",
            "bogie_frame",
            mass=frame_mass,
            inertia=frame_inertia,
            position=(x, 0, h["bogie_frame_cg"]),
            dofs=ALL_DOFS,
        )
    ws_mass, ws_inertia = masses["wheelset"]
    for bogie, xb in coach.bogie_x.items():
        for axle_sign, axle in AXLES:
            x = xb + axle_sign * semi_wheelbase
            ws = m.body(
                f"{bogie}_{axle}_wheelset",
                f"{bogie} bogie {axle} wheelset",
                "wheelset",
                mass=ws_mass,
                inertia=ws_inertia,
                position=(x, 0, wheel.rolling_radius),
                dofs=("y", "z", "roll", "yaw"),
                spin_radius=wheel.rolling_radius,
            )
            coach.wheelsets.append((bogie, x, ws))


def element(m, name, a, b, *, at, direction, stiffness_damping, stage):
    """A spring-damper from a (stiffness, damping) pair (either may be None)."""
    stiffness, damping = stiffness_damping
    return m.spring_damper(
        name, a, b, at=at, direction=direction, stiffness=stiffness, damping=damping, stage=stage
    )
