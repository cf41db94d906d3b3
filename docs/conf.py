"""Sphinx configuration of the apo_sym documentation (built by ``scripts/docs``)."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import apo_sym

sys.path.insert(0, str(Path(__file__).parent / "_ext"))
# command-output runs ``apo-sym``: the one installed beside this interpreter.
os.environ["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}"

project = "apo_sym"
author = "apo_sym developers"
copyright = "the apo_sym developers, GPL-3.0-or-later"
release = version = apo_sym.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax copied into _static/mathjax: math renders offline
    "numpydoc",
    "myst_parser",
    "sphinxcontrib.programoutput",  # command-output: CLI examples run at build time
    "matplotlib.sphinxext.plot_directive",  # plot: drawings made at build time
    "apiref",  # docs/_ext/apiref.py: the API and CLI reference, generated from __all__
    "sceneschema",  # docs/_ext/sceneschema.py: the scene-file reference, from SCENE_SCHEMA
    "tolerances",  # docs/_ext/tolerances.py: the table of every tolerance constant
    "selfcontained",  # docs/_ext/selfcontained.py: fails on any load from outside the site
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build"]
root_doc = "index"
nitpicky = True

# --- API reference ---------------------------------------------------------------------
autosummary_generate = False  # the pages are written by apiref, autosummary only tabulates
autodoc_typehints = "signature"
autodoc_typehints_format = "short"
autodoc_member_order = "bysource"
autodoc_preserve_defaults = True
numpydoc_show_class_members = False  # autodoc's :members: lists them, once
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()

# The build is offline (no intersphinx inventories), so names from the standard
# library and third-party packages in signatures cannot be linked; only those are
# exempt from the nitpicky check, every apo_sym name must resolve.
nitpick_ignore_regex = [
    (r"py:.*", r"(collections\.abc|typing|fractions|decimal|numbers|enum|argparse|pathlib)\..*"),
    (r"py:.*", r"(sympy|sp|numpy|np|networkx|nx|shapely|matplotlib|cdd)(\..*)?"),
    (r"py:class", r"(Fraction|Iterable|Sequence|Mapping|Callable|Iterator|Any|Path)"),
    (r"py:class", r"(optional|default.*|array_like|ndarray|Matrix|Expr|Axes|Figure)"),
    (r"py:class", r"apo_sym(\.\w+)*\.[A-Z]"),  # type variables (one capital) have no entry
]

# --- Command output (run from the repository root, so paths read as in a shell there) ---
programoutput_prompt_template = "$ {command}\n{output}"

# --- Drawings made at build time -------------------------------------------------------
plot_formats = [("png", 110)]
plot_html_show_formats = False
plot_html_show_source_link = False

# --- Markdown (proofs/REPORT.md and the other generated reports are included as is) --
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3

# --- HTML -------------------------------------------------------------------------------
# The scientific-Python theme (numpy, scipy, networkx): code blocks and tables scroll
# inside themselves, so a long doctest line never makes the page scroll sideways.
# Everything it loads ships with it (no web fonts, no CDN); docs/_ext/selfcontained.py
# and docs/_ext/pagecheck.py check that.  One sidebar (this page's sections, then the
# site) leaves the text column up to 60em wide, room for the wide tables.
html_theme = "pydata_sphinx_theme"
html_title = f"apo_sym {release}"
templates_path = ["_ext/templates"]
html_sidebars = {"**": ["page-toc.html", "site-nav.html"]}
html_theme_options = {
    "header_links_before_dropdown": 4,
    "navbar_end": ["theme-switcher"],
    "secondary_sidebar_items": [],
    "primary_sidebar_end": [],
    "show_toc_level": 2,
    "navigation_with_keys": False,
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version", "theme-version"],
}
html_context = {"default_mode": "light"}  # the figures are drawn on white
html_static_path: list[str] = []
