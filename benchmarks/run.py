"""`make bench`: railsym beside the baseline it is compared to, in one run.

Each row: what is timed, railsym's figure, the baseline's, their ratio, and the target
(icf37 on the 2-core development machine unless said). BLAS runs single-threaded in this
process and in every worker (set below, before NumPy loads), so that 1 and 2 workers are
compared honestly.
"""

from __future__ import annotations

import itertools
import os

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
import timeit  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import railsym  # noqa: E402
from railsym import Vehicle  # noqa: E402
from railsym.linear.modal import modes  # noqa: E402
from railsym.linear.sensitivity import sensitivity  # noqa: E402
from railsym.linear.stability import critical_speed  # noqa: E402
from railsym.ride_quality import spectra as track_spectra  # noqa: E402
from railsym.units import KMH  # noqa: E402
from railsym.vehicle.spectrum import state_matrix  # noqa: E402

BASELINE_LIMIT_S = 120
STUDY_SETS = 2000
#: icf37's earlier fit, whose Hopf point on S1002/60E1 lies below 600 km/h (README)
PAPER_FIT = "icf_gs_loaded_calibrated"
LOOP_SETS = 300


def best(fn, repeat=5, number=1):
    return min(timeit.repeat(fn, repeat=repeat, number=number)) / number


def run(cmd, timeout=None):
    start = time.perf_counter()
    try:
        subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    return time.perf_counter() - start


def fmt(seconds):
    if seconds is None:
        return f"did not finish in {BASELINE_LIMIT_S} s"
    for unit, scale in (("s", 1), ("ms", 1e-3), ("us", 1e-6)):
        if seconds >= scale or unit == "us":
            return f"{seconds / scale:.3g} {unit}"


def row(what, ours, baseline, target):
    """baseline: seconds, None (did not finish) or False (no baseline for this row)."""
    if baseline is False or ours is None:
        ratio = ""
    elif baseline is None:
        ratio = "baseline unfinished"
    else:
        ratio = f"{baseline / ours:.2f}"
    shown = "n/a" if baseline is False else fmt(baseline)
    print(f"| {what} | {'n/a' if ours is None else fmt(ours)} | {shown} | {ratio} | {target} |")


LAGRANGE_BASELINE = """
import sympy as sp, sys
sys.path.insert(0, {root!r})
from sympy.physics.mechanics import LagrangesMethod, dynamicsymbols
from generator import models
from generator.nonlinear import element_energies
model = models.build("icf37")
coords, energies = element_energies(model)
t = sp.Symbol("t")
q = dynamicsymbols([c.q.name for c in coords])
qd = [sp.diff(x, t) for x in q]
sub = {{c.q: x for c, x in zip(coords, q)}}
sub.update({{c.qd: x for c, x in zip(coords, qd)}})
L = sum(e.xreplace(sub) for kind, e in energies if kind == "T") - \\
    sum(e.xreplace(sub) for kind, e in energies if kind == "V")
lm = LagrangesMethod(L, q)
lm.form_lagranges_equations()
lm.linearize(q_ind=q, qd_ind=qd, simplify=False)
"""


def main():
    model = railsym.load_model("icf37")
    params = model.default_parameters()
    p = model.vector(params)
    print("railsym benchmarks (icf37 unless said; machine: this one)\n")
    print("| what | railsym | baseline | baseline / railsym | target |")
    print("|---|---|---|---|---|")

    _generation()

    compiled = railsym.load_model("icf37", backend="c")
    numpy_model = railsym.load_model("icf37", backend="numpy")
    speed = 80 * KMH
    ours = best(lambda: compiled.matrices(p, speed), number=200)
    terms_only = best(lambda: compiled.coefficient_terms(p), number=500)
    import sympy as sp  # baseline only

    from generator import models
    from generator.derive import derive

    d = derive(models.build("icf37"))
    syms = [par.sym for par in d.model.parameters.values()]
    derived = {x.sym: x.expr for x in d.model.derived.values()}
    n = len(d.coordinates)
    V = sp.Symbol("V", positive=True)
    mats = {}
    for t in d.terms:
        m = mats.setdefault(t.matrix, sp.zeros(n, n))
        for (i, j), e in t.entries.items():
            m[i, j] += V**t.power * e.xreplace(derived)
    fn = sp.lambdify(syms + [V], [mats["M"], mats["C"], mats["K"]], "numpy", cse=True)
    base = best(lambda: fn(*p, speed), number=50)
    row(
        "assemble M, C, K, one set, one speed: compiled C (vs sympy.lambdify cse=True)",
        ours,
        base,
        "<= 5 us (compiled)",
    )
    row("  of which the coefficient terms alone (C call)", terms_only, False, "")
    rng = np.random.default_rng(0)
    batch = p * rng.uniform(0.8, 1.2, size=(10_000, len(p)))
    per_set = best(lambda: numpy_model.coefficient_entries(batch), repeat=3) / len(batch)
    row(
        "vectorised NumPy, nonzero entries of every term, per set in a batch of 10^4 "
        "(vs lambdify, one set)",
        per_set,
        base,
        "<= 2 us per set, batches of 10^4",
    )
    small = batch[:500]
    dense = best(lambda: numpy_model.coefficient_terms(small), repeat=3) / len(small)
    row(
        "  dense terms instead, per set in a batch of 500 (10^4 dense would need 0.9 GB)",
        dense,
        base,
        "",
    )

    modal = _modal(model, params, speed)

    _critical_speed_rows(model, params, modal)
    _sensitivity_row(model, params)
    _ride(model, params, speed)
    _contact()
    _profiles_critical_speed(model, params)
    _nonlinear()
    _bifurcation()
    _curving()
    _tradeoff()
    _studies(model, params)


def _generation():
    """`make generate` for icf37 from nothing (--force), in a fresh process each."""
    with tempfile.TemporaryDirectory() as tmp:
        cold = run([sys.executable, "-m", "generator", "--force", "--out", tmp, "icf37"])
        script = Path(tmp) / "baseline.py"
        script.write_text(LAGRANGE_BASELINE.format(root=str(ROOT)))
        baseline = run([sys.executable, str(script)], timeout=BASELINE_LIMIT_S)
        layout = (
            "icf37 beside wheel_rail, its LaTeX beside its code"
            if (os.cpu_count() or 1) > 1
            else "one core: all in one process"
        )
        row(
            f"make generate icf37, cold, one process per core ({layout}; vs "
            "sympy.physics.mechanics LagrangesMethod + linearize, same energies, no "
            "dissipation or creep)",
            cold,
            baseline,
            "<= 10 s",
        )
        generator = [sys.executable, "-m", "generator", "--force", "--jobs", "1", "--out", tmp]
        serial = run([*generator, "icf37"])
        row("  one process per core (vs one process, --jobs 1)", cold, serial, "")
        warm = run([sys.executable, "-m", "generator", "--out", tmp, "icf37"])
        row("make generate, nothing changed", warm, False, "<= 1 s")


#: The sensitivity row's speeds [km/h]: icf37's default set is stable to 400 km/h (its
#: critical speed 439.5 km/h), so the range reaches past it.
SENSITIVITY_RANGE_KMH = (5, 700)


def _sensitivity_row(model, params):
    """The critical speed's exact derivatives to every parameter against central
    differences and against one critical speed, all over SENSITIVITY_RANGE_KMH."""
    speeds = tuple(v * KMH for v in SENSITIVITY_RANGE_KMH)
    exact = best(lambda: sensitivity(Vehicle(model, params), speed_range=speeds), repeat=3)
    start = time.perf_counter()
    sensitivity(Vehicle(model, params), method="fd", speed_range=speeds)
    fd = time.perf_counter() - start
    found = critical_speed(Vehicle(model, params), kinds=False, speed_range=speeds)
    one = best(
        lambda: critical_speed(Vehicle(model, params), kinds=False, speed_range=speeds), repeat=3
    )
    low, high = SENSITIVITY_RANGE_KMH
    row(
        f"sensitivity of Vc ({found.critical_speed / KMH:.1f} km/h, {low}-{high} km/h) to all "
        f"{len(model.parameter_names)} parameters, exact (vs central differences); = "
        f"{exact / one:.1f} critical-speed computations",
        exact,
        fd,
        "<= 3 x one critical speed, >= 100 x faster than central differences",
    )


def _critical_speed_rows(model, params, modal):
    """The linear critical speed on the 20 km/h grid and by validated steps, each from a
    fresh vehicle (its eigen-solves counted), against a 1 km/h scan; `modal`: one modal
    analysis's time. Both state their verdict (the same here)."""
    crit = best(lambda: critical_speed(Vehicle(model, params)), repeat=3)
    family = Vehicle(model, params)
    scan = best(
        lambda: [np.linalg.eigvals(family.state_matrix(v * KMH)) for v in range(5, 401)], repeat=3
    )
    counted = Vehicle(model, params)
    found = critical_speed(counted)
    row(
        f"linear critical speed to 0.1 km/h, 5-400 km/h, by validated steps (the default, "
        f"docs/validated-steps.md): {found.status}, {sum(counted.solves.values())} "
        f"eigen-solves with vectors (vs 1 km/h dense scan, eigenvalues only); = "
        f"{crit / modal:.1f} modal analyses",
        crit,
        scan,
        "<= 4 modal analyses' worth",
    )
    grid = best(lambda: critical_speed(Vehicle(model, params), validated=False), repeat=3)
    counted = Vehicle(model, params)
    found = critical_speed(counted, validated=False)
    row(
        f"  the same on the 20 km/h grid (validated=False; can miss a narrow window): "
        f"{found.status}, {sum(counted.solves.values())} eigen-solves; = "
        f"{grid / modal:.1f} modal analyses (vs validated steps)",
        grid,
        crit,
        "",
    )


def _modal(model, params, speed):
    """The modal rows, each beside numpy.linalg.eig of the full 74 x 74 A in the same rounds
    (interleaved, so that both see the machine alike): an analysis from a fresh vehicle,
    set-up included (a vehicle keeps its latest spectra, so repeating an analysis on one
    vehicle would time the memory), and one at a new speed of a vehicle built once, as a
    report or a root locus asks (its speed-independent block solved once). Returns the
    first's time."""
    A = state_matrix(*model.matrices(params, speed))
    coach = Vehicle(model, params)
    speeds = (speed * (1 + 1e-9 * k) for k in itertools.count(1))
    rounds = [
        (
            best(lambda: np.linalg.eig(A), repeat=3, number=20),
            best(lambda: modes(Vehicle(model, params), speed), repeat=3, number=20),
            best(lambda: modes(coach, next(speeds)), repeat=3, number=20),
        )
        for _ in range(5)
    ]
    eig, fresh, built = (min(r[k] for r in rounds) for k in range(3))
    row(
        f"modal analysis at one speed with eigenvectors and names, a fresh vehicle (vs "
        f"numpy.linalg.eig of the full 74 x 74 A): {fresh / eig:.2f} x eig",
        fresh,
        eig,
        "<= 1.1 x eig",
    )
    row(
        f"  at a new speed of a vehicle built once: {built / eig:.2f} x eig",
        built,
        eig,
        "",
    )
    return fresh


def _curving():
    """Steady curving of icf37 on S1002/60E1 1676 mm (Shen-Hedrick-Elkins, mu 0.4, table
    smoothed over 0.5 mm as the CLI's default): one curve from straight track against the
    linear answer; a sweep of 20 radii continued point to point against the same 20 each
    from straight track."""
    from railsym.contact import contact_table, track_setup
    from railsym.curving.curve import SteadyCurve
    from railsym.curving.steady import curving_sweep, linear_curving, steady_curving
    from railsym.nonlinear import NonlinearVehicle

    track = track_setup("indian-broad", rolling_radius_mm=457.5, flange_back_mm=1600)
    table = contact_table("S1002", "60E1", track)
    nonlinear = NonlinearVehicle(
        railsym.load("icf37"), table=table, creep="shen-hedrick-elkins", friction=0.4,
        contact_smoothing=5e-4,
    )  # fmt: skip
    curve = SteadyCurve(600.0, 100.0, 80 * KMH, "left", 1750.0)
    one = best(lambda: steady_curving(nonlinear, curve), repeat=3)
    cheap = best(lambda: linear_curving(nonlinear, curve), repeat=3)
    row("steady curving, one curve (600 m, 100 mm, 80 km/h) from straight track (vs the "
        "linear answer K x = F xi)", one, cheap, "<= 50 ms")  # fmt: skip
    radii = np.geomspace(3000.0, 200.0, 20)
    curves = [SteadyCurve(float(r), 100.0, 80 * KMH, "left", 1750.0) for r in radii]
    sweep = best(lambda: curving_sweep(nonlinear, curves), repeat=2)
    alone = best(lambda: [steady_curving(nonlinear, c) for c in curves], repeat=1)
    row("steady curving, 20 radii 3000-200 m, each continued from the last (vs each from "
        "straight track)", sweep, alone, "<= 0.5 s")  # fmt: skip
    two = NonlinearVehicle(
        railsym.load("icf37"), table=table, creep="shen-hedrick-elkins", friction=0.4,
        contact_smoothing=5e-4, two_point=True,
    )  # fmt: skip
    steady_curving(two, curve)  # its library built and loaded
    both = best(lambda: steady_curving(two, curve), repeat=3)
    row("steady curving on two points per wheel (tread and flange), the same curve (vs one "
        "point)", both, one, "<= 50 ms")  # fmt: skip
    _curving_sensitivity(nonlinear, curve)
    _dynamic_curving(nonlinear)


def _curving_sensitivity(nonlinear, curve):
    """The elasticities of the four curving objectives to every parameter in one curve,
    exact, after the steady solve (vs central differences of +-1e-5, each side a new
    vehicle re-solved from straight track, as a user of steady_curving would)."""
    from railsym.curving.results import curving_result
    from railsym.curving.steady import steady_curving
    from railsym.studies.curving_sensitivity import curving_sensitivity
    from railsym.studies.tradeoff import curve_objectives

    solution = steady_curving(nonlinear, curve)
    found = curving_sensitivity(nonlinear, curve, solution=solution)
    ours = best(lambda: curving_sensitivity(nonlinear, curve, solution=solution), repeat=5)
    names = [r.parameter for r in found.objectives["T_gamma"].rows if r.elasticity is not None]
    start, baseline = time.perf_counter(), None
    for k, name in enumerate(names):
        for factor in (1 + 1e-5, 1 - 1e-5):
            other = _scaled(nonlinear, name, factor)
            curve_objectives(curving_result(steady_curving(other, curve)))
        if time.perf_counter() - start > BASELINE_LIMIT_S:
            break
        if k == len(names) - 1:
            baseline = time.perf_counter() - start
    row(f"curving elasticities, 4 objectives x all {len(names)} differentiable parameters, "
        "one curve, exact after the solve (vs central differences re-solving each side "
        "from straight track)", ours, baseline, "<= 50 ms")  # fmt: skip


def _scaled(nonlinear, name, factor):
    """The NonlinearVehicle with a model or creep-law parameter scaled by `factor`."""
    from railsym.nonlinear import NonlinearVehicle

    law, vehicle = nonlinear.law, nonlinear.linear
    if name in law.values:
        law = type(law)(**(law.values | {name: law.values[name] * factor}))
    else:
        vehicle = vehicle.with_values({name: vehicle[name] * factor})
    return NonlinearVehicle(vehicle, table=nonlinear.table, creep=law,
                            contact_smoothing=nonlinear.contact_smoothing)  # fmt: skip


def _dynamic_curving(nonlinear):
    """20 s of icf37 on the profiles at 80 km/h through straight, 60 m transition, 600 m
    curve with 100 mm cant, transition, straight: the compiled loop (vs the same run on
    scipy's DOP853 over the NumPy right-hand side, once)."""
    from railsym.curving.dynamic import simulate_layout
    from railsym.curving.layout import TrackLayout

    layout = TrackLayout.curve(radius_m=600.0, cant_mm=100.0, cant_base_mm=1750.0,
                               transition_m=60.0, straight_m=50.0, curve_m=300.0)  # fmt: skip
    options = {"speed": 80 * KMH, "duration": 20.0, "kick": 0.0}
    simulate_layout(nonlinear, layout, **options)  # the library built and loaded
    ours = best(lambda: simulate_layout(nonlinear, layout, **options), repeat=3)
    numpy = best(lambda: simulate_layout(nonlinear, layout, method="DOP853", **options), repeat=1)
    what = ("dynamic curving, 20 s of icf37 on S1002/60E1 through a 600 m curve at 80 km/h, "
            "compiled (vs scipy DOP853 on the NumPy right-hand side)")  # fmt: skip
    row(what, ours, numpy, "<= 1 s")


def _tradeoff(nonlinear_only=False):
    """The stability-curving trade-off of icf37 on S1002/60E1 1676 mm (as
    docs/stability-curving.md): 200 designs of primary longitudinal and lateral stiffness
    (0.3 to 3 times), the linear critical speed and the nonlinear steady curving in one
    curve (600 m, 75 mm deficiency, 100 km/h), on 2 workers; against the same designs'
    critical speeds alone (no curve) in one process, and with the linear curving; then the
    nonlinear critical speed's row (_nonlinear_tradeoff)."""
    from railsym.contact.quasilinear import linear_contact, with_contact
    from railsym.curving.curve import SteadyCurve
    from railsym.nonlinear.system import Contact, Profiles
    from railsym.studies.tradeoff import design_factors, tradeoff

    profiles = Profiles("S1002", "60E1", "indian-broad", flange_back_mm=1600)
    base = railsym.load("icf37")
    table = profiles.table(base)
    coach = with_contact(base, linear_contact(table, amplitude_mm=3.0, method="klingel"))
    contact = Contact(profiles=profiles, creep="shen-hedrick-elkins", friction=0.4,
                      surface=None, smoothing=5e-4)  # fmt: skip
    curve = SteadyCurve.with_deficiency(radius_m=600.0, deficiency_mm=75.0, speed=100 * KMH,
                                        cant_base_mm=1750.0)  # fmt: skip
    vary = {"primary_longitudinal_stiffness": (0.3, 3.0), "primary_lateral_stiffness": (0.3, 3.0)}
    given = {"vary": vary, "points": 200, "curves": [curve], "contact": contact,
             "speed_range": (5 * KMH, 600 * KMH), "refine": 0}  # fmt: skip
    if nonlinear_only:
        return _nonlinear_tradeoff(base, contact, given)
    start = time.perf_counter()
    found = tradeoff(coach, workers=2, **given)
    ours = time.perf_counter() - start
    start = time.perf_counter()
    for factors in design_factors(vary, 200):
        critical_speed(coach.scaled(factors), speed_range=given["speed_range"], kinds=False)
    alone = time.perf_counter() - start
    row(f"stability-curving trade-off, icf37, 200 designs (2 stiffnesses), linear critical "
        f"speed + nonlinear curving in one curve, 2 workers ({len(found.front)} on the front; "
        "vs the same critical speeds alone, no curve, 1 process)", ours, alone,
        "<= 20 s")  # fmt: skip
    start = time.perf_counter()
    tradeoff(coach, workers=2, linear=True, **given)
    linear = time.perf_counter() - start
    row("  the same with the linear curving (K x = F xi), 2 workers (vs the nonlinear, "
        "2 workers)", linear, ours, "")  # fmt: skip
    start = time.perf_counter()
    refined = tradeoff(coach, workers=2, **(given | {"points": 16, "refine": None}))
    seconds = time.perf_counter() - start
    row(f"  16 sampled designs refined about their front (the document's: {len(refined.rows)} "
        f"designs, {len(refined.front)} on the front), 2 workers (vs the 200-design study)",
        seconds, ours, "")  # fmt: skip
    _nonlinear_tradeoff(base, contact, given)


#: Designs of the nonlinear trade-off's row: the issue's 200 would take the bench 15 min.
NONLINEAR_DESIGNS = 20


def _nonlinear_tradeoff(base, contact, given):
    """The trade-off with the nonlinear critical speed (`railsym tradeoff --nonlinear`:
    the fold from a ramp's cycle per design, on the profiles smoothed over 0.1 mm, from
    the Hopf point in 5-1000 km/h: the default set's is at 845 km/h), NONLINEAR_DESIGNS
    designs of the same two stiffnesses on 2 workers, on the vehicle with its typed
    contact values as the command takes it; its time a design and the 200 designs of the
    issue's target extrapolated from it (linear in the designs); against the same designs
    with the linear critical speed."""
    from dataclasses import replace

    from railsym.studies.tradeoff import tradeoff

    fold = replace(contact, smoothing=1e-4)
    given = given | {"points": NONLINEAR_DESIGNS, "speed_range": (5 * KMH, 1000 * KMH)}
    start = time.perf_counter()
    found = tradeoff(base, workers=2, nonlinear=fold, **given)
    ours = time.perf_counter() - start
    start = time.perf_counter()
    tradeoff(base, workers=2, **given)
    linear = time.perf_counter() - start
    designs = len(found.rows)
    stated = sum(r.critical_speed_km_h is not None for r in found.rows)
    each = ours / designs
    row(f"stability-curving trade-off with the nonlinear critical speed (the fold), icf37, "
        f"{designs} designs (2 stiffnesses), nonlinear curving in one curve, 2 workers: "
        f"{each:.2f} s a design, {stated} of {designs} folds stated, {len(found.front)} on the "
        f"front; EXTRAPOLATED to 200 designs: {200 * each / 60:.1f} min (vs the same designs "
        "with the linear critical speed, 2 workers)", ours, linear,
        "200 designs <= 10 min")  # fmt: skip


def _ride(model, params, speed):
    """One speed, 1000 frequencies, three floor points, both directions: the ride path
    against a per-frequency numpy.linalg.solve loop and the time-domain simulation."""
    from railsym.ride_quality import response as track_response

    count = 1000
    ours = best(lambda: track_response.ride(Vehicle(model, params), speed, "fra-4", count=count))
    coach = Vehicle(model, params)
    where = track_response.layout(coach)
    points = track_response.default_points(coach)
    f = track_response.frequencies(count=count)

    def naive():
        M, C, K = model.matrices(params, speed)
        Fd, Fv = model.input_matrices(params)
        rows = track_response.output_rows(where, points, M.shape[0]).reshape(-1, M.shape[0])
        E = track_response._excitation(
            where.channel, (where.x.max() - where.x) / speed, 2 * np.pi * f
        )
        rails = track_spectra.SPECTRA["fra-4"].rail_spectra(2 * np.pi * f / speed)
        out = []
        for k, fk in enumerate(f):
            w = 2 * np.pi * fk
            H = np.linalg.solve(K - w**2 * M + 1j * w * C, (Fd + 1j * w * Fv) @ E[k])
            Y = -(w**2) * rows @ H
            out.append(np.einsum("or,rs,os->o", Y, rails[k], Y.conj()).real)
        return out

    loop = best(naive, repeat=3)
    start = time.perf_counter()
    track_response.time_domain_rms(coach, speed, "fra-4", length=3000.0)
    simulated = time.perf_counter() - start
    row(
        f"ride at one speed, {count} frequencies 0.1-30 Hz, 3 points x 2 directions, PSDs and "
        "indices (vs a per-frequency numpy.linalg.solve loop)",
        ours,
        loop,
        "<= 50 ms",
    )
    row(
        "  the same RMS from a time-domain simulation (scipy lsim, 3 km of track)",
        ours,
        simulated,
        "",
    )


def _nonlinear():
    """The nonlinear vehicle (railsym.nonlinear): icf37 with its 8 contacts on S1002/60E1
    (Indian broad gauge) and Polach creep. Its right-hand side compiled (timed inside C)
    against the NumPy one; 10 s at 200 km/h and 32 speeds, 10 s each, on the compiled
    Dormand-Prince loop against scipy.integrate.solve_ivp on the NumPy right-hand side."""
    from scipy.integrate import solve_ivp

    from railsym.contact import contact_table, track_setup
    from railsym.nonlinear import NonlinearVehicle, simulate, simulate_speeds
    from railsym.nonlinear.compiled import CompiledVehicle
    from railsym.nonlinear.inputs import SpeedProfile
    from railsym.nonlinear.simulate import Drive, absolute_tolerance, initial_state

    setup = track_setup(
        "indian-broad", flange_back_mm=1600, inclination="1:40", rolling_radius_mm=457.5
    )
    table = contact_table("S1002", "60E1", setup)
    coach = NonlinearVehicle(railsym.load("icf37", PAPER_FIT), table=table, creep="polach")
    x = initial_state(coach, 3e-3)
    drive = Drive(coach, SpeedProfile(200 * KMH, 200 * KMH, 10.0))
    compiled = CompiledVehicle(coach)
    compiled.drive(drive)
    ours = min(compiled.seconds_per_evaluation(0.0, x) for _ in range(5))
    numpy_rhs = best(lambda: drive(0.0, x), number=200)
    row(
        "nonlinear right-hand side, icf37, 8 contacts on profiles, Polach: compiled C, "
        "timed inside C (vs the NumPy right-hand side)",
        ours,
        numpy_rhs,
        "<= 10 us",
    )
    ours = best(lambda: simulate(coach, speed=200 * KMH, duration=10.0, kick=3e-3), repeat=3)

    def baseline():
        times = np.arange(2001) / 200.0
        solve_ivp(
            drive,
            (0.0, 10.0),
            x,
            method="DOP853",
            t_eval=times,
            rtol=1e-6,
            atol=absolute_tolerance(coach.n, 1e-6),
        )

    row(
        "10 s of icf37 at 200 km/h, 3 mm kick, rtol 1e-6, 200 samples/s: compiled loop "
        "(vs solve_ivp DOP853 on the NumPy right-hand side)",
        ours,
        best(baseline, repeat=1),
        "<= 0.5 s",
    )
    speeds = np.linspace(100, 400, 32) * KMH
    start = time.perf_counter()
    simulate_speeds(coach, speeds, duration=10.0, kick=3e-3)
    ours = time.perf_counter() - start
    row(
        "32 speeds 100-400 km/h, 10 s each, one after the other on the compiled loop (vs "
        "32 x the solve_ivp baseline, extrapolated from the one above)",
        ours,
        32 * best(baseline, repeat=1),
        "<= 8 s",
    )


#: The ramp rows' START [km/h] and kick [m]: where the kick hunts, so that the ramp starts on
#: a cycle (railsym.nonlinear_critical_speed refuses one that does not). A 3 mm kick at 450
#: km/h dies out on icf37 (the row once timed that ramp: "hunting stops at 449.0 km/h").
RAMPS = {
    "restrained wheelset": dict(ramp_from=250, kick=3e-3),
    "icf37": dict(ramp_from=450, kick=5e-3),
}


#: The fold rows' ramp (5 km/h per s from `ramp_from` after `kick`) and their baseline, the
#: slow ramp (`slow`: from, to [km/h], rate [km/h per s]) that stops 0.5 km/h or less below
#: the fold (icf37 245.4 against 245.9 km/h, 0.35 below the whole branch's 245.75; the
#: restrained wheelset 159.1 against 159.5, tested); each kick hunts at its START (a 5 mm
#: kick dies out on icf37 at 300 km/h).
FOLDS = {
    "restrained wheelset": dict(ramp_from=250, kick=3e-3, slow=(200, 150, 0.125)),
    "icf37": dict(ramp_from=450, kick=5e-3, slow=(350, 240, 0.03125)),
}
#: The targets of issue 35 for icf37's rows (none is set for the restrained wheelset).
NONLINEAR_TARGETS = {"fold": "<= 3 s CPU", "branch": "<= 10 s", "study": "<= 5 min for 100"}


def wheelset_on_profiles():
    """The restrained wheelset on S1002/60E1 (1435 mm, 1:40), Kalker's linear law."""
    from railsym.contact import contact_table, track_setup
    from railsym.nonlinear import NonlinearVehicle

    setup = track_setup("standard", inclination="1:40", rolling_radius_mm=457.5)
    return NonlinearVehicle(
        railsym.load("wheelset_restrained"), table=contact_table("S1002", "60E1", setup)
    )


def icf37_on_profiles():
    """icf37's earlier fit on S1002/60E1 (1676/1600 mm, 1:40), Shen-Hedrick-Elkins at mu
    0.4, its table smoothed over the bifurcation command's default width."""
    from railsym.contact import contact_table, track_setup
    from railsym.hunting.critical import BRANCH_SMOOTHING_MM
    from railsym.nonlinear import NonlinearVehicle

    setup = track_setup(
        "indian-broad", flange_back_mm=1600, inclination="1:40", rolling_radius_mm=457.5
    )
    return NonlinearVehicle(
        railsym.load("icf37", PAPER_FIT),  # its Hopf point below 600 km/h (README)
        table=contact_table("S1002", "60E1", setup),
        creep="shen-hedrick-elkins",
        friction=0.4,
        contact_smoothing=BRANCH_SMOOTHING_MM * 1e-3,
    )


def ramp_answer(vehicle, start, *, ramp_from, kick):
    """The ramp method's answer (railsym.nonlinear_critical_speed, method 'ramp'): 1 km/h
    per s from `ramp_from` to 100 km/h after a `kick` [m], once a run of that kick at
    `ramp_from` hunts (InputError otherwise); `start`: (Hopf, linear CriticalSpeed)."""
    from railsym.hunting import nonlinear_critical_speed

    speeds = (ramp_from * KMH, 100 * KMH)
    return nonlinear_critical_speed(
        vehicle, method="ramp", start=start, speeds=speeds, rate=1 * KMH, kick=kick
    )


def _bifurcation():
    """Branches of limit cycles and the ramp method beside them: the restrained wheelset,
    whose branch reaches its fold, and icf37, 40 orbits (wheelset_on_profiles,
    icf37_on_profiles)."""
    wheelset = wheelset_on_profiles()
    _branch_rows("restrained wheelset", wheelset)
    coach = icf37_on_profiles()
    _branch_rows("icf37", coach)
    _fold_rows("restrained wheelset", wheelset, **FOLDS["restrained wheelset"])
    _fold_rows("icf37", coach, **FOLDS["icf37"])
    _nonlinear_study_row()
    _icf37_nonlinear_study_row()


def _nonlinear_study_row():
    """A nonlinear study's rows (the fold from a ramp's cycle per set: railsym study
    --nonlinear) against the same sets by whole branches from the Hopf point (railsym
    sweep --nonlinear), one process each: the restrained wheelset on S1002/60E1, five yaw
    stiffnesses 4-10 MN m/rad. CPU time."""
    from railsym.hunting.continuation import Settings
    from railsym.studies import study
    from railsym.studies.nonlinear import Case, nonlinear_sweep

    wheelset, plan, evaluate = wheelset_study()
    contact, speeds = evaluate.contact, evaluate.speed_range
    name = WHEELSET_SWEPT
    with tempfile.TemporaryDirectory() as tmp:
        start = time.process_time()
        path, _ = study.run(wheelset, plan, Path(tmp), evaluate=evaluate)
        ours = time.process_time() - start
        stated = study.lowest(path, evaluate)["rows_stating_it"]
    branch = Settings(points=110, speed_range=speeds, start_amplitude=2e-5)
    case = Case(model=wheelset.name, params=wheelset.params, contact=contact, settings=branch)
    start = time.process_time()
    swept = nonlinear_sweep(case, name, [r[name] for r in plan.rows])
    baseline = time.process_time() - start
    found = sum(r["nonlinear_critical_speed_km_h"] is not None for r in swept.rows)
    row(
        f"nonlinear study, restrained wheelset, 5 yaw stiffnesses: {stated} folds stated "
        f"(baseline: the same sets by branches of 110 orbits, sweep --nonlinear: {found}); CPU",
        ours,
        baseline,
        "",
    )


#: The parameter the restrained wheelset's nonlinear study row sweeps.
WHEELSET_SWEPT = "restraint_yaw_stiffness"


def wheelset_study():
    """The restrained wheelset's nonlinear study row: (the vehicle, the plan of five yaw
    stiffnesses 4-10 MN m/rad, FoldRows on S1002/60E1 with Kalker's linear law)."""
    from railsym.nonlinear.system import Contact, Profiles
    from railsym.studies import study
    from railsym.studies.nonlinear import FoldRows

    wheelset = railsym.load("wheelset_restrained")
    contact = Contact(profiles=Profiles("S1002", "60E1", "standard"), creep="linear",
                      friction=None, surface=None, smoothing=1e-4)  # fmt: skip
    plan = study.design(wheelset, "grid", {WHEELSET_SWEPT: ("value", 4e6, 1e7)}, levels=5)
    return wheelset, plan, FoldRows(contact=contact, speed_range=(5 * KMH, 700 * KMH))


def icf37_study(sets):
    """icf37's nonlinear study row (_icf37_nonlinear_study_row): (the vehicle, the plan of
    `sets` sets, FoldRows)."""
    from railsym.hunting.critical import BRANCH_SMOOTHING_MM
    from railsym.nonlinear.system import Contact, Profiles
    from railsym.studies import study
    from railsym.studies.nonlinear import FoldRows

    coach = railsym.load("icf37", PAPER_FIT)
    profiles = Profiles("S1002", "60E1", "indian-broad", flange_back_mm=1600)
    contact = Contact(profiles=profiles, creep="shen-hedrick-elkins", friction=0.4,
                      surface=None, smoothing=BRANCH_SMOOTHING_MM * 1e-3)  # fmt: skip
    variation = study.parse_variation(["primary_*=10%", "secondary_*=10%"], coach.model)
    plan = study.design(coach, "monte-carlo", variation, samples=sets, seed=1)
    return coach, plan, FoldRows(contact=contact, speed_range=(5 * KMH, 700 * KMH))


#: Sets of the icf37 nonlinear study row on 2 workers (extrapolated to 100), and of its
#: baseline in one process.
NONLINEAR_STUDY_SETS = (8, 4)


def _icf37_nonlinear_study_row():
    """A nonlinear study of icf37 (railsym study --nonlinear: per set its Hopf point and the
    fold from a ramp's cycle as the study's Search chooses the ramp) on S1002/60E1 at
    1676/1600 mm, Shen-Hedrick-Elkins at mu 0.4, the table smoothed over the bifurcation
    command's width: +-10 % on the primary and secondary suspension, on 2 workers against
    one process, each extrapolated to 100 sets. Wall clock: the workers' CPU is spent in
    other processes."""
    from railsym.studies import study

    sets, one_process = NONLINEAR_STUDY_SETS
    coach, plan, evaluate = icf37_study(sets)
    _, baseline_plan, _ = icf37_study(one_process)
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        path, _ = study.run(coach, plan, Path(tmp) / "two", evaluate=evaluate, workers=2)
        ours = (time.perf_counter() - start) * 100 / sets
        stated = study.lowest(path, evaluate)["rows_stating_it"]
        start = time.perf_counter()
        study.run(coach, baseline_plan, Path(tmp) / "one", evaluate=evaluate)
        baseline = (time.perf_counter() - start) * 100 / one_process
    row(
        f"nonlinear study of 100 icf37 sets, +-10 % on primary and secondary, 2 workers "
        f"(measured on {sets}: {stated} folds stated; vs one process, measured on "
        f"{one_process})",
        ours,
        baseline,
        NONLINEAR_TARGETS["study"],
    )


def _fold_rows(name, vehicle, *, ramp_from, kick, slow):
    """The nonlinear critical speed to 0.5 km/h: the fold from a ramp's cycle (a 5 km/h/s
    ramp, then continuation down to the fold; railsym.hunting.fold), against the ramp
    method alone slow enough for the same accuracy (`slow`: from, to [km/h] and rate [km/h
    per s] where it stops within 0.5 km/h above or below the fold: the restrained wheelset
    0.6 km/h below it at 0.25 km/h per s, 0.4 at 0.125; icf37 1.9 km/h at 0.25, 1.3 at
    0.125, 0.8 at 0.0625 and 0.5 at 0.03125 (measured 2026-12-25), which the row runs from
    350 km/h, where a 5 mm kick hunts). CPU time (time.process_time) for both: the
    development machine is shared, and its wall clock says more of the others' runs. The
    fold's own accuracy against the whole branch from the Hopf point:
    tests/hunting/test_bifurcation.py (the restrained wheelset, 0.05 %) and
    docs/nonlinear.md (icf37)."""
    start = time.process_time()
    fold = fold_answer(vehicle, ramp_from=ramp_from, kick=kick)
    ours = time.process_time() - start
    start = time.process_time()
    slow_ramp = slow_ramp_answer(vehicle, slow=slow, kick=kick)
    baseline = time.process_time() - start
    said = "n/a" if slow_ramp.speed is None else f"{slow_ramp.speed / KMH:.1f} km/h"
    row(
        f"{name} nonlinear critical speed, fold from a 5 km/h/s ramp's cycle: "
        f"{'none' if fold is None else f'{fold / KMH:.1f} km/h'} (baseline: the ramp alone at "
        f"{slow[2]:g} km/h per s from {slow[0]} km/h: hunting stops at {said}); CPU time",
        ours,
        baseline,
        NONLINEAR_TARGETS["fold"] if name == "icf37" else "",
    )


def fold_answer(vehicle, *, ramp_from, kick):
    """The fold row's answer [m/s]: the fold from the cycle of a 5 km/h per s ramp from
    `ramp_from` [km/h] after `kick` [m] (railsym.hunting.fold), None where none."""
    from railsym.hunting.fold import fold_from_ramp
    from railsym.hunting.hopf import start_point
    from railsym.hunting.ramp import ramp

    hopf, _ = start_point(vehicle, (5 * KMH, 700 * KMH))
    caught = ramp(
        vehicle, start_speed=ramp_from * KMH, end_speed=100 * KMH, rate=5 * KMH, kick=kick
    )
    return fold_from_ramp(vehicle, hopf, caught).nonlinear_critical_speed()


def slow_ramp_answer(vehicle, *, slow, kick):
    """The fold row's baseline: the ramp alone, `slow` = (from, to [km/h], rate [km/h per
    s]), after `kick` [m] (a RampResult)."""
    from railsym.hunting.ramp import ramp

    low, high, rate = slow[1] * KMH, slow[0] * KMH, slow[2] * KMH
    return ramp(vehicle, start_speed=high, end_speed=low, rate=rate, kick=kick)


#: The branch rows' orbits and first amplitude [m], and their excitation row (`excite`:
#: from, to, step [km/h] and the kick [m], 10 s at each speed).
BRANCHES = {
    "restrained wheelset": dict(points=110, amplitude=2e-5, excite=(150, 400, 1, 1e-3)),
    "icf37": dict(points=40, amplitude=5e-5, excite=(300, 560, 10, 5e-3)),
}


def branch_answer(vehicle, *, points, amplitude):
    """The branch row's answer: (the linear CriticalSpeed over 5-700 km/h, the Hopf point,
    the Branch of `points` orbits from it, the first at `amplitude` [m])."""
    from railsym.hunting.continuation import Settings, follow
    from railsym.hunting.hopf import hopf_point
    from railsym.linear.stability import critical_speed

    found_linear = critical_speed(vehicle.linear, speed_range=(5 * KMH, 700 * KMH))
    hopf = hopf_point(vehicle, found_linear.critical_speed)
    branch = follow(vehicle, hopf, settings=Settings(points=points, start_amplitude=amplitude))
    return found_linear, hopf, branch


def excitation_answer(vehicle, excite):
    """The excitation row's answer: (its speeds [m/s], the ExcitationResult)."""
    from railsym.hunting.excitation import excitation, speed_list

    low, high, step, kick = excite
    speeds = speed_list(low * KMH, high * KMH, step * KMH)
    return speeds, excitation(vehicle, speeds, kick=kick, duration=10.0)


def _branch_rows(name, vehicle):
    """The branch's row (time, verdict or why it is partial; BRANCHES), the ramp method's
    (RAMPS: its kick at its START, 1 km/h per s down to 100 km/h; ramp_answer) and the
    excitation method's (BRANCHES' `excite`)."""
    from railsym.errors import InputError

    points, amplitude = BRANCHES[name]["points"], BRANCHES[name]["amplitude"]
    start = time.perf_counter()
    found_linear, hopf, branch = branch_answer(vehicle, points=points, amplitude=amplitude)
    ours = time.perf_counter() - start
    linear = found_linear.critical_speed
    found = branch.nonlinear_critical_speed()
    verdict = (
        f"nonlinear critical speed {found / KMH:.1f} km/h"
        if found is not None
        else f"PARTIAL, no verdict: {branch.doubts[0][1]}"
        if branch.doubts
        else f"no nonlinear critical speed on the branch followed ({branch.reason})"
    )
    row(
        f"{name} branch, {points} orbits: linear {linear / KMH:.1f} km/h, Hopf "
        f"{hopf.speed / KMH:.1f} km/h ({branch.kind}), {verdict}",
        ours,
        False,
        NONLINEAR_TARGETS["branch"] if name == "icf37" else "",
    )
    start = time.perf_counter()
    settings = RAMPS[name]
    try:
        answer = ramp_answer(vehicle, (hopf, found_linear), **settings)
        said = f"{answer.speed / KMH:.1f} km/h" if answer.speed else answer.reason
    except InputError as exc:
        said = f"no answer ({exc})"
    row(
        f"{name} ramp method, {settings['kick'] * 1e3:g} mm kick, 1 km/h per s from "
        f"{settings['ramp_from']} km/h: hunting stops at {said}",
        time.perf_counter() - start,
        False,
        "beside the fold",
    )
    low, high, step, kick = BRANCHES[name]["excite"]
    start = time.perf_counter()
    speeds, found = excitation_answer(vehicle, BRANCHES[name]["excite"])
    said = found.reason if found.speed is None else f"{found.speed / KMH:.1f} km/h"
    row(
        f"{name} excitation method, {kick * 1e3:g} mm kick at {low}-{high} km/h by {step} "
        f"km/h ({len(speeds)} runs of 10 s): hunting from {said}",
        time.perf_counter() - start,
        False,
        "beside the fold",
    )


def _contact():
    """Contact geometry and equivalent conicity of S1002 on 60E1 1:40 (1435/1360 mm): the
    table against a per-shift loop that searches each wheel on the same 0.5 mm samples and
    minimises the exact gap with scipy; the conicity against brentq + quad per amplitude."""
    from scipy.integrate import quad
    from scipy.optimize import brentq, minimize_scalar

    from railsym.contact import contact_table, equivalent_conicity, track_setup

    track = track_setup("standard", inclination="1:40")
    contact_table("S1002", "60E1", track)  # profiles loaded once, as a session would
    ours = best(lambda: contact_table("S1002", "60E1", track), repeat=7)
    table = contact_table("S1002", "60E1", track)
    sides = table.setup["placed_rails"], table.setup["profiles"][0]

    def loop():
        for y in table.shift_mm:
            for k, sign in ((0, 1.0), (1, -1.0)):
                _gap_minimum(sides[0][k], sides[1][k], track, sign * y, minimize_scalar)

    row(
        f"contact table S1002/60E1 1:40, {len(table.shift_mm)} shifts of 0.05 mm to flange "
        "contact, both wheels, with derivatives (vs per-shift loop: sampled search + "
        "scipy minimize_scalar on the exact gap, no derivatives)",
        ours,
        best(loop, repeat=1),
        "<= 50 ms",
    )
    amplitudes = 0.1 * np.arange(1, 67)

    def fresh():
        table._cache.clear()
        return equivalent_conicity(table, amplitudes)

    ours = best(fresh, repeat=7)
    S = table.interpolant("delta_r_mm").antiderivative()

    def per_amplitude():
        for a in amplitudes:
            bracket = table.range_mm[0], table.range_mm[1] - 2 * a
            low = brentq(lambda x, a=a: S(x + 2 * a) - S(x), *bracket)

            def integrand(t, a=a, low=low):
                height = S(low + 2 * a) - S(low + a + a * np.sin(t))
                return a * np.cos(t) / np.sqrt(max(height, 1e-300))

            quad(integrand, -np.pi / 2, np.pi / 2, limit=200)

    row(
        f"equivalent conicity at {len(amplitudes)} amplitudes 0.1-6.6 mm, Annex B and C "
        "(vs brentq + quad per amplitude, Annex B only)",
        ours,
        best(per_amplitude, repeat=1),
        "<= 10 ms",
    )


def _profiles_critical_speed(model, params):
    """icf37's critical speed with S1002 on 60E1 at its own gauge (1676 mm, flange-back
    1600 mm, 1:40) beside the same vehicle with the same conicity typed: the contact table
    kept for the session (railsym.contact.quasilinear.cached_table), as a study over
    amplitudes or parameters has it; and with the table built for this one speed."""
    from railsym.contact import contact_table, track_setup
    from railsym.contact.quasilinear import linear_contact, on_profiles, with_contact

    track = track_setup("indian-broad", inclination="1:40")
    vehicle = Vehicle(model, params)
    on_profiles(vehicle, "S1002", "60E1", track)  # builds and keeps the table
    conicity = on_profiles(vehicle, "S1002", "60E1", track)["conicity"]
    typed = vehicle.with_values({"conicity": conicity}).params
    baseline = best(lambda: critical_speed(Vehicle(model, typed)), repeat=5)
    ours = best(
        lambda: critical_speed(on_profiles(Vehicle(model, params), "S1002", "60E1", track)),
        repeat=5,
    )
    row(
        "critical speed with S1002/60E1 1676 mm 1:40 profiles at 3 mm, table kept for the "
        f"session (vs the same conicity {conicity:.4f} typed)",
        ours,
        baseline,
        "<= 1.2 x typed",
    )

    def built():
        table = contact_table("S1002", "60E1", track)
        return critical_speed(with_contact(Vehicle(model, params), linear_contact(table)))

    row(
        "critical speed with the same profiles, the contact table built for it (vs typed)",
        best(built, repeat=3),
        baseline,
        "(the table's own <= 50 ms is the cost)",
    )


def _gap_minimum(rail, wheel, track, y_side, minimize_scalar):
    """The baseline's lowest wheel point over one rail at one shift (level wheelset)."""
    offset = 0.5 * track.flange_back_mm - wheel.back_face_mm
    low, high = rail.u_range

    def gap(s):
        return wheel.height(s) - track.radius(0) - rail.height(y_side + offset + s)

    s = np.arange(
        max(wheel.extent[0], low - offset - y_side),
        min(wheel.extent[1], high - offset - y_side),
        0.5,
    )
    start = s[np.argmin(gap(s))]
    return minimize_scalar(gap, bounds=(start - 0.5, start + 0.5), method="bounded").fun


def _studies(model, params):
    from railsym.studies import study

    coach = Vehicle(model, params)
    plan = study.design(
        coach,
        "monte-carlo",
        study.parse_variation(["primary_*=20%", "secondary_*=20%"], model),
        samples=STUDY_SETS,
        seed=1,
    )
    scale = 10_000 / STUDY_SETS
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        study.run(coach, plan, Path(tmp) / "one")
        one = time.perf_counter() - start
        start = time.perf_counter()
        study.run(coach, plan, Path(tmp) / "two", workers=2)
        two = time.perf_counter() - start
        start = time.perf_counter()
        for r in plan.rows[:LOOP_SETS]:  # the plain loop over the public API
            critical_speed(Vehicle(model, params.with_values(r)), kinds=False)
        loop = (time.perf_counter() - start) * STUDY_SETS / LOOP_SETS
        start = time.perf_counter()
        for r in plan.rows[:LOOP_SETS]:
            critical_speed(Vehicle(model, params.with_values(r)), kinds=False, validated=False)
        on_grid = (time.perf_counter() - start) * STUDY_SETS / LOOP_SETS
        row(
            f"parameter study, 10^4 sets, +-20 % on primary and secondary (measured on "
            f"{STUDY_SETS}, x{scale:.0f}), 2 workers (vs plain loop over the public API, "
            f"one process, measured on {LOOP_SETS})",
            two * scale,
            loop * scale,
            "<= 30 s, >= 10 x faster than the loop",
        )
        row(
            f"  the plain loop on the 20 km/h grid (validated=False), one process, measured on "
            f"{LOOP_SETS} (vs the plain loop by validated steps)",
            on_grid * scale,
            loop * scale,
            "",
        )
        row(
            "  speed-up from 1 to 2 worker processes (each single-threaded)",
            two * scale,
            one * scale,
            ">= 1.7 x",
        )
        try:
            start = time.perf_counter()
            study.run(coach, plan, Path(tmp) / "dask", scheduler="local", workers=2)
            dask2 = time.perf_counter() - start
            row(
                "  on a Dask LocalCluster, 2 workers, incl. its start (vs 1 process)",
                dask2 * scale,
                one * scale,
                "speed-up from 1 to 2 workers",
            )
        except Exception as exc:  # noqa: BLE001 - a benchmark row, not a failure
            print(f"| Dask LocalCluster | failed: {exc} | | | |")


if __name__ == "__main__":
    if sys.argv[1:] == ["tradeoff"]:
        print("| what | railsym | baseline | baseline / railsym | target |")
        print("|---|---|---|---|---|")
        _tradeoff()
    elif sys.argv[1:] == ["tradeoff-nonlinear"]:  # the nonlinear critical speed's row alone
        print("| what | railsym | baseline | baseline / railsym | target |")
        print("|---|---|---|---|---|")
        _tradeoff(nonlinear_only=True)
    elif sys.argv[1:] == ["linear"]:  # the critical speed's rows and the study's
        print("| what | railsym | baseline | baseline / railsym | target |")
        print("|---|---|---|---|---|")
        model = railsym.load_model("icf37")
        params = model.default_parameters()
        _critical_speed_rows(model, params, _modal(model, params, 80 * KMH))
        _studies(model, params)
    elif sys.argv[1:] == ["sensitivity"]:
        print("| what | railsym | baseline | baseline / railsym | target |")
        print("|---|---|---|---|---|")
        model = railsym.load_model("icf37")
        _sensitivity_row(model, model.default_parameters())
    elif sys.argv[1:] == ["generate"]:
        print("| what | railsym | baseline | baseline / railsym | target |")
        print("|---|---|---|---|---|")
        _generation()
    elif sys.argv[1:] == ["modal"]:
        print("| what | railsym | baseline | baseline / railsym | target |")
        print("|---|---|---|---|---|")
        model = railsym.load_model("icf37")
        _modal(model, model.default_parameters(), 80 * KMH)
    elif sys.argv[1:] in (["contact"], ["nonlinear"], ["bifurcation"], ["curving"]):
        print("| what | railsym | baseline | baseline / railsym | target |")
        print("|---|---|---|---|---|")
        if sys.argv[1] == "contact":
            _contact()
            model = railsym.load_model("icf37")
            _profiles_critical_speed(model, model.default_parameters())
        else:
            sections = {"nonlinear": _nonlinear, "bifurcation": _bifurcation, "curving": _curving}
            sections[sys.argv[1]]()
    else:
        main()
