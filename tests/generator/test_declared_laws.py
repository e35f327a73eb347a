"""Creep laws as declared data (generator/creep_laws.py): a new law is one declaration,
and the generator gives it NumPy and C forms that agree, with its exact Jacobian; the
runtime offers every declared law by name."""

import ctypes
import importlib.util
import subprocess

import numpy as np
import pytest
import sympy as sp
from conftest import needs_compiler

from generator import creep_laws, wheel_rail_emit
from generator.creep_laws import Law, LawParameter, linear_forces
from railsym.vehicle.compiled import compiler


def _toy(xi, load, patch, speed, p, let):
    """Kalker's linear law times a gain, saturating as tanh: enough to need its Jacobian."""
    fx, fy, mz = linear_forces(xi, patch[:4])
    scale = let("toy_scale", sp.tanh(p["gain"] * (fx**2 + fy**2) / (1 + load) ** 2 + 1))
    return scale * fx, scale * fy, scale * mz


TOY = Law(
    "toy",
    "Toy",
    "a test's own law: Kalker's linear forces scaled by tanh(gain |F|^2 / (1 + N)^2 + 1)",
    _toy,
    parameters=(LawParameter("gain", "1", "the toy's gain", (0.0, 10.0, False)),),
)


@pytest.fixture(scope="module")
def toy(tmp_path_factory):
    """generated/wheel_rail.{py,c} with the toy law added, imported and (with a compiler)
    built."""
    folder = tmp_path_factory.mktemp("toy")
    files = wheel_rail_emit.render("toy", ["generator/creep_laws.py"], laws=(*creep_laws.LAWS, TOY))
    for suffix, text in files.items():
        (folder / f"wheel_rail{suffix}").write_text(text)
    spec = importlib.util.spec_from_file_location("toy_wheel_rail", folder / "wheel_rail.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    library = None
    if compiler():
        so = folder / "wheel_rail.so"
        subprocess.run([compiler(), "-O2", "-shared", "-fPIC", "-o", str(so),
                        str(folder / "wheel_rail.c"), "-lm"], check=True)  # fmt: skip
        library = ctypes.CDLL(str(so))
    return module, library


def test_a_new_law_is_one_declaration_with_its_exact_jacobian(toy):
    module, _ = toy
    assert [d["name"] for d in module.LAWS][-1] == "toy"
    assert module.LAWS[-1]["parameters"][0]["name"] == "gain"
    rng = np.random.default_rng(0)
    xi, load = rng.normal(size=(3, 20)) * 1e-3, rng.uniform(1e4, 8e4, 20)
    patch = np.array([8e6, 7e6, 2e4, 50.0, 6e-3, 4.5e-3, 6e4, 1.0])[:, None] * np.ones(20)
    forces, jacobian = module.creep_toy(xi, load, patch, 30.0, np.array([2e-9]))
    for j in range(4):  # central differences of the forces, column by column
        step = np.zeros((4, 20))
        step[j] = 1e-5 * np.abs(np.r_[xi, load[None]][j])
        up = module.creep_toy(xi + step[:3], load + step[3], patch, 30.0, np.array([2e-9]))[0]
        down = module.creep_toy(xi - step[:3], load - step[3], patch, 30.0, np.array([2e-9]))[0]
        numeric = (up - down) / (2 * step[j])
        scale = np.abs(jacobian).max()
        np.testing.assert_allclose(jacobian[:, j], numeric, rtol=1e-6, atol=1e-7 * scale)


@needs_compiler
def test_a_new_law_runs_the_same_in_c_and_numpy(toy):
    """The toy's forces and Jacobian, and a contact's outputs and Jacobian under it, from
    the C functions equal the NumPy ones to rounding."""
    module, library = toy
    rng = np.random.default_rng(1)
    double = ctypes.POINTER(ctypes.c_double)

    def pointer(a):
        return np.ascontiguousarray(a, dtype=float).ctypes.data_as(double)

    patch = np.array([8e6, 7e6, 2e4, 50.0, 6e-3, 4.5e-3, 6e4, 1.0])
    parameters = np.array([2e-9])
    for _ in range(20):
        xi, load = rng.normal(size=3) * 1e-3, rng.uniform(1e4, 8e4)
        forces, jacobian = np.zeros(3), np.zeros(12)
        library.railsym_wr_creep_toy(pointer(xi), ctypes.c_double(load), pointer(patch),
                                     ctypes.c_double(30.0), pointer(parameters),
                                     forces.ctypes.data_as(double),
                                     jacobian.ctypes.data_as(double))  # fmt: skip
        f, j = module.creep_toy(xi[:, None], np.array([load]), patch[:, None], 30.0, parameters)
        np.testing.assert_allclose(forces, f[:, 0], rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(jacobian.reshape(3, 4), j[..., 0], rtol=1e-12, atol=1e-9)
    n_out, n_in = len(module.OUTPUTS), 2 * len(module.POSE) + len(module.RAIL)
    constants = np.array([1.0, 1, 1, 0.46, 6e4, 7.8e7, 3.75e4, 8e6, 7e6, 2e4, 50, 6e-3, 4.5e-3, 1])
    for _ in range(20):
        pose, rate = rng.normal(size=5) * 1e-3, rng.normal(size=5) * 1e-2
        rail = rng.normal(size=len(module.RAIL)) * 1e-4  # the turn rate too
        value = (
            np.array([0.0, 0.46, 0.0, 0.0, 0.46, 0.0, 0.75, 0.46, 0.05]) + rng.normal(size=9) * 1e-4
        )
        first, second = rng.normal(size=9) * 1e-2, rng.normal(size=9)
        out, jac = np.zeros(n_out), np.zeros(5 * n_in)
        library.railsym_wr_contact_toy(*map(pointer, (pose, rate, rail, value, first, second,
                                                      constants)), ctypes.c_double(30.0),
                                       pointer(parameters), out.ctypes.data_as(double),
                                       jac.ctypes.data_as(double))  # fmt: skip
        o, J = module.contact_toy_jacobian(pose[None], rate[None], rail[None], value[None],
                                           first[None], second[None], constants[None], 30.0,
                                           parameters)  # fmt: skip
        np.testing.assert_allclose(out, o[0], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(jac.reshape(5, n_in), J[0], rtol=1e-11, atol=1e-6)


def test_the_runtime_offers_every_declared_law():
    from railsym.contact.creep_laws import LAWS, creep_law, declarations

    names = [d["name"] for d in declarations()]
    assert names == [law.name for law in creep_laws.LAWS] == list(LAWS)
    for name in names:
        assert creep_law(name, friction=0.3).name == name
