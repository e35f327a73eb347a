"""The nonlinear vehicle (railsym.nonlinear): tied to the linear model at rest, exact
Jacobians, the compiled right-hand side equal to the NumPy one, and the physics of the
issue's list: a small kick follows the least-damped eigenvalue, Klingel's wavelength,
Polach at small creepage and |F| <= mu N, energy conservation without damping and creep,
mirror symmetry. Expected numbers come from the linear model or tests/data/closed_forms.md,
never from the code under test."""

import numpy as np
import pytest
from conftest import MODELS, needs_compiler, vehicle

from railsym.contact import contact_table, track_setup
from railsym.contact.creep_laws import Polach
from railsym.nonlinear.inputs import SpeedProfile, synthesised
from railsym.nonlinear.simulate import Drive, initial_state, leading_coordinate, simulate
from railsym.nonlinear.system import NonlinearVehicle, with_table_values
from railsym.units import KMH

SPEEDS = (5.0, 25.0, 60.0, 110.0)


def s1002_table():
    """S1002 on 60E1 at Indian broad gauge, flange-back 1600 mm, 1:40, r = 457.5 mm."""
    setup = track_setup(
        "indian-broad", flange_back_mm=1600, inclination="1:40", rolling_radius_mm=457.5
    )
    return contact_table("S1002", "60E1", setup)


TABLE = None


def table():
    global TABLE
    if TABLE is None:
        TABLE = s1002_table()
    return TABLE


@pytest.mark.parametrize("name", MODELS)
def test_jacobian_at_rest_equals_the_linear_state_matrix(name):
    """Cone on a knife edge, Kalker's linear law: d f / d x at the steady state is the
    generated A(V) to 1e-8 of its largest entry, at every speed tested."""
    v = vehicle(name)
    nonlinear = NonlinearVehicle(v)
    rest = np.zeros(2 * v.n)
    for speed in SPEEDS:
        assert np.abs(nonlinear.derivative(rest, speed)).max() < 1e-6
        A = v.state_matrix(speed)
        J = nonlinear.jacobian(rest, speed)
        assert np.abs(J - A).max() <= 1e-8 * np.abs(A).max(), (name, speed)


def test_with_profiles_the_linearisation_is_the_linear_model_with_the_table_slopes():
    """With S1002 on 60E1, the Jacobian at y = 0 equals the linear model run with the
    table's conicity, rolling radius and contact half-distance in every entry but those a
    cone on a knife edge cannot share with real profiles: a wheelset's lateral, roll and
    yaw accelerations against its own lateral and roll displacement and velocity, and yaw
    against yaw. There the rail-head height's derivatives differ (the centred contact
    angle 1.14 deg and its slope instead of the conicity, the crowned rail's curvature,
    the contact's lead under yaw); the profile geometry itself is checked against the
    exact contact in tests/nonlinear/test_nonlinear_geometry.py."""
    v = vehicle("icf37")
    nonlinear = NonlinearVehicle(v, table=table())
    linear = with_table_values(v, table())
    n = v.n
    geometric = np.zeros((2 * n, 2 * n), dtype=bool)
    for body in {c.body for c in v.meta.coordinates if c.body.endswith("wheelset")}:
        own = {c.dof: k for k, c in enumerate(v.meta.coordinates) if c.body == body}
        rows = [n + own[d] for d in ("y", "roll", "yaw")]
        columns = [own["y"], own["roll"], n + own["y"], n + own["roll"]]
        geometric[np.ix_(rows, columns)] = True
        geometric[n + own["yaw"], own["yaw"]] = True
    for speed in (20.0, 60.0):
        J = nonlinear.jacobian(np.zeros(2 * n), speed)
        A = linear.state_matrix(speed)
        difference = np.where(geometric, 0.0, np.abs(J - A))
        assert difference.max() <= 1e-8 * np.abs(A).max()
        assert np.abs(J - A)[geometric].max() > 1e-4 * np.abs(A).max()  # they do differ


def test_with_profiles_the_linear_model_takes_the_contact_angle_terms_at_amplitude_0():
    """NonlinearVehicle.linear, on which the Hopf point's linear critical speed is
    computed, is the quasi-linear contact at amplitude 0: the table's exact slopes with
    the contact angle's terms. Its state matrix lies closer to the Jacobian at rest than
    the conicity-only model's: 4.2e-5 of the largest entry against 7.1e-3 on icf37. The
    rest is a wheelset's roll against its roll (-116191 against -116157 1/s^2 here): the
    crown's own roll stiffness, which the linear model leaves out
    (generator/contact_geometry.py). A wheelset's yaw against its roll agrees since its
    rolling radius takes the crown's depth (tests/contact/test_yaw_roll.py; the knife edge's
    r0 phi gave -1051 against -1741 1/s^2 and 8.4e-4)."""
    v = vehicle("icf37")
    nonlinear = NonlinearVehicle(v, table=table())
    assert nonlinear.linear.params.values["profile_contact_angle"].value == 1.0
    conicity_only = with_table_values(v, table())
    J = nonlinear.jacobian(np.zeros(2 * v.n), 60.0)
    scale = np.abs(J).max()
    closer = np.abs(J - nonlinear.linear.state_matrix(60.0)).max() / scale
    farther = np.abs(J - conicity_only.state_matrix(60.0)).max() / scale
    assert closer < 6e-5 < 5e-3 < farther


@pytest.mark.parametrize(
    "name, profiles, law, friction",
    [
        ("bogie_rigid", False, "linear", None),
        ("wheelset_knife_edge", False, "polach", 0.4),
        ("icf37", False, "shen-hedrick-elkins", 0.3),
        ("icf37", True, "polach", 0.4),
        ("icf37", True, "shen-hedrick-elkins", 0.3),
    ],
)
def test_the_jacobian_is_exact_away_from_rest(name, profiles, law, friction):
    """Against central differences (Richardson-extrapolated) at a state with creep forces
    well into saturation, over the track of a synthesised record."""
    v = vehicle(name)
    nonlinear = NonlinearVehicle(
        v, table=table() if profiles else None, creep=law, friction=friction
    )
    rng = np.random.default_rng(3)
    x = np.r_[rng.normal(size=v.n) * 2e-4, rng.normal(size=v.n) * 2e-2]
    drive = Drive(nonlinear, SpeedProfile(30.0, 30.0, 10.0), synthesised("fra-5", length_m=400))
    t = 2.3
    exact = drive.jacobian(t, x)
    numeric = np.zeros_like(exact)
    for k in range(2 * v.n):
        h = 1e-6 * max(1e-3, abs(x[k]))
        e = np.zeros(2 * v.n)

        def central(step, k=k, e=e):
            e[k] = step
            return (drive(t, x + e) - drive(t, x - e)) / (2 * step)

        numeric[:, k] = (4 * central(h / 2) - central(h)) / 3
    assert np.abs(exact - numeric).max() <= 1e-6 * np.abs(exact).max()


@needs_compiler
@pytest.mark.parametrize(
    "law, friction", [("linear", None), ("shen-hedrick-elkins", 0.3), ("polach", 0.4)]
)
@pytest.mark.parametrize("profiles", [False, True])
def test_compiled_right_hand_side_equals_the_numpy_one(law, friction, profiles):
    """rhs.c against system.py on a speed ramp over a synthesised track, to rounding."""
    from railsym.nonlinear.compiled import CompiledVehicle

    v = vehicle("icf37")
    nonlinear = NonlinearVehicle(
        v, table=table() if profiles else None, creep=law, friction=friction
    )
    drive = Drive(nonlinear, SpeedProfile(20.0, 60.0, 10.0), synthesised("fra-4", length_m=500))
    compiled = CompiledVehicle(nonlinear)
    compiled.drive(drive)
    rng = np.random.default_rng(5)
    for t in (0.0, 1.7, 6.2):
        x = np.r_[rng.normal(size=v.n) * 3e-4, rng.normal(size=v.n) * 3e-2]
        expected = drive(t, x)
        assert np.abs(compiled.derivative(t, x) - expected).max() <= 1e-12 * np.abs(expected).max()


@needs_compiler
@pytest.mark.parametrize(
    "name, profiles, law, friction",
    [
        ("bogie_rigid", False, "linear", None),  # poses not linear in q: the Hessian terms
        ("icf37", False, "polach", 0.4),
        ("icf37", True, "shen-hedrick-elkins", 0.3),
    ],
)
def test_the_compiled_jacobian_equals_the_numpy_one(name, profiles, law, friction):
    """The state Jacobian rhs.c assembles for the variational equations against
    NonlinearVehicle.jacobian, on a speed ramp over a synthesised track, to rounding."""
    from railsym.nonlinear.compiled import CompiledVehicle

    v = vehicle(name)
    nonlinear = NonlinearVehicle(
        v, table=table() if profiles else None, creep=law, friction=friction
    )
    drive = Drive(nonlinear, SpeedProfile(20.0, 60.0, 10.0), synthesised("fra-4", length_m=500))
    compiled = CompiledVehicle(nonlinear)
    compiled.drive(drive)
    rng = np.random.default_rng(7)
    for t in (0.0, 2.9, 7.4):
        x = np.r_[rng.normal(size=v.n) * 3e-4, rng.normal(size=v.n) * 3e-2]
        expected = drive.jacobian(t, x)
        assert np.abs(compiled.jacobian(t, x) - expected).max() <= 1e-12 * np.abs(expected).max()


@needs_compiler
def test_a_compiled_run_reads_nothing_another_model_left_behind():
    """The free wheelset's contacts have no height or roll, so its generated pose writes
    no Z or roll entries: the compiled right-hand side must take them as 0 whatever ran
    before it (an icf37 run left its poses on the same stack, and the free wheelset's
    amplitude after it moved from 0.987 to 1.07 mm before rhs.c zeroed them)."""
    free = NonlinearVehicle(vehicle("wheelset_free"), creep="shen-hedrick-elkins", friction=0.4)

    def amplitude():
        run = simulate(free, speed=20 * KMH, duration=2.0, kick=1e-3)
        return np.abs(run.states[:, 0]).max()

    alone = amplitude()
    coach = NonlinearVehicle(vehicle("icf37"), creep="shen-hedrick-elkins", friction=0.4)
    simulate(coach, speed=30 * KMH, duration=0.01, kick=1e-3)
    assert amplitude() == alone


def least_damped_lateral(v, speed):
    """The least-damped oscillatory eigenvalue of the lateral block and its state vector."""
    A = v.state_matrix(speed)
    values, vectors = np.linalg.eig(A)
    y = [k for k, c in enumerate(v.meta.coordinates) if c.dof == "y"]
    lateral = np.abs(vectors[y]).sum(axis=0) > 1e-9 * np.abs(vectors).sum(axis=0)
    candidates = np.flatnonzero((values.imag > 1e-3) & lateral)
    k = candidates[np.argmax(values.real[candidates])]
    return values[k], vectors[:, k]


def fitted(time, signal):
    """(growth rate, frequency) of a decaying or growing oscillation: a line through the
    log of its peaks, and the mean spacing of its zero crossings."""
    s = np.sign(signal)
    k = np.flatnonzero(s[1:] * s[:-1] < 0)
    crossings = time[k] - signal[k] * (time[k + 1] - time[k]) / (signal[k + 1] - signal[k])
    frequency = 0.5 / np.mean(np.diff(crossings))
    inner = signal[1:-1]
    peaks = (
        np.flatnonzero(
            (np.abs(inner) >= np.abs(signal[:-2])) & (np.abs(inner) > np.abs(signal[2:]))
        )
        + 1
    )
    # a parabola through each peak and its neighbours
    a, b, c = (np.abs(signal[peaks + d]) for d in (-1, 0, 1))
    dt = time[1] - time[0]
    offset = 0.5 * (a - c) / (a - 2 * b + c)
    top = b - 0.25 * (a - c) * offset
    growth = np.polyfit(time[peaks] + offset * dt, np.log(top), 1)[0]
    return growth, frequency


@needs_compiler
@pytest.mark.parametrize("factor", [0.97, 1.03])
def test_a_small_kick_follows_the_least_damped_eigenvalue(factor):
    """icf37 just below and just above its linear critical speed (cone on a knife edge,
    Kalker's law): a kick of 0.1 mm in the shape of the least-damped mode decays (grows)
    with its real part and frequency to 1 % (fitted envelope and zero crossings)."""
    import railsym

    v = vehicle("icf37")
    critical = railsym.critical_speed(v, speed_range=(100 * KMH, 600 * KMH)).critical_speed
    speed = factor * critical
    value, vector = least_damped_lateral(v, speed)
    shape = np.real(vector / vector[np.argmax(np.abs(vector[: v.n]))])
    nonlinear = NonlinearVehicle(v)
    period = 2 * np.pi / value.imag
    duration = min(40 * period, 6.0)
    sim = simulate(
        nonlinear,
        speed=speed,
        duration=duration,
        initial=1e-4 * shape,
        rtol=1e-9,
        sample_rate=400.0,
    )
    k = int(np.argmax(np.abs(shape[: v.n])))
    growth, frequency = fitted(sim.time, sim.states[:, k])
    assert growth == pytest.approx(value.real, rel=0.01, abs=0.01 * abs(value))
    assert frequency == pytest.approx(value.imag / (2 * np.pi), rel=0.01)


@needs_compiler
def test_a_lateral_kick_of_the_free_wheelset_grows_with_its_eigenvalue():
    """The free wheelset is unstable at every speed (closed_forms.md, case 1): a lateral
    kick grows with the kinematic eigenvalue's real part, at its frequency (1 %)."""
    v = vehicle("wheelset_free")
    speed = 20.0
    values = np.linalg.eigvals(v.state_matrix(speed))
    value = values[np.argmax(values.imag)]
    sim = simulate(
        NonlinearVehicle(v), speed=speed, duration=6.0, kick=1e-4, rtol=1e-10, sample_rate=500.0
    )
    growth, frequency = fitted(sim.time[sim.time > 0.5], sim.states[sim.time > 0.5, 0])
    assert growth == pytest.approx(value.real, rel=0.01)
    assert frequency == pytest.approx(value.imag / (2 * np.pi), rel=0.01)


@needs_compiler
def test_free_wheelset_runs_at_klingels_wavelength():
    """Cone 0.15 at 5 m/s: Klingel's kinematic wavelength 2 pi sqrt(r0 l0 / lambda)
    (closed_forms.md, case 1; 9.53 m with r0 = 0.46 m, l0 = 0.75 m) from the zero
    crossings, to 1e-3."""
    v = vehicle("wheelset_free", conicity=0.15)
    klingel = 2 * np.pi * np.sqrt(v["rolling_radius"] * v["contact_half_distance"] / v["conicity"])
    speed = 5.0
    sim = simulate(
        NonlinearVehicle(v), speed=speed, duration=20.0, kick=1e-4, rtol=1e-10, sample_rate=200.0
    )
    _, frequency = fitted(sim.time, sim.states[:, 0])
    assert speed / frequency == pytest.approx(klingel, rel=1e-3)


@needs_compiler
def test_polach_at_high_friction_is_the_linear_law_at_small_creepage():
    """The free wheelset, Polach with kA = kS = 1 (Polach's reduction factors lower the
    small-creepage slope by (kA + kS)/2: set to 1 here), no friction fall-off and mu = 1:
    a 0.1 mm kick moves as with Kalker's linear law (to 1e-4 of the amplitude)."""
    v = vehicle("wheelset_free")
    kick = 1e-4
    runs = [
        simulate(NonlinearVehicle(v, creep=law), speed=20.0, duration=3.0, kick=kick, rtol=1e-10)
        for law in ("linear", Polach(friction=1.0))
    ]
    linear, polach = (r.states[:, 0] for r in runs)
    assert np.abs(polach - linear).max() <= 1e-4 * np.abs(linear).max()


@needs_compiler
def test_saturating_creep_forces_never_exceed_mu_n():
    """The free wheelset with Polach's dry set at mu0 = 0.3, thrown sideways at 0.4 m/s at
    30 m/s until it leaves the cone: the creep forces saturate (at the largest creepage a
    fifth of Kalker's linear force or less) and |(Fx, Fy)| <= mu N at every sample (mu
    falls with the slip velocity from mu0, so mu0 N bounds it)."""
    from railsym.nonlinear.results import contact_states

    v = vehicle("wheelset_free")
    nonlinear = NonlinearVehicle(v, creep="polach", friction=0.3)
    sim = simulate(nonlinear, speed=30.0, duration=2.0, initial=np.array([2e-3, 0, 0.4, 0]))
    contact, *_ = contact_states(sim)
    magnitude = np.hypot(contact.creep[0], contact.creep[1])
    assert np.all(magnitude <= 0.3 * contact.normal * (1 + 1e-12))
    k = np.unravel_index(np.argmax(np.abs(contact.creepage[1])), magnitude.shape)
    linear = v["creep_lateral"] * np.abs(contact.creepage[1][k])
    assert magnitude[k] < 0.2 * linear


def energy(nonlinear, states, speed):
    """T + V of a model without damping and creep: 1/2 q'M q' + 1/2 q'K_s q (K_s holds the
    gyroscopic system's -T_qq; its skew C does no work) + per contact the track spring's
    1/2 k g^2 - N0 g + the static load's b0 . q."""
    n = nonlinear.n
    q, qd = states[:, :n], states[:, n:]
    _, K = nonlinear.parts.matrices(speed)
    contact, pose, *_ = nonlinear.state(states, np.full(len(states), speed))
    wheels = nonlinear.contacts
    gap = (wheels.static_load - contact.normal_unclipped) / np.where(
        wheels.track_stiffness > 0, wheels.track_stiffness, 1.0
    )
    spring = np.where(
        wheels.track_stiffness > 0,
        0.5 * wheels.track_stiffness * gap**2 - wheels.static_load * gap,
        0.0,
    )
    kinetic = 0.5 * np.einsum("ti,ij,tj->t", qd, nonlinear.parts.mass, qd)
    potential = 0.5 * np.einsum("ti,ij,tj->t", q, K, q) + spring.sum(axis=1) + q @ nonlinear.static
    return kinetic + potential


@needs_compiler
def test_a_conservative_model_conserves_energy():
    """icf37 on S1002/60E1 with every damper and the creep removed (track layers 1e-9 N s/m:
    the series equivalent of the track dampers vanishes): a 3 mm kick, 10 s at 100 km/h;
    the energy stays within 1e-6 of the kick's."""
    names = vehicle("icf37").model.parameter_names
    zero = {n: 0.0 for n in names if n.endswith("_damping") and not n.startswith("track_")}
    zero |= {n: 0.0 for n in names if n.startswith("creep_")}
    zero |= {n: 1e-9 for n in names if n.startswith("track_subgrade_") and n.endswith("damping")}
    v = vehicle("icf37", **zero)
    nonlinear = NonlinearVehicle(v, table=table())
    damping, K = nonlinear.parts.matrices(100 * KMH)
    assert np.abs(damping + damping.T).max() <= 1e-9 * np.abs(damping).max()
    assert np.abs(K - K.T).max() <= 1e-9 * np.abs(K).max()
    sim = simulate(
        nonlinear, speed=100 * KMH, duration=10.0, kick=3e-3, rtol=1e-11, sample_rate=50.0
    )
    assert not sim.diverged
    e = energy(nonlinear, sim.states, 100 * KMH)
    rest = energy(nonlinear, np.zeros((1, 2 * v.n)), 100 * KMH)[0]
    assert np.abs(e - e[0]).max() <= 1e-6 * (e[0] - rest)


def mirrored(v):
    """+1 for the coordinates a left-right mirror keeps (z, pitch), -1 for y, roll, yaw."""
    return np.array([1.0 if c.dof in ("z", "pitch") else -1.0 for c in v.meta.coordinates])


@needs_compiler
def test_a_mirrored_kick_gives_the_mirrored_response():
    """S1002 on 60E1, Shen-Hedrick-Elkins: kicks of +3 mm and -3 mm at 300 km/h, into the
    nonlinear range (the contact jumps at 0.7 mm): the runs are mirror images (1e-7)."""
    v = vehicle("icf37")
    nonlinear = NonlinearVehicle(v, table=table(), creep="shen-hedrick-elkins", friction=0.3)
    runs = [
        simulate(nonlinear, speed=300 * KMH, duration=2.0, kick=k, rtol=1e-10)
        for k in (3e-3, -3e-3)
    ]
    sign = np.r_[mirrored(v), mirrored(v)]
    left, right = runs[0].states, runs[1].states * sign
    assert np.abs(left - right).max() <= 1e-7 * np.abs(left).max()


@needs_compiler
def test_the_stiff_solver_with_the_exact_jacobian_agrees_with_the_compiled_loop():
    """Radau on the NumPy right-hand side with the exact Jacobian against the compiled
    Dormand-Prince loop: icf37 on S1002/60E1, 3 mm kick, 1 s at 150 km/h (1e-5 of the
    kick)."""
    v = vehicle("icf37")
    nonlinear = NonlinearVehicle(v, table=table(), creep="polach", friction=0.4)
    options = dict(speed=150 * KMH, duration=1.0, kick=3e-3, rtol=1e-8, sample_rate=100.0)
    explicit = simulate(nonlinear, method="dopri5", **options)
    stiff = simulate(nonlinear, method="Radau", **options)
    assert np.abs(stiff.states - explicit.states)[:, : v.n].max() <= 1e-5 * 3e-3


@pytest.mark.parametrize(
    ("name", "kick"),
    [("manchester1", 1e-3), ("wheelset_knife_edge", 1e-3), ("wheelset_knife_edge", 1e-6)],
)
def test_a_kick_keeps_the_wheels_on_their_rails(name, kick):
    """Stiff track (manchester1 1e9 N/m, the knife-edge wheelset 1e13 N/m), the cone: a
    shift alone raised one wheel by conicity x kick, beyond the static deflection (a lift
    at t = 0). The kicked state keeps each wheel's static load (to 1e-9) with the wheelset
    shifted by the kick and rolled as the linear rail-head height of a cone on a knife edge
    says, phi = lambda y / (l0 - r0 lambda) (both gaps z - s lambda y + s phi (l0 - r0
    lambda) = 0, generator/contact_geometry.py; to 1e-3, the second-order terms), its
    height second order (z = 0 to first order), the rest at rest; 50 ms later no wheel
    has lifted."""
    from railsym.nonlinear.results import contact_states

    v = vehicle(name)
    nonlinear = NonlinearVehicle(v, creep="shen-hedrick-elkins", friction=0.4)
    x = initial_state(nonlinear, kick)
    body = nonlinear.parts.flags["body"][0]
    index = {d: list(v.coordinates).index(f"{body}.{d}") for d in ("y", "z", "roll")}
    contact, *_ = nonlinear.state(x, 30.0)
    assert np.abs(contact.normal_unclipped / nonlinear.contacts.static_load - 1).max() <= 1e-9
    cone, r0, l0 = v["conicity"], v["rolling_radius"], v["contact_half_distance"]
    assert x[index["y"]] == kick
    assert x[index["roll"]] == pytest.approx(cone * kick / (l0 - r0 * cone), rel=1e-3)
    assert abs(x[index["z"]]) <= 1e-2 * cone * kick
    assert np.count_nonzero(x) == 3
    sim = simulate(nonlinear, speed=30.0, duration=0.05, kick=kick)
    assert not sim.diverged
    assert contact_states(sim)[0].normal.min() > 0.5 * nonlinear.contacts.static_load.min()


def test_a_kick_beyond_the_contact_geometry_is_refused_and_such_a_state_stops_at_once():
    """A kick past the cone's extent is an input mistake (the run would learn nothing);
    a state given past it stops at t = 0 saying the contact left the geometry, on the
    compiled loop and on scipy's (the NumPy path's event functions see no crossing there:
    the same check runs before either integrates)."""
    from railsym.errors import InputError

    nonlinear = NonlinearVehicle(vehicle("icf37"))
    beyond = 1.5 * nonlinear.contacts.geometry.range_m.max()
    with pytest.raises(InputError, match="past the cone's extent"):
        simulate(nonlinear, speed=30.0, duration=0.05, kick=beyond)
    x = np.zeros(2 * nonlinear.n)
    x[leading_coordinate(nonlinear)] = beyond
    for method in ("dopri5", "RK45"):
        sim = simulate(nonlinear, speed=30.0, duration=0.05, initial=x, method=method)
        assert sim.event.kind == "left the contact geometry" and sim.event.time == 0.0


def test_a_measured_record_is_read_with_its_units(tmp_path):
    """Components in their stated units, the rails from them (inputs module docstring),
    and a record that is not evenly spaced is refused."""
    from railsym.errors import InputError
    from railsym.nonlinear.inputs import read_record

    path = tmp_path / "line.csv"
    rows = [f"{0.5 * k},{k},{2 * k},{0.001 * k},{-k}" for k in range(6)]
    path.write_text(
        "# a measured line\n"
        + "\n".join(["distance_m,alignment_mm,cross_level_mm,vertical_m,gauge_mm", *rows])
        + "\n"
    )
    record = read_record(path)
    k = np.arange(6)
    assert record.step == 0.5
    vertical, cross, alignment, gauge = 1e-3 * k, 2e-3 * k, 1e-3 * k, -1e-3 * k
    assert np.allclose(
        record.rails,
        [vertical + cross / 2, vertical - cross / 2, alignment + gauge / 2, alignment - gauge / 2],
    )
    value, slope = record.at(np.array([1.0, 1.25]))  # y_L = a + g/2 = 0.5 mm per sample
    assert np.allclose(value[2], [1e-3, 1.25e-3]) and np.allclose(slope[2], 1e-3)
    path.write_text("distance_m,alignment_mm\n0,0\n0.5,1\n1.5,2\n2,3\n2.5,4\n")
    with pytest.raises(InputError, match="evenly spaced"):
        read_record(path)


@pytest.mark.parametrize("method", ["dopri5", "Radau"])
@pytest.mark.parametrize(("roll_rate", "wheel"), [(0.05, "left"), (-0.05, "right")])
def test_a_wheel_lifting_off_its_rail_stops_the_run_naming_it(method, roll_rate, wheel):
    """The wheelset on stiff knife-edge rails, set rolling (positive roll lifts the left
    wheel, y left and z up): the rising wheel's normal force soon falls to 0 and the run
    stops early as a wheel lift of that wheel: the compiled loop (DOP853 without a
    compiler) and the stiff solver's terminal event alike (the model's 1e13 N/m rails
    are what the stiff option is for)."""
    v = vehicle("wheelset_knife_edge")
    x = np.zeros(2 * v.n)
    x[v.n + list(v.coordinates).index("wheelset.roll")] = roll_rate
    sim = simulate(NonlinearVehicle(v), speed=20.0, duration=0.01, initial=x, method=method)
    assert sim.diverged and sim.event.kind == "wheel lift"
    assert sim.event.contact == f"wheelset.{wheel}_contact"
    assert 0 < sim.event.time < 0.01
