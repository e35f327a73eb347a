"""Gravity in the suspension: the roll term -W h of a dead load, the pendulum W/L of a
swing link, a load that enters a body through a link, a coil spring whose stiffness is
stated under load, statics that balance every body, and a switch that removes it all."""

import math

import numpy as np
import pytest
import sympy as sp
from conftest import derivation, load, random_parameters

from generator.blocks import GROUND
from generator.derive import derive
from generator.kinematics import JET, BodyKinematics, make_coordinates
from generator.model import Model


def small_model(build):
    """A model built by `build(m, g)` on the blocks, derived directly."""
    m = Model("test", "test", "", "none")
    g = m.parameter("gravitational_acceleration", "m/s^2", "g", "acceleration")
    m.parameter("preload_geometry", "1", "switch", "switch")
    m.gravity = g
    build(m, g)
    return derive(m)


def matrix(d, name, values, source=None):
    n = len(d.coordinates)
    out = np.zeros((n, n))
    symbols = {p.sym: values[p.name] for p in d.model.parameters.values()}
    for term in d.terms:
        if term.matrix == name and source in (None, term.source):
            for (i, j), e in term.entries.items():
                out[i, j] += float(e.xreplace(symbols))
    return out


ROLL = {
    "gravitational_acceleration": 9.81,
    "preload_geometry": 1.0,
    "mass": 1000.0,
    "roll_inertia": 400.0,
    "k": 2.0e5,
    "b": 0.8,
    "h": 0.9,
}


def body_on_two_springs(m, g):
    P = m.parameter
    mass, inertia = P("mass", "kg", "", "mass"), P("roll_inertia", "kg*m^2", "", "inertia")
    k, b, h = P("k", "N/m", "", "stiffness"), P("b", "m", "", "length"), P("h", "m", "", "height")
    body = m.body(
        "body",
        "body",
        "car_body",
        mass=mass,
        inertia=(inertia, 1, 1),
        position=(0, 0, h),
        dofs=("y", "z", "roll"),
    )
    for s, side in ((1, "left"), (-1, "right")):
        m.spring_damper(
            f"{side}_spring",
            body,
            GROUND,
            at=(0, s * b, 0),
            direction="z",
            stiffness=k,
            line_of_action="ground",
        )
    m.spring_damper("lateral", body, GROUND, at=(0, 0, 0), direction="y", stiffness=k / 10)


def test_dead_load_roll_stiffness_is_2kb2_minus_wh():
    d = small_model(body_on_two_springs)
    K = matrix(d, "K", ROLL)
    roll = [c.name for c in d.coordinates].index("body.roll")
    W, k, b, h = (ROLL["mass"] * 9.81, ROLL["k"], ROLL["b"], ROLL["h"])
    lateral_spring = k / 10 * h**2  # the lateral spring at rail level, h below the c.g.
    assert K[roll, roll] == pytest.approx(2 * k * b**2 - W * h + lateral_spring, rel=1e-12)
    off = matrix(d, "K", ROLL | {"preload_geometry": 0.0})
    assert off[roll, roll] == pytest.approx(2 * k * b**2 + lateral_spring, rel=1e-12)


def test_coupled_lateral_roll_frequencies_equal_the_closed_form():
    """Sway of a body on vertical dead-load springs and a lateral spring at rail level:
    det(K - w^2 M) = 0 in (y, roll) with K_yy = kl, K_yr = kl h, K_rr = 2kb^2 - Wh + kl h^2."""
    d = small_model(body_on_two_springs)
    K, M = matrix(d, "K", ROLL), matrix(d, "M", ROLL)
    names = [c.name for c in d.coordinates]
    idx = [names.index("body.y"), names.index("body.roll")]
    ours = np.sort(
        np.sqrt(np.linalg.eigvals(np.linalg.solve(M[np.ix_(idx, idx)], K[np.ix_(idx, idx)])).real)
    )
    W, k, b, h, m_, i_ = (
        ROLL["mass"] * 9.81,
        ROLL["k"],
        ROLL["b"],
        ROLL["h"],
        ROLL["mass"],
        ROLL["roll_inertia"],
    )
    kl = k / 10
    a = m_ * i_
    bq = -(m_ * (2 * k * b**2 - W * h + kl * h**2) + i_ * kl)
    c = kl * (2 * k * b**2 - W * h + kl * h**2) - (kl * h) ** 2
    expected = np.sort(
        np.sqrt([(-bq - s * math.sqrt(bq**2 - 4 * a * c)) / (2 * a) for s in (1, -1)])
    )
    np.testing.assert_allclose(ours, expected, rtol=1e-10)


PENDULUM = {
    "gravitational_acceleration": 9.81,
    "preload_geometry": 1.0,
    "mass": 500.0,
    "k": 1.0e6,
    "L": 0.41,
}


def hanging_mass(m, g):
    P = m.parameter
    mass, k, L = (
        P("mass", "kg", "", "mass"),
        P("k", "N/m", "", "stiffness"),
        P("L", "m", "", "length"),
    )
    body = m.body(
        "mass", "mass", "bolster", mass=mass, inertia=(1, 1, 1), position=(0, 0, 0), dofs=("y", "z")
    )
    spring = m.spring_damper(
        "spring", body, GROUND, at=(0, 0, 0), direction="z", stiffness=k, line_of_action="ground"
    )
    m.swing_link("link", GROUND, body, upper=(0, 0, L), length=L, in_series_with=spring)


def test_pendulum_lateral_stiffness_is_w_over_l():
    d = small_model(hanging_mass)
    K, M = matrix(d, "K", PENDULUM), matrix(d, "M", PENDULUM)
    y = [c.name for c in d.coordinates].index("mass.y")
    W, L = PENDULUM["mass"] * 9.81, PENDULUM["L"]
    assert K[y, y] == pytest.approx(W / L, rel=1e-12)
    assert math.sqrt(K[y, y] / M[y, y]) / (2 * math.pi) == pytest.approx(
        math.sqrt(9.81 / L) / (2 * math.pi), rel=1e-12
    )
    assert matrix(d, "K", PENDULUM | {"preload_geometry": 0.0})[y, y] == 0


FRAME = {
    "gravitational_acceleration": 9.81,
    "preload_geometry": 1.0,
    "frame_mass": 2400.0,
    "bolster_mass": 900.0,
    "primary_k": 1.0e6,
    "primary_b": 1.08,
    "secondary_k": 3.7e5,
    "secondary_b": 1.0,
    "frame_h": 0.65,
    "bolster_h": 0.70,
    "seat_h": 0.60,
    "link_L": 0.41,
}


def frame_on_links(m, g):
    """A bogie frame on two dead-load springs at rail level; a bolster on two springs whose
    seats are at `seat_h`, each hanging on a swing link whose upper pin is on the frame
    half a link above the seat (the ICF layout)."""
    kinds = {"mass": "mass", "k": "stiffness", "b": "length", "h": "height", "L": "length"}
    s = {
        n: m.parameter(n, "", "", kinds[n.split("_")[-1]])
        for n in FRAME
        if n not in ("gravitational_acceleration", "preload_geometry")
    }
    frame = m.body(
        "frame",
        "frame",
        "bogie_frame",
        mass=s["frame_mass"],
        inertia=(1900, 1, 1),
        position=(0, 0, s["frame_h"]),
        dofs=("y", "z", "roll"),
    )
    bolster = m.body(
        "bolster",
        "bolster",
        "bolster",
        mass=s["bolster_mass"],
        inertia=(500, 1, 1),
        position=(0, 0, s["bolster_h"]),
        dofs=("y", "z", "roll"),
    )
    for side in (1, -1):
        m.spring_damper(
            f"primary_{side}",
            frame,
            GROUND,
            at=(0, side * s["primary_b"], 0),
            direction="z",
            stiffness=s["primary_k"],
            line_of_action="ground",
        )
        seat = (0, side * s["secondary_b"], s["seat_h"])
        spring = m.spring_damper(
            f"secondary_{side}",
            bolster,
            frame,
            at=seat,
            direction="z",
            stiffness=s["secondary_k"],
            line_of_action="ground",
        )
        pin = (0, seat[1], s["seat_h"] + s["link_L"] / 2)
        m.swing_link(
            f"link_{side}", frame, bolster, upper=pin, length=s["link_L"], in_series_with=spring
        )


def test_load_through_a_link_enters_the_frame_at_the_pin():
    """Roll stiffness of a frame whose bolster load hangs on two swing links, against the
    closed form. With W_f, W_b the frame's and bolster's weights, h_f the frame's c.g.
    height, h_p = seat + L/2 the pins' height, the frame's potential to second order in its
    roll phi (bolster held) is the sum of
      2 * 1/2 k_p (b_p phi)^2 + 2 * 1/2 k_s (b phi)^2   the four springs' elastic energy;
      -(W_f + W_b) h_f phi^2/2   the primary springs' dead load, h_f below the c.g. (the
                                 body-on-springs term -W h);
      -W_b (h_p - h_f) phi^2/2   each link's load W_b/2 hangs from its pin, which a roll
                                 lowers by (h_p - h_f) phi^2/2 (a load above the c.g.);
      +W_b (h_p - h_f)^2 phi^2 / (2 L)   each pin swings sideways by (h_p - h_f) phi under
                                 its link's lower pin: the lift u^2/(2L) times W_b/2;
    the frame's own weight does no work to second order in a roll about its c.g. So
    K = 2 k_p b_p^2 + 2 k_s b^2 - (W_f + W_b) h_f - W_b (h_p - h_f) + W_b (h_p - h_f)^2/L.
    Were the load measured at the spring seats, -W_b (seat - h_f) would stand in for the
    pin term: W_b L/2 higher."""
    d = small_model(frame_on_links)
    K = matrix(d, "K", FRAME)
    roll = [c.name for c in d.coordinates].index("frame.roll")
    v = FRAME
    w_f, w_b = (v[f"{b}_mass"] * v["gravitational_acceleration"] for b in ("frame", "bolster"))
    h_f, pin, L = v["frame_h"], v["seat_h"] + v["link_L"] / 2, v["link_L"]
    expected = (
        2 * v["primary_k"] * v["primary_b"] ** 2
        + 2 * v["secondary_k"] * v["secondary_b"] ** 2
        - (w_f + w_b) * h_f
        - w_b * (pin - h_f)
        + w_b * (pin - h_f) ** 2 / L
    )
    assert K[roll, roll] == pytest.approx(expected, rel=1e-12)
    forces = dict(d.preloads)
    symbols = {p.sym: v[p.name] for p in d.model.parameters.values()}
    assert float(forces["secondary_1"].xreplace(symbols)) == pytest.approx(-w_b / 2)
    assert float(forces["primary_1"].xreplace(symbols)) == pytest.approx(-(w_f + w_b) / 2)


def coil_spring_body(under_load):
    """A body on one vertical coil spring from the ground, its top a height e above the
    body's c.g. (whose y, roll and pitch move the top across the spring)."""

    def build(m, g):
        P = m.parameter
        mass, k = P("mass", "kg", "", "mass"), P("k", "N/m", "", "stiffness")
        L, h = P("L", "m", "", "length"), P("h", "m", "", "height")
        body = m.body(
            "body",
            "body",
            "bogie_frame",
            mass=mass,
            inertia=(1, 1, 1),
            position=(0, 0, h),
            dofs=("y", "z", "roll", "pitch"),
        )
        m.coil_spring(
            "spring",
            body,
            GROUND,
            top=(0, 0, L),
            bottom=(0, 0, 0),
            stiffness=k,
            under_load=under_load,
        )

    return build


COIL = {"gravitational_acceleration": 9.81, "preload_geometry": 1.0, "mass": 2000.0}
COIL |= {"k": 2.3e5, "L": 0.25, "h": 0.10}


def test_coil_spring_under_load_has_no_preload_term_in_that_direction():
    """End to end, a spring of length L under the load W gives -W/L across it in each
    direction: with the top e = L - h above the c.g., (y, roll) get -W/L [[1, -e], [-e, e^2]]
    and pitch -W e^2/L, on top of +W e from the top's drop in a tilt (the load entering the
    body above its c.g.). Declared under load in y, the y part is gone, x (pitch) keeps it."""
    free = small_model(coil_spring_body(()))
    lateral = small_model(coil_spring_body(("y",)))
    names = [c.name for c in free.coordinates]
    y, roll, pitch = (names.index(f"body.{n}") for n in ("y", "roll", "pitch"))
    W, L = COIL["mass"] * 9.81, COIL["L"]
    e = L - COIL["h"]
    on, off = (matrix(d, "K", COIL, source="preload") for d in (free, lateral))
    across = -W / L * np.array([[1, -e], [-e, e**2]])
    np.testing.assert_allclose(on[np.ix_([y, roll], [y, roll])], across + np.diag([0, W * e]))
    np.testing.assert_allclose(off[np.ix_([y, roll], [y, roll])], np.diag([0, W * e]), atol=1e-9)
    assert on[pitch, pitch] == pytest.approx(W * e - W * e**2 / L, rel=1e-12)
    assert off[pitch, pitch] == pytest.approx(on[pitch, pitch], rel=1e-12)
    elastic = [matrix(d, "K", COIL, source="elastic") for d in (free, lateral)]
    np.testing.assert_array_equal(*elastic)  # the declaration touches only the preload


@pytest.mark.parametrize(
    ("declare", "message"),
    [
        (
            lambda m, a, b: m.coil_spring(
                "c", a, b, top=(0, 0, 1), bottom=(0, 0, 0), under_load=("z",)
            ),
            "element c: under_load 'z' must be across the spring",
        ),
        (
            lambda m, a, b: m.coil_spring(
                "c", a, b, top=(0, 0, 1), bottom=(0, 0, 0), under_load=("q",)
            ),
            "element c: under_load direction 'q'",
        ),
        (
            lambda m, a, b: m.swing_link(
                "link",
                a,
                b,
                upper=(0, 0.1, 1),
                length=0.4,
                in_series_with=m.spring_damper(
                    "s", b, a, at=(0, 0, 0), direction="z", line_of_action="ground"
                ),
            ),
            "upper pin must lie on the spring's vertical line",
        ),
        (
            lambda m, a, b: m.swing_link(
                "link",
                b,
                a,
                upper=(0, 0, 1),
                length=0.4,
                in_series_with=m.spring_damper(
                    "s", b, a, at=(0, 0, 0), direction="z", line_of_action="ground"
                ),
            ),
            "the link must hang from the spring's body_b",
        ),
        (
            lambda m, a, b: m.swing_link(
                "link",
                a,
                b,
                upper=(0, 0, 1),
                length=0.4,
                in_series_with=m.spring_damper("s", b, a, at=(0, 0, 0), direction="z"),
            ),
            "must be a vertical dead load",
        ),
    ],
)
def test_load_declarations_are_checked(declare, message):
    m = Model("test", "test", "", "none")
    a = m.body(
        "a",
        "a",
        "bogie_frame",
        mass=1,
        inertia=(1, 1, 1),
        position=(0, 0, 1),
        dofs=("y", "z", "roll"),
    )
    b = m.body(
        "b", "b", "bolster", mass=1, inertia=(1, 1, 1), position=(0, 0, 0), dofs=("y", "z", "roll")
    )
    with pytest.raises(ValueError, match=message):
        declare(m, a, b)


def test_icf_load_conventions_and_first_order_kinematics():
    """The ICF bolster springs' load passes through the swing links; the axle-box springs'
    horizontal stiffness is stated under load. Neither changes an element's deflection to
    first order (statics, elastic and damper terms stay as they were), and each preload in
    the metadata says its convention."""
    from generator import models

    model = models.build("icf37")
    kin = BodyKinematics(make_coordinates(model), JET)
    for e in model.elements:
        if hasattr(e, "load_deflection"):
            first = kin.first_order(e.load_deflection(kin))
            assert sp.expand(first - kin.first_order(e.deflection(kin))) == 0, e.name
    conventions = {p.element: p.convention for p in load("icf37").meta.preloads}
    springs = [n for n in conventions if "_secondary_spring_" in n]
    boxes = [n for n in conventions if ".primary_" in n]
    assert len(springs) == 8 and all("swing link" in conventions[n] for n in springs)
    assert len(boxes) == 16 and all("under load in x, y" in conventions[n] for n in boxes)


def test_report_names_the_preload_conventions():
    from railsym.present.report import _preload_convention

    model = load("icf37")
    text = _preload_convention(model.meta, model.default_parameters())
    for convention in {p.convention for p in model.meta.preloads}:
        count = sum(p.convention == convention for p in model.meta.preloads)
        assert f"{convention} ({count} elements)" in text


@pytest.mark.parametrize("name", ["icf37", "manchester1"])
def test_static_preloads_balance_every_body(name):
    """With the element forces at rest the generalised force on every coordinate is zero
    (derive() refuses a model otherwise); here checked again, and the forces are the
    statically determinate shares."""
    from generator import models, statics

    model = models.build(name)
    kin = BodyKinematics(make_coordinates(model), JET)
    force = statics.solve_preloads(model, kin)
    derived = {d.sym: d.expr for d in model.derived.values()}
    for residual in statics.residuals(model, kin, force):
        assert sp.simplify(sp.expand(residual.subs(derived))) == 0
    g = sp.Symbol("gravitational_acceleration", real=True)
    car = sp.Symbol("car_body_mass", real=True)
    first = next(f for n, f in force.items() if "front" in n)
    assert sp.simplify(first + car * g / 4) == 0  # a quarter of the car body on each


def test_generated_preloads_are_the_statics():
    model = load("icf37")
    p = random_parameters(model, 4)
    forces = dict(zip(model.module.PRELOADS, model.module.evaluate(p)[2], strict=True))
    values = dict(zip(model.parameter_names, p, strict=True))
    g, car = values["gravitational_acceleration"], values["car_body_mass"]
    assert forces["front_side_bearer_left_vertical"] == pytest.approx(-car * g / 4)
    primary = [f for n, f in forces.items() if ".primary_" in n]
    bolster, frame, ws = (values[f"{b}_mass"] for b in ("bolster", "bogie_frame", "wheelset"))
    assert sum(primary) == pytest.approx(-g * (car + 2 * bolster + 2 * frame))
    assert len(primary) == 16


@pytest.mark.parametrize("name", ["icf37", "manchester1"])
def test_switched_off_matrices_equal_the_model_without_preload(name):
    """preload_geometry = 0 removes exactly the preload term: every other term equals the
    model's terms with preload geometry on (the preload term is the only difference)."""
    model = load(name)
    p = model.default_parameters()
    on = model.matrices_by_source(p)
    off = model.matrices_by_source(p.with_values({"preload_geometry": 0.0}))
    for key in on:
        if key[2] == "preload":
            assert np.abs(off[key]).max() == 0 and np.abs(on[key]).max() > 0
        else:
            np.testing.assert_array_equal(off[key], on[key])


def test_switch_is_a_derivation_input():
    d = derivation("icf37")
    assert any(t.source == "preload" for t in d.terms)
