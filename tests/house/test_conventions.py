"""Physics conventions pinned: creep coefficient names, signs, units, axle vs wheel load."""

import numpy as np
import pytest
from conftest import load

#: name -> (Kalker's name, the name of Sharma 2013 and Garg & Dukkipati)
CREEP_NAMES = {
    "creep_longitudinal": ("f11", "f33"),
    "creep_lateral": ("f22", "f11"),
    "creep_lateral_spin": ("f23", "f12"),
    "creep_spin": ("f33", "f22"),
}


def test_creep_names_state_both_conventions():
    """The generated model's descriptions and paper symbols say which coefficient is which:
    Kalker f11, f22, f23, f33 are the paper's f33, f11, f12, f22."""
    specs = {p.name: p for p in load("icf37").parameter_specs}
    for name, (kalker, paper) in CREEP_NAMES.items():
        assert f"Kalker {kalker}" in specs[name].description
        assert f"Dukkipati {paper}" in specs[name].description
        assert specs[name].symbol == f"f_{{{paper[1:]}}}"


def test_each_creep_coefficient_multiplies_its_own_creepage():
    """Doubling one coefficient doubles exactly the creep entries of its creepage: the
    longitudinal one the yaw entries, the lateral one the lateral entries."""
    model = load("wheelset_free")
    p = model.default_parameters()
    y, yaw = model.coordinates.index("wheelset.y"), model.coordinates.index("wheelset.yaw")
    base = model.matrices_by_source(p)
    for name, changed in (
        ("creep_longitudinal", {(yaw, y), (yaw, yaw)}),
        ("creep_lateral", {(y, y), (y, yaw)}),
    ):
        doubled = model.matrices_by_source(p.with_values({name: 2 * p[name]}))
        for key in (("K", 0, "creep"), ("C", -1, "creep")):
            for i, j in np.ndindex(base[key].shape):
                if base[key][i, j] == 0:
                    continue
                factor = doubled[key][i, j] / base[key][i, j]
                assert factor == pytest.approx(2.0 if (i, j) in changed else 1.0), (name, i, j)


def free_wheelset_terms():
    model = load("wheelset_free")
    p = model.default_parameters()
    terms = model.matrices_by_source(p)
    y, yaw = model.coordinates.index("wheelset.y"), model.coordinates.index("wheelset.yaw")
    return p, terms, y, yaw


def test_creep_signs():
    """+y (to the left) enlarges the left rolling radius; longitudinal creep then yaws the
    wheelset back (negative yaw moment); yaw makes a lateral creep force to the left."""
    p, terms, y, yaw = free_wheelset_terms()
    K, C = terms[("K", 0, "creep")], terms[("C", -1, "creep")]
    f11, f22 = p["creep_longitudinal"], p["creep_lateral"]
    l0, r0, lam = p["contact_half_distance"], p["rolling_radius"], p["conicity"]
    # Q = -K q - C qd, two wheels
    assert K[yaw, y] == pytest.approx(2 * f11 * l0 * lam / r0, rel=1e-12)
    assert K[y, yaw] == pytest.approx(-2 * f22, rel=1e-12)
    assert K[y, y] == 0 and K[yaw, yaw] == 0
    assert C[y, y] == pytest.approx(2 * f22, rel=1e-12)  # times 1/V
    assert C[yaw, yaw] == pytest.approx(2 * f11 * l0**2, rel=1e-12)


def test_gyroscopic_sign():
    """Spin about +y at V/r0: yaw rate makes a roll moment -I_y (V/r0) psi_dot."""
    model = load("wheelset_knife_edge")
    p = model.default_parameters()
    G = model.matrices_by_source(p)[("C", 1, "gyroscopic")]
    roll, yaw = (model.coordinates.index(f"wheelset.{d}") for d in ("roll", "yaw"))
    iy, r0 = p["wheelset_spin_inertia"], p["rolling_radius"]
    assert G[yaw, roll] == pytest.approx(iy / r0, rel=1e-12)
    assert G[roll, yaw] == pytest.approx(-iy / r0, rel=1e-12)


def gravitational(model, params, coordinate):
    G = model.matrices_by_source(params)[("K", 0, "gravitational")]
    i = model.coordinates.index(coordinate)
    return G[i, i]


def test_axle_load_is_both_wheels():
    """The coach carries a quarter of its weight on each axle, half of it on each wheel.

    The knife-edge wheelset's `axle_load` parameter is the load on both wheels (closed
    forms per unit axle load, test_closed_forms); the gravitational stiffness is linear in
    the load, so the ratio of the coach's to the knife-edge's at unit axle load is the
    coach's axle load, which must be a quarter of the weight computed here."""
    coach = load("icf37")
    p = coach.default_parameters()
    edge = load("wheelset_knife_edge")
    geometry = {n: p[n] for n in ("rolling_radius", "contact_half_distance", "conicity")}
    unit = edge.default_parameters().with_values(dict(geometry, axle_load=1.0))
    weight = p["gravitational_acceleration"] * (
        p["car_body_mass"]
        + 2 * p["bolster_mass"]
        + 2 * p["bogie_frame_mass"]
        + 4 * p["wheelset_mass"]
    )
    axle_load = gravitational(coach, p, "front_leading_wheelset.roll") / gravitational(
        edge, unit, "wheelset.roll"
    )
    assert axle_load == pytest.approx(weight / 4, rel=1e-12)


def test_coordinates_follow_paper_numbering():
    names = load("icf37").coordinates
    assert names[:5] == (
        "car_body.y",
        "car_body.z",
        "car_body.roll",
        "car_body.pitch",
        "car_body.yaw",
    )
    assert len(names) == 37
    bodies = []
    for n in names:
        b = n.split(".")[0]
        if b not in bodies:
            bodies.append(b)
    assert bodies == [
        "car_body",
        "front_bolster",
        "rear_bolster",
        "front_bogie_frame",
        "rear_bogie_frame",
        "front_leading_wheelset",
        "front_trailing_wheelset",
        "rear_leading_wheelset",
        "rear_trailing_wheelset",
    ]
