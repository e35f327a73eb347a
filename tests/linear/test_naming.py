"""Mode names an engineer recognises: by body group, motion and phase pattern, unique at a
speed, and following the body that dominates."""

import numpy as np
import pytest
from conftest import load

from railsym import Vehicle
from railsym.linear.modal import modes
from railsym.linear.naming import Namer, unique
from railsym.units import KMH


@pytest.fixture(scope="module")
def coach():
    model = load("icf37")
    return model, Namer(model.meta)


def shape(model, amplitudes):
    """A mode shape (q) and its kinetic-energy shares from {coordinate: amplitude}."""
    q = np.zeros(len(model.coordinates), dtype=complex)
    for name, value in amplitudes.items():
        q[model.coordinates.index(name)] = value
    energy = np.abs(q) ** 2
    return q, energy / energy.sum()


@pytest.mark.parametrize(
    "amplitudes, expected",
    [
        ({"car_body.z": 1.0}, "car body bounce"),
        ({"car_body.pitch": 1.0}, "car body pitch"),
        ({"car_body.yaw": 1.0}, "car body yaw"),
        # lateral at height s above the c.g. is y - s roll: zero at s = y / roll
        ({"car_body.y": 1.0, "car_body.roll": 1.0}, "car body lower sway"),  # centre 1 m above
        ({"car_body.y": 1.0, "car_body.roll": -1.0}, "car body upper sway"),  # 1 m below
        ({"rear_bogie_frame.y": 1.0}, "rear bogie frame lateral"),
        ({"front_bogie_frame.y": 1.0, "rear_bogie_frame.y": 1.0}, "bogie frames lateral, in phase"),
        (
            {"front_bogie_frame.y": 1.0, "rear_bogie_frame.y": -1.0},
            "bogie frames lateral, anti-phase",
        ),
        ({"front_bolster.z": 1.0, "rear_bolster.z": 1.0}, "bolsters vertical, in phase"),
        ({"rear_leading_wheelset.y": 1.0}, "rear bogie leading wheelset lateral"),
        (
            {
                "front_leading_wheelset.y": 1.0,
                "front_trailing_wheelset.y": -1.0,
                "rear_leading_wheelset.y": 1.0,
                "rear_trailing_wheelset.y": -1.0,
            },
            "wheelsets lateral: bogies in phase, axles anti-phase",
        ),
        (
            {
                "front_leading_wheelset.y": 1.0,
                "front_leading_wheelset.yaw": 0.8,
                "front_trailing_wheelset.y": 1.0,
                "front_trailing_wheelset.yaw": 0.8,
                "rear_leading_wheelset.y": -1.0,
                "rear_leading_wheelset.yaw": -0.8,
                "rear_trailing_wheelset.y": -1.0,
                "rear_trailing_wheelset.yaw": -0.8,
            },
            "wheelsets lateral-yaw: bogies anti-phase, axles in phase",
        ),
    ],
)
def test_synthetic_mode_shapes(coach, amplitudes, expected):
    model, namer = coach
    assert namer.name(*shape(model, amplitudes)) == expected


def test_a_dominant_body_is_named_and_follows_the_change(coach):
    """When one bogie dominates (asymmetric parameters) its body is named; a change that
    moves the energy to the other bogie moves the name."""
    model, namer = coach
    rear = {"front_bogie_frame.y": 0.3, "rear_bogie_frame.y": 1.0}
    front = {"front_bogie_frame.y": 1.0, "rear_bogie_frame.y": 0.3}
    assert namer.name(*shape(model, rear)) == "rear bogie frame lateral"
    assert namer.name(*shape(model, front)) == "front bogie frame lateral"


def test_modes_at_80_km_h_have_unique_names(coach):
    model, _ = coach
    result = modes(Vehicle(model), 80 * KMH)
    names = [m.name for m in result.pairs]
    assert len(names) == len(set(names))
    assert "car body bounce" in names and any("sway" in n for n in names)
    for m in result.modes:  # a conjugate pair shares its name
        partner = min(result.modes, key=lambda x: abs(x.eigenvalue - m.eigenvalue.conjugate()))
        assert partner.name == m.name


def test_unique_numbers_only_repeats():
    assert unique(["a", "b", "a"], [2.0, 1.0, 3.0]) == ["a", "b", "a (2)"]


def test_json_keeps_shares_per_body_and_group(coach):
    model, _ = coach
    mode = modes(Vehicle(model), 80 * KMH).pairs[10].as_dict()
    assert sum(mode["group_shares"].values()) == pytest.approx(1.0, abs=1e-3)
    assert set(mode["group_shares"]) <= {"car_body", "bolster", "bogie_frame", "wheelset"}
    assert mode["body_shares"]


def test_the_icf_coachs_sways_are_named_by_their_roll_centres(coach):
    """The convention (naming module): lower sway rolls about a centre above the c.g., upper
    sway below. The ICF coach's 0.37 Hz mode rolls about a centre 2.00 m below its c.g.
    (about rail level): its upper sway, although it is the lower of the two frequencies;
    the 1.26 Hz mode rolls about a centre 0.72 m above it: its lower sway."""
    model, _ = coach
    sways = {m.name: m for m in modes(Vehicle(model), 80 * KMH).pairs if "sway" in m.name}
    upper, lower = sways["car body upper sway"], sways["car body lower sway"]
    assert upper.frequency_hz == pytest.approx(0.374, abs=0.005)
    assert upper.roll_centre_m == pytest.approx(-2.00, abs=0.01)
    assert lower.frequency_hz == pytest.approx(1.259, abs=0.005)
    assert lower.roll_centre_m == pytest.approx(0.72, abs=0.01)
    assert upper.described == "car body upper sway (roll centre 2.00 m below its c.g.)"
    assert upper.as_dict()["roll_centre_above_cg_m"] == upper.roll_centre_m


def test_the_modes_are_set_as_the_dataclass_sets_them():
    """name_modes fills its Mode objects without the dataclass's __init__: each holds every
    field, in the dataclass's order, and equals the Mode built from the same values."""
    from dataclasses import fields

    from railsym.linear.modal import Mode

    names = [f.name for f in fields(Mode)]
    for mode in modes(Vehicle(load("icf37")), 80 * KMH).modes:
        assert list(vars(mode)) == names
        assert Mode(*(getattr(mode, n) for n in names)) == mode
