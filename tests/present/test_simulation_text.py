"""A simulation's text (railsym.present.simulation): an EN 14363 row prints the digits
that tell a value from its limit."""

from railsym.present.simulation import deciding_digits


def test_an_en14363_row_prints_the_digits_that_decide():
    assert deciding_digits(24.7012, 24.7) == ("24.701", "24.7", "1.00005")
    assert deciding_digits(36.3, 24.7) == ("36.3", "24.7", "1.470")
    assert deciding_digits(0.462, 24.7)[2] == "0.019"
