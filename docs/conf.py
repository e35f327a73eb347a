"""Sphinx configuration of railsym's documentation (`make docs`, warnings as errors).

The pages are the Markdown files of docs/ (myst-parser), the API reference is generated
from the docstrings of every public name (autodoc, numpydoc), and numpydoc's validation
makes a public name without its Parameters, Returns or Examples a warning, so a build
with -W fails on it."""

from pathlib import Path

import railsym

# The top-level names load on first use (railsym.__getattr__): load them all, so that
# autodoc finds every name of railsym.__all__ on the module.
for _name in railsym.__all__:
    getattr(railsym, _name)

project = "railsym"
author = "railsym contributors"
release = version = railsym.__version__

extensions = ["sphinx.ext.autodoc", "numpydoc", "myst_parser"]
source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
exclude_patterns = ["_build"]
myst_heading_anchors = 3

autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the signature shows the names; the Parameters say the kinds
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# The sections every public name carries (a missing one fails the build under -W):
# PR01 a parameter not documented, PR02 one documented that is not there, RT01 no
# Returns, EX01 no Examples, SS01 no summary.
numpydoc_validation_checks = {"PR01", "PR02", "RT01", "EX01", "SS01"}
# A class's methods are shown with its page but held to no sections: the class's own
# docstring is the public name's.
numpydoc_validation_exclude = {r"\.[A-Z]\w*\.\w+$"}

html_theme = "pydata_sphinx_theme"
html_title = "railsym"
html_theme_options = {"navigation_depth": 2, "show_toc_level": 2, "header_links_before_dropdown": 3}
# The left column only where a page has pages below it (the API reference).
html_sidebars = {page.stem: [] for page in Path(__file__).parent.glob("*.md")}
html_show_sourcelink = False


def _skip_top_level_names(app, what, name, obj, skip, options):
    """A room's page leaves out the names railsym exports itself (they are documented
    once, on the top-level page, so that each has one anchor)."""
    module = getattr(app.env, "temp_data", {}).get("autodoc:module") or ""
    if module != "railsym" and name in railsym.__all__ and getattr(railsym, name) is obj:
        return True
    return skip


def setup(app):
    # The tutorial's profile file is a ```csv block (tests/docs/test_tutorial.py reads it by
    # that name); Pygments has no CSV lexer, so it is shown as text.
    from pygments.lexers.special import TextLexer
    from sphinx.highlighting import lexers

    lexers["csv"] = TextLexer()
    app.connect("autodoc-skip-member", _skip_top_level_names)
