"""Generated NumPy, compiled C and direct SymPy evaluation of the same matrices agree."""

import numpy as np
import pytest
import sympy as sp
from conftest import derivation, load, needs_compiler, random_parameters

RTOL = 1e-12


def sympy_terms(name, p, inputs=False):
    """The derivation's coefficient terms (or input-map terms: the track inputs', then the
    curve inputs' in the generated map's columns), evaluated by SymPy."""
    from generator.emit import all_input_terms, all_inputs

    d = derivation(name)
    model = d.model
    values = {par.sym: sp.Float(v, 30) for par, v in zip(model.parameters.values(), p, strict=True)}
    for der in model.derived.values():
        values[der.sym] = der.expr.xreplace(values)
    n = len(d.coordinates)
    terms = all_input_terms(d) if inputs else d.terms
    out = np.zeros((len(terms), n, len(all_inputs(d)) if inputs else n))
    for k, term in enumerate(terms):
        for (i, j), e in term.entries.items():
            out[k, i, j] = float(e.xreplace(values))
    return out


def assert_close(a, b):
    scale = np.maximum(np.abs(b).max(axis=(-2, -1), keepdims=True), 1e-300)
    assert np.all(np.abs(a - b) <= RTOL * scale), np.abs(a - b).max()


@pytest.mark.parametrize("seed", [1, 2])
def test_numpy_and_sympy_agree(model_name, seed):
    np_model = load(model_name, "numpy")
    assert np_model.backend == "numpy"
    p = random_parameters(np_model, seed)
    assert_close(np_model.coefficient_terms(p), sympy_terms(model_name, p))
    expected = sympy_terms(model_name, p, inputs=True)
    got = np_model._input_terms(p)
    assert got.shape == expected.shape
    for k in range(len(np_model.input_terms)):
        np.testing.assert_allclose(got[k], expected[k], rtol=RTOL, atol=0)


@needs_compiler
@pytest.mark.parametrize("seed", [1, 2])
def test_c_and_numpy_agree(model_name, seed):
    c_model, np_model = load(model_name, "c"), load(model_name, "numpy")
    assert c_model.backend == "c"
    p = random_parameters(np_model, seed)
    assert_close(c_model.coefficient_terms(p), np_model.coefficient_terms(p))
    for a, b in zip(c_model.input_matrices(p), np_model.input_matrices(p), strict=True):
        np.testing.assert_allclose(a, b, rtol=RTOL, atol=0)
    curves = zip(c_model.curve_matrices(p, 30.0), np_model.curve_matrices(p, 30.0), strict=True)
    for a, b in curves:
        np.testing.assert_allclose(a, b, rtol=RTOL, atol=0)


@pytest.mark.parametrize("backend", [pytest.param("c", marks=needs_compiler), "numpy"])
def test_batches_equal_single_evaluations(backend):
    model = load("icf37", backend)
    batch = np.stack([random_parameters(model, s) for s in range(5)])
    together = model.coefficient_terms(batch)
    assert together.shape == (5, len(model.terms), 37, 37)
    for k in range(5):
        np.testing.assert_array_equal(together[k], model.coefficient_terms(batch[k]))


def test_speed_structure_is_explicit():
    """Speed enters only through creep (1/V) and wheel spin (V)."""
    model = load("icf37")
    powers = {(t.matrix, t.source): t.power for t in model.terms}
    assert powers[("C", "creep")] == -1
    assert powers[("C", "gyroscopic")] == 1
    assert all(t.power == 0 for t in model.terms if t.source not in ("creep", "gyroscopic"))
    p = model.default_parameters()
    M1, C1, K1 = model.matrices(p, 10.0)
    M2, C2, K2 = model.matrices(p, 20.0)
    np.testing.assert_array_equal(M1, M2)
    np.testing.assert_array_equal(K1, K2)
    assert not np.allclose(C1, C2)


@needs_compiler
def test_compiled_matrices_at_speed_equal_the_summed_terms(model_name):
    c_model, np_model = load(model_name, "c"), load(model_name, "numpy")
    p = random_parameters(np_model, 5)
    for speed in (3.0, 55.0):
        for a, b in zip(c_model.matrices(p, speed), np_model.matrices(p, speed), strict=True):
            assert_close(a[None], b[None])


def test_sparse_entries_rebuild_the_dense_terms(model_name):
    model = load(model_name, "numpy")
    batch = np.stack([random_parameters(model, s) for s in range(3)])
    values, term, row, col = model.coefficient_entries(batch)
    dense = np.zeros((3,) + model.coefficient_terms(batch).shape[1:])
    dense[:, term, row, col] = values
    np.testing.assert_array_equal(dense, model.coefficient_terms(batch))
