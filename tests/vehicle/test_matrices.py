"""Structure of the generated matrices and of the state matrix built from them."""

import numpy as np
import pytest
from conftest import companion, load, random_parameters

from railsym import Vehicle


@pytest.mark.parametrize("seed", [0, 3])
def test_mass_spd_and_symmetric_elastic_parts(model_name, seed):
    model = load(model_name)
    p = random_parameters(model, seed)
    terms = model.matrices_by_source(p)
    M = terms[("M", 0, "inertia")]
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 0
    for key, value in terms.items():
        matrix, _, source = key
        if source in ("elastic", "gravitational", "dampers", "spin"):
            np.testing.assert_allclose(value, value.T, rtol=0, atol=1e-9 * np.abs(value).max())
        if source == "gyroscopic":
            np.testing.assert_allclose(value, -value.T, rtol=0, atol=0)


@pytest.mark.parametrize("speed", [5.0, 30.0, 110.0])
def test_state_matrix_is_the_first_order_form(model_name, speed):
    model = load(model_name)
    p = random_parameters(model, 11)
    A = Vehicle(model, p).state_matrix(speed)
    expected = companion(*model.matrices(p, speed))
    np.testing.assert_allclose(A, expected, rtol=0, atol=1e-9 * np.abs(expected).max())


def test_coach_wheel_loads_balance_its_weight():
    """What the axle-box springs carry plus the wheelsets' weight is what the wheel loads
    carry, for any parameter values; the gravitational stiffness scales with g (it is the
    rail-head preload's)."""
    model = load("icf37")
    p = model.default_parameters()
    for seed in (1, 2):
        values = dict(zip(model.parameter_names, random_parameters(model, seed), strict=True))
        g = values["gravitational_acceleration"]
        springs = -sum(f for n, f in model.preloads(values).items() if ".primary_" in n)
        wheelsets = 4 * values["wheelset_mass"] * g
        axle_load = g * (
            values["car_body_mass"] / 4
            + values["bolster_mass"] / 2
            + values["bogie_frame_mass"] / 2
            + values["wheelset_mass"]
        )
        assert springs + wheelsets == pytest.approx(4 * axle_load, rel=1e-12)
    gravitational = model.matrices_by_source(p)[("K", 0, "gravitational")]
    ws = model.coordinates.index("front_leading_wheelset.roll")
    assert gravitational[ws, ws] > 0
    scaled = model.matrices_by_source(p.with_values({"gravitational_acceleration": 2 * 9.81}))
    np.testing.assert_allclose(
        scaled[("K", 0, "gravitational")], 2 * gravitational, rtol=1e-12, atol=0
    )
