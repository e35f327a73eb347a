"""Two-point contact (railsym issue 32 item 4): a tread and a flange point on every wheel,
each the lowest point of its region of the wheel profile, the load shared by the
penetration of each into the linearised Hertz spring, the flange point resolved in its
contact plane (generator/wheel_rail.py, contact_plane)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import needs_compiler, vehicle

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
    (their heights within 0.01 mm): both carry load, and the wheel's load is their sum."""
    v = vehicle("icf37")
    two = NonlinearVehicle(v, table=table(), creep="polach", friction=0.4, two_point=True)
    x = _state(v, 0.0055, 3)
    _, pose, jacobian, _ = two.state(x, 30.0)
    rates = np.einsum("can,n->ca", jacobian, x[v.n :])
    points = two.contacts.evaluate_points(pose, rates, np.array([30.0]))
    wheels = two.contacts.evaluate(pose, rates, np.array([30.0]))
    count = len(two.contacts.side)
    left = two.contacts.side > 0
    tread, flange = points.normal[:count], points.normal[count:]
    assert np.all(tread[left] > 1e4) and np.all(flange[left] > 1e4)
    assert np.all(flange[~left] == 0.0)
    assert np.allclose(wheels.normal, points.vertical[:count] + points.vertical[count:])
    assert np.allclose(wheels.load, points.load[:count] + points.load[count:])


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
        assert np.abs(compiled.derivative(t, x) - expected).max() <= 1e-12 * np.abs(
            expected
        ).max()
        expected = drive.jacobian(t, x)
        assert np.abs(compiled.jacobian(t, x) - expected).max() <= 1e-12 * np.abs(
            expected
        ).max()


@pytest.mark.parametrize("angle_deg", [30.0, 60.0, 70.0])
def test_a_flange_point_sliding_at_the_friction_limit_gives_nadals_quotient(angle_deg):
    """The generated contact with contact_plane 1 on a flange of angle gamma, sliding
    laterally at full saturation (Shen-Hedrick-Elkins at a lateral creepage of 0.5): the
    rail's force on the wheel has Y/Q = (tan g -+ mu) / (1 +- mu tan g), Nadal's
    quotients for the two directions of sliding (climbing: the minus sign). In the
    track's plane (contact_plane 0) it was tan g -+ mu."""
    mu, t = 0.3, np.tan(np.radians(angle_deg))
    module = wheel_rail()
    evaluate, _ = module.CONTACT["shen-hedrick-elkins"]
    names, outputs = module.CONSTANTS, module.OUTPUTS
    r0, n0, k = 0.46, 60e3, 1.2e9
    constants = dict.fromkeys(names, 0.0)
    constants |= dict(side=1.0, gravitational=1.0, rolling_radius=r0, static_load=n0,
                      track_stiffness=k, f11=8e6, f22=7e6, f23=1e3, f33=20.0, semi_a=6e-3,
                      semi_b=4e-3, hertz=1.0, contact_plane=1.0)  # fmt: skip
    c = np.array([[constants[name] for name in names]])
    channels = dict(H=0.0, A1=0.75, A2=0.0, B2=0.0, R=r0, R1=0.0, P=0.75, P1=-r0, T=t)
    value = np.array([[channels[name] for name in module.CHANNELS]])
    zero = np.zeros_like(value)
    speed = 20.0
    ratios = []
    for direction in (1.0, -1.0):
        pose = np.array([[0.0, 0.0, -1e-4, 0.0, 0.0]])  # pressed 0.1 mm into its rail
        rates = np.array([[0.0, direction * 0.5 * speed, 0.0, 0.0, 0.0]])
        rail = np.zeros((1, len(module.RAIL)))
        law = np.array([mu])
        out = evaluate(pose, rates, rail, value, zero, zero, c, speed, law)[0]
        column = {name: j for j, name in enumerate(outputs)}
        ratios.append(abs(out[column["lateral"]] / out[column["vertical"]]))
    nadal = sorted([(t - mu) / (1 + mu * t), (t + mu) / (1 - mu * t)])
    assert np.allclose(sorted(ratios), nadal, rtol=2e-3)
