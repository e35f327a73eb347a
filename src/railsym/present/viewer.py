"""The mode-shape viewer: one self-contained HTML page (script, style and data inline, no
request to anywhere when it is opened) that draws the vehicle from its generated geometry
(railsym.present.scene) and animates the modes of `railsym.modes` at one or more speeds,
a mode followed from speed to speed by the root locus's MAC tracking.

The page's data (`page_data`, JSON in the page) is what a reader or a later tool needs,
in SI units but speeds in km/h:

- `scene`: bodies (c.g., box half-sizes or None for a wheelset, coordinates), suspension
  elements (end points on their two bodies), wheels, rails, the size note;
- `coordinates`: the order of every displacement vector q (`body.dof`);
- `speeds`: per speed, its modes as `railsym.modes` lists them (each conjugate pair once):
  name, frequency, damping ratio, verdict, the complex shape over `coordinates` (largest
  component 1) and `branch`, the locus column it lies on; `mode_of_branch` maps each
  column back to a mode at that speed (a pair's two columns to the same mode);
- `history`: None on the mode page.

`simulation_data` makes the other page the same template and drawing give: a simulation's
time history (`railsym simulate --view`) played back, its `history` the run's q at frames
FRAME_RATE_HZ apart in simulated time (at most MAX_FRAMES of them: a longer run is shown
at a lower rate, which the page states), each wheel's Q and Y there, the speed and the
run's divergence (railsym.nonlinear.results for the columns and their signs).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..linear.locus import root_locus
from ..linear.modal import modes
from ..units import KMH
from . import scene as drawing

FORMAT = 1
#: The page's template, script and style (package data).
PAGE = Path(__file__).with_name("page")
#: Speeds of the locus that follows a mode between the listed speeds (MAC tracking needs
#: neighbouring speeds close together; the listed speeds are added to them).
TRACKING_POINTS = 100
#: Decimals kept in the page: positions to 0.1 mm, shapes to 1e-4 of their largest entry.
POSITION_DECIMALS = 4
SHAPE_DECIMALS = 4
#: A simulation is played back at this many frames per second of simulated time (the
#: hunting modes, 1-10 Hz, at 5 frames a cycle or more), and at most MAX_FRAMES frames:
#: a 10 s icf37 run is then 0.18-0.24 MB (cone, profiles) and one at the cap 0.8 MB.
FRAME_RATE_HZ = 50.0
MAX_FRAMES = 3000
#: Displacements kept to 1 um and 1 urad, forces to 10 N, times to 1 us, speeds to 1 m/h.
DISPLACEMENT_DECIMALS = 6
FORCE_DECIMALS = 2
TIME_DECIMALS = 6
SPEED_DECIMALS = 3


#: The speed a mode-shape page opens at when none is given or listed [m/s].
DEFAULT_SPEED = 80 * KMH


def page_speeds(listed, initial=None):
    """(the page's speeds [m/s], sorted, each once; the one it opens at): the `listed`
    ones and `initial`, which defaults to the lowest listed (none: DEFAULT_SPEED)."""
    listed = list(listed)
    if initial is None:
        initial = min(listed) if listed else DEFAULT_SPEED
    return np.unique(np.append(listed, initial)), initial


def page_data(vehicle, speeds, *, initial=None, grid=None) -> dict:
    """The page's data for the modes at `speeds` [m/s]; `initial` the speed shown first
    (default the first), `grid` the speeds a mode is tracked along between them (default
    TRACKING_POINTS from the lowest to the highest; the listed ones are added)."""
    speeds = np.unique(np.asarray(speeds, dtype=float))
    initial = speeds[0] if initial is None else float(initial)
    results = [modes(vehicle, v) for v in speeds]
    columns = _tracking(vehicle, speeds, results, grid)
    return {
        **_vehicle_data(vehicle),
        "speeds": [
            _speed_data(result, eigenvalues)
            for result, eigenvalues in zip(results, columns, strict=True)
        ],
        "initial": int(np.argmin(np.abs(speeds - initial))),
        "history": None,
    }


def _vehicle_data(vehicle):
    """What both pages draw: the vehicle, its drawing and the order of q."""
    return {
        "format": FORMAT,
        "model": vehicle.name,
        "title": vehicle.title,
        "parameter_set": vehicle.parameter_set,
        "coordinates": list(vehicle.coordinates),
        "scene": scene_data(drawing.scene(vehicle)),
    }


def _tracking(vehicle, speeds, results, grid):
    """Per listed speed, the eigenvalue of each locus column there (None: one speed)."""
    if len(speeds) < 2:
        return [None]
    if grid is None:
        grid = np.linspace(speeds[0], speeds[-1], TRACKING_POINTS)
    grid = np.union1d(np.asarray(grid, dtype=float), speeds)
    locus = root_locus(vehicle, grid)
    rows = np.searchsorted(grid, speeds)
    return [locus.eigenvalues[k] for k in rows]


def _speed_data(result, eigenvalues):
    pairs = result.pairs
    values = np.array([m.eigenvalue for m in pairs])
    if eigenvalues is None:
        branch, mode_of_branch = np.arange(len(pairs)), None
    else:
        branch = np.argmin(np.abs(eigenvalues[None, :] - values[:, None]), axis=1)
        distance = np.minimum(
            np.abs(eigenvalues[:, None] - values[None, :]),
            np.abs(eigenvalues[:, None] - values.conj()[None, :]),
        )
        mode_of_branch = np.argmin(distance, axis=1).tolist()
    return {
        "speed_km_h": result.speed / KMH,
        "modes": [_mode_data(m, int(j)) for m, j in zip(pairs, branch, strict=True)],
        "mode_of_branch": mode_of_branch,
    }


def _mode_data(mode, branch):
    shape = np.asarray(mode.shape, dtype=complex)
    return {
        "name": mode.name,
        "frequency_hz": mode.frequency_hz,
        "damping_ratio": _finite(mode.damping_ratio),
        "stability": mode.stability.value,
        "oscillatory": mode.oscillatory,
        "kind": mode.kind.value,
        "eigenvalue": [mode.eigenvalue.real, mode.eigenvalue.imag],
        "branch": branch,
        "shape_re": _rounded(shape.real, SHAPE_DECIMALS),
        "shape_im": _rounded(shape.imag, SHAPE_DECIMALS),
    }


def scene_data(scene) -> dict:
    """The drawing as JSON: every position rounded to POSITION_DECIMALS."""

    def at(p):
        return _rounded(p, POSITION_DECIMALS)

    return {
        "bodies": [
            {
                "name": b.name,
                "label": b.label,
                "group": b.group,
                "cg": at(b.cg),
                "half": None if b.half is None else at(b.half),
                "dofs": b.dofs,
            }
            for b in scene.bodies
        ],
        "elements": [
            {
                "name": e.name,
                "kind": e.kind,
                "stage": e.stage,
                "bodies": [scene.index(e.body_a), scene.index(e.body_b)],
                "axis": e.axis,
                "ends": [at(e.on_a), at(e.on_b)],
            }
            for e in scene.elements
        ],
        "wheels": [
            {"body": scene.index(w.body), "centre": at(w.centre), "rail_point": at(w.rail_point)}
            for w in scene.wheels
        ],
        "rails": [[at(end) for end in rail] for rail in scene.rails],
        "stroke": round(scene.stroke, POSITION_DECIMALS),
        "rim_points": drawing.RIM_POINTS,
        "note": drawing.SIZE_NOTE,
    }


def _rounded(values, decimals):
    """A list of floats rounded to `decimals`, without negative zeros."""
    return (np.round(np.asarray(values, dtype=float), decimals) + 0.0).tolist()


def _finite(value):
    return float(value) if math.isfinite(value) else None


def frames(time, *, frame_rate=FRAME_RATE_HZ, max_frames=MAX_FRAMES):
    """(indices of the samples shown, frames per simulated second): the sample nearest
    each multiple of 1/rate and the last one, the rate lowered to keep max_frames."""
    time = np.asarray(time, dtype=float)
    if not (math.isfinite(frame_rate) and frame_rate > 0):
        raise InputError(f"frame rate must be positive, got {frame_rate!r} per second")
    if not 2 <= max_frames <= 100_000:
        raise InputError(f"max_frames must be in [2, 100000], got {max_frames!r}")
    duration = float(time[-1] - time[0])
    if duration > 0:
        frame_rate = min(frame_rate, (max_frames - 2) / duration)
    count = int(np.floor(duration * frame_rate + 1e-9)) + 1
    targets = time[0] + np.arange(count) / frame_rate
    nearest = np.rint(np.interp(targets, time, np.arange(time.size))).astype(int)
    return np.unique(np.append(nearest, time.size - 1)), frame_rate


def simulation_data(sim, *, columns=None, frame_rate=FRAME_RATE_HZ, max_frames=MAX_FRAMES):
    """The simulation page's data for `sim` (a railsym.nonlinear Simulation); `columns`
    its histories (railsym.nonlinear.results.histories) if already made."""
    from ..nonlinear import results

    if sim.time.size == 0:
        raise InputError("the simulation has no samples to play back")
    columns = results.histories(sim) if columns is None else columns
    shown, rate = frames(sim.time, frame_rate=frame_rate, max_frames=max_frames)
    vehicle = sim.vehicle.linear
    scene = drawing.scene(vehicle)
    q = sim.states[shown, : sim.vehicle.n]

    def at(name, decimals):
        return _rounded(np.asarray(columns[name])[shown], decimals)

    history = {
        "frame_rate_hz": round(float(rate), 6),
        "time_s": at("time_s", TIME_DECIMALS),
        "speed_km_h": at("speed_km_h", SPEED_DECIMALS),
        "q": [_rounded(row, DISPLACEMENT_DECIMALS) for row in q],
        "wheels": [
            {
                "contact": w.contact,
                "label": _wheel_label(scene, w),
                "Q_kN": at(f"{w.contact}.Q_kN", FORCE_DECIMALS),
                "Y_kN": at(f"{w.contact}.Y_kN", FORCE_DECIMALS),
            }
            for w in scene.wheels
        ],
        "event": sim.event.as_dict() if sim.event else None,
        "run": _run_data(sim),
        "track_note": TRACK_NOTE if sim.track is not None else "",
    }
    return {**_vehicle_data(vehicle), "history": history}


#: The rails are drawn straight: the bodies move by their own q, the track's
#: irregularities under them are not drawn.
TRACK_NOTE = (
    "The rails are drawn at their nominal place: this run's track irregularities move the "
    "contacts under the wheels but are not drawn."
)


def _wheel_label(scene, wheel):
    body = scene.bodies[scene.index(wheel.body)]
    return f"{body.label}, {wheel.contact.rpartition('.')[2].replace('_', ' ')}"


def _run_data(sim):
    vehicle = sim.vehicle
    return {
        "contact": "profiles" if vehicle.table is not None else "cone on knife edge",
        "creep_law": vehicle.law.label,
        "speed_km_h": [sim.speed.start / KMH, sim.speed.end / KMH],
    }


def page_html(data) -> str:
    """The self-contained page: the template with its style, script and data inlined."""
    template = (PAGE / "viewer.html").read_text(encoding="utf-8")
    style = (PAGE / "viewer.css").read_text(encoding="utf-8")
    kind = "modes" if data.get("history") is None else "simulation"
    # the drawing both pages share, then the page's own script
    script = "\n".join(
        (PAGE / name).read_text(encoding="utf-8") for name in ("viewer.js", f"{kind}.js")
    )
    # "<" escaped: no "</script>" can end the data block early; JSON reads \u003c as "<"
    payload = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("<", "\\u003c")
    title = f"{data['title']}: {kind} ({data['parameter_set']})"
    for marker, text in (
        ("/*RAILSYM_STYLE*/", style),
        ("/*RAILSYM_SCRIPT*/", script),  # they hold no "</" (a test checks)
        ("RAILSYM_DATA", payload),
        ("RAILSYM_TITLE", _escape(title)),
        ("RAILSYM_PAGE", kind),
    ):
        template = template.replace(marker, text)
    return template


def _escape(text):
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


@dataclass(frozen=True)
class ModePage:
    """A mode-shape page written: where, of what, at which speeds [m/s], in how long."""

    path: Path
    title: str
    speeds: tuple
    seconds: float
    size: int  # bytes

    def as_dict(self) -> dict:
        """Where the page is, its size, its speeds [km/h] and the seconds it took."""
        return {"page": str(self.path), "bytes": self.size,
                "seconds": round(self.seconds, 3),
                "speeds_km_h": [round(v / KMH, 6) for v in self.speeds]}  # fmt: skip

    def text(self) -> str:
        """Two lines: what the page shows, and where it was written."""
        low, high, count = self.speeds[0] / KMH, self.speeds[-1] / KMH, len(self.speeds)
        return (f"{self.title}: modes at {count} speed{'s' if count > 1 else ''} ({low:g}-"
                f"{high:g} km/h)\npage written: {self.path} ({self.size / 1e3:.0f}"
                f" kB in {self.seconds:.1f} s)")  # fmt: skip


def write_page(vehicle, out, name, *, speeds, initial=None, grid=None) -> ModePage:
    """Write the page for `speeds` [m/s] as `name` into OutputFolder `out`."""
    import time

    start = time.perf_counter()
    html = page_html(page_data(vehicle, speeds, initial=initial, grid=grid))
    path = out.write_text(name, html)
    title = f"{vehicle.title}, parameter set {vehicle.parameter_set}"
    return ModePage(path, title, tuple(speeds), time.perf_counter() - start, path.stat().st_size)


def write_simulation_page(sim, out, name="simulation.html", **options) -> Path:
    """Write the simulation page of `sim` as `name` into OutputFolder `out` (`options`
    as simulation_data's)."""
    return out.write_text(name, page_html(simulation_data(sim, **options)))
