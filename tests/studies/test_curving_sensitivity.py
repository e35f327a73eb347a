"""Exact gradients of curving results (railsym issue 33, item 2): the generated parameter
derivatives the steady residual is assembled from equal differences of the generated
functions, and the curving objectives' elasticities equal central differences of the
re-solved equilibrium to 1e-5; `railsym sensitivity --curve` answers them, and refuses
bad input in one line with exit status 2, writing nothing."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from conftest import SENSITIVITY_CONTACT, SENSITIVITY_CURVE, load, random_parameters

from railsym.curving.results import curving_result
from railsym.curving.steady import CurvingProblem, Solution, steady_curving
from railsym.nonlinear.parts import Parts
from railsym.nonlinear.system import NonlinearVehicle
from railsym.studies.curving_sensitivity import _Candidates, _objective, curving_sensitivity
from railsym.studies.tradeoff import OBJECTIVES, curve_objectives
from railsym.vehicle.generated import wheel_rail
from railsym.vehicle.vehicle import load as load_vehicle

#: A suspension stiffness, a mass, a creep coefficient and the creep law's friction.
PARAMETERS = ("primary_lateral_stiffness", "car_body_mass", "creep_lateral", "friction")
#: Relative step of the central differences: small enough that no wheel's shift crosses
#: a node of its contact geometry's grid (the C1 interpolant's second derivative steps
#: there: at 1e-3 primary_lateral_stiffness's differences are 1 % off).
STEP = 1e-5


def _differentiate(vector, function, step=1e-6):
    """Central differences of function(p) by every parameter: (P, ...)."""
    out = []
    for j, value in enumerate(vector):
        h = step * (abs(value) or 1.0)
        up, down = vector.copy(), vector.copy()
        up[j], down[j] = value + h, value - h
        out.append((function(up) - function(down)) / (2 * h))
    return np.array(out)


def _sparse(values, entry, parameter, shape):
    out = np.zeros(shape)
    np.add.at(out, (parameter, entry), values)
    return out


@pytest.mark.parametrize("name", ["icf37", "wheelset_restrained", "manchester1"])
def test_the_generated_parameter_derivatives_equal_differences(name):
    """Of the curve inputs' entries and stations (the linear module's) and of the
    stiffness entries and contact constants (the nonlinear part's)."""
    model = load(name, "numpy")
    p = random_parameters(model, 4)
    m, nonlinear = model.module, Parts.of(load_vehicle(name)).module
    curve = m.INPUT_ENTRY_COL >= m.N_TRACK_INPUTS
    stiffness = np.isin(nonlinear.ENTRY_TERM, np.flatnonzero(nonlinear.TERM_MATRIX == 2))
    checks = [
        (m.curve_derivatives(p), m.CURVE_DERIVATIVES_ENTRY, m.CURVE_DERIVATIVES_PARAMETER,
         lambda x: m.evaluate(x)[1], curve),
        (m.station_derivatives(p), m.STATION_DERIVATIVES_ENTRY, m.STATION_DERIVATIVES_PARAMETER,
         lambda x: model.stations(x), None),
        (nonlinear.stiffness_derivatives(p), nonlinear.STIFFNESS_DERIVATIVES_ENTRY,
         nonlinear.STIFFNESS_DERIVATIVES_PARAMETER, nonlinear.suspension, stiffness),
        (nonlinear.constant_derivatives(p), nonlinear.CONSTANT_DERIVATIVES_ENTRY,
         nonlinear.CONSTANT_DERIVATIVES_PARAMETER, lambda x: nonlinear.constants(x).ravel(),
         None),
    ]  # fmt: skip
    for values, entry, parameter, function, covered in checks:
        fd = _differentiate(p, function)
        exact = _sparse(values, entry, parameter, fd.shape)
        covered = np.ones(fd.shape[1], bool) if covered is None else covered
        scale = np.abs(function(p))[None, :] / np.where(p == 0, 1.0, np.abs(p))[:, None]
        error = np.abs(fd - exact) - 1e-6 * np.maximum(np.abs(exact), scale) - 1e-9
        assert np.all(error[:, covered] <= 0), function
        assert not np.any(exact[:, ~covered])  # derivatives of the covered entries only


@pytest.mark.parametrize("law", ["shen-hedrick-elkins", "polach", "linear"])
def test_the_contact_sensitivity_equals_differences(law):
    """d OUTPUTS / d (pose, QUANTITIES, the law's parameters) of the generated contact."""
    friction = None if law == "linear" else 0.35
    nonlinear = SENSITIVITY_CONTACT.on(load_vehicle("icf37"))
    nonlinear = NonlinearVehicle(nonlinear.linear, table=nonlinear.table, creep=law,
                                 friction=friction, surface="dry" if law == "polach" else None,
                                 contact_smoothing=0.5e-3)  # fmt: skip
    contacts, module = nonlinear.contacts, wheel_rail()
    rng = np.random.default_rng(3)
    pose = rng.normal(0.0, [0, 2e-3, 1e-4, 1e-3, 2e-3], (len(contacts.side), 5))
    rail = (0, 0, 0, 0, np.full(len(contacts.side), 0.03))
    quantities = [module.CONSTANTS.index(n) for n in module.QUANTITIES]

    def outputs(x):
        pose_, constants = x[:5], contacts.constants.copy()
        constants[:, quantities] = x[5 : 5 + len(quantities)]
        args = list(contacts._arguments(np.broadcast_to(pose_, pose.shape), 0 * pose, 20.0, rail))
        args[6], args[8] = constants, x[5 + len(quantities) :]
        return module.CONTACT[law][0](*args)

    args = contacts._arguments(pose, 0 * pose, 20.0, rail)
    values, derivatives = module.SENSITIVITY[law](*args)
    np.testing.assert_allclose(values, module.CONTACT[law][0](*args), rtol=1e-13, atol=1e-9)
    for c in range(len(contacts.side)):  # one contact at a time: its own pose and constants
        x = np.r_[pose[c], contacts.constants[c, quantities], contacts.parameters]
        fd = _differentiate(x, lambda y, c=c: outputs(y)[c])
        exact = derivatives[c].T
        scale = np.abs(values[c])[None, :] / np.maximum(np.abs(x), 1e-3)[:, None]
        assert np.all(np.abs(fd - exact) <= 1e-5 * np.maximum(np.abs(exact), scale) + 1e-6)


def _polished(problem, q):
    """q refined by full Newton steps to rounding (the solve stops at its tolerance)."""
    for _ in range(8):
        step = np.linalg.solve(problem.stiffness(q, 1.0), problem.acceleration(q, 1.0))
        q = q - step
        if np.max(np.abs(step)) < 1e-15:
            break
    return q


def _objectives(nonlinear, q):
    """CurveObjectives of the vehicle re-solved on CURVE from q (Newton, then polished)."""
    problem = CurvingProblem(nonlinear, SENSITIVITY_CURVE)
    found, _ = problem.newton(q, 1.0)
    assert found is not None
    solution = Solution(
        nonlinear, SENSITIVITY_CURVE, _polished(problem, found), 1.0, True, "", 0, "nonlinear"
    )
    return curve_objectives(curving_result(solution))


def _with(nonlinear, name, factor):
    """The NonlinearVehicle with model parameter or creep-law parameter `name` scaled."""
    law, vehicle = nonlinear.law, nonlinear.linear
    if name in law.values:
        law = type(law)(**(law.values | {name: law.values[name] * factor}))
    else:
        vehicle = vehicle.with_values({name: vehicle[name] * factor})
    return NonlinearVehicle(vehicle, table=nonlinear.table, creep=law,
                            contact_smoothing=nonlinear.contact_smoothing)  # fmt: skip


def _central_elasticities(nonlinear, q, names):
    """{name: {objective: d ln objective / d ln p}} by central differences of re-solves."""
    out = {}
    for name in names:
        up, down = (_objectives(_with(nonlinear, name, 1 + s), q) for s in (STEP, -STEP))
        out[name] = {
            o: (np.log(up.value(o)) - np.log(down.value(o))) / (np.log1p(STEP) - np.log1p(-STEP))
            for o in OBJECTIVES
        }
    return out


@pytest.mark.parametrize("law", ["shen-hedrick-elkins", "polach"])
def test_gradients_of_curving_objectives_equal_central_differences(law):
    """The issue's test: on icf37 on S1002/60E1, every objective's elasticity to a
    suspension stiffness, a mass, a creep coefficient and the friction equals the central
    difference of the re-solved equilibrium to 1e-5 relative (Polach: its contact
    ellipse differenced, as the method says)."""
    nonlinear = SENSITIVITY_CONTACT.on(load_vehicle("icf37"))
    if law == "polach":
        nonlinear = NonlinearVehicle(nonlinear.linear, table=nonlinear.table, creep="polach",
                                     friction=0.4, surface="dry",
                                     contact_smoothing=0.5e-3)  # fmt: skip
    solution = steady_curving(nonlinear, SENSITIVITY_CURVE)
    found = curving_sensitivity(
        nonlinear, SENSITIVITY_CURVE, parameters=PARAMETERS, solution=solution
    )
    assert ("semi_axes" in found.method) == (law == "polach")
    rigid = solution.vehicle
    central = _central_elasticities(rigid, solution.q, PARAMETERS)
    summary = curve_objectives(curving_result(solution))
    for objective, answer in found.objectives.items():
        assert not answer.why, answer.why
        assert answer.value == pytest.approx(summary.value(objective), rel=1e-12)
        rows = {r.parameter: r for r in answer.rows}
        assert list(rows) == sorted(rows, key=lambda n: -abs(rows[n].elasticity))
        for name in PARAMETERS:
            assert rows[name].elasticity == pytest.approx(central[name][objective], rel=1e-5), (
                objective,
                name,
            )
            assert rows[name].gradient * rows[name].value / answer.value == pytest.approx(
                rows[name].elasticity
            )


def test_what_is_not_differentiated_says_why():
    nonlinear = SENSITIVITY_CONTACT.on(load_vehicle("icf37"))
    found = curving_sensitivity(nonlinear, SENSITIVITY_CURVE, objectives=["attack"])
    rows = {r.parameter: r for r in found.objectives["attack"].rows}
    assert set(rows) == set(load_vehicle("icf37").model.parameter_names) | {"friction"}
    assert rows["track_rail_lateral_stiffness"].note == "laterally rigid track on a curve"
    assert rows["conicity"].note == "set by the profiles' contact table"
    assert "built at it" in rows["rolling_radius"].note
    assert "switch" in rows["preload_geometry"].note
    for name in ("conicity", "rolling_radius", "preload_geometry"):
        assert rows[name].elasticity is None and rows[name].gradient is None
    # the mass matrix does not act at rest: an inertia moves nothing
    assert rows["car_body_yaw_inertia"].elasticity == 0.0
    # the two bogies of the symmetric coach tie, with the same gradients
    assert "ties with" in found.objectives["attack"].note
    assert found.seconds < 1.0


def test_an_equilibrium_on_a_contact_point_jump_has_no_elasticities(sensitivity_on_a_jump):
    """On the unsmoothed table the leading wheels of the 600 m curve sit between the
    flange root's and the tread's contact points (tan gamma 0.30 to 0.13 within one
    0.05 mm cell): two-point contact, where the objectives kink."""
    for answer in sensitivity_on_a_jump.objectives.values():
        assert "front_leading_wheelset.right_contact sits on a contact-point jump" in answer.why
        assert all(r.elasticity is None for r in answer.rows)


def test_a_tie_with_different_gradients_is_a_kink_and_a_kinked_state_no_answer():
    derivatives = SimpleNamespace(names=("a", "b"), values=np.array([2.0, 3.0]), units=("1", "1"),
                                  refused={}, kinks=())  # fmt: skip
    tied = _Candidates(["x", "y"], np.array([1.0, -1.0]),
                       np.array([[0.5, 0.25], [-0.5, 0.75]]), True)  # fmt: skip
    answer = _objective("attack", tied, derivatives, [0, 1])
    rows = {r.parameter: r for r in answer.rows}
    # |y| has gradient (0.5, -0.75): a agrees with x, b does not
    assert rows["a"].elasticity == pytest.approx(1.0) and not rows["a"].note
    assert rows["b"].elasticity is None and rows["b"].note.startswith("kink")
    derivatives.kinks = ("w sits on a contact-point jump of the table (smooth it)",)
    answer = _objective("attack", tied, derivatives, [0, 1])
    assert "jump" in answer.why and all(r.elasticity is None for r in answer.rows)
