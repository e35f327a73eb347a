"""Command-line values, each kind declared once: how it is read, its unit and its domain.

Every option of every command takes its type from the table below (argparse calls the
kind on the text; a value outside its domain is a one-line usage error, exit 2, before
anything runs or is written). What needs the model to check (a parameter's name, a value
in its unit and physical range) is checked when the vehicle is loaded, still before any
analysis or file. Speeds are km/h on the command line and m/s inside.
"""

from __future__ import annotations

import argparse
import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

from ..contact.geometry import MAX_SHIFT_MM
from ..curving.curve import MAX_CANT_DEFICIENCY_MM
from ..curving.layout import MAX_CANT_MM
from ..errors import InputError, RailsymError
from ..nonlinear.geometry import MAX_SMOOTHING_M
from ..nonlinear.inputs import MAX_DURATION_S, MAX_KICK_M
from ..nonlinear.simulate import MAX_SAMPLE_RATE_HZ
from ..present.output import check_folder, check_page
from ..ride_quality.response import parse_point
from ..units import KMH, check_speed_range, parse_speed

#: Bounds that keep time and memory sane: a count beyond them is a typing mistake.
MAX_POINTS = 2000  # speeds of a root locus
MAX_BRANCH_POINTS = 400  # orbits of a branch
MAX_FREQUENCIES = 20_000  # frequencies of a ride band
MAX_LEVELS = 1000
MAX_CHUNK = 100_000
MAX_STARTS = 100
MAX_FIT_SAMPLES = 10_000
MAX_SEED = 2**32 - 1  # numpy's seed range
MAX_FREQUENCY_HZ = 1000.0
MAX_HEIGHT_M = 10.0
MAX_SPEED_VALUES = 1000  # speeds of a ride-against-speed run
MAX_VIEW_SPEEDS = 50  # speeds of a mode-shape page (each adds about 30 kB for icf37)
MAX_RAMP_RATE_KMH_S = 100.0  # a deceleration of 2.8 g: no ramp method runs faster
MAX_RUNS = 8  # speeds of simulate and of the report's simulation section (each a run)


@dataclass(frozen=True)
class Kind:
    """A typed option kind: `read(text)` gives the value or raises ValueError/InputError
    with a message that says what was expected."""

    name: str
    read: object
    metavar: str
    unit: str = ""

    def __call__(self, text):
        try:
            return self.read(str(text))
        except (ValueError, RailsymError) as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    @property
    def __name__(self):  # argparse names the kind in its messages
        return self.name


def _number(text, what):
    t = text.strip()
    if re.fullmatch(r"[-+]?\d+,\d+", t):
        raise ValueError(f"{what} {text!r}: use a decimal point ({t.replace(',', '.', 1)})")
    try:
        value = float(t)
    except ValueError:
        raise ValueError(f"{what} {text!r} is not a number") from None
    if not math.isfinite(value):
        raise ValueError(f"{what} {text!r} must be finite")
    return value


def _integer(text, what):
    try:
        return int(text.strip())
    except ValueError:
        raise ValueError(f"{what} {text!r} is not a whole number") from None


def count(low, high, what):
    """A whole number in [low, high]."""

    def read(text):
        value = _integer(text, what)
        if not low <= value <= high:
            raise ValueError(f"{what} must be between {low} and {high}, got {value}")
        return value

    return Kind(f"count of {what}", read, "N")


def bounded(low, high, what, *, unit="", closed="()", metavar=None):
    """A number between low and high, each end open or closed (`closed`: '()', '[)', '(]'
    or '[]'), in `unit`, which the text may end in ('3mm', '8 s')."""

    def read(text):
        t = text.strip()
        value = _number(t[: -len(unit)] if unit and t.lower().endswith(unit.lower()) else t, what)
        above = value >= low if closed[0] == "[" else value > low
        below = value <= high if closed[1] == "]" else value < high
        if not (above and below):
            ends = f"in {closed[0]}{low:g}, {high:g}{closed[1]}" if math.isfinite(high) else (
                f"{'>=' if closed[0] == '[' else '>'} {low:g}")  # fmt: skip
            raise ValueError(f"{what} must be {ends}{' ' + unit if unit else ''}, got {value:g}")
        return value

    return Kind(what, read, metavar or _METAVARS.get(unit, "X"), unit)


_METAVARS = {"mm": "MM", "s": "S", "m": "M", "Hz": "HZ", "%": "PERCENT"}
_GAUGE_MM = bounded(0.0, math.inf, "gauge", unit="mm")


def _speed(text):
    return parse_speed(text, what="speed") * KMH


def _assignment(separator, what, example):
    def read(text):
        name, sep, value = text.partition(separator)
        if not sep or not name.strip() or not value.strip():
            raise ValueError(f"expected {what}, e.g. {example!r}; got {text!r}")
        if not re.fullmatch(r"[A-Za-z0-9_*?\[\]!.-]+", name.strip()):
            raise ValueError(f"{text!r}: {name.strip()!r} is not a parameter name or pattern")
        return text

    return read


def _name(text):
    if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", text.strip()):
        raise ValueError(f"{text!r} is not a name (letters, digits and _)")
    return text.strip()


def _pattern(text):
    if not re.fullmatch(r"[A-Za-z0-9_*?\[\]!]+", text.strip()):
        raise ValueError(f"{text!r} is not a parameter name or pattern")
    return text.strip()


def _what_is(text):
    """'folder', 'file' or None (nothing there, or a name no path can have: too long, a
    NUL in it)."""
    try:
        path = Path(text)
        return "folder" if path.is_dir() else "file" if path.is_file() else None
    except (OSError, ValueError):
        return None


def _file(text):
    if not text.strip():
        raise ValueError("a file name is needed, got ''")
    found = _what_is(text)
    if found == "folder":
        raise ValueError(f"{text} is a folder, not a file")
    if found is None:
        raise ValueError(f"file not found: {text}")
    return Path(text)


def _name_or_file(what, suffix):
    """A bundled name (no suffix) or an existing file with `suffix`."""

    def read(text):
        t = text.strip()
        if not t:
            raise ValueError(f"{what} is empty: give a bundled name or a {suffix} file")
        if Path(t).suffix or os.sep in t:
            found = _what_is(t)
            if found == "folder":
                raise ValueError(f"{t} is a folder, not a {suffix} file")
            if found is None:
                raise ValueError(f"{what} file not found: {t}")
            return t
        if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_.\-]*", t):
            raise ValueError(f"{what} {t!r} is neither a bundled name nor a {suffix} file")
        return t

    return read


def _address(text):
    t = text.strip()
    if t == "local" or re.fullmatch(r"(tcp://|tls://)?[A-Za-z0-9_.\-\[\]:]+:\d{1,5}", t):
        return t
    raise ValueError(f"{text!r}: expected 'local' or a scheduler address such as tcp://host:8786")


def _profile(kind):
    """A built-in `kind` ('wheel' or 'rail') profile's name or a profile file, read as the
    contact will read it (contact.builtin.load_profile: names, cone-<slope>, CSV and
    SIMPACK files)."""

    def read(text):
        from ..contact.builtin import load_profile

        if not text.strip():
            raise ValueError("a profile is needed: a built-in name or a file, got ''")
        load_profile(text.strip(), kind=kind)
        return text.strip()

    return Kind(f"{kind} profile", read, "PROFILE")


def _gauge(text):
    """'standard' (1435 mm), 'indian-broad' (1676), 'metre' (1000) or a gauge in mm (its
    domain the track's, checked when it is built: contact.track.Track)."""
    from ..contact.track import GAUGES

    t = text.strip()
    return t.lower() if t.lower() in GAUGES else _GAUGE_MM.read(t)


def _inclination(text):
    """'1:40', '1:20', 'none' or the tangent of the rail cant (its domain the track's)."""
    from ..contact.errors import ContactError
    from ..contact.profiles import parse_inclination

    try:
        value = parse_inclination(text)
    except ContactError as exc:
        raise ValueError(exc.worded(f"--inclination {text.strip()}")) from None
    if not math.isfinite(value):
        raise ValueError(f"--inclination {text!r} must be finite")
    return value


#: Lengths on the command line: a bare number is in mm (a kick of 1 is 1 mm).
_LENGTHS = {"mm": 1e-3, "m": 1.0, "cm": 1e-2}
MAX_KICK_MM = MAX_KICK_M * 1e3


def _kick(text):
    """A lateral displacement: '1mm', '0.5 mm', '0.001 m' or a bare number in mm, of at
    most MAX_KICK_MM in magnitude [returned in m]."""
    match = re.fullmatch(r"\s*([-+]?[0-9.eE+-]+)\s*([a-z]*)\s*", text)
    unit = match.group(2) if match else ""
    if not match or unit not in ("", *_LENGTHS):
        raise ValueError(f"kick {text!r}: expected a length such as '1mm' or '0.5 mm'")
    value = _number(match.group(1), "kick") * _LENGTHS[unit or "mm"]
    if abs(value) > MAX_KICK_MM * 1e-3:
        raise ValueError(f"kick {text!r} is more than {MAX_KICK_MM:g} mm: no wheelset moves so far")
    return value


def _factor_range(text):
    """'NAME=LOW:HIGHx': a parameter (or pattern) and the factors it is scaled between,
    positive and increasing: (name, low, high)."""
    example = "primary_longitudinal_stiffness=0.3:3x"
    name, sep, value = text.partition("=")
    name, value = name.strip(), value.strip().lower()
    low, colon, high = value.removesuffix("x").partition(":")
    if not sep or not name or not value.endswith("x") or not colon:
        raise ValueError(f"expected NAME=LOW:HIGHx (factors), e.g. {example!r}; got {text!r}")
    _pattern(name)
    low, high = (_number(x, f"--vary {name} factor") for x in (low, high))
    if not 0 < low < high:
        raise ValueError(f"--vary {text!r}: the factors must be positive and LOW below HIGH")
    return name, low, high


#: The fields of a --curve: its key and the value's kind (which reads the value's unit).
CURVE_FIELDS = {"R": "radius", "cant": "cant", "deficiency": "cant_deficiency", "speed": "speed"}


def _curve(text):
    """'R=600,cant=75mm,speed=80' (or deficiency=75mm for cant): a steady curve, radius
    [m], cant or cant deficiency [mm], speed [km/h]: {key: value} (speed in m/s)."""
    usage = (
        "expected R=METRES,cant=MM (or deficiency=MM),speed=KMH, e.g. 'R=600,cant=75mm,speed=80'"
    )
    fields = {}
    for part in text.split(","):
        key, sep, value = (t.strip() for t in part.partition("="))
        if not sep or key not in CURVE_FIELDS:
            raise ValueError(f"--curve {text!r}: {usage}")
        if key in fields:
            raise ValueError(f"--curve {text!r}: {key} given twice")
        fields[key] = KINDS[CURVE_FIELDS[key]].read(value)
    if "cant" in fields and "deficiency" in fields:
        raise ValueError(f"--curve {text!r}: give cant or deficiency, not both")
    if not {"R", "speed"} <= set(fields) or not {"cant", "deficiency"} & set(fields):
        raise ValueError(f"--curve {text!r}: {usage}")
    return fields


#: The option kinds every command uses (tests feed each of them random text).
KINDS = {
    "speed": Kind("speed", _speed, "KMH", "km/h"),
    "damping_ratio": bounded(0.0, 1.0, "damping ratio", closed="[)"),
    "relative_step": bounded(0.0, 0.5, "relative step"),
    "percent": bounded(0.0, 100.0, "percentage", unit="%"),
    "frequency": bounded(0.0, MAX_FREQUENCY_HZ, "frequency", unit="Hz"),
    "height": bounded(0.0, MAX_HEIGHT_M, "height", unit="m"),
    "seed": count(0, MAX_SEED, "seed"),
    "assignment": Kind("NAME=VALUE", _assignment("=", "NAME=VALUE", "conicity=0.2"), "NAME=VALUE"),
    "scale": Kind(
        "PATTERN=FACTOR", _assignment("=", "PATTERN=FACTOR", "primary_*=1.2"), "PATTERN=FACTOR"
    ),
    "variation": Kind(
        "PATTERN=RANGE", _assignment("=", "PATTERN=RANGE", "primary_*=20%"), "PATTERN=RANGE"
    ),
    "name": Kind("name", _name, "NAME"),
    "pattern": Kind("pattern", _pattern, "PATTERN"),
    "file": Kind("file", _file, "FILE"),
    "parameter_set": Kind("parameter set", _name_or_file("--params", ".toml"), "FILE"),
    "calibration": Kind("calibration", _name_or_file("--calibration", ".toml"), "NAME"),
    "track": Kind("track", _name_or_file("--track", ".csv"), "TRACK"),
    "folder": Kind("folder", check_folder, "DIR"),
    "page": Kind("HTML file", check_page, "FILE"),
    "address": Kind("address", _address, "ADDRESS"),
    "point": Kind("point", parse_point, "NAME=X,Y,Z"),
    "value": Kind("value", lambda t: t if t.strip() else _number(t, "value"), "VALUE"),
    "wheel_profile": _profile("wheel"),
    "rail_profile": _profile("rail"),
    "gauge": Kind("gauge", _gauge, "GAUGE", "mm"),
    "inclination": Kind("inclination", _inclination, "1:N"),
    "amplitude": bounded(0.0, MAX_SHIFT_MM, "amplitude", unit="mm", closed="[]"),
    "flange_back": bounded(0.0, math.inf, "flange-back distance", unit="mm"),
    "rolling_radius": bounded(0.0, math.inf, "rolling radius", unit="mm"),
    "shift": bounded(-MAX_SHIFT_MM, MAX_SHIFT_MM, "lateral shift", unit="mm", closed="[]"),
    "kick": Kind("kick", _kick, "LENGTH", "mm"),
    "duration": bounded(0.0, MAX_DURATION_S, "duration", unit="s", closed="(]"),
    "friction": bounded(0.0, 1.0, "friction coefficient", closed="(]", metavar="MU"),
    "tolerance": bounded(1e-13, 1e-2, "relative tolerance", closed="[)"),
    "sample_rate": bounded(0.0, MAX_SAMPLE_RATE_HZ, "sample rate", unit="Hz", closed="(]"),
    "millimetres": bounded(0.0, 2000.0, "length", unit="mm"),
    "smoothing": bounded(0.0, MAX_SMOOTHING_M * 1e3, "contact smoothing", unit="mm", closed="[]"),
    "radius": bounded(0.0, 1e6, "curve radius", unit="m", closed="(]"),
    "cant": bounded(0.0, MAX_CANT_MM, "cant", unit="mm", closed="[]"),
    "transition": bounded(0.0, 10_000.0, "transition length", unit="m"),
    "cant_deficiency": bounded(
        -MAX_CANT_DEFICIENCY_MM, MAX_CANT_DEFICIENCY_MM, "cant deficiency", unit="mm", closed="[]"
    ),  # fmt: skip
    "factor_range": Kind("NAME=LOW:HIGHx", _factor_range, "NAME=LOW:HIGHx"),
    "curve": Kind("curve", _curve, "R=M,cant=MM,speed=KMH"),
    "ramp_rate": bounded(0.0, MAX_RAMP_RATE_KMH_S, "ramp rate", unit="km/h per s", closed="(]"),
}


class Once(argparse.Action):
    """A single-valued option given twice is refused (argparse silently keeps the last)."""

    def __call__(self, parser, namespace, values, option_string=None):
        if option_string in getattr(namespace, "_given", set()):
            parser.error(f"{option_string} given twice: give it once")
        namespace._given = getattr(namespace, "_given", set()) | {option_string}
        setattr(namespace, self.dest, values)


class SpeedRange(Once):
    """MIN MAX [km/h]: both speeds, MIN below MAX; stored as (low, high) in m/s."""

    def __call__(self, parser, namespace, values, option_string=None):
        low, high = values
        try:
            check_speed_range(low / KMH, high / KMH, what=option_string)
        except InputError as exc:
            parser.error(str(exc))
        super().__call__(parser, namespace, (low, high), option_string)


def given(args, option) -> bool:
    """Whether `option` (e.g. '--step') was typed, not left at its default."""
    return option in getattr(args, "_given", set())


def refuse_unused(args, options, reason):
    """An option (a flag, or each of several) that has no effect with the other options
    given is an error, not silently ignored."""
    for option in (options,) if isinstance(options, str) else options:
        if given(args, option):
            raise InputError(f"{option} has no effect {reason}")


def add(parser, *flags, kind=None, **options):
    """An option of a declared kind (single-valued ones refuse a second use)."""
    if kind is not None:
        options.setdefault("type", KINDS[kind])
        options.setdefault("metavar", KINDS[kind].metavar)
    if options.get("action") is None and "nargs" not in options:
        options["action"] = Once
    elif options.get("nargs") is not None and options.get("action") is None:
        options["action"] = Once
    return parser.add_argument(*flags, **options)
