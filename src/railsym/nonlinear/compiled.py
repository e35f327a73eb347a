"""The compiled nonlinear vehicle: generated/<model>_nonlinear.c (the axle poses) built
with rhs.c (the right-hand side and the Dormand-Prince loop) into a cached shared library
(railsym.vehicle.compiled), called through ctypes with the vehicle's arrays.

Without a compiler, `available()` is False and simulate() takes scipy's DOP853 on the
NumPy right-hand side instead (one warning)."""

from __future__ import annotations

import ctypes
import hashlib
import time
import warnings
from functools import cache
from pathlib import Path

import numpy as np

from ..files import write_atomically
from ..vehicle import compiled as builder
from ..vehicle.generated import generated_dir, wheel_rail

RHS = Path(__file__).with_name("rhs.c")
STATUS = {1: "wheel lift", 2: "geometry", 3: "not finite", 4: "too many steps"}
MAX_STEPS = 50_000_000
#: Largest step [s]: the dense output and divergence checks see every 5 ms at least.
MAX_STEP_S = 5e-3
#: Sizes rhs.c is written for (a model beyond them is refused by railsym_nl_derivative).
MAX_CONTACTS = 64

#: The structures rhs.c reads, declared once as (C type, name) fields: their C definitions
#: are printed from this above rhs.c when the library is built (c_header), and the ctypes
#: classes below are made from it, so the two layouts cannot drift.
STRUCTS = {
    "Sparse": (  # a sparse matrix in compressed rows (rows + 1 starts), times V^power
        ("int", "power"),
        ("int", "rows"),
        ("const int *", "row_start"),
        ("const int *", "column"),
        ("const double *", "value"),
    ),
    "Model": (
        *(("int", n) for n in ("n", "contacts", "nodes", "inputs", "record_samples")),
        ("int", "points"),  # contact points per wheel: the geometry's and constants' blocks
        ("int", "damping_terms"),
        ("int", "stiffness_terms"),
        ("const double *", "parameters"),
        ("const Sparse *", "damping"),  # C_s by power of V
        ("const Sparse *", "stiffness"),  # K_s by power of V
        ("const Sparse *", "mass_inverse"),
        ("const Sparse *", "input_displacement"),
        ("const Sparse *", "input_velocity"),
        ("const double *", "static_load_force"),  # b0
        # per contact the generated code's CONSTANTS (contacts, WHEEL_RAIL_CONSTANTS, or
        # TWO_POINT_CONSTANTS with two points)
        ("const double *", "contact_constants"),
        ("const int *", "rail_vertical"),  # each wheel's rail channels in the record
        ("const int *", "rail_lateral"),
        ("const double *", "rail_delay"),  # and how far behind the leading axle [m]
        # geometry: (points x contacts, nodes, CHANNELS) values and node slopes on start + step k
        ("const double *", "grid_start"),
        ("const double *", "grid_step"),
        ("const double *", "values"),
        ("const double *", "slopes"),
        ("int", "law"),  # the law's place in railsym.contact.creep_laws (railsym_wr_contacts)
        ("const double *", "law_parameters"),
        # track record: (4, samples) on step * k; each input's channel and delay [m]
        ("double", "record_step"),
        ("const double *", "record"),
        ("const int *", "input_channel"),
        ("const double *", "input_delay"),
        ("double", "speed_start"),
        ("double", "speed_slope"),
        # curve: (channels, samples) values and d/dd slopes on step * k of the distance run
        # (railsym.nonlinear.inputs.CurveRecord: the curve inputs, each contact's turn per
        # metre, the reference's curvature and cant); none where samples is 0
        ("int", "curve_inputs"),
        ("int", "curve_samples"),
        ("double", "curve_step"),
        ("const double *", "curve_values"),
        ("const double *", "curve_slopes"),
        # F_d, F_v of the curve inputs by power of V (NonlinearVehicle.curve_terms)
        ("const Sparse *", "curve_displacement"),
        ("int", "curve_displacement_terms"),
        ("const Sparse *", "curve_velocity"),
        ("int", "curve_velocity_terms"),
    ),
    "Watch": (  # what one evaluation leaves for the divergence checks, per contact
        (f"double[{MAX_CONTACTS}]", "normal"),
        (f"double[{MAX_CONTACTS}]", "shift"),
    ),
    "Options": (
        ("double", "rtol"),
        ("double", "first_step"),
        ("double", "max_step"),
        ("const double *", "atol"),
        ("long", "max_steps"),
        # steps: NULL, or with fixed == 0 where the accepted step sizes are written (at most
        # n_steps; Result.steps says how many were taken), with fixed == 1 the step sizes to
        # take instead of the error control's (the last one ends at t_out[n_out - 1])
        ("double *", "steps"),
        ("long", "n_steps"),
        ("int", "fixed"),
        # sensitivity: NULL, or a 2n x 2n matrix (row-major) carried along by the variational
        # equations on the same steps: Phi(t_out[0]) in, Phi at the run's last state out
        ("double *", "sensitivity"),
    ),
    "Result": (
        ("int", "status"),  # 0 done, 1 wheel lift, 2 left the geometry, 3 not finite, 4 ...
        ("int", "contact"),
        ("int", "samples"),
        ("long", "steps"),
        ("long", "rejected"),
        ("long", "evaluations"),
        ("double", "time"),  # of the divergence
        ("double", "step"),  # the next step size (to continue a run)
    ),
}
_SCALARS = {"int": ctypes.c_int, "long": ctypes.c_long, "double": ctypes.c_double}


def _ctype(kind, made):
    """The ctypes type of a field's C type (`made`: the structures declared so far)."""
    if kind.endswith("]"):
        base, count = kind[:-1].split("[")
        return _SCALARS[base] * int(count)
    if kind.endswith("*"):
        base = kind.removeprefix("const ").removesuffix("*").strip()
        return ctypes.POINTER(made.get(base) or _SCALARS[base])
    return _SCALARS[kind]


def _structures():
    made = {}
    for name, fields in STRUCTS.items():
        made[name] = type(
            f"_{name}", (ctypes.Structure,), {"_fields_": [(n, _ctype(k, made)) for k, n in fields]}
        )
    return made


_MADE = _structures()
_Sparse, _Model, _Watch = _MADE["Sparse"], _MADE["Model"], _MADE["Watch"]
_Options, _Result = _MADE["Options"], _MADE["Result"]
_DOUBLE_P, _INT_P = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_int)


def c_header() -> str:
    """The C definitions rhs.c is compiled with: the generated code's sizes and the
    structures of STRUCTS."""
    module = wheel_rail()
    lines = [
        "/* Printed by railsym/nonlinear/compiled.py (c_header) from its STRUCTS and the",
        " * generated wheel_rail module's sizes. */",
        f"enum {{ POSE = {len(module.POSE)}, CHANNELS = {len(module.CHANNELS)}, "
        f"MAX_CONTACTS = {MAX_CONTACTS} }};",
        f"enum {{ WHEEL_RAIL_CONSTANTS = {len(module.CONSTANTS)}, CONSTANT_TRACK_STIFFNESS = "
        f"{list(module.CONSTANTS).index('track_stiffness')} }};",
        f"enum {{ OUTPUTS = {len(module.OUTPUTS)}, RAIL_CHANNELS = {len(module.RAIL)}, "
        f"WHEEL_RAIL_INPUTS = {len(module.POSE) * 2 + len(module.RAIL)} }};",
        f"enum {{ TWO_POINT_CONSTANTS = {len(module.TWO_POINT_CONSTANTS)}, "
        f"TWO_POINT_OUTPUTS = {len(module.TWO_POINT_OUTPUTS)} }};",
        "/* railsym_wr_forces[law] gives out[POSE + 1]: the generalised forces, then the",
        " * unclipped normal force. */",
        "typedef void (*railsym_wr_forces_fn)(const double *, const double *, const double *,",
        "    const double *, const double *, const double *, const double *, double,",
        "    const double *, double *);",
        "extern const railsym_wr_forces_fn railsym_wr_forces[], railsym_wr_two_point_forces[];",
        "/* railsym_wr_contacts[law] gives out[OUTPUTS] (the load first) and, where its last",
        " * argument is not NULL, d load / d (pose, rates, rail) (POSE x WHEEL_RAIL_INPUTS). */",
        "typedef void (*railsym_wr_contact_fn)(const double *, const double *, const double *,",
        "    const double *, const double *, const double *, const double *, double,",
        "    const double *, double *, double *);",
        "extern const railsym_wr_contact_fn railsym_wr_contacts[],",
        "    railsym_wr_two_point_contacts[];",
    ]
    for name, fields in STRUCTS.items():
        lines.append("typedef struct {")
        for kind, field in fields:
            if kind.endswith("]"):
                base, count = kind[:-1].split("[")
                lines.append(f"    {base} {field}[{count}];")
            else:
                lines.append(f"    {kind}{'' if kind.endswith('*') else ' '}{field};")
        lines.append(f"}} {name};")
    return "\n".join(lines) + "\n"


def _sources(name):
    """The files a model's nonlinear library is built from: its generated poses, the
    generated wheel-rail forces and rhs.c with the header printed above it (written once
    into the cache, named by its content)."""
    text = c_header() + RHS.read_text()
    digest = hashlib.sha256(text.encode()).hexdigest()[:20]
    rhs = builder.cache_dir() / f"rhs-{digest}.c"
    if not rhs.exists():
        rhs.parent.mkdir(parents=True, exist_ok=True)
        write_atomically(rhs, text.encode())
    folder = generated_dir()
    return folder / f"{name}_nonlinear.c", rhs, folder / "wheel_rail.c"


@cache
def library(name: str, source_hash: str):
    """The loaded library of a model's nonlinear part, or None (no compiler, or a build
    that fails: one warning)."""
    source, *others = _sources(name)
    path, error = builder.compiled_library(source, *others)
    if path is None:
        warnings.warn(
            f"railsym: cannot compile {source.name} ({error}); simulations use "
            "scipy on the NumPy right-hand side",
            RuntimeWarning,
            stacklevel=3,
        )
        return None
    lib = ctypes.CDLL(str(path))
    built = (ctypes.c_char * 65).in_dll(lib, "railsym_nl_source_hash").value.decode()
    if built != source_hash:
        path.unlink(missing_ok=True)
        raise OSError(f"{path} was built from other sources")
    lib.railsym_nl_derivative.argtypes = [
        ctypes.POINTER(_Model),
        ctypes.c_double,
        _DOUBLE_P,
        _DOUBLE_P,
        ctypes.POINTER(_Watch),
    ]
    lib.railsym_nl_derivative.restype = ctypes.c_int
    lib.railsym_nl_integrate.argtypes = [
        ctypes.POINTER(_Model),
        _DOUBLE_P,
        ctypes.c_int,
        _DOUBLE_P,
        _DOUBLE_P,
        ctypes.POINTER(_Options),
        ctypes.POINTER(_Result),
    ]
    lib.railsym_nl_integrate.restype = ctypes.c_int
    lib.railsym_nl_jacobian.argtypes = [ctypes.POINTER(_Model), ctypes.c_double]
    lib.railsym_nl_jacobian.argtypes += [_DOUBLE_P] * 2
    lib.railsym_nl_jacobian.restype = ctypes.c_int
    lib.railsym_nl_repeat.argtypes = [
        ctypes.POINTER(_Model),
        ctypes.c_double,
        _DOUBLE_P,
        _DOUBLE_P,
        ctypes.c_long,
    ]
    lib.railsym_nl_repeat.restype = ctypes.c_int
    lib.railsym_nl_channels.argtypes = [ctypes.POINTER(_Model), ctypes.c_int, ctypes.c_double]
    lib.railsym_nl_channels.argtypes += [_DOUBLE_P] * 3
    lib.railsym_nl_channels.restype = None
    return lib


def available(vehicle) -> bool:
    return library(vehicle.name, vehicle.linear.meta.source_hash) is not None


def _pointer(array, kind=ctypes.c_double):
    return array.ctypes.data_as(ctypes.POINTER(kind))


class CompiledVehicle:
    """The C structures of one NonlinearVehicle (arrays kept alive here)."""

    def __init__(self, vehicle):
        self.vehicle = vehicle
        self.lib = library(vehicle.name, vehicle.linear.meta.source_hash)
        self._keep = []
        self.model = _Model()
        self._fill(vehicle)

    def _array(self, values, dtype=np.float64):
        a = np.ascontiguousarray(values, dtype=dtype)
        self._keep.append(a)
        return _pointer(a, ctypes.c_int if dtype == np.int32 else ctypes.c_double)

    def _sparse(self, matrix, power=0):
        rows, cols = np.nonzero(matrix)
        start = np.searchsorted(rows, np.arange(matrix.shape[0] + 1))
        s = _Sparse(
            power,
            matrix.shape[0],
            self._array(start, np.int32),
            self._array(cols, np.int32),
            self._array(matrix[rows, cols]),
        )
        self._keep.append(s)
        return s

    def _terms(self, by_power):
        items = [self._sparse(m, p) for p, m in sorted(by_power.items())]
        array = (_Sparse * max(len(items), 1))(*items)
        self._keep.append(array)
        return array, len(items)

    def _fill(self, vehicle):
        m, parts, contacts = self.model, vehicle.parts, vehicle.contacts
        m.n, m.contacts = vehicle.n, len(parts.contacts)
        m.parameters = self._array(parts.vector)
        m.damping, m.damping_terms = self._terms(parts.damping)
        m.stiffness, m.stiffness_terms = self._terms(parts.stiffness)
        for name, matrix in (
            ("mass_inverse", vehicle.mass_inverse),
            ("input_displacement", vehicle.input_displacement),
            ("input_velocity", vehicle.input_velocity),
        ):
            setattr(m, name, ctypes.pointer(self._sparse(matrix)))
        m.inputs = vehicle.input_displacement.shape[1]
        for matrix, name in (("F_displacement", "displacement"), ("F_velocity", "velocity")):
            by_power = {p: b for (kind, p), b in vehicle.curve_terms.items() if kind == matrix}
            terms, count = self._terms(by_power)
            setattr(m, f"curve_{name}", terms)
            setattr(m, f"curve_{name}_terms", count)
        m.static_load_force = self._array(vehicle.static)
        m.contact_constants = self._array(contacts.constants)
        m.points = contacts.points
        wheels = contacts.geometry
        m.nodes = wheels.nodes
        for name in ("start", "step"):
            setattr(m, f"grid_{name}", self._array(getattr(wheels, name)))
        m.values, m.slopes = self._array(wheels.values), self._array(wheels.slopes)
        self._law(vehicle.law)

    def _law(self, law):
        """The law's place among the declared laws and its parameters (generated code)."""
        names = [d["name"] for d in wheel_rail().LAWS]
        self.model.law = names.index(law.name)
        self.model.law_parameters = self._array(np.r_[law.vector(), 0.0])

    def drive(self, drive):
        """Set the speed profile, the track record and the curve of a run."""
        m = self.model
        m.speed_start, m.speed_slope = drive.speed.start, drive.speed.slope
        (vertical, lateral), delay = drive.rail_channels, drive.rail_delay
        m.rail_vertical = self._array(vertical, np.int32)
        m.rail_lateral = self._array(lateral, np.int32)
        m.rail_delay = self._array(delay)
        m.input_channel = self._array(np.r_[drive.channel, 0], np.int32)
        m.input_delay = self._array(np.r_[drive.delay, 0.0])
        curve = drive.curve
        m.curve_samples = 0 if curve is None else curve.values.shape[1]
        if curve is not None:
            m.curve_inputs, m.curve_step = curve.inputs, curve.step
            m.curve_values, m.curve_slopes = self._array(curve.values), self._array(curve.slopes)
        track = drive.track
        if track is None:
            m.record_samples, m.record = 0, None
            return
        m.record_step, m.record_samples = track.step, track.rails.shape[1]
        m.record = self._array(track.rails)

    def derivative(self, t, x):
        x = np.ascontiguousarray(x, dtype=np.float64)
        out = np.empty_like(x)
        watch = _Watch()
        self.lib.railsym_nl_derivative(
            ctypes.byref(self.model), t, _pointer(x), _pointer(out), ctypes.byref(watch)
        )
        return out

    def jacobian(self, t, x):
        """d f / d x at (t, x), (2n x 2n), as the variational equations take it (the C
        twin of NonlinearVehicle.jacobian)."""
        x = np.ascontiguousarray(x, dtype=np.float64)
        out = np.empty((len(x), len(x)))
        if self.lib.railsym_nl_jacobian(ctypes.byref(self.model), t, _pointer(x), _pointer(out)):
            raise ValueError("the compiled Jacobian refused the model (too large)")
        return out

    def channels(self, contact, shift):
        """(value, d/dY, d2/dY2) of every channel of one contact at a shift [m] by the C
        lookup (its NumPy twin: railsym.nonlinear.geometry.WheelGeometry.evaluate)."""
        out = [np.zeros(9) for _ in range(3)]
        self.lib.railsym_nl_channels(
            ctypes.byref(self.model), int(contact), float(shift), *map(_pointer, out)
        )
        return tuple(out)

    def seconds_per_evaluation(self, t, x, *, repeats=20_000):
        """Wall time of one right-hand side evaluation inside C [s]."""
        x = np.ascontiguousarray(x, dtype=np.float64)
        out = np.empty_like(x)
        start = time.perf_counter()
        self.lib.railsym_nl_repeat(ctypes.byref(self.model), t, _pointer(x), _pointer(out), repeats)
        return (time.perf_counter() - start) / repeats

    def integrate(
        self,
        x0,
        times,
        *,
        rtol,
        atol,
        first_step=1e-4,
        max_steps=MAX_STEPS,
        steps=None,
        fixed=False,
        sensitivity=None,
    ):
        """(states at `times`, last state, Result). `steps` (float64, C-contiguous): with
        `fixed` the step sizes to take (no error control; the last ends at times[-1]),
        without it filled with the accepted step sizes (Result.steps of them).
        `sensitivity` (2n x 2n, float64, C-contiguous): Phi at times[0], overwritten with
        Phi at the last state by the variational equations on the same steps."""
        x = np.array(x0, dtype=np.float64)
        times = np.ascontiguousarray(times, dtype=np.float64)
        out = np.zeros((len(times), len(x)))
        atol = np.ascontiguousarray(atol, dtype=np.float64)
        log = (None, 0) if steps is None else (_pointer(steps), len(steps))
        if sensitivity is not None:
            size = len(x)
            if sensitivity.shape != (size, size) or not sensitivity.flags.c_contiguous:
                raise ValueError(f"the sensitivity must be a C-contiguous {size} x {size} array")
        phi = None if sensitivity is None else _pointer(sensitivity)
        options = _Options(
            rtol, first_step, MAX_STEP_S, _pointer(atol), max_steps, log[0], log[1], int(fixed), phi
        )
        result = _Result()
        code = self.lib.railsym_nl_integrate(
            ctypes.byref(self.model),
            _pointer(x),
            len(times),
            _pointer(times),
            _pointer(out),
            ctypes.byref(options),
            ctypes.byref(result),
        )
        if code != 0:
            raise ValueError("the compiled integrator refused the model (too large)")
        return out[: result.samples], x, result
