"""A model file's declarations: its parameter tables read as written, refuse what is not a
table, and the two-bogie builder gives each coach the bodies and parameters it declares."""

import pytest

from generator import models
from generator.model import Model, parameter_table


def test_a_table_row_is_its_columns_and_the_description_under_it():
    (spacing, radius) = parameter_table(
        r"""
        name            unit  kind    symbol
        semi_wheelbase  m     length  l_{$bogie}
            half the bogie
            wheelbase
        rolling_radius  m     radius  t_{\delta p}
            wheel rolling radius
        """,
        bogie="W",
    )
    assert (spacing.name, spacing.unit, spacing.kind, spacing.symbol) == (
        "semi_wheelbase",
        "m",
        "length",
        "l_{W}",
    )
    assert spacing.description == "half the bogie wheelbase"
    assert radius.symbol == r"t_{\delta p}"  # the last column may hold spaces


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("name unit kind\nsemi_wheelbase m length l_W\n    half", "starts with the headings"),
        ("name unit kind symbol\nsemi_wheelbase m length\n    half", "name, unit, kind, symbol"),
        ("name unit kind symbol\n    half\nsemi_wheelbase m length l_W", "before any row"),
        ("name unit kind symbol\nsemi_wheelbase m length l_W", "semi_wheelbase has no desc"),
    ],
)
def test_a_table_that_is_not_one_is_refused(text, message):
    with pytest.raises(ValueError, match=message):
        parameter_table(text)


def test_declaring_a_table_gives_its_symbols_by_name_and_refuses_a_name_twice():
    m = Model(name="m", title="", description="", default_parameter_set="")
    table = parameter_table("name unit kind symbol\nsemi_wheelbase m length l_W\n    half")
    p = m.declare(table)
    assert p.semi_wheelbase == m.parameters["semi_wheelbase"].sym
    with pytest.raises(ValueError, match="semi_wheelbase declared twice"):
        m.declare(table)


@pytest.mark.parametrize(
    ("name", "bolsters", "car_mass_symbol"), [("icf37", 2, "m_{1}"), ("manchester1", 0, "m_{c}")]
)
def test_the_two_bogie_builder_declares_each_coach_with_its_own_subscripts(
    name, bolsters, car_mass_symbol
):
    m = models.build(name)
    groups = [b.group for b in m.bodies]
    assert groups == ["car_body"] + ["bolster"] * bolsters + ["bogie_frame"] * 2 + ["wheelset"] * 4
    assert m.parameters["car_body_mass"].symbol == car_mass_symbol
    assert ("bolster_mass" in m.parameters) == bool(bolsters)
    assert len(m.contacts) == 8  # two wheels on each of four wheelsets
    assert m.bodies[0].outline[3]  # the car body's outline keeps its source
