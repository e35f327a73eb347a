"""Time-domain ride from the nonlinear vehicle's simulations against the frequency-domain
ride of its linearisation (railsym.nonlinear.ride), and vertically against the linear
model's own railsym.ride.

Tolerance 0.5 %: both sides evaluate the same indices (railsym.ride_quality.comfort) on
the same frequency lines; what remains is the synthesis giving each line its cell's
integrated power where the frequency domain samples the PSD at the line, the record's
interpolation between its 0.25 m samples, the integration tolerance 1e-7, and the small
nonlinearity at 2 % of FRA class 4's amplitudes (measured: below 5e-4)."""

import numpy as np
import pytest
from conftest import needs_compiler, vehicle

import railsym
from railsym.nonlinear.ride import frequency_domain_ride, rail_input_maps, time_domain_ride
from railsym.nonlinear.system import NonlinearVehicle

SPEED = 80 / 3.6
SCALE = 0.02


@pytest.fixture(scope="module")
def rides():
    nonlinear = NonlinearVehicle(vehicle("icf37"))
    measured, runs = time_domain_ride(nonlinear, SPEED, "fra-4", scale=SCALE)
    linearised = frequency_domain_ride(nonlinear, SPEED, "fra-4", f_hz=measured.f_hz, scale=SCALE)
    return nonlinear, measured, linearised, runs


@needs_compiler
def test_time_domain_ride_equals_the_frequency_domain_ride_of_its_linearisation(rides):
    _, measured, linearised, runs = rides
    assert not any(r.diverged for r in runs)
    for index in ("rms", "iso", "sperling"):
        ours, theirs = getattr(measured, index), getattr(linearised, index)
        assert np.abs(ours / theirs - 1).max() < 5e-3, index


@needs_compiler
def test_vertical_ride_equals_the_linear_models(rides):
    """The vertical inputs of the nonlinear contact are the linear model's maps (k_v and
    c_v on the rail-head height): its vertical ride is railsym.ride's, at the amplitudes
    scaled back (rms and ISO linear in them; Sperling's Wz with the power 0.3)."""
    nonlinear, measured, _, _ = rides
    linear = railsym.ride(
        nonlinear.linear, SPEED, "fra-4", band=(measured.f_hz[0], measured.f_hz[-1]), count=4000
    )
    vertical = 0
    assert np.allclose(measured.rms[:, vertical] / SCALE, linear.rms[:, vertical], rtol=5e-3)
    assert np.allclose(measured.iso[:, vertical] / SCALE, linear.iso[:, vertical], rtol=5e-3)
    assert np.allclose(
        measured.sperling[:, vertical] / SCALE**0.3, linear.sperling[:, vertical], rtol=5e-3
    )


def test_vertical_rail_input_maps_are_the_linear_models():
    v = vehicle("icf37")
    nonlinear = NonlinearVehicle(v)
    fd, fv, _, _ = rail_input_maps(nonlinear, SPEED)
    linear_fd, linear_fv = v.input_matrices()
    names = list(v.model.inputs)
    offset = len(names)
    for c, contact in enumerate(nonlinear.parts.contacts):
        k = names.index(f"{contact}.vertical")
        assert np.allclose(fd[:, offset + c], linear_fd[:, k], rtol=1e-12, atol=1e-6)
        assert np.allclose(fv[:, offset + c], linear_fv[:, k], rtol=1e-12, atol=1e-9)
