"""Two-point contact (railsym issue 32 item 4): a tread and a flange point on every wheel,
each the lowest point of its region of the wheel profile, the load shared by the
penetration of each into the linearised Hertz spring, the flange point resolved in its
contact plane (generator/wheel_rail.py, two_point_contact)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT, needs_compiler, vehicle

from railsym.contact import contact_table, track_setup
from railsym.contact.errors import SetupError
from railsym.contact.geometry import two_point_tables
from railsym.errors import ParameterError
from railsym.nonlinear.inputs import SpeedProfile, synthesised
from railsym.nonlinear.simulate import Drive
from railsym.nonlinear.system import NonlinearVehicle
from railsym.vehicle.generated import wheel_rail

TABLE = None


def table():
    """S1002 on 60E1, Indian broad gauge, flange-back 1600 mm, 1:40, r = 460 mm."""
    global TABLE
    if TABLE is None:
        setup = track_setup("indian-broad", flange_back_mm=1600, rolling_radius_mm=460)
        TABLE = contact_table("S1002", "60E1", setup)
    return TABLE


def _height(t, side):
    return t[f"contact_z_{side}_mm"] + t[f"rolling_radius_{side}_mm"]


def test_the_rigid_contact_is_the_higher_of_the_two_points():
    """At every shift the rigid table's axle height is the larger of the two regions'
    (the lower gap touches first), and each point is the rigid contact where the rigid
    contact lies in its region: the tread at the centre, the flange beyond the jump onto
    the flange root (5.5 mm here)."""
    rigid = table()
    tread, flange = two_point_tables(rigid)
    for side in ("left", "right"):
        both = np.maximum(_height(tread, side), _height(flange, side))
        assert np.abs(both - _height(rigid, side)).max() < 1e-9
        split = tread[f"split_{side}_mm"][0]
        assert -28.4 < split < -17.8  # between the jump's two points on S1002
        on_tread = rigid[f"wheel_contact_{side}_mm"] > split
        for region, rows in ((tread, on_tread), (flange, ~on_tread)):
            angle = region[f"contact_angle_{side}_rad"][rows]
            assert np.allclose(angle, rigid[f"contact_angle_{side}_rad"][rows], atol=1e-9)
        assert on_tread[np.argmin(np.abs(rigid.shift_mm))]
        assert (~on_tread).any()


def test_two_point_contact_needs_profiles_with_a_flange_jump():
    with pytest.raises(ParameterError, match="two-point contact needs wheel and rail"):
        NonlinearVehicle(vehicle("icf37"), two_point=True)
    cone = contact_table("cone-1:20", "60E1", "standard")  # a cone has no flange to jump to
    with pytest.raises(SetupError, match="left wheel's contact reaches its flange without"):
        two_point_tables(cone)


def _state(v, shift, seed):
    """Every wheelset at `shift` [m] with a small random rest of the state."""
    rng = np.random.default_rng(seed)
    n = v.n
    x = np.r_[rng.normal(size=n) * 1e-6, rng.normal(size=n) * 1e-3]
    for k, c in enumerate(v.meta.coordinates):
        if c.body.endswith("wheelset") and c.dof == "y":
            x[k] += shift
    return x


def test_with_the_flange_clear_two_points_are_the_single_point():
    """Near the centre every flange point is clear of its rail (0.9 mm above it at y = 0
    against a static penetration of 0.05 mm): the right-hand side and its Jacobian are
    the single point's to rounding, so every straight-track result stands."""
    v = vehicle("icf37")
    one = NonlinearVehicle(v, table=table(), creep="polach", friction=0.4)
    two = NonlinearVehicle(v, table=table(), creep="polach", friction=0.4, two_point=True)
    for seed, speed in ((1, 20.0), (2, 60.0)):
        x = _state(v, 0.0005, seed)
        f1, f2 = one.derivative(x, speed), two.derivative(x, speed)
        assert np.abs(f1 - f2).max() <= 1e-12 * np.abs(f1).max()
        j1, j2 = one.jacobian(x, speed), two.jacobian(x, speed)
        assert np.abs(j1 - j2).max() <= 1e-12 * np.abs(j1).max()


def test_at_the_jump_both_points_carry_load():
    """At the shift of the jump onto the flange root both points of the left wheels touch
    (their heights within 0.01 mm): with every wheelset there both carry load, the right
    wheels' flanges none; the wheel's vertical and lateral forces are the points' sums."""
    v = vehicle("icf37")
    two = NonlinearVehicle(v, table=table(), creep="polach", friction=0.4, two_point=True)
    x = _state(v, 0.0055, 3)  # the axles at rest height: 0.44 mm into both points
    wheels, *_ = two.state(x, 30.0)
    tread, flange = wheels.points
    left = two.contacts.side > 0
    assert np.all(tread.normal[left] > 1e3) and np.all(flange.normal[left] > 1e3)
    assert np.all(flange.normal[~left] == 0.0)
    assert np.allclose(wheels.normal, tread.normal + flange.normal)
    assert np.allclose(wheels.lateral, tread.lateral + flange.lateral)


def test_the_load_is_shared_through_the_hertz_springs_over_the_rail_layers():
    """Two points of one wheel at the same approach u (both just touching): the rail
    layers (1/k_r = 1/k_v - 1/k_t) deflect w = (k_t + k_f') u / (k_r + k_t + k_f') under
    them, each carries k_i (u - w), k_f' = k_f cos^2(gamma_f) the flange's Hertz
    stiffness seen vertically; the sum is more than the single point's k_v u (two springs
    in parallel over the rail layers) and less than twice it."""
    module = wheel_rail()
    evaluate, _ = module.TWO_POINT["linear"]
    out, (k_v, k_t, k_f, t_f) = _two_point(evaluate, 1e-4, 0.0, flange_angle_deg=40.0)
    column = {name: j for j, name in enumerate(module.TWO_POINT_OUTPUTS)}
    n0 = 60e3
    u = n0 / k_v + 1e-4
    rest = 1 / (1 / k_v - 1 / k_t)
    k_fv = k_f / (1 + t_f**2)
    w = (k_t + k_fv) * u / (rest + k_t + k_fv)
    assert out[column["tread_vertical"]] == pytest.approx(k_t * (u - w), rel=1e-12)
    assert out[column["flange_normal"]] == pytest.approx(k_fv * (u - w), rel=1e-12)
    total = out[column["tread_vertical"]] + out[column["flange_normal"]]
    assert k_v * u < total < 2 * k_v * u


def _two_point(evaluate, press_m, flange_gap_m, *, flange_angle_deg, lateral_rate=0.0, mu=0.3):
    """One wheel on two points: its tread (flat) and flange (at `flange_angle_deg`) under
    the same axle, the flange `flange_gap_m` higher than the tread, the axle pressed
    `press_m` into its rail; (outputs, (k_v, k_t, k_f, tan of the flange angle))."""
    module = wheel_rail()
    r0, n0, k_v, k_t, k_f = 0.46, 60e3, 8e7, 1.4e9, 0.9e9
    t = np.tan(np.radians(flange_angle_deg))
    constants = dict.fromkeys(module.TWO_POINT_CONSTANTS, 0.0)
    constants |= dict(side=1.0, gravitational=1.0, rolling_radius=r0, static_load=n0,
                      track_stiffness=k_v, f11=8e6, f22=7e6, f23=1e3, f33=20.0, semi_a=6e-3,
                      semi_b=4e-3, hertz=1.0, hertz_stiffness_tread=k_t,
                      hertz_stiffness_flange=k_f)  # fmt: skip
    c = np.array([[constants[name] for name in module.TWO_POINT_CONSTANTS]])
    tread = dict(H=0.0, A1=0.75, A2=0.0, B2=0.0, R=r0, R1=0.0, P=0.75, P1=-r0, T=0.0)
    flange = dict(tread, H=-flange_gap_m, P=0.74, T=t)
    value = np.array([[tread[n] for n in module.CHANNELS] + [flange[n] for n in module.CHANNELS]])
    first = np.zeros_like(value)  # dH/dY = s tan(gamma): the flange's rise
    first[0, len(module.CHANNELS) + module.CHANNELS.index("H")] = t
    zero = np.zeros_like(value)
    speed = 20.0
    pose = np.array([[0.0, 0.0, -press_m, 0.0, 0.0]])
    rates = np.array([[0.0, lateral_rate * speed, 0.0, 0.0, 0.0]])
    rail = np.zeros((1, len(module.RAIL)))
    law = np.array([mu])
    out = evaluate(pose, rates, rail, value, first, zero, c, speed, law)[0]
    return out, (k_v, k_t, k_f, t)


@needs_compiler
def test_the_compiled_two_point_contact_equals_the_numpy_one():
    """rhs.c sums a wheel's points as Contacts does: right-hand side and Jacobian to
    rounding, with both points loaded on the left wheels."""
    from railsym.nonlinear.compiled import CompiledVehicle

    v = vehicle("icf37")
    two = NonlinearVehicle(
        v, table=table(), creep="shen-hedrick-elkins", friction=0.3, two_point=True
    )
    drive = Drive(two, SpeedProfile(20.0, 60.0, 10.0), synthesised("fra-4", length_m=500))
    compiled = CompiledVehicle(two)
    compiled.drive(drive)
    for seed, t in ((4, 0.0), (5, 3.1)):
        x = _state(v, 0.0055, seed)
        expected = drive(t, x)
        assert np.abs(compiled.derivative(t, x) - expected).max() <= 1e-12 * np.abs(expected).max()
        expected = drive.jacobian(t, x)
        assert np.abs(compiled.jacobian(t, x) - expected).max() <= 1e-12 * np.abs(expected).max()


@pytest.mark.parametrize("angle_deg", [30.0, 60.0, 70.0])
def test_a_flange_point_sliding_at_the_friction_limit_gives_nadals_quotient(angle_deg):
    """The flange point of a wheel whose tread has lifted (1 mm clear), in its contact
    plane, sliding laterally at full saturation (Shen-Hedrick-Elkins at a lateral
    creepage of 0.5): the rail's force on the wheel has Y/Q = (tan g -+ mu) / (1 +- mu
    tan g), Nadal's quotients for the two directions of sliding (climbing: the minus
    sign). In the track's plane, as a single point is, it would be tan g -+ mu."""
    module = wheel_rail()
    evaluate, _ = module.TWO_POINT["shen-hedrick-elkins"]
    column = {name: j for j, name in enumerate(module.TWO_POINT_OUTPUTS)}
    mu = 0.3
    ratios = []
    for direction in (1.0, -1.0):
        out, (*_, t) = _two_point(
            evaluate, -1e-3 + 1e-4, -1e-3, flange_angle_deg=angle_deg,
            lateral_rate=0.5 * direction, mu=mu,
        )  # fmt: skip
        assert out[column["tread_normal"]] == 0.0
        ratios.append(abs(out[column["flange_lateral"]] / out[column["flange_vertical"]]))
    nadal = sorted([(t - mu) / (1 + mu * t), (t + mu) / (1 - mu * t)])
    assert np.allclose(sorted(ratios), nadal, rtol=2e-3)


def _curving(two_point, radius, *, speed_kmh=100.0, cant_mm=90.0):
    from railsym.curving.curve import SteadyCurve
    from railsym.curving.results import curving_result
    from railsym.curving.steady import steady_curving

    nonlinear = NonlinearVehicle(
        vehicle("icf37"), table=table(), creep="shen-hedrick-elkins", friction=0.4,
        contact_smoothing=5e-4, two_point=two_point,
    )  # fmt: skip
    curve = SteadyCurve(radius, cant_mm, speed_kmh / 3.6, "left", 1750.0)
    return curving_result(steady_curving(nonlinear, curve))


def test_in_a_wide_curve_the_flanges_stay_clear_and_two_points_are_one():
    """R = 3000 m: no wheel reaches its flange, and the two-point answer is the single
    point's (to the solver's tolerance), each wheel's load on its tread."""
    one, two = _curving(False, 3000.0), _curving(True, 3000.0)
    assert one.converged and two.converged
    for a, b in zip(one.axles, two.axles, strict=True):
        assert b.lateral_shift_mm == pytest.approx(a.lateral_shift_mm, abs=1e-6)
        assert b.angle_of_attack_mrad == pytest.approx(a.angle_of_attack_mrad, abs=1e-6)
        for side in ("outer", "inner"):
            wheel = b.wheels[side]
            assert wheel.points["flange"].vertical_force_kn == 0.0
            assert not wheel.flange_contact
            assert wheel.vertical_force_kn == pytest.approx(a.wheels[side].vertical_force_kn)


def test_a_flanging_wheel_reports_both_points_and_their_sums():
    """R = 300 m: the leading outer wheels run on their flange root. The wheel's Y, Q and
    T gamma are its points' sums; the flange point's contact angle is the flange root's
    (above 20 deg), the tread point's a tread's (below 12 deg); the wheel is in flange
    contact because its flange point carries load, and no note says its forces are in
    the track plane (they are in the flange's contact plane)."""
    result = _curving(True, 300.0, speed_kmh=70.0)
    assert result.converged
    lead = result.axles[0].wheels["outer"]
    tread, flange = lead.points["tread"], lead.points["flange"]
    assert lead.flange_contact and flange.vertical_force_kn > 0
    assert lead.lateral_force_kn == pytest.approx(tread.lateral_force_kn + flange.lateral_force_kn)
    assert lead.vertical_force_kn == pytest.approx(
        tread.vertical_force_kn + flange.vertical_force_kn
    )
    assert lead.wear_number_n == pytest.approx(tread.wear_number_n + flange.wear_number_n)
    assert np.degrees(flange.contact_angle_rad) > 20 > 12 > np.degrees(tread.contact_angle_rad)
    assert not any("track plane" in note for note in result.notes)
    # FASTSIM checks the flange point's creep forces at its creepages and normal load
    from railsym.contact.creep_laws import creep_law
    from railsym.curving.results import FASTSIM_NOTE

    k = [c for c in result.solution.vehicle.parts.contacts].index(lead.contact)
    patch = result.solution.vehicle.contacts.patch
    load = flange.vertical_force_kn * 1e3 / np.cos(flange.contact_angle_rad)
    want = creep_law("fastsim", friction=0.4)(
        np.array(flange.creepage), load, patch, speed=70 / 3.6, jacobian=False
    ).force[:, k]
    np.testing.assert_allclose(np.array(flange.fastsim_creep_force_kn) * 1e3, want, rtol=1e-9)
    law, fastsim = (
        np.hypot(*f[:2]) for f in (flange.creep_force_kn, flange.fastsim_creep_force_kn)
    )
    said = [n for n in result.notes if n.startswith(f"{result.axles[0].name} outer wheel's flange")]
    assert len(said) == (abs(fastsim / law - 1) > FASTSIM_NOTE)


def test_the_hertz_springs_and_the_two_point_band_are_the_documented_ones():
    """Each point's linearised Hertz stiffness 1.5 N0 / delta0 at the static load
    (docs/curving.md's 1.46 GN/m on the tread, 0.87 GN/m on the flange root, an approach
    of about 0.06 mm), and the band of shifts where a wheel at its static load stands on both
    points (5.3 to 5.9 mm: the load moves from tread to flange over 0.6 mm)."""
    from scipy.optimize import brentq

    readme = (ROOT / "docs" / "curving.md").read_text()
    two = NonlinearVehicle(vehicle("icf37"), table=table(), creep="linear", two_point=True)
    contacts = two.contacts
    tread, flange = contacts.hertz[0]
    assert f"{tread / 1e9:.2f} GN/m on the tread" in readme
    assert f"{flange / 1e9:.2f} GN/m on the flange root" in readme
    load = contacts.static_load[0]
    assert f"about {1.5 * load / tread * 1e3:.2f} mm" in readme

    def points(shift):  # the left wheel (contact 0) lowered until it carries its load
        def state(z):
            pose = np.zeros((1, len(contacts.side), 5))
            pose[..., 1], pose[..., 2] = shift, z
            return contacts.evaluate(pose, np.zeros_like(pose), np.array([20.0])).points

        def excess(z):
            tread, flange = state(z)
            return tread.normal[0, 0] + flange.normal[0, 0] - load

        tread, flange = state(brentq(excess, -5e-3, 5e-3))
        return tread.normal[0, 0], flange.normal[0, 0]

    shifts = np.arange(5.0, 6.2, 0.02) * 1e-3
    both = [y for y in shifts if min(points(y)) > 0]
    assert f"from {both[0] * 1e3:.1f} to {both[-1] * 1e3:.1f} mm" in readme
    assert f"over {(both[-1] - both[0]) * 1e3:.1f} mm of shift" in readme


def test_a_vehicle_with_other_values_shares_its_contacts_where_it_can():
    """NonlinearVehicle.with_values (what rigid_track builds a curve's vehicle with):
    the lateral track springs leave the contact constants alone, so the contacts are
    shared and the right-hand side is a fresh build's to the last bit; a changed wheel
    load rebuilds them."""
    v = vehicle("icf37")
    two = NonlinearVehicle(v, table=table(), creep="polach", friction=0.4, two_point=True)
    from railsym.curving.steady import rigid_track_values

    values = rigid_track_values(two.linear)
    assert values
    shared = two.with_values(values, source="test")
    fresh = NonlinearVehicle(
        two.linear.with_values(values, source="test"), table=table(), creep="polach",
        friction=0.4, two_point=True,
    )  # fmt: skip
    assert shared.contacts is two.contacts
    x = _state(v, 0.0055, 6)
    np.testing.assert_array_equal(shared.derivative(x, 30.0), fresh.derivative(x, 30.0))
    np.testing.assert_array_equal(shared.jacobian(x, 30.0), fresh.jacobian(x, 30.0))
    heavier = two.with_values({"car_body_mass": 1.1 * v["car_body_mass"]}, source="test")
    assert heavier.contacts is not two.contacts
