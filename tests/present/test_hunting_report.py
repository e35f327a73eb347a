"""The report's nonlinear critical speed section (railsym.present.hunting): its numbers
are those of the library's routes (the fold from a ramp's cycle, the Hopf point, the
kind), its figure is drawn, and the command refuses it without profiles."""

import pytest
from conftest import branch, needs_compiler, wheelset

from railsym.hunting.fold import Search
from railsym.present.hunting import HuntingOptions, hunting_section
from railsym.units import KMH


@needs_compiler
def test_the_section_states_the_fold_of_the_branch():
    """The restrained wheelset on S1002/60E1 (linear creep: it declares no wheel load):
    the section's nonlinear critical speed is the fold of the whole branch from the Hopf
    point to 0.05 %, beside the linear critical speed and the kind."""
    nonlinear = wheelset(True)
    figures = {}
    options = HuntingOptions(
        speed_range=(5 * KMH, 700 * KMH),
        creep="linear",
        frictions=(0.4,),
        smoothing=0.0,
        search=Search(start_fractions=(0.5,), kick=3e-3),
    )
    lines = hunting_section(nonlinear.linear, nonlinear.table, options, figures)
    text = "\n".join(lines)
    fold = branch(True, amplitude=2e-5, points=110).nonlinear_critical_speed() / KMH
    stated = next(line for line in lines if line.startswith("| **nonlinear critical speed**"))
    value = float(stated.split("**")[-2].split()[0])
    assert value == pytest.approx(fold, rel=5e-4)
    assert "| its kind from the field | subcritical (order 3) |" in text
    assert "nonlinear_critical_speed_mu0.4.png" in figures


@needs_compiler
def test_a_section_whose_ramps_cannot_run_says_so():
    """Every ramp start above the 600 km/h a run may go (the restrained wheelset's Hopf
    point is at 491 km/h): the section says no ramp ran and states no nonlinear critical
    speed, instead of failing (it read the ramp's speed of a ramp that never ran)."""
    nonlinear = wheelset(True)
    options = HuntingOptions(
        speed_range=(5 * KMH, 700 * KMH),
        creep="linear",
        frictions=(0.4,),
        smoothing=0.0,
        search=Search(start_fractions=(1.3,)),
    )
    figures = {}
    text = "\n".join(hunting_section(nonlinear.linear, nonlinear.table, options, figures))
    assert "none ran: no ramp start at or below 600 km/h" in text
    assert "| nonlinear critical speed | not stated: no ramp start" in text and not figures


@needs_compiler
def test_the_section_seeks_its_hopf_point_in_the_reports_speed_range():
    """The section takes the report's --speed-range (it searched 5-700 km/h whatever the
    report's): below the restrained wheelset's Hopf point it says none lies there."""
    nonlinear = wheelset(True)
    options = HuntingOptions(speed_range=(5 * KMH, 400 * KMH), creep="linear", frictions=(0.4,))
    figures = {}
    text = "\n".join(hunting_section(nonlinear.linear, nonlinear.table, options, figures))
    assert "its Hopf point sought in 5-400 km/h" in text
    assert "No nonlinear critical speed: no Hopf point of the linear model in 5-400 km/h" in text
    assert not figures
