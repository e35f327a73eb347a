"""Property-based checks over random physical parameter sets (hypothesis)."""

import numpy as np
from conftest import MODELS, companion, load
from hypothesis import given, settings
from hypothesis import strategies as st

import railsym
from railsym.vehicle.spectrum import state_matrix


def perturbed(model, factors):
    p = model.vector(model.default_parameters())
    return p * np.asarray(factors)


def factors_for(name):
    n = len(load(name).parameter_names)
    return st.lists(st.floats(0.6, 1.6), min_size=n, max_size=n)


@settings(max_examples=12, deadline=None)
@given(st.sampled_from(MODELS), st.data(), st.floats(5.0, 120.0))
def test_random_physical_sets(name, data, speed):
    model = load(name)
    p = perturbed(model, data.draw(factors_for(name)))
    M, C, K = model.matrices(p, speed)
    np.testing.assert_array_equal(M, M.T)
    assert np.linalg.eigvalsh(M).min() > 0
    expected = companion(M, C, K)
    np.testing.assert_allclose(  # the vehicle's A(V) from its speed structure
        railsym.Vehicle(model, p).state_matrix(speed),
        expected,
        rtol=0,
        atol=1e-9 * np.abs(expected).max(),
    )


@settings(max_examples=8, deadline=None)
@given(
    st.sampled_from([m for m in MODELS if any(c.endswith(".z") for c in load(m).coordinates)]),
    st.data(),
)
def test_symmetric_vehicle_modes_are_symmetric_or_antisymmetric(name, data):
    """Left/right symmetry: every mode lives in the vertical plane (z, pitch: symmetric)
    or in the lateral plane (y, roll, yaw: antisymmetric), never in both."""
    model = load(name)
    p = perturbed(model, data.draw(factors_for(name)))
    lateral = np.array([c.split(".")[1] in ("y", "roll", "yaw") for c in model.coordinates])
    n = len(model.coordinates)
    values, vectors = np.linalg.eig(state_matrix(*model.matrices(p, 30.0)))
    q = np.abs(vectors[:n]) ** 2
    share = q[lateral].sum(axis=0) / q.sum(axis=0)
    assert np.all((share < 1e-8) | (share > 1 - 1e-8))


@settings(max_examples=10, deadline=None)
@given(st.permutations(list(range(10))))
def test_parameter_order_in_file_does_not_matter(tmp_path_factory, order):
    model = load("bogie_rigid")
    from conftest import ROOT

    text = (ROOT / "src/railsym/vehicle/parameter_sets/bogie_rigid_textbook.toml").read_text()
    head, body = text.split("[parameters]\n")
    lines = [line for line in body.splitlines() if line.strip()]
    path = tmp_path_factory.mktemp("p") / "set.toml"
    path.write_text(head + "[parameters]\n" + "\n".join(lines[i] for i in order) + "\n")
    a = railsym.modes(railsym.Vehicle(model, model.default_parameters()), 20.0)
    b = railsym.modes(railsym.Vehicle(model, model.parameters(str(path))), 20.0)
    assert [m.eigenvalue for m in a.modes] == [m.eigenvalue for m in b.modes]
