"""Ride: frequency response to track irregularities against closed forms (a base-excited
oscillator and the wheelbase filter of a two-axle body, both built from the blocks), the
floor-point kinematics against the generator's, Parseval against a time-domain
simulation, the state-space form, and the command."""

from types import SimpleNamespace

import numpy as np
import pytest
import sympy as sp

import railsym
from generator.blocks import GROUND, CreepCoefficients, TrackSupport
from generator.derive import derive
from generator.model import Model
from railsym.ride_quality import response as ride
from railsym.units import KMH
from railsym.vehicle.vehicle import Block

ZERO_CREEP = CreepCoefficients(sp.Integer(0), sp.Integer(0), sp.Integer(0), sp.Integer(0))


def matrices(d, values):
    """M, C, K, F_displacement, F_velocity of a derivation at parameter `values`."""
    n, m = len(d.coordinates), len(d.inputs)
    symbols = {p.sym: values[p.name] for p in d.model.parameters.values()}
    out = {k: np.zeros((n, n)) for k in "MCK"} | {
        "F_displacement": np.zeros((n, m)),
        "F_velocity": np.zeros((n, m)),
    }
    for term in d.terms + d.input_terms:
        for (i, j), e in term.entries.items():
            out[str(term.matrix)][i, j] += float(e.xreplace(symbols))
    return out["M"], out["C"], out["K"], out["F_displacement"], out["F_velocity"]


def excited(d, values, channel, delays):
    """The ride response of a derivation (no generated model): an Excited whose vehicle
    stand-in declares one block of every coordinate, so `transfer` is one dense solve."""
    M, C, K, Fd, Fv = matrices(d, values)
    whole = SimpleNamespace(blocks=[Block(np.arange(2 * M.shape[0]), True, {})])
    return ride.Excited(
        vehicle=whole, speed=1.0, M=M, C=C, K=K, F_displacement=Fd, F_velocity=Fv,
        channel=np.asarray(channel), delays=np.asarray(delays, dtype=float),
    )  # fmt: skip


def dense_transfer(system, f):
    """(K - w^2 M + i w C)^-1 (F_d + i w F_v) E over all coordinates at once, E the delay
    exp(-i w tau_j) of input j into its rail channel: independent of the block split."""
    w = 2 * np.pi * f
    inputs = np.arange(len(system.channel))
    E = np.zeros((len(w), len(inputs), 4), dtype=complex)
    E[:, inputs, system.channel] = np.exp(-1j * np.outer(w, system.delays))
    jw = 1j * w[:, None, None]
    Z = system.K - (w**2)[:, None, None] * system.M + jw * system.C
    return np.linalg.solve(Z, (system.F_displacement + jw * system.F_velocity) @ E)


def wheel(m, name, x, k, c, mass):
    """A body moving vertically on one wheel whose rail is the irregularity."""
    body = m.body(
        name, name, "wheelset", mass=mass, inertia=(1, 1, 1), position=(x, 0, 0.5), dofs=("z",)
    )
    m.wheel_rail_contact(
        f"{name}.left_contact",
        body,
        1,
        axle_x=x,
        conicity=sp.Integer(0),
        rolling_radius=sp.Rational(1, 2),
        contact_half_distance=sp.Rational(3, 4),
        wheel_load=None,
        creep=ZERO_CREEP,
        track=TrackSupport(vertical_stiffness=(k,), vertical_damping=(c,)),
        gravitational_stiffness=False,
        spin_creep=False,
    )
    return body


def test_base_excited_oscillator_equals_the_closed_form():
    """m z'' + c (z' - xi') + k (z - xi) = 0: H = (k + i w c) / (k - w^2 m + i w c), within
    1e-10 relative, from the blocks through derive and the ride transfer function."""
    m = Model("oscillator", "oscillator", "", "none")
    P = m.parameter
    k, c, mass = (
        P("k", "N/m", "", "stiffness"),
        P("c", "N*s/m", "", "damping"),
        P("m", "kg", "", "mass"),
    )
    wheel(m, "mass", 0, k, c, mass)
    d = derive(m)
    values = {"k": 4.0e5, "c": 3.0e3, "m": 1.0e3}
    f = np.geomspace(0.1, 30, 200)
    H = excited(d, values, [0], [0.0]).transfer(f)[:, 0, 0]
    w = 2 * np.pi * f
    closed = (values["k"] + 1j * w * values["c"]) / (
        values["k"] - w**2 * values["m"] + 1j * w * values["c"]
    )
    assert np.allclose(H, closed, rtol=1e-10, atol=0)


def two_axle_body():
    """A rigid body (bounce, pitch) on springs over two wheels at x = +/- a."""
    m = Model("two_axle", "two axle", "", "none")
    P = m.parameter
    a = P("a", "m", "", "length")
    kt, ct = P("kt", "N/m", "", "stiffness"), P("ct", "N*s/m", "", "damping")
    ks, cs = P("ks", "N/m", "", "stiffness"), P("cs", "N*s/m", "", "damping")
    mw, mb, ib = (
        P("mw", "kg", "", "mass"),
        P("mb", "kg", "", "mass"),
        P("ib", "kg*m^2", "", "inertia"),
    )
    body = m.body(
        "body",
        "body",
        "car_body",
        mass=mb,
        inertia=(1, ib, 1),
        position=(0, 0, 1.5),
        dofs=("z", "pitch"),
    )
    for name, x in (("front", a), ("rear", -a)):
        w = wheel(m, name, x, kt, ct, mw)
        m.spring_damper(
            f"{name}_spring", body, w, at=(x, 0, 1.0), direction="z", stiffness=ks, damping=cs
        )
    return derive(m)


TWO_AXLE = {
    "a": 4.0,
    "kt": 2e8,
    "ct": 1e5,
    "ks": 1e6,
    "cs": 2e4,
    "mw": 1500.0,
    "mb": 3e4,
    "ib": 2e5,
}


def test_wheelbase_filter_appears_in_bounce_and_pitch():
    """Front and rear wheels read the same rail 2a/V apart: bounce is the in-phase response
    times |cos(w a/V)|, pitch the anti-phase response times |sin(w a/V)| (within 1e-9)."""
    d = two_axle_body()
    names = [c.name for c in d.coordinates]
    bounce, pitch = names.index("body.z"), names.index("body.pitch")
    a, speed = TWO_AXLE["a"], 30.0
    f = np.geomspace(0.2, 30, 400)
    delayed = excited(d, TWO_AXLE, [0, 0], [0.0, 2 * a / speed]).transfer(f)[:, :, 0]
    both = excited(d, TWO_AXLE, [0, 1], [0.0, 0.0]).transfer(f)  # front on rail 0, rear on 1
    in_phase, anti_phase = both[..., 0] + both[..., 1], both[..., 0] - both[..., 1]
    phase = 2 * np.pi * f * a / speed
    for k, geometric in ((bounce, np.cos(phase)), (pitch, np.sin(phase))):
        reference = in_phase if k == bounce else anti_phase
        expected = np.abs(reference[:, k] * geometric)
        floor = 1e-12 * expected.max()  # at the filter's zeros
        assert np.allclose(np.abs(delayed[:, k]), expected, rtol=1e-9, atol=floor)
    assert np.abs(in_phase[:, pitch]).max() < 1e-12 * np.abs(anti_phase[:, pitch]).max()


def test_floor_point_kinematics_are_the_generators():
    """A spring at a point of the body couples its coordinates as the point moves; the
    ride module's point rows must be the same combination (signs of roll, pitch, yaw)."""
    m = Model("point", "point", "", "none")
    P = m.parameter
    k = P("k", "N/m", "", "stiffness")
    h = 1.8
    body = m.body(
        "body",
        "body",
        "car_body",
        mass=P("m", "kg", "", "mass"),
        inertia=(1, 1, 1),
        position=(0, 0, h),
        dofs=("y", "z", "roll", "pitch", "yaw"),
    )
    at = (3.0, 0.7, 1.2)
    m.spring_damper("vertical", body, GROUND, at=at, direction="z", stiffness=k)
    m.spring_damper("lateral", body, GROUND, at=at, direction="y", stiffness=k)
    d = derive(m)
    K = matrices(d, {"k": 1.0, "m": 1.0})[2]
    # K = k (r_z r_z^T + r_y r_y^T) with r the point's displacement row
    where = ride.Layout(
        np.array([0]),
        np.array([0.0]),
        np.array([0.0, 0.0, h]),
        {c.dof: i for i, c in enumerate(d.coordinates)},
        (),
    )
    rows = ride.output_rows(where, [ride.FloorPoint("p", *at)], len(d.coordinates))[0]
    assert np.allclose(np.outer(rows[0], rows[0]) + np.outer(rows[1], rows[1]), K, atol=1e-12)


def test_parseval_time_domain_equals_frequency_domain(ride_coach):
    """RMS floor accelerations of a simulation over synthesised profiles (same spectra)
    equal the frequency-domain ones within 3 % (they agree to about 0.1 %)."""
    speed = 80 * KMH
    frequency = ride.ride(ride_coach, speed, "fra-4", count=3000)
    simulated = ride.time_domain_rms(ride_coach, speed, "fra-4", length=3000.0)
    assert np.allclose(simulated, frequency.rms, rtol=0.03)


def test_modal_sum_equals_the_direct_solve(ride_coach, monkeypatch):
    """The modal sum over the vehicle's blocks, and the block-by-block direct solve, both
    equal one dense solve of all coordinates (which knows nothing of the blocks)."""
    # the fallback to the direct solve off: the modal sum itself is what is compared
    monkeypatch.setattr(ride, "MODAL_CHECK_TOLERANCE", np.inf)
    speed = 120 * KMH
    where = ride.layout(ride_coach)
    system = ride.excited(ride_coach, speed, where)
    assert len(system.blocks) > 1  # the coach's decoupled blocks are what is exercised
    rows = ride.output_rows(where, ride.default_points(ride_coach), ride_coach.n).reshape(-1, 37)
    f = np.geomspace(0.1, 30, 300)
    dense = dense_transfer(system, f)
    scale = np.abs(dense).max()
    assert np.allclose(system.transfer(f), dense, rtol=1e-9, atol=1e-12 * scale)
    modal = system.output_transfer(f, rows)
    direct = np.einsum("on,fnr->for", rows, dense)
    assert np.allclose(modal, direct, rtol=1e-7, atol=1e-9 * np.abs(direct).max())


def test_geometry_comes_from_the_model(ride_coach):
    """Delays and rails from the generated geometry: wheelsets 2 x semi-wheelbase apart in
    a bogie, bogies 2 x semi-centre-distance apart, left rails at y > 0."""
    where = ride.layout(ride_coach)
    xs = sorted(set(np.round(where.x, 9)), reverse=True)
    l_b, l_w = ride_coach["semi_bogie_centre_distance"], ride_coach["semi_wheelbase"]
    assert xs == pytest.approx([l_b + l_w, l_b - l_w, -l_b + l_w, -l_b - l_w])
    bodies, inputs = ride_coach.geometry()
    left = [i.name.split(".")[1].startswith("left") for i in ride_coach.meta.inputs]
    assert list(inputs[:, 1] > 0) == left
    assert bodies["car_body"][2] == ride_coach["car_body_cg_height"]


def test_state_space_has_the_same_frequency_response(ride_coach):
    from scipy.signal import StateSpace

    speed = 80 * KMH
    system = railsym.state_space(ride_coach, speed)
    assert isinstance(system, StateSpace)
    f = np.array([0.7, 3.0])
    w = 2 * np.pi * f
    A, B, C, D = system.A, system.B, system.C, system.D
    M, Cd, K = ride_coach.matrices(speed)
    Fd, Fv = ride_coach.input_matrices()
    for wk in w:
        from_ss = (C @ np.linalg.solve(1j * wk * np.eye(A.shape[0]) - A, B) + D)[:37]
        direct = np.linalg.solve(K - wk**2 * M + 1j * wk * Cd, Fd + 1j * wk * Fv)
        assert np.allclose(from_ss, direct, rtol=1e-8, atol=1e-10 * np.abs(direct).max())


def test_ride_indices_grow_with_a_rougher_track(ride_coach):
    smooth = ride.ride(ride_coach, 100 * KMH, "fra-6")
    rough = ride.ride(ride_coach, 100 * KMH, "fra-4")
    assert np.all(rough.sperling > smooth.sperling) and np.all(rough.iso > smooth.iso)
    assert np.all(rough.iso <= rough.rms)  # the weightings are at most 1 in the band


def test_a_track_table_of_one_component_rides_on_that_one(ride_coach, tmp_path):
    """A user table of fra-4's vertical profile only: the components it lacks are zero and
    the result says so. The floor points (all at y = 0) then move vertically as on fra-4
    (its cross-level and alignment are antisymmetric: they do not move them vertically)
    and not at all laterally (the vehicle is symmetric), within the table's log-log
    interpolation (1e-4)."""
    from railsym.ride_quality.spectra import SPECTRA

    omega = np.geomspace(0.01, 10, 300)  # rad/m: the ride band at 100 km/h is 0.023-6.8
    table = tmp_path / "vertical.csv"
    rows = np.column_stack([omega, SPECTRA["fra-4"].psd("vertical", omega)])
    lines = [f"{float(w)!r},{float(s)!r}" for w, s in rows]
    table.write_text("wavenumber_rad_per_m,vertical_m2_per_rad_per_m\n" + "\n".join(lines))
    given = ride.ride(ride_coach, 100 * KMH, str(table))
    full = ride.ride(ride_coach, 100 * KMH, "fra-4")
    assert given.missing == ("alignment", "cross_level")
    assert "no alignment, cross_level spectrum: taken as zero" in given.table_lines()[-1]
    assert given.as_dict()["track_components_missing"] == ["alignment", "cross_level"]
    assert np.allclose(given.rms[:, 0], full.rms[:, 0], rtol=1e-4)
    assert np.all(given.rms[:, 1] == 0) and np.all(full.rms[:, 1] > 0.1)


def test_the_ride_figure_shades_the_speeds_without_a_response(ride_coach):
    from matplotlib.patches import Rectangle

    from railsym.present.plots import ride_speed_figure

    found = ride.ride_against_speed(ride_coach, np.array([400, 420, 440, 460]) * KMH, "fra-4",
                                    count=50)  # fmt: skip
    figure = ride_speed_figure(found)
    spans = [p for p in figure.axes[0].patches if isinstance(p, Rectangle)]
    assert len(spans) == 2  # one cell a refused speed, from halfway past 420 km/h
    assert spans[0].get_x() == pytest.approx(430) and spans[1].get_x() == pytest.approx(450)


def test_the_report_says_why_it_has_no_ride_section_above_the_critical_speed(ride_coach):
    from railsym.present.report import ReportOptions, _ride

    lines = _ride(ride_coach, ReportOptions(speed=480 * KMH, track="fra-4"), {})
    assert lines[0] == "## Ride at 480 km/h" and "unstable" in lines[2]
