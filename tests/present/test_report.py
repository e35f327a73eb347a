"""The report's comparison with the published figures, and docs/icf-coach.md that quotes it."""

import re

import pytest
from conftest import ROOT, vehicle

from railsym.present.report import published_comparison


def readme_table():
    text = (ROOT / "docs" / "icf-coach.md").read_text()
    lines = text.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("| figure ("))
    end = next(k for k in range(start, len(lines)) if not lines[k].startswith("|"))
    return lines[start:end]


@pytest.fixture(scope="module")
def coach_rows():
    """The ICF coach's comparison at its default set, computed once for the module (each
    computation is a critical-speed search and more)."""
    return published_comparison(vehicle("icf37"))


def test_readme_comparison_is_the_reports(coach_rows):
    """docs/icf-coach.md and the report agree on every figure, the onset mode included (they
    are the same function's output; paste the expected lines below into docs/icf-coach.md
    when they change)."""
    assert readme_table() == coach_rows, "\n" + "\n".join(coach_rows)


def test_comparison_rows_say_what_is_compared(coach_rows):
    rows = coach_rows
    assert re.match(r"\| figure \(at conicity [0-9.]+\) \|", rows[0])
    labels = [row.split("|")[1].strip() for row in rows[2:]]
    assert "mode at onset" in labels and "complex conjugate pairs at 80 km/h" in labels


def test_no_published_figures_no_table():
    assert published_comparison(vehicle("wheelset_restrained")) == []


@pytest.mark.parametrize("conicity", [0.1, 0.3])
def test_comparison_is_computed_at_the_published_conicity(coach_rows, conicity):
    """A set at another conicity is compared at the published 0.15 (the figures were
    published there), and says so; before, the 0.3 critical speed was printed beside
    the published one at 0.15."""
    rows = published_comparison(vehicle("icf37", conicity=conicity))
    assert rows[0].startswith("Computed at the published conditions (conicity 0.15)")
    assert f"not at this set's conicity {conicity:g}" in rows[0]
    assert rows[2:] == coach_rows


def test_a_report_stopped_in_a_late_section_writes_no_page_without_its_report(
    tmp_path, monkeypatch
):
    """Every section is made before any file is written: stopped in the simulation
    section (the slowest, after the mode shapes), the report leaves no modes.html."""
    import railsym
    from railsym.present import report
    from railsym.present.output import OutputFolder

    def stopped(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(report, "_simulation_section", stopped)
    out = OutputFolder(tmp_path / "r")
    with pytest.raises(KeyboardInterrupt):
        report.build(railsym.load("bogie_rigid"), out, options=report.ReportOptions(points=5))
    assert not (tmp_path / "r").exists() or not any((tmp_path / "r").iterdir())
