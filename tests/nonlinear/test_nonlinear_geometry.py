"""The nonlinear contact's geometry channels (railsym.nonlinear.geometry): on the linear
model's cone on a knife edge they are its exact second-order geometry (the generator's
own expansion, generator/contact_geometry.py); on S1002/60E1 the roll expansion about the
level contact is the exact rolled contact (railsym.contact.wheelrail) to third order."""

import numpy as np
import pytest
import sympy as sp
from conftest import needs_compiler, vehicle

from railsym.contact import contact_table, track_setup
from railsym.contact.wheelrail import WheelOnRail
from railsym.nonlinear import geometry

R0, L0, CONICITY = 0.46, 0.75, 0.15


def cone_on_knife_edge(cg):
    """The generator's contact symbols for a cone on a knife-edge rail: the contact
    angle's tangent is the cone's slope, its slope and the rail-head depth are zero."""
    return {
        cg.CONICITY: CONICITY, cg.HALF_DISTANCE: L0, cg.RADIUS: R0,
        cg.TANGENT: CONICITY, cg.ANGLE_SLOPE: 0, cg.DEPTH: 0,
    }  # fmt: skip


@pytest.mark.parametrize("side", [1, -1])
def test_knife_edge_channels_are_the_linear_models_second_order_geometry(side):
    """Gradient and Hessian at rest of the gap g(Y, Z, roll, yaw) from the channels
    against those of the generator's rail-head height h (the same quantity)."""
    from generator import contact_geometry as cg

    h = cg.solve_contact(side).height.subs(cone_on_knife_edge(cg))
    local = (cg.Y, cg.Z, cg.PHI, cg.PSI)
    gradient = [float(sp.diff(h, v).subs(dict.fromkeys(local, 0))) for v in local]
    hessian = [
        [float(sp.diff(h, a, b).subs(dict.fromkeys(local, 0))) for b in local] for a in local
    ]
    wheels = geometry.knife_edge(np.array([[R0, L0, CONICITY]]), (side,))
    value, first, second = (c[0] for c in wheels.evaluate(np.array([0.0])))
    k = {name: j for j, name in enumerate(geometry.CHANNELS)}
    ours_gradient = [-first[k["H"]], 1.0, side * value[k["A1"]], 0.0]
    ours_hessian = np.zeros((4, 4))
    ours_hessian[0, 0] = -second[k["H"]]
    ours_hessian[0, 2] = ours_hessian[2, 0] = side * first[k["A1"]]
    ours_hessian[2, 2] = value[k["A2"]]
    ours_hessian[3, 3] = value[k["B2"]]
    assert np.allclose(ours_gradient, gradient, rtol=1e-13, atol=1e-15)
    assert np.allclose(ours_hessian, hessian, rtol=1e-12, atol=1e-9)  # H'': grid rounding


def test_knife_edge_rolling_radius_and_contact_position_follow_the_cone():
    """r = r0 + s lambda (y + r0 roll) and the contact's distance l0 - s y - r0 roll to
    first order (generator/contact_geometry.py's tread point)."""
    from generator import contact_geometry as cg

    for side in (1, -1):
        solution = cg.solve_contact(side)
        values = cone_on_knife_edge(cg)
        radius = sp.Poly(solution.radius.subs(values), cg.Y, cg.PHI)
        lateral = sp.Poly(side * solution.lateral.subs(values), cg.Y, cg.PHI)
        wheels = geometry.knife_edge(np.array([[R0, L0, CONICITY]]), (side,))
        value, first, _ = (c[0] for c in wheels.evaluate(np.array([0.0])))
        k = {name: j for j, name in enumerate(geometry.CHANNELS)}
        assert value[k["R"]] == pytest.approx(float(radius.coeff_monomial(1)))
        assert first[k["R"]] == pytest.approx(float(radius.coeff_monomial(cg.Y)))
        assert side * value[k["R1"]] == pytest.approx(float(radius.coeff_monomial(cg.PHI)))
        assert value[k["P"]] == pytest.approx(float(lateral.coeff_monomial(1)))
        assert first[k["P"]] == pytest.approx(float(lateral.coeff_monomial(cg.Y)))
        assert side * value[k["P1"]] == pytest.approx(float(lateral.coeff_monomial(cg.PHI)))


@pytest.fixture(scope="module")
def s1002():
    setup = track_setup(
        "indian-broad", flange_back_mm=1600, inclination="1:40", rolling_radius_mm=457.5
    )
    return contact_table("S1002", "60E1", setup)


def exact_rolled(table, k, shift_mm, roll):
    """(gap [mm] at axle height 0, rolling radius [mm]) of wheel k of a level-table pair
    rolled by `roll`, from the exact contact search (railsym.contact.wheelrail)."""
    wheels, _ = table.setup["profiles"]
    track = table.setup["track"]
    side = WheelOnRail(
        wheels[k],
        table.setup["placed_rails"][k],
        radius=track.radius(k),
        offset=0.5 * track.flange_back_mm - wheels[k].back_face_mm,
    )
    s = 1.0 if k == 0 else -1.0
    y, phi = np.atleast_1d(s * shift_mm), np.atleast_1d(s * roll)
    first, _ = side.candidates(y, phi)
    found, _ = side.refine(side.s[first], y, phi)
    state = side.state(found, y, phi)
    return state.gap[0], -state.q[0]


@pytest.mark.parametrize("k", [0, 1])
@pytest.mark.parametrize("shift_mm", [-3.0, 2.0, 4.0])
def test_profile_roll_expansion_is_the_exact_rolled_contact_to_third_order(s1002, k, shift_mm):
    """Away from the contact jumps (at +-0.7 and +-5.5 mm), the gap's error is of third
    order in the roll (halving the roll divides it by 5 to 11, about 8) and small against
    the second-order term, and the rolling radius's is of second order (about 4)."""
    s = 1 if k == 0 else -1
    wheels = geometry.from_table(s1002, (1, -1))
    value, _, _ = wheels.evaluate(np.full(2, shift_mm * 1e-3))
    c = {name: value[k, j] for j, name in enumerate(geometry.CHANNELS)}
    rest, _ = exact_rolled(s1002, k, 0.0, 0.0)
    errors, radius_errors = [], []
    for roll in (1e-3, 5e-4):
        gap, radius = exact_rolled(s1002, k, shift_mm, roll)
        model = -c["H"] + s * roll * c["A1"] + 0.5 * roll * roll * c["A2"]
        errors.append(model - (gap - rest) * 1e-3)
        radius_errors.append(c["R"] + s * roll * c["R1"] - radius * 1e-3)
        assert abs(errors[-1]) < 0.2 * abs(0.5 * roll * roll * c["A2"])
    assert 5.0 < errors[0] / errors[1] < 11.0
    assert 3.0 < radius_errors[0] / radius_errors[1] < 5.0


@needs_compiler
@pytest.mark.parametrize("profiles", [False, True], ids=["cone", "S1002/60E1"])
def test_the_c_lookup_of_the_channels_is_its_numpy_twin(profiles):
    """The contact-table lookup is the one hand-written part the two backends share in
    two languages: rhs.c's channels() gives what WheelGeometry.evaluate gives (values and
    first and second derivatives, to rounding) at shifts across and beyond each grid."""
    from railsym.nonlinear.compiled import CompiledVehicle
    from railsym.nonlinear.system import Contact, Profiles

    contact = Contact(
        profiles=Profiles("S1002", "60E1", "standard") if profiles else None,
        creep="linear", friction=None, surface=None, smoothing=1e-4 if profiles else 0.0,
    )  # fmt: skip
    nonlinear = contact.on(vehicle("icf37"))
    compiled = CompiledVehicle(nonlinear)
    geometry = nonlinear.contacts.geometry
    rng = np.random.default_rng(5)
    for c in range(len(geometry.start)):
        low, high = geometry.range_m[c]
        shifts = np.r_[rng.uniform(low, high, 50), low - 1e-4, high + 1e-4, low, high]
        for y in shifts:
            at = np.full(len(geometry.start), y)
            expected = [part[c] for part in geometry.evaluate(at)]
            for got, want in zip(compiled.channels(c, y), expected, strict=True):
                np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13 * np.abs(want).max())
