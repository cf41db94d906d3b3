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
html_theme = "alabaster"
html_title = f"apo_sym {release}"
html_theme_options = {
    "description": "Contact states by polyhedral convex cones, and Assembly Plan from Observation",
    "fixed_sidebar": True,
    "page_width": "1100px",
    "sidebar_width": "240px",
}
html_static_path: list[str] = []
