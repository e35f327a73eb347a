"""Wheel and rail cross-section profiles as data with their source.

Coordinates, the same for every profile whatever its side: y lateral and z vertical, both
in mm; y positive towards the field side (away from the track centre), z positive up. This
is the orientation of the EN 15302 reference files, so such a two-column file works as it
is. A right and a left wheel of the same shape are the same Profile; the track mirrors it.

Wheel: origin at the tape circle. z = 0 is the nominal rolling radius r0, the radius at y
is r0 - z(y) (z is negative on the flange); the inner (back) face of the wheel lies at
y = back_face_mm, -70 mm for EN 13715 profiles such as S1002 (tape circle 70 mm from the
inner face). Rail: any origin (the track places the rail by its gauge point); the points are
upright (rail axis vertical) unless `inclination` states the cant already in them, and the
running surface (the level the gauge is measured a stated height below) is the highest
point unless `top_mm` states its z. A stated level holds for the cant the points are in:
where the track turns the rail to another inclination, the gauge is measured from the
turned head's highest point (track.place_rail).

CSV files (read_csv): one point a line, y then z in mm, separated by commas, semicolons,
tabs or spaces; further columns are ignored. Lines starting with '#' are comments; a comment
of the form '# key: value' sets an option (keyword arguments win, but for kind: the
keyword is the role the file is read for, and a header that states another is refused):

    # kind: wheel            (or rail)
    # lateral: field         y grows towards the field side (default) or 'centre'
    # vertical: up           z grows upwards (default) or 'down'
    # side: left             informative only: which wheel or rail was measured
    # back_face_mm: -70      wheels: lateral position of the inner face
    # inclination: 1:40      rails: cant already in the points ('none', '1:20', 0.05)
    # top_of_rail_mm: 0      rails: z of the running surface (default: the highest point)
    # name: ...  / # source: ...

Keys are read regardless of case, with '-' for '_' and without their '_mm' ('# Top-of-rail:
0 mm' is top_of_rail_mm); lengths may carry their unit 'mm'. A setting of the other kind
(a wheel's back face on a rail) is refused.

SIMPACK .prw (wheel) and .prr (rail) files (read_simpack): the points between point.begin
and point.end, with the header's mirror, inversion, shift and length-unit settings applied;
SIMPACK's z points down, so z is negated.

Points must run along the profile without turning back laterally (no undercut, no loop),
and are reordered if given from the field side to the flange side. A measured profile
(noisy, unevenly spaced) is put on a uniform arc-length grid and smoothed, without
shifting it, by Profile.resampled(step_mm=0.1, smooth_mm=0.3) before the contact geometry
uses it: the geometry takes the points as the exact surface.
"""

from __future__ import annotations

import dataclasses
import re
from functools import cached_property
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.ndimage import gaussian_filter1d

from .errors import ProfileError

#: Fewer points cannot describe a tread or a rail head.
MIN_POINTS = 10
#: A measured profile has a few thousand points; more is a mistake (or a 3D scan).
MAX_POINTS = 100_000
#: A wheel profile spans about 135 mm, a rail head about 75 mm; below 5 mm nothing is
#: described, above 1 m the unit is wrong.
MIN_EXTENT_MM, MAX_EXTENT_MM = 5.0, 1000.0
#: Grid of the smoothing filter along the arc (mm).
SMOOTHING_GRID_MM = 0.01
#: Two consecutive points closer than this are the same point.
REPEAT_TOLERANCE_MM = 1e-9
KINDS = ("wheel", "rail")
#: A rail's stated top-of-rail level lies within this of its highest point: farther, it is
#: another length (the rail's height, a sign) taken for the running surface's level.
MAX_TOP_OFFSET_MM = 5.0
#: EN 13715 (and S1002): the tape circle lies 70 mm from the inner face of the wheel.
EN13715_BACK_FACE_MM = -70.0


@dataclasses.dataclass(frozen=True, eq=False, kw_only=True)
class Profile:
    """A validated profile in the convention of the module's docstring (make one with
    `make_profile` or `load_profile`, which check the points).

    Parameters
    ----------
    y, z : ndarray
        The points, lateral and vertical [mm].
    kind : {"wheel", "rail"}
        Its role.
    name : str
        Its name in outputs.
    source : str
        Where its points come from.
    back_face_mm : float, optional
        A wheel's inner face, laterally [mm].
    inclination : float
        A rail's cant already in its points (a tangent).
    top_mm : float, optional
        A rail's running-surface level [mm] (default: its highest point).
    side : {"left", "right"}, optional
        Which wheel or rail was measured (informative).

    Examples
    --------
    >>> from railsym.contact import load_profile
    >>> wheel = load_profile("S1002")
    >>> wheel.kind, wheel.back_face_mm
    ('wheel', -70.0)
    """

    y: np.ndarray
    z: np.ndarray
    kind: str
    name: str
    source: str = ""
    back_face_mm: float | None = None
    inclination: float = 0.0
    top_mm: float | None = None
    side: str | None = None

    @cached_property
    def spline(self) -> CubicSpline:
        """z(y) through the points: the surface the contact geometry works on."""
        return CubicSpline(self.y, self.z)

    def height(self, y):
        return self.spline(y)

    def surface(self, y):
        """z, dz/dy and d2z/dy2 at y in one pass over the spline's cubic pieces (the
        geometry evaluates these together many times; scipy would take three calls)."""
        spline = self.spline
        x = np.asarray(y, dtype=float)
        i = np.searchsorted(spline.x[1:-1], x, side="right")  # the piece, 0 .. n - 2
        t = x - spline.x[i]
        c0, c1, c2, c3 = spline.c[:, i]
        return (
            ((c0 * t + c1) * t + c2) * t + c3,
            (3 * c0 * t + 2 * c1) * t + c2,
            6 * c0 * t + 2 * c1,
        )

    @property
    def extent(self) -> tuple[float, float]:
        return float(self.y[0]), float(self.y[-1])

    def replace(self, **changes) -> Profile:
        return make_profile(**{**_fields(self), **changes})

    def mirrored(self) -> Profile:
        """The same points with y negated: for points given with y towards the track
        centre (or a profile of the other side drawn in the same frame)."""
        return self.replace(y=-self.y[::-1], z=self.z[::-1], name=f"{self.name} (mirrored)")

    def resampled(self, *, step_mm=0.1, smooth_mm=None) -> Profile:
        """The profile on a uniform arc-length grid (points every step_mm along the
        curve), from a cubic spline through the points in their arc length s. With
        smooth_mm, first smoothed by a Gaussian filter of that standard deviation along
        the arc (on a 0.01 mm grid between the points joined by straight lines, both
        coordinates): a symmetric, zero-phase kernel, so
        noise goes without shifting the profile; its one bias is a shrink of
        smooth_mm^2 / (2 R) towards the centre of a radius R (0.01 mm at S1002's 13 mm
        flange root for smooth_mm = 0.5; within about 3 smooth_mm of the profile's ends
        the ends are held). 0.2 to 0.5 mm suits profiles measured every 0.1 to 0.2 mm."""
        _check_step(step_mm)
        s = np.r_[0.0, np.cumsum(np.hypot(np.diff(self.y), np.diff(self.z)))]
        fy, fz = CubicSpline(s, self.y), CubicSpline(s, self.z)
        how = "interpolating cubic spline in arc length"
        if smooth_mm is not None:
            if not (np.isfinite(smooth_mm) and 0.01 <= smooth_mm <= 5.0):
                raise ProfileError(f"smooth_mm = {smooth_mm:g} must lie between 0.01 and 5 mm")
            fine = np.linspace(0.0, s[-1], int(s[-1] / SMOOTHING_GRID_MM) + 1)
            width = smooth_mm / (fine[1] - fine[0])
            # linear between the points: a cubic through noisy, uneven points rings
            y = gaussian_filter1d(np.interp(fine, s, self.y), width, mode="nearest")
            z = gaussian_filter1d(np.interp(fine, s, self.z), width, mode="nearest")
            fy, fz = CubicSpline(fine, y), CubicSpline(fine, z)
            how += f", Gaussian filter of {smooth_mm:g} mm along the arc (zero phase)"
        grid = np.linspace(0.0, s[-1], max(int(round(s[-1] / step_mm)), MIN_POINTS) + 1)
        return self.replace(
            y=fy(grid),
            z=fz(grid),
            source=f"{self.source}; resampled every {step_mm:g} mm of arc length, {how}",
        )


def _fields(profile: Profile) -> dict:
    return {f.name: getattr(profile, f.name) for f in dataclasses.fields(profile)}


def make_profile(
    y,
    z,
    *,
    kind,
    name,
    source="",
    back_face_mm=None,
    inclination=0.0,
    top_mm=None,
    side=None,
) -> Profile:
    """A Profile from points in mm, checked and put in lateral order, so that a bad point
    is refused where it is given rather than inside a contact search.

    Parameters
    ----------
    y, z : array_like
        The points [mm], in the module docstring's orientation.
    kind : {"wheel", "rail"}
        Its role.
    name : str
        Its name in outputs.
    source : str
        Where the points come from.
    back_face_mm : float, optional
        A wheel's inner face [mm].
    inclination : float
        A rail's cant already in its points (a tangent).
    top_mm : float, optional
        A rail's running-surface level [mm].
    side : {"left", "right"}, optional
        Which one was measured.

    Returns
    -------
    Profile
        The profile.

    Raises
    ------
    railsym.contact.ProfileError
        Too few or too many points, repeated or unsorted points, a loop, NaN.

    Examples
    --------
    >>> import numpy as np
    >>> from railsym.contact import make_profile
    >>> y = np.linspace(-20, 20, 41)
    >>> make_profile(y, y**2 / 400, kind="rail", name="crown").kind
    'rail'
    """
    if kind not in KINDS:
        raise ProfileError(f"profile '{name}': kind must be 'wheel' or 'rail', got {kind!r}")
    _check_own_settings(kind, name, back_face_mm, top_mm)
    y, z = check_points(y, z, name=name)
    if kind == "wheel":
        back_face_mm = EN13715_BACK_FACE_MM if back_face_mm is None else float(back_face_mm)
        if not (np.isfinite(back_face_mm) and y[0] - 20.0 <= back_face_mm <= 0.0):
            raise ProfileError(
                argument="back_face_mm",
                value=back_face_mm,
                reason=f"must lie between the profile's inner end - 20 mm ({y[0] - 20:g}) "
                "and the tape circle (0)",
                prefix=f"wheel profile '{name}': ",
            )
    if top_mm is not None:
        top_mm = float(top_mm)
        if not (np.isfinite(top_mm) and abs(top_mm - z.max()) <= MAX_TOP_OFFSET_MM):
            raise ProfileError(
                argument="top_mm",
                value=top_mm,
                reason=f"must lie within {MAX_TOP_OFFSET_MM:g} mm of the profile's highest "
                f"point (z = {z.max():.3g} mm)",
                prefix=f"rail profile '{name}': ",
            )
    inclination = float(inclination)
    if not (np.isfinite(inclination) and abs(inclination) <= 0.2):
        raise ProfileError(
            argument="inclination",
            value=inclination,
            reason="is not a rail cant (|tan| <= 0.2; 1:40 is 0.025)",
            prefix=f"rail profile '{name}': ",
        )
    for array in (y, z):
        array.setflags(write=False)
    return Profile(
        y=y,
        z=z,
        kind=kind,
        name=name,
        source=source,
        back_face_mm=back_face_mm,
        inclination=inclination,
        top_mm=top_mm,
        side=side,
    )


def _check_own_settings(kind, name, back_face_mm, top_mm):
    """A wheel has no top of rail and a rail no back face: such a setting is a mistake
    (a rail file given as a wheel, a header copied from the other kind), not ignored."""
    other = {"wheel": ("top_mm", top_mm, "rail's"), "rail": ("back_face_mm", back_face_mm,
                                                               "wheel's")}[kind]  # fmt: skip
    if other[1] is not None:
        raise ProfileError(
            argument=other[0],
            value=other[1],
            reason=f"is a {other[2]} setting, not a {kind}'s",
            prefix=f"{kind} profile '{name}': ",
        )


def check_points(y, z, *, name):
    """Finite, bounded in number, in mm, lateral order without repeats, turns or loops;
    returns float arrays in increasing y (reversed if given the other way round)."""
    try:
        y = np.array(y, dtype=float).ravel()
        z = np.array(z, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ProfileError(f"profile '{name}': points must be numbers (y, z in mm)") from None
    if y.size != z.size:
        raise ProfileError(f"profile '{name}': {y.size} y values but {z.size} z values")
    if not (MIN_POINTS <= y.size <= MAX_POINTS):
        raise ProfileError(
            f"profile '{name}': {y.size} points; a profile needs {MIN_POINTS} to "
            f"{MAX_POINTS} points"
        )
    bad = np.flatnonzero(~(np.isfinite(y) & np.isfinite(z)))
    if bad.size:
        raise ProfileError(
            f"profile '{name}': point {bad[0] + 1} is not a finite number "
            f"(y = {y[bad[0]]}, z = {z[bad[0]]})"
        )
    _check_units(y, z, name)
    if y[-1] < y[0]:
        y, z = y[::-1].copy(), z[::-1].copy()
    _check_order(y, z, name)
    return y, z


def _check_units(y, z, name):
    extent = max(np.ptp(y), np.ptp(z))
    if extent < 1.0:
        raise ProfileError(
            f"profile '{name}': the points span only {extent:.4g} in y and z; they look like "
            "metres, give millimetres"
        )
    if np.ptp(y) < MIN_EXTENT_MM:
        raise ProfileError(
            f"profile '{name}': the points span {np.ptp(y):.3g} mm laterally; a profile "
            f"spans at least {MIN_EXTENT_MM:g} mm (are they in mm?)"
        )
    if extent > MAX_EXTENT_MM:
        raise ProfileError(
            f"profile '{name}': the points span {extent:.4g} mm; a wheel or rail profile "
            f"spans less than {MAX_EXTENT_MM:g} mm: give millimetres (not micrometres)"
        )


def _check_order(y, z, name):
    dy, dz = np.diff(y), np.diff(z)
    repeated = np.flatnonzero((np.abs(dy) < REPEAT_TOLERANCE_MM) & (np.abs(dz) < 1e-9))
    if repeated.size:
        k = repeated[0]
        raise ProfileError(
            f"profile '{name}': point {k + 2} repeats point {k + 1} (y = {y[k]:g}, "
            f"z = {z[k]:g} mm); remove repeated points"
        )
    back = np.flatnonzero(dy <= 0)
    if not back.size:
        return
    k = back[0]
    crossing = _first_crossing(y, z)
    if crossing is not None:
        i, j = crossing
        raise ProfileError(
            f"profile '{name}': the profile crosses itself (a loop: the segment from point "
            f"{i + 1} meets the segment from point {j + 1}); remove the loop"
        )
    turns = int(np.count_nonzero(np.diff(np.sign(dy[dy != 0])) != 0))
    what = "the points are unsorted" if turns > 2 else "the profile turns back laterally"
    raise ProfileError(
        f"profile '{name}': {what}: y goes from {y[k]:g} to {y[k + 1]:g} mm at point "
        f"{k + 2} ({turns} reversals); give the points in lateral order, without undercut"
    )


def _first_crossing(y, z, limit=4000):
    """The first pair of non-adjacent segments that intersect, or None (profiles longer
    than `limit` points are only checked for order, not for loops)."""
    if y.size > limit:
        return None
    p, r = np.c_[y[:-1], z[:-1]], np.c_[np.diff(y), np.diff(z)]
    q = p[None, :, :] - p[:, None, :]
    rxs = r[:, None, 0] * r[None, :, 1] - r[:, None, 1] * r[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (q[..., 0] * r[None, :, 1] - q[..., 1] * r[None, :, 0]) / rxs
        u = (q[..., 0] * r[:, None, 1] - q[..., 1] * r[:, None, 0]) / rxs
    hit = (t > 0) & (t < 1) & (u > 0) & (u < 1)
    hit &= np.abs(np.subtract.outer(np.arange(len(p)), np.arange(len(p)))) > 1
    pairs = np.argwhere(np.triu(hit))
    return None if not pairs.size else tuple(int(v) for v in pairs[0])


def _check_step(step_mm):
    if not (np.isfinite(step_mm) and 0.001 <= step_mm <= 5.0):
        raise ProfileError(f"step_mm = {step_mm:g} must lie between 0.001 and 5 mm")


# ----------------------------------------------------------------------------- readers

_HEADER = re.compile(r"^#\s*([A-Za-z][A-Za-z_-]*)\s*[:=]\s*(.*?)\s*$")
_OPTIONS = ("kind", "lateral", "vertical", "side", "back_face_mm", "inclination",
            "top_of_rail_mm", "name", "source")  # fmt: skip
#: make_profile's arguments that a header key sets under another name.
_ARGUMENTS = {"top_mm": "top_of_rail_mm"}


def _header_key(text):
    """A header's key as an option: case, '-' for '_' and the unit '_mm' left out are
    the same key ('Top-of-rail' is top_of_rail_mm); None where it is no option (a plain
    comment such as '# measured: 2024')."""
    key = text.lower().replace("-", "_")
    for option in (key, f"{key}_mm"):
        if option in _OPTIONS:
            return option
    return None


def read_csv(path, **options) -> Profile:
    r"""A profile from a CSV or plain two-column file (its format in the module's
    docstring): how a measured profile comes in.

    Parameters
    ----------
    path : str or path
        The file.
    **options
        Settings the file's '# key: value' lines may also state (kind, lateral, vertical,
        back_face_mm, inclination, top_of_rail_mm, name, source); keywords win, but a
        header stating another kind is refused.

    Returns
    -------
    Profile
        The profile.

    Raises
    ------
    railsym.contact.ProfileError
        An unreadable file or bad points, naming the file and line.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from railsym.contact import read_csv
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "crown.csv"
    >>> points = "".join(f"{y},{y * y / 400}\n" for y in range(-20, 21))
    >>> _ = path.write_text("# kind: rail\n" + points)
    >>> read_csv(path).name
    'crown'
    """
    path = Path(path)
    text = _read_text(path)
    header, rows = {}, []
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            match = _HEADER.match(stripped)
            key = match and _header_key(match.group(1))
            if key:
                header[key] = match.group(2)
            continue
        separators = r"[;\s]+" if ";" in stripped else r"[,\s]+"  # '1,5;2,5': decimal commas
        fields = [f for f in re.split(separators, stripped) if f]
        try:
            rows.append((float(fields[0]), float(fields[1])))
        except (ValueError, IndexError):
            if rows or not re.search(r"[A-Za-z]", stripped):  # a title only before the points
                raise ProfileError(_bad_line(path, number, stripped)) from None
    if not rows:
        raise ProfileError(f"{path}: no points found (expected lines 'y, z' in mm)")
    unknown = sorted(set(options) - set(_OPTIONS))
    if unknown:
        raise ProfileError(f"read_csv: unknown option {unknown[0]!r} (known: {_OPTIONS})")
    kind = _kind(header.get("kind"), options.pop("kind", None), path)
    given = {k: v for k, v in options.items() if v is not None}
    y, z = np.array(rows).T
    try:
        return _oriented(y, z, {**header, **given, "kind": kind}, path)
    except ProfileError as exc:
        key = _ARGUMENTS.get(exc.argument, exc.argument)
        if key not in header or key in given:
            raise
        raise ProfileError(exc.worded(f"'# {key}: {header[key]}'", prefix=f"{path}: ")) from None


def _kind(stated, role, path):
    """The file's kind: what its header states, which must be a kind and fit the role it
    is read for (`role`, the keyword kind: a rail file given as a wheel is a mistake);
    the role where the header says nothing (a bare two-column file)."""
    if stated is None:
        if role is None:
            raise ProfileError(f"{path}: say whether it is a wheel or a rail ('# kind: wheel')")
        return role
    kind = stated.strip().lower()
    if kind not in KINDS:
        raise ProfileError(f"{path}: '# kind: {stated}' is not a kind of profile (wheel or rail)")
    if role is not None and role != kind:
        raise ProfileError(f"{path}: the file says '# kind: {kind}', but it is used as a {role}")
    return kind


def _bad_line(path, number, line):
    hint = " (decimal commas? use a decimal point)" if re.search(r"\d,\d", line) else ""
    return f"{path}, line {number}: {line[:40]!r} is not a point 'y, z' in mm{hint}"


def _oriented(y, z, settings, path) -> Profile:
    lateral = str(settings.get("lateral", "field")).lower()
    vertical = str(settings.get("vertical", "up")).lower()
    if lateral not in ("field", "centre", "center"):
        raise ProfileError(f"{path}: lateral must be 'field' or 'centre', got {lateral!r}")
    if vertical not in ("up", "down"):
        raise ProfileError(f"{path}: vertical must be 'up' or 'down', got {vertical!r}")
    y = -y if lateral != "field" else y
    z = -z if vertical == "down" else z
    return make_profile(
        y,
        z,
        kind=settings["kind"],
        name=str(settings.get("name", path.stem)),
        source=str(settings.get("source", f"file {path.name}")),
        back_face_mm=_length(settings.get("back_face_mm"), "back_face_mm"),
        inclination=parse_inclination(settings.get("inclination", 0.0)),
        top_mm=_length(settings.get("top_of_rail_mm"), "top_mm"),
        side=settings.get("side"),
    )


def _length(text, argument):
    """A length in mm from a header or an option ('-70', '0.5 mm'), None where not given."""
    if text is None or isinstance(text, int | float):
        return text
    try:
        return float(re.sub(r"\s*mm$", "", str(text).strip(), flags=re.IGNORECASE))
    except ValueError:
        raise ProfileError(argument=argument, value=text, reason="is not a number (mm)") from None


def parse_inclination(value) -> float:
    """'1:40', '1/20', 'none', 0.025 -> tan of the inclination."""
    if isinstance(value, int | float | np.floating):
        return float(value)
    text = str(value).strip().lower()
    if text in ("none", "0", "", "upright"):
        return 0.0
    match = re.fullmatch(r"1\s*[:/]\s*([0-9.]+)", text)
    try:
        return 1.0 / float(match.group(1)) if match else float(text)
    except (ValueError, ZeroDivisionError):
        raise ProfileError(
            argument="inclination",
            value=value,
            reason="is not a slope: expected '1:40', '1:20', 'none' or a tangent",
        ) from None


def _read_text(path: Path) -> str:
    try:
        if path.stat().st_size > 50_000_000:
            raise ProfileError(f"{path}: larger than 50 MB, not a profile file")
        # utf-8-sig: spreadsheets save UTF-8 with a byte-order mark, which is no point
        return path.read_text(encoding="utf-8-sig", errors="replace")
    except FileNotFoundError:
        raise ProfileError(f"profile file {path} not found") from None
    except IsADirectoryError:
        raise ProfileError(f"{path} is a folder, not a profile file") from None
    except OSError as exc:
        raise ProfileError(f"cannot read profile file {path}: {exc.strerror}") from None


_SIMPACK_KEY = re.compile(r"^\s*([a-z.]+)\s*=\s*([^!]*)", re.IGNORECASE)


def read_simpack(path, *, name=None, back_face_mm=None, inclination=0.0) -> Profile:
    r"""A profile from a SIMPACK .prw (wheel) or .prr (rail) file, with its header's mirror,
    inversion, shift and unit settings applied.

    Parameters
    ----------
    path : str or path
        The file.
    name : str, optional
        Its name in outputs (default the file's stem).
    back_face_mm : float, optional
        A wheel's inner face [mm].
    inclination : float
        A rail's cant already in its points (a tangent).

    Returns
    -------
    Profile
        The profile.

    Raises
    ------
    railsym.contact.ProfileError
        An unreadable file or bad points.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from railsym.contact import read_simpack
    >>> points = "".join(f"{y} {-y * y / 400}\n" for y in range(-20, 21))
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "crown.prr"
    >>> _ = path.write_text("header.begin\nheader.end\npoint.begin\n" + points + "point.end\n")
    >>> read_simpack(path).kind
    'rail'
    """
    path = Path(path)
    keys, points = _simpack_sections(_read_text(path), path)
    kind = {"1": "wheel", "0": "rail"}.get(keys.get("type", "").strip())
    if kind is None:
        kind = {".prw": "wheel", ".prr": "rail"}.get(path.suffix.lower())
    if kind is None:
        raise ProfileError(f"{path}: header type must be 0 (rail) or 1 (wheel)")
    for key in ("rotate", "point.dist.min"):
        if abs(_simpack_float(keys, key, 0.0, path)) > 0:
            raise ProfileError(f"{path}: {key} = {keys[key].strip()} is not supported")
    y, z = points.T
    y = y + _simpack_float(keys, "shift.y", 0.0, path)
    z = z + _simpack_float(keys, "shift.z", 0.0, path)
    if _simpack_float(keys, "mirror.y", 0, path):
        y = -y
    if _simpack_float(keys, "mirror.z", 0, path):
        z = -z
    to_mm = 1000.0 / _simpack_float(keys, "units.len.f", 1000.0, path)
    comment = keys.get("comment", "").strip().strip("'")
    return make_profile(
        y * to_mm,
        -z * to_mm,  # SIMPACK's z points down
        kind=kind,
        name=name or path.stem,
        source=f"SIMPACK file {path.name}" + (f": {comment}" if comment else ""),
        back_face_mm=back_face_mm,
        inclination=parse_inclination(inclination),
    )


def _simpack_sections(text, path):
    keys, points, inside = {}, [], False
    for line in text.splitlines():
        stripped = line.split("!")[0].strip()
        if stripped.lower() == "point.begin":
            inside = True
        elif stripped.lower() == "point.end":
            inside = False
        elif inside and stripped:
            try:
                points.append([float(v) for v in stripped.split()[:2]])
            except ValueError:
                raise ProfileError(f"{path}: {stripped[:40]!r} is not a point") from None
        elif not inside:
            match = _SIMPACK_KEY.match(line)
            if match:
                keys.setdefault(match.group(1).lower(), match.group(2))
    if not points or any(len(p) < 2 for p in points):
        raise ProfileError(f"{path}: no 'point.begin ... point.end' block with y z pairs")
    return keys, np.array(points)


def _simpack_float(keys, key, default, path):
    text = keys.get(key)
    if text is None:
        return default
    try:
        return float(text.strip().strip("'"))
    except ValueError:
        raise ProfileError(f"{path}: {key} = {text.strip()!r} is not a number") from None
