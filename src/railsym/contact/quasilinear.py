"""The linear model's contact from a contact table: the quasi-linear contact at an amplitude.

The linear model describes each wheel's contact by six numbers (generator/contact_geometry.py
says how each enters): the conicity lambda (the rolling-radius difference, in the
creepages), the tangent t of the contact angle (the roll coupling and the yaw term of the
gravitational stiffness), the contact-angle slope kappa (the lateral gravitational
stiffness), the depth d of the rail head's centre of curvature below the contact point,
the rolling radius r0 and the contact half-distance l0. From a table of the level wheelset
(EN 15302's set-up, roll=False):

- lambda is the equivalent conicity at the amplitude A by the chosen method (EN 15302
  Annex B, Klingel's formula, or Annex C, linear regression of delta_r);
- t and kappa are quasi-linearised at the same amplitude by the least-squares line of
  Annex C, applied (an extension of the standard, which treats delta_r only) to the
  table's roll angle, which the level wheelset takes as t y / l0 to first order, and to
  the difference of the tangents of the contact angles, whose slope is 2 kappa;
- d, r0 and l0 are the values at the centred position, d = rho cos(delta) from the rail
  head's curvature at the contact.

With the amplitude 0 every slope is the table's exact derivative at y = 0: the linearisation
proper, in which lambda is the linear conicity (half the slope of delta_r).

A pair that is not its own mirror image (another profile or rolling radius on one wheel)
runs about its kinematic equilibrium, where delta_r = 0 (conicity.equilibrium_shift_mm):
the oscillation's centre is there, and the "centred" values and the amplitude-0 slopes are
the table's interpolants at that shift. The linear model then describes the motion about
that offset running position.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np

from .conicity import ANNEX_B, ANNEX_C, equilibrium_shift_mm, equivalent_conicity
from .errors import AmplitudeError, SetupError
from .table import ContactTable, as_table

METHODS = {"klingel": ANNEX_B, "regression": ANNEX_C}
SHORT = {"klingel": "EN 15302 Annex B (Klingel)", "regression": "EN 15302 Annex C (regression)"}
NOMINAL = "the exact slopes at the centred position (amplitude 0)"
#: The parameters the contact sets, in the order they are listed.
PARAMETERS = (
    "conicity",
    "profile_contact_angle",
    "contact_angle_tangent",
    "contact_angle_slope",
    "rail_curvature_depth",
    "rolling_radius",
    "contact_half_distance",
)


@dataclasses.dataclass(frozen=True, kw_only=True)
class LinearContact:
    """The linear model's contact values from a contact table, SI units, with where they
    came from.

    Parameters
    ----------
    conicity : float
        The equivalent conicity.
    contact_angle_tangent : float
        The tangent of the contact angle at the centred position.
    contact_angle_slope_per_m : float
        The slope of the contact-angle difference [1/m].
    rail_curvature_depth_m : float
        The depth of the rail head's centre of curvature below the contact [m].
    rolling_radius_m : float
        The rolling radius [m].
    contact_half_distance_m : float
        Half the distance between the contacts [m].
    amplitude_mm : float
        The amplitude the conicity was taken at [mm].
    method : {"klingel", "regression", "nominal"}
        How.
    origin : str
        The profile pair and track in words.
    equilibrium_mm : float
        The shift the wheelset runs about (0 unless the wheels differ).

    Examples
    --------
    >>> from railsym.contact import contact_table, track_setup
    >>> table = contact_table("S1002", "60E1", track_setup("standard"))
    >>> from railsym.contact import linear_contact
    >>> linear_contact(table).origin
    'wheel S1002 on rail 60E1, gauge 1435 mm, flange-back 1360 mm, rails 1:40'
    """

    conicity: float
    contact_angle_tangent: float
    contact_angle_slope_per_m: float
    rail_curvature_depth_m: float
    rolling_radius_m: float
    contact_half_distance_m: float
    amplitude_mm: float
    method: str
    origin: str
    equilibrium_mm: float = 0.0

    def values(self) -> dict:
        """{model parameter: value} (profile_contact_angle 1: the contact angle is t)."""
        return dict(
            zip(
                PARAMETERS,
                (self.conicity, 1.0, self.contact_angle_tangent, self.contact_angle_slope_per_m,
                 self.rail_curvature_depth_m, self.rolling_radius_m,
                 self.contact_half_distance_m),
                strict=True,
            )
        )  # fmt: skip

    @property
    def _centred(self):
        """Where the values 'at the centred contact' are taken, in words."""
        if self.equilibrium_mm == 0.0:
            return "the centred contact", "y = 0", NOMINAL
        shift = f"the equilibrium shift {self.equilibrium_mm:.3g} mm (delta_r = 0)"
        nominal = f"the slopes at the equilibrium shift {self.equilibrium_mm:.3g} mm, amplitude 0"
        return f"the contact at {shift}", shift, nominal

    def sources(self) -> dict:
        """{model parameter: where its value came from}, one sentence each."""
        centred, shift, nominal = self._centred
        at = nominal if self.method == "nominal" else f"amplitude {self.amplitude_mm:g} mm"
        if self.method != "nominal" and self.equilibrium_mm != 0.0:
            at += f" of the oscillation off centre ({shift})"
        line = "the least-squares line of EN 15302 Annex C over the amplitude"
        slopes = line if self.method != "nominal" else f"the exact slope at {shift}"
        conicity = METHODS.get(self.method, f"half the slope of delta_r at {shift}")
        return {
            "conicity": f"equivalent conicity, {conicity}, {at}: {self.origin}",
            "profile_contact_angle": f"1: the contact angle of the profiles: {self.origin}",
            "contact_angle_tangent": f"l0 times the roll angle's slope by {slopes}, {at}: "
            f"{self.origin}",
            "contact_angle_slope": "half the slope of tan(left contact angle) - tan(right) "
            f"by {slopes}, {at}: {self.origin}",
            "rail_curvature_depth": "rail head radius of curvature times the cosine of the "
            f"contact angle at {centred}: {self.origin}",
            "rolling_radius": f"mean rolling radius at {centred}: {self.origin}",
            "contact_half_distance": "half the distance between the "
            + ("centred contact points" if self.equilibrium_mm == 0.0 else
               f"contact points at {shift}") + f": {self.origin}",
        }  # fmt: skip

    def linearised(self) -> str:
        """What a linear result on this contact is linearised at, for its label."""
        if self.method == "nominal":
            where = "the centred position" if self.equilibrium_mm == 0.0 else self._centred[1]
            return f"zero amplitude: the table's slopes at {where}"
        about = "" if self.equilibrium_mm == 0.0 else f" about {self._centred[1]}"
        return (
            f"equivalent conicity {self.conicity:.4f} at {self.amplitude_mm:g} mm amplitude" + about
        )

    def describe(self) -> str:
        """One line: the values and where they came from."""
        _, shift, nominal = self._centred
        how = nominal if self.method == "nominal" else (
            f"{SHORT[self.method]} at {self.amplitude_mm:g} mm amplitude"
        )  # fmt: skip
        about = "" if self.equilibrium_mm == 0.0 else f", about {shift}"
        return (
            f"contact from profiles, {self.origin}{about}: conicity {self.conicity:.4f} "
            f"({how}); tan contact angle {self.contact_angle_tangent:.4f}, contact-angle "
            f"slope {self.contact_angle_slope_per_m:.3g} 1/m, rail curvature depth "
            f"{self.rail_curvature_depth_m * 1e3:.1f} mm, r0 "
            f"{self.rolling_radius_m * 1e3:.2f} mm, l0 "
            f"{self.contact_half_distance_m * 1e3:.2f} mm"
        )

    def as_dict(self) -> dict:
        return {
            "values": self.values(),
            "amplitude_mm": self.amplitude_mm,
            "method": METHODS.get(self.method, self._centred[2]),
            "origin": self.origin,
            "linearised_at": self.linearised(),
            "equilibrium_shift_mm": self.equilibrium_mm,
        }


def linear_contact(table: ContactTable, *, amplitude_mm=3.0, method="klingel"):
    """The linear model's contact values from a contact table at an amplitude: conicity,
    rolling radius, contact half-distance and the gravitational-stiffness terms.

    Parameters
    ----------
    table : ContactTable
        The profile pair's table (`contact_table`).
    amplitude_mm : float
        The amplitude [mm]; 0 takes the exact linearisation at y = 0 (`method` unused).
    method : {"klingel", "regression"}
        EN 15302 Annex B or Annex C.

    Returns
    -------
    LinearContact
        The values in SI units, with their origin in words.

    Raises
    ------
    railsym.contact.AmplitudeError
        An amplitude beyond flange contact.

    Examples
    --------
    >>> from railsym.contact import contact_table, track_setup
    >>> table = contact_table("S1002", "60E1", track_setup("standard"))
    >>> from railsym.contact import linear_contact
    >>> contact = linear_contact(table, amplitude_mm=3.0)
    >>> round(contact.conicity, 4), contact.method
    (0.1804, 'klingel')
    """
    if method not in METHODS:
        raise AmplitudeError(f"conicity method {method!r}: expected 'klingel' or 'regression'")
    if as_table(table, "linear_contact").setup.get("roll"):
        raise SetupError(
            "the linear model reads a table of the level wheelset (roll=False): its own "
            "roll kinematics add the rest"
        )
    equilibrium = equilibrium_shift_mm(table)
    nominal = table.nominal if equilibrium == 0.0 else table.contact_at(equilibrium)
    amplitude = _amplitude(amplitude_mm)
    if amplitude == 0.0:
        conicity = nominal.conicity
        roll_slope, delta_tan_slope = nominal.roll_slope_per_mm, nominal.delta_tan_slope_per_mm
        method = "nominal"
    else:
        try:
            curve = equivalent_conicity(table, [amplitude])
        except AmplitudeError as exc:  # the one amplitude of this function's argument
            raise exc.renamed("amplitude_mm") if exc.argument else exc from None
        conicity = float(getattr(curve, method)[0])
        centre = float(curve.centre_mm[0])
        roll_slope = _regression_slope(table, "roll_angle_rad", centre, amplitude)
        delta_tan_slope = _regression_slope(table, "delta_tan_contact_angle", centre, amplitude)
    if not np.isfinite(conicity):
        raise AmplitudeError(
            f"no equivalent conicity at {amplitude:g} mm: delta_r changes sign more than "
            "once over the oscillation (smooth the measured profile)"
        )
    return LinearContact(
        conicity=conicity,
        contact_angle_tangent=nominal.contact_half_distance_mm * roll_slope,
        contact_angle_slope_per_m=0.5e3 * delta_tan_slope,
        rail_curvature_depth_m=_depth_m(nominal),
        rolling_radius_m=nominal.rolling_radius_mm / 1e3,
        contact_half_distance_m=nominal.contact_half_distance_mm / 1e3,
        amplitude_mm=amplitude,
        method=method,
        origin=origin(table),
        equilibrium_mm=equilibrium,
    )


def _amplitude(amplitude_mm):
    try:
        amplitude = float(amplitude_mm)
    except (TypeError, ValueError):
        raise AmplitudeError(
            argument="amplitude_mm", value=amplitude_mm, reason="is not a number (mm)"
        ) from None
    if not (np.isfinite(amplitude) and amplitude >= 0.0):
        raise AmplitudeError(
            argument="amplitude_mm", value=amplitude, reason="must be a finite length >= 0 (mm)"
        )
    return amplitude


def _regression_slope(table, key, centre, amplitude):
    """Slope of the least-squares line through the table's interpolant of `key` over
    [c - A, c + A]: 3 / (2 A^3) times the integral of (y - c) f(y), by parts exactly
    on the piecewise polynomial (as conicity._regression does for delta_r)."""
    once = table.interpolant(key).antiderivative()
    twice = once.antiderivative()
    a, b = centre - amplitude, centre + amplitude
    moment = amplitude * (once(b) + once(a)) - (twice(b) - twice(a))
    return float(moment / (2.0 * amplitude**3 / 3.0))


def _depth_m(nominal):
    """d = rho cos(delta) of the two rails at the centred contact (mean of both sides), in
    m; 0 for a knife edge. A rail head concave at the contact has no such centre above
    the rail and is refused."""
    depths = []
    for side in ("left", "right"):
        curvature = getattr(nominal, f"rail_curvature_{side}_per_mm")
        angle = getattr(nominal, f"contact_angle_{side}_rad")
        if not curvature > 0:
            raise SetupError(
                f"the {side} rail head is not convex at the centred contact (curvature "
                f"{curvature:.3g} 1/mm): the linear model needs a crowned rail head there"
            )
        depths.append(np.cos(angle) / curvature)
    return float(np.mean(depths)) / 1e3


def origin(table: ContactTable) -> str:
    """The profile pair and track of a table in words (the wheels' rolling radii where they
    are not the default 460 mm)."""
    from .track import Track

    setup = table.setup
    track = setup["track"]
    wheels, rails = (_pair(setup[k]) for k in ("wheels", "rails"))
    inclination = "upright" if track.inclination == 0 else f"1:{1 / track.inclination:g}"
    left, right = track.rolling_radius_left_mm, track.rolling_radius_right_mm
    radii = (
        f", rolling radii {left:g} (left) / {right:g} (right) mm"
        if left != right
        else ""
        if left == Track.rolling_radius_left_mm
        else f", rolling radius {left:g} mm"
    )
    return (
        f"wheel {wheels} on rail {rails}, gauge {track.gauge_mm:g} mm, flange-back "
        f"{track.flange_back_mm:g} mm, rails {inclination}{radii}"
    )  # fmt: skip


def _pair(names):
    return names[0] if names[0] == names[1] else f"{names[0]} (left) / {names[1]} (right)"


def with_contact(vehicle, contact: LinearContact):
    """The vehicle with its contact values from `contact`, each with its source.

    A model without the profile terms (no vertical or roll freedom at its wheels) takes
    the conicity, rolling radius and contact half-distance only, and says so in a warning.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    contact : LinearContact
        From `linear_contact`.

    Returns
    -------
    Vehicle
        A new vehicle; `vehicle` is unchanged.

    Examples
    --------
    >>> import railsym
    >>> from railsym.contact import contact_table, track_setup
    >>> table = contact_table("S1002", "60E1", track_setup("standard"))
    >>> coach = railsym.with_contact(railsym.load("icf37"), railsym.linear_contact(table))
    >>> round(coach.params.values["conicity"].value, 4)
    0.1804
    """
    from ..vehicle.parameters import check_value
    from ..vehicle.vehicle import Vehicle

    _check_vehicle(vehicle, "with_contact")
    if not isinstance(contact, LinearContact):
        raise SetupError(
            f"with_contact takes a LinearContact, got {type(contact).__name__}: give "
            "railsym.linear_contact(table, amplitude_mm=..., method=...)"
        )
    names = vehicle.model.parameter_names
    missing = [n for n in ("conicity", "rolling_radius", "contact_half_distance") if n not in names]
    if missing:
        raise SetupError(
            f"model {vehicle.name} has no parameter {missing[0]!r}: its contact is not "
            "described by profiles"
        )
    if any(n not in names for n in PARAMETERS):
        warnings.warn(
            f"model {vehicle.name} has no contact-angle terms (no vertical or roll freedom "
            "at its wheels): only the conicity, rolling radius and contact half-distance "
            "come from the profiles",
            stacklevel=2,
        )
    params = vehicle.params
    sources = contact.sources()
    for name, value in contact.values().items():
        if name in names:
            checked = check_value(vehicle.model.spec(name), value, "contact from profiles")
            params = params.with_values({name: checked}, sources[name], "derived")
    return Vehicle(vehicle.model, params)


def _check_vehicle(vehicle, function):
    from ..vehicle.vehicle import Vehicle

    if not isinstance(vehicle, Vehicle):
        raise SetupError(
            f"{function} takes a Vehicle, got {type(vehicle).__name__} {vehicle!r:.40}: give "
            "railsym.load(model name)"
        )


def on_profiles(
    vehicle, wheel, rail, track=None, *, amplitude_mm=3.0, method="klingel", step_mm=0.05
):
    """The vehicle on a wheel and rail profile pair: the contact table (kept for the
    session: see `cached_table`), its quasi-linear contact at the amplitude, and the
    vehicle with it, in one step.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    wheel, rail : str, path or Profile
        Built-in names, files or Profiles.
    track : Track, str or float, optional
        A Track, a gauge name or a gauge in mm (`track_setup`'s other defaults).
    amplitude_mm : float
        The amplitude the conicity is taken at [mm]; 0 the exact slopes at y = 0.
    method : {"klingel", "regression"}
        EN 15302 Annex B or Annex C.
    step_mm : float
        The table's shift grid [mm].

    Returns
    -------
    Vehicle
        The vehicle with the contact's values, each with its source.

    Raises
    ------
    railsym.InputError
        An unknown profile, a set-up off its domain, an amplitude beyond flange contact.

    Examples
    --------
    >>> import railsym
    >>> coach = railsym.on_profiles(railsym.load("icf37"), "S1002", "60E1",
    ...                             railsym.track_setup("indian-broad"))
    >>> round(coach.params.values["conicity"].value, 4)
    0.1648
    """
    _check_vehicle(vehicle, "on_profiles")
    table = cached_table(wheel, rail, track, step_mm=step_mm)
    return with_contact(vehicle, linear_contact(table, amplitude_mm=amplitude_mm, method=method))


def cached_table(wheel, rail, track=None, *, step_mm=0.05):
    """`contact_table` of built-in names or files, kept for the session (the last 16), so
    that a study over a pair's amplitudes or a vehicle's parameters builds its table once.

    A file is known by its path, size and modification time; Profiles are not kept.

    Parameters
    ----------
    wheel, rail : str or path
        Built-in names or files.
    track : Track, str or float, optional
        As for `contact_table`.
    step_mm : float
        The shift grid [mm].

    Returns
    -------
    ContactTable
        The same object for the same inputs.

    Examples
    --------
    >>> from railsym.contact import cached_table
    >>> cached_table("S1002", "60E1", "standard") is cached_table("S1002", "60E1", "standard")
    True
    """
    from .geometry import contact_table
    from .track import as_track

    track = as_track(track)
    try:
        key = (_file_key(wheel), _file_key(rail), track, float(step_mm))
    except TypeError:  # a Profile or a pair of them
        return contact_table(wheel, rail, track, step_mm=step_mm)
    if key not in _TABLES:
        _TABLES[key] = contact_table(wheel, rail, track, step_mm=step_mm)
        while len(_TABLES) > 16:
            _TABLES.pop(next(iter(_TABLES)))
    return _TABLES[key]


_TABLES: dict = {}


def _file_key(spec):
    from pathlib import Path

    if not isinstance(spec, str | Path):
        raise TypeError("not a name or a file")
    path = Path(spec)
    if path.is_file():
        stat = path.stat()
        return (str(path.resolve()), stat.st_size, stat.st_mtime_ns)
    return str(spec).strip().lower()
