"""Built-in profiles, and load_profile: a built-in name or a file path.

    S1002            wheel, EN 13715 / UIC 510-2, from its section formulas
    60E1 (UIC60)     rail, EN 13674-1, from the Manchester benchmark point file (canted 1:40)
    cone-1:20, cone-1:40, cone-<tan>   conical wheels without flange, for checks
    EN15302-A, -B, -H, -I              EN 15302 reference wheel profiles (Annex D)
    EN15302-rail-A                     EN 15302 reference rail profile (Annex D)

Sources and licences of the data files are in src/railsym/contact/data/README.md.
"""

from __future__ import annotations

import re
from functools import cache
from importlib import resources
from pathlib import Path

import numpy as np

from .errors import ProfileError
from .profiles import Profile, make_profile, parse_inclination, read_csv, read_simpack

# S1002 section formulas: S in mm from the tape circle, positive towards the field side,
# F(S) the radius increase in mm. EN 13715 (profile S1002, from UIC 510-2) in the widely
# reproduced DLR form of its sections A-H; the coefficients reproduce the Manchester
# benchmark file MBench_S1002_v3.prw to 2e-6 mm (tests/contact/test_contact_profiles.py).
_B = (0.0, -3.358537058e-2, 1.565681624e-3, -2.810427944e-5, 5.844240864e-8,
      -1.562379023e-8, 5.309217349e-15, -5.957839843e-12, 2.646656573e-13)  # fmt: skip
_C = (-4.320221063e3, -1.038384026e3, -1.065501873e2, -6.051367875, -2.054332446e-1,
      -4.169739389e-3, -4.687195829e-5, -2.252755540e-7)  # fmt: skip
# Sections D, F, G, H are circular arcs: F = A + sign * sqrt(B^2 - (S + C)^2).
_ARCS = {
    "D": (16.446, -1.0, 13.0, 26.210665),
    "F": (8.834924130, 1.0, 20.0, 58.558326413),
    "G": (16.0, 1.0, 12.0, 55.0),
    "H": (9.519259302, 1.0, 20.5, 49.5),
}
# Section boundaries, from the field side (A) to the flange back (H).
_BOUNDS = (60.0, 32.15796, -26.0, -35.0, -38.426669071, -39.764473993, -49.662510381,
           -62.764705882, -70.0)  # fmt: skip
S1002_RANGE = (-70.0, 60.0)


def s1002_radius_increase(s):
    """F(S) of S1002 in mm (section formulas above); NaN outside -70 <= S <= 60."""
    s = np.asarray(s, dtype=float)
    out = np.full(s.shape, np.nan)
    sections = [
        lambda x: 1.364323640 - 0.066666667 * x,
        lambda x: np.polynomial.polynomial.polyval(x, _B),
        lambda x: np.polynomial.polynomial.polyval(x, _C),
        lambda x: _arc(x, "D"),
        lambda x: -93.576667419 - 2.747477419 * x,
        lambda x: _arc(x, "F"),
        lambda x: _arc(x, "G"),
        lambda x: _arc(x, "H"),
    ]
    for k, formula in enumerate(sections):
        upper, lower = _BOUNDS[k], _BOUNDS[k + 1]
        inside = (s <= upper) & (s >= lower) & np.isnan(out)
        out[inside] = formula(s[inside])
    return out


def _arc(x, name):
    a, sign, b, c = _ARCS[name]
    return a + sign * np.sqrt(np.maximum(b * b - (x + c) ** 2, 0.0))


@cache
def s1002(step_mm=0.02) -> Profile:
    """S1002 from its formulas (EN 13715), sampled every `step_mm` with the section ends
    included, so that no point file's rounding enters the contact.

    Parameters
    ----------
    step_mm : float
        The sampling step [mm].

    Returns
    -------
    Profile
        The wheel.

    Examples
    --------
    >>> from railsym.contact import s1002
    >>> s1002().name
    'S1002'
    """
    count = int(round((S1002_RANGE[1] - S1002_RANGE[0]) / step_mm))
    y = np.union1d(np.linspace(*S1002_RANGE, count + 1), _BOUNDS)
    y = y[np.r_[True, np.diff(y) > step_mm / 10]]
    return make_profile(
        y,
        -s1002_radius_increase(y),
        kind="wheel",
        name="S1002",
        source="EN 13715 / UIC 510-2 profile S1002, section formulas (DLR form)",
        back_face_mm=-70.0,
    )


def cone(slope, *, back_face_mm=-70.0, field_end_mm=65.0) -> Profile:
    """A conical wheel without flange, radius r0 - slope * y from the back face to the
    field side: the Klingel and textbook wheel that checks the rest.

    Parameters
    ----------
    slope : float
        The cone's slope (1:20 is 0.05).
    back_face_mm : float
        The inner face, laterally [mm].
    field_end_mm : float
        Where the tread ends on the field side [mm].

    Returns
    -------
    Profile
        The wheel.

    Examples
    --------
    >>> from railsym.contact import cone
    >>> cone(0.05).kind
    'wheel'
    """
    slope = float(slope)
    if not (np.isfinite(slope) and 0.0 < slope <= 0.5):
        raise ProfileError(
            argument="slope", value=slope, reason="must lie in (0, 0.5] (1:40 is 0.025)"
        )
    y = np.linspace(back_face_mm, field_end_mm, 271)
    return make_profile(
        y,
        slope * y,
        kind="wheel",
        name=f"cone {slope:g}",
        source=f"conical wheel, slope {slope:g} (tan of the cone half-angle)",
        back_face_mm=back_face_mm,
    )


def _data(name) -> Path:
    return Path(str(resources.files("railsym.contact.data") / name))


@cache
def rail_60e1() -> Profile:
    """60E1 (UIC60): no analytic definition is public, so this is the Manchester contact
    benchmark's point file, canted 1:40 (its stated set-up), origin at the highest point.

    Returns
    -------
    Profile
        The rail, with its source.

    Examples
    --------
    >>> from railsym.contact import rail_60e1
    >>> rail_60e1().inclination
    0.025
    """
    profile = read_simpack(_data("MBench_UIC60_v3.prr"), name="60E1", inclination="1:40")
    return profile.replace(
        source="60E1 (UIC60, EN 13674-1), Manchester contact benchmark file "
        "MBench_UIC60_v3.prr (CONTACT, E. Vollebregt, Apache-2.0), canted 1:40"
    )


_EN15302 = {
    "A": "RUIC519A.dat",
    "B": "RUIC519B.dat",
    "H": "RUIC519H.dat",
    "I": "RUIC519I.dat",
}
_EN15302_SOURCE = (
    "EN 15302 Annex D reference {what} profile {letter}, transcription by criogenox "
    "(A_WRCC-Wheel-Rail-Contact-Characterization, MIT)"
)


@cache
def en15302_wheel(letter) -> Profile:
    """An EN 15302 Annex D reference wheel, for the standard's Annex E cases.

    Parameters
    ----------
    letter : {"A", "B", "H", "I"}
        Which one.

    Returns
    -------
    Profile
        The wheel, with its source.

    Raises
    ------
    railsym.contact.ProfileError
        Another letter.

    Examples
    --------
    >>> from railsym.contact import en15302_wheel
    >>> en15302_wheel("b").name
    'EN15302-B'
    """
    letter = letter.upper()
    if letter not in _EN15302:
        raise ProfileError(f"EN 15302 reference wheels are A, B, H, I; not {letter!r}")
    y, z = np.loadtxt(_data(_EN15302[letter])).T
    source = _EN15302_SOURCE.format(what="wheel", letter=letter)
    return make_profile(y, z, kind="wheel", name=f"EN15302-{letter}", source=source)


@cache
def en15302_rail() -> Profile:
    """EN 15302 rail A. Its points are canted 1:20: turned back by 1:20 the head is
    symmetric to 0.001 mm rms (and the Manchester 60E1, canted 1:40, matches it turned by
    a further 1:40 to 0.008 mm rms). Its gauge point (-32.5, -14) lies 14 mm below z = 0,
    so z = 0 is the running-surface level the gauge is measured from (top_mm = 0).

    Returns
    -------
    Profile
        The rail, with its source.

    Examples
    --------
    >>> from railsym.contact import en15302_rail
    >>> en15302_rail().inclination, en15302_rail().top_mm
    (0.05, 0.0)
    """
    y, z = np.loadtxt(_data("SUIC519A.dat")).T
    return make_profile(
        y,
        z,
        kind="rail",
        name="EN15302-rail-A",
        source=_EN15302_SOURCE.format(what="rail", letter="A"),
        inclination=1 / 20,
        top_mm=0.0,
    )


def builtin_names() -> list[str]:
    """The built-in profiles' names, as `load_profile` and the command line accept them.

    Returns
    -------
    list of str
        The names.

    Examples
    --------
    >>> from railsym.contact import builtin_names
    >>> builtin_names()[:3]
    ['S1002', '60E1', 'UIC60']
    """
    return ["S1002", "60E1", "UIC60", "cone-1:20", "cone-1:40", "EN15302-A", "EN15302-B",
            "EN15302-H", "EN15302-I", "EN15302-rail-A"]  # fmt: skip


def builtin(name) -> Profile:
    """A built-in profile by name (case-insensitive)."""
    key = name.strip().lower()
    if key == "s1002":
        return s1002()
    if key in ("60e1", "uic60"):
        return rail_60e1()
    if key == "en15302-rail-a":
        return en15302_rail()
    match = re.fullmatch(r"en15302-([a-z])", key)
    if match:
        return en15302_wheel(match.group(1))
    match = re.fullmatch(r"cone-(.+)", key)
    if match:
        try:
            return cone(parse_inclination(match.group(1)))
        except ProfileError as exc:
            slope = f"its slope {match.group(1)}" if exc.argument == "slope" else match.group(1)
            raise ProfileError(exc.worded(slope, prefix=f"profile {name!r}: ")) from None
    raise ProfileError(
        f"no built-in profile {name!r} (built-in: {', '.join(builtin_names())}; "
        "or give a file path)"
    )


def load_profile(spec, *, kind=None, **options) -> Profile:
    """A Profile from a built-in name, a Profile or a file: what every `--wheel` and
    `--rail` takes.

    Parameters
    ----------
    spec : str, path or Profile
        A built-in name (`builtin_names`), a .prw/.prr file (SIMPACK) or anything else as
        CSV / two columns.
    kind : {"wheel", "rail"}, optional
        The role it is loaded for: a profile of the other kind is refused, and a CSV file
        without a '# kind:' header is read as this kind.
    **options
        Passed to the reader (`read_csv`).

    Returns
    -------
    Profile
        The profile.

    Raises
    ------
    railsym.contact.ProfileError
        An unknown name, an unreadable file, a profile of the other kind.

    Examples
    --------
    >>> from railsym.contact import load_profile
    >>> load_profile("60E1", kind="rail").name
    '60E1'
    """
    if isinstance(spec, Profile):
        return _of_kind(spec, kind, f"profile '{spec.name}'")
    text = str(spec)
    path = Path(text)
    try:
        exists = path.exists()
    except OSError:  # a name longer than the file system allows is no file
        exists = False
    if not exists and not any(c in text for c in "/\\"):
        return _of_kind(builtin(text), kind, f"built-in profile {text!r}")
    if path.suffix.lower() in (".prw", ".prr"):
        return _of_kind(read_simpack(path, **options), kind, str(path))
    return read_csv(path, kind=kind, **options)


def _of_kind(profile, kind, subject):
    if kind is not None and profile.kind != kind:
        raise ProfileError(f"{subject} is a {profile.kind} profile, not a {kind}")
    return profile
