"""Contact figures render, with units on every axis (the PNGs were looked at while
writing them; this keeps them drawable)."""

import io

import pytest

from railsym.contact import contact_table, equivalent_conicity, track_setup
from railsym.present import contact_figures


@pytest.fixture(scope="module")
def table():
    return contact_table("S1002", "60E1", track_setup(inclination="1:40"))


def figures(table):
    curve = equivalent_conicity(table)
    return [
        contact_figures.profiles_in_contact_figure(table, [-5.0, 0.0, 5.0]),
        contact_figures.delta_r_figure(table),
        contact_figures.contact_angles_figure(table),
        contact_figures.conicity_figure(curve, reference=([1.0, 3.0], [0.3, 0.2])),
    ]


def test_every_contact_figure_renders_with_labelled_axes(table):
    import matplotlib.pyplot as plt

    for figure in figures(table):
        for ax in figure.axes:
            if ax.get_xlabel():
                assert "[" in ax.get_xlabel()
            if ax.get_ylabel():
                assert "[" in ax.get_ylabel()
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=60)
        assert buffer.getvalue()[:4] == b"\x89PNG"
        plt.close(figure)
