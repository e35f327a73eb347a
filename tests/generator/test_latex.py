"""The LaTeX equations (generator/latex.py, generated/*.tex): every generated file compiles
with pdflatex and no line runs off the page, model text prints as written, and what the
document prints adds up to the energies and matrices the generator derived.

"Off the page" here means beyond the text block by more than OVERFULL_TOLERANCE: the
18 mm margins are part of the page's design, a formula reaching into them already reads
as not fitting, and a line past the margin is past the paper's edge. The tolerance only
absorbs TeX's rounding. Overfull \\vbox (a table row or display taller than the page)
counts the same way.
"""

import re
import shutil
import subprocess

import pytest
import sympy as sp
from conftest import ROOT, derivation

from generator import latex
from generator.blocks import SPEED

PDFLATEX = shutil.which("pdflatex")
needs_pdflatex = pytest.mark.skipif(
    PDFLATEX is None,
    reason="pdflatex is not installed (Debian: apt-get install --no-install-recommends "
    "texlive-latex-base, as .ci/run does)",
)
OVERFULL_TOLERANCE = 1.0  # pt
GENERATED_TEX = sorted((ROOT / "generated").glob("*.tex"))
_OVERFULL = re.compile(r"^Overfull \\[hv]box \((\d+(?:\.\d+)?)pt too \w+\) (.*)$", re.M)


def compile_latex(folder, name, text):
    """(pdflatex's exit status, its log) for `text`, compiled twice as a reader would:
    longtable settles its column widths on the second run."""
    (folder / f"{name}.tex").write_text(text)
    for _ in range(2):
        run = subprocess.run(
            [PDFLATEX, "-interaction=nonstopmode", "-halt-on-error", f"{name}.tex"],
            cwd=folder,
            capture_output=True,
            timeout=300,
        )
    log = (folder / f"{name}.log").read_text(errors="replace")
    return run.returncode, log


def problems(returncode, log):
    """The LaTeX errors and the boxes beyond the page in a log, one line each."""
    errors = [line for line in log.splitlines() if line.startswith("!")]
    if returncode and not errors:
        errors = [f"pdflatex exit status {returncode}"]
    overfull = [
        f"overfull by {amount} pt {where}"
        for amount, where in _OVERFULL.findall(log)
        if float(amount) > OVERFULL_TOLERANCE
    ]
    return errors + overfull


@pytest.mark.slow
@needs_pdflatex
@pytest.mark.parametrize("path", GENERATED_TEX, ids=lambda p: p.stem)
def test_generated_equations_compile_within_the_page(tmp_path, path):
    returncode, log = compile_latex(tmp_path, path.stem, path.read_text())
    assert not problems(returncode, log), "\n".join(problems(returncode, log)[:10])
    assert re.search(r"Output written on .*\(\d+ pages?", log)


def test_every_model_has_its_equations():
    assert [p.stem for p in GENERATED_TEX] == sorted(
        p.stem for p in (ROOT / "generated").glob("*.json")
    )


SPECIALS = "&%$#_{}~^\\"
ESCAPE_SEQUENCE = re.compile(r"\\(?:textbackslash|textasciitilde|textasciicircum)\{\}|\\[&%$#_{}]")


def test_escaping_replaces_each_special_and_nothing_else():
    text = r"Garg & Dukkipati, 100% of $5 #3: a_b {x} ~y ^z back\slash"
    escaped = latex.escape(text)
    assert ESCAPE_SEQUENCE.sub("", escaped) == "".join(c for c in text if c not in SPECIALS)
    assert len(ESCAPE_SEQUENCE.findall(escaped)) == sum(c in SPECIALS for c in text)


@needs_pdflatex
def test_text_from_a_model_prints_as_written(tmp_path):
    """The ten LaTeX specials where a model's text goes: a paragraph, a table cell (where
    an unescaped & was a column break) and a typewriter name; units as typeset."""
    text = r"Garg & Dukkipati, 100% of $5 #3: a_b {x} ~y ^z back\slash"
    document = "\n".join(
        [
            r"\documentclass{article}",
            r"\usepackage{longtable}",
            r"\newcommand{\name}{\texttt}",
            r"\newcommand{\us}{\char95\relax}",
            r"\begin{document}",
            latex.escape(text),
            r"\begin{longtable}{lp{8cm}}",
            rf"{latex.name('car_body.roll')} & {latex.escape(text)} \\",
            rf"{latex.unit('N*s/m')} & {latex.unit('kg*m^2')} \\",
            r"\end{longtable}",
            r"\end{document}",
        ]
    )
    returncode, log = compile_latex(tmp_path, "specials", document)
    assert not problems(returncode, log), problems(returncode, log)
    if shutil.which("pdftotext"):  # poppler-utils: optional, for the text as printed
        printed = subprocess.run(
            ["pdftotext", "specials.pdf", "-"], cwd=tmp_path, capture_output=True, text=True
        ).stdout
        assert "Garg & Dukkipati, 100% of $5 #3" in printed and "car_body.roll" in printed


def reconstructed(items):
    return sp.Add(*(item.value for item in items))


def check_printed_sums(d):
    """What each section prints, as the SymPy values its pieces carry, equals what was
    derived: every energy, every creep force, every equation row and matrix entry."""
    from generator.emit import all_input_terms

    printer = latex.Printer(d)
    forces = dict(d.preloads)
    derived = [e for e in d.energies if e.expr != 0]
    printed = [items for _, rows in latex.energies(printer, d) for _, items in rows]
    assert len(printed) == len(derived)
    for energy, items in zip(derived, printed, strict=True):
        force = forces.get(energy.element.removesuffix(".preload"), 0)
        value = reconstructed(items).subs(latex.T0, force)
        assert sp.expand(value - energy.expr) == 0, energy.element
    for (contact, rows), (_, _, force) in zip(
        latex.creep_forces(printer, d), d.creep_forces, strict=True
    ):
        nonzero = [f for f in force if f != 0]
        for (_, items), f in zip(rows, nonzero, strict=True):
            assert sp.expand(reconstructed(items) - f) == 0, contact
    coords = d.coordinates
    multiplied = {"M": printer.accelerations, "C": [c.qd for c in coords]}
    multiplied["K"] = [c.q for c in coords]
    inputs = printer.inputs + printer.curve_inputs  # the track's, then the curve's
    multiplied["F_displacement"] = [x for x, _ in inputs]
    multiplied["F_velocity"] = [r for _, r in inputs]

    def row(terms, i):
        return sum(
            SPEED**t.power * e * multiplied[t.matrix][j]
            for t in terms
            for (k, j), e in t.entries.items()
            if k == i
        )

    for c, left, right in latex.equations(printer, d):
        assert sp.expand(reconstructed(left) - row(d.terms, c.index)) == 0, c.name
        assert sp.expand(reconstructed(right) - row(all_input_terms(d), c.index)) == 0, c.name
    for key, parts in latex.entry_parts(d.terms).items():
        value = reconstructed(printer.entry(parts, budget=100.0))  # narrow: many expanded
        assert sp.expand(value - sum(SPEED**p * e for p, e in parts)) == 0, key


def test_printed_sums_are_the_derived_equations():
    check_printed_sums(derivation("wheelset_knife_edge"))


@pytest.mark.slow
def test_printed_sums_are_the_derived_equations_with_preloads_and_inputs():
    d = derivation("manchester1")
    assert d.preloads and d.inputs
    check_printed_sums(d)


@pytest.mark.slow
@needs_pdflatex
def test_estimated_widths_leave_the_margin_the_layout_assumes(tmp_path):
    """Lines are packed to the text width over WIDTH_MARGIN: every printed term of a
    31-DoF model, measured by pdflatex, is at most WIDTH_MARGIN times its estimate."""
    d = derivation("manchester1")
    printer = latex.Printer(d)
    items = [i for _, rows in latex.energies(printer, d) for _, x in rows for i in x]
    items += [i for _, left, right in latex.equations(printer, d) for i in left + right]
    tokens = {t.tex: t.width for t in printer.tokens(items)}
    measured = [
        rf"\setbox0\hbox{{$\displaystyle {{}} {tex}$}}\typeout{{W{k} \the\wd0}}"
        for k, tex in enumerate(tokens)
    ]
    document = "\n".join(
        [r"\documentclass[10pt]{article}", r"\usepackage{amsmath}", r"\begin{document}"]
        + measured
        + [r"\end{document}"]
    )
    returncode, log = compile_latex(tmp_path, "widths", document)
    assert not problems(returncode, log)
    real = dict(re.findall(r"^W(\d+) (\d+(?:\.\d+)?)pt", log, re.M))
    assert len(real) == len(tokens)
    ratios = [float(real[str(k)]) / est for k, est in enumerate(tokens.values())]
    assert max(ratios) <= latex.WIDTH_MARGIN, max(ratios)
