"""The generated table of tolerances (docs/developing.rst) lists every tolerance of apo_sym.

The rule that finds them, and the table, are ``docs/_ext/tolerances.py``; it uses only
the standard library, so this runs without the docs extra.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _load_extension():
    path = ROOT / "docs" / "_ext" / "tolerances.py"
    spec = importlib.util.spec_from_file_location("docs_tolerances", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up by name
    spec.loader.exec_module(module)
    return module


tolerances = _load_extension()
FOUND = tolerances.collect()


def test_the_rule_finds_the_tolerances_of_every_layer():
    names = {t.name for t in FOUND}
    # one per part of the package that decides with floats, so a broken rule shows
    for name in (
        "DEFAULT_TOLERANCE",  # core.numeric
        "SNAP_TOLERANCE",  # modes.matrix
        "CONTACT_DISTANCE_TOLERANCE",  # geometry.scene
        "LOCALISATION_TOLERANCE",  # apo.localisation
        "STEPPER_RESOLUTION",  # robot.program
        "DEPTH_SAMPLE_SPACING",  # named otherwise: listed in ALSO
    ):
        assert name in names
    assert len(FOUND) >= 25


@pytest.mark.parametrize("tol", FOUND, ids=lambda t: t.name)
def test_every_tolerance_has_a_meaning_and_a_unit(tol):
    assert tol.meaning, f"{tol.module}.{tol.name} has no #: comment"
    assert tol.unit, (
        f"{tol.module}.{tol.name}: its #: comment states no unit; write '(unit: ...)' "
        f"or one of {tolerances.UNITS} in parentheses"
    )


def test_the_table_has_a_row_per_tolerance_with_its_meaning_and_unit():
    text = "\n".join(tolerances.table_lines(FOUND))
    for tol in FOUND:
        assert tol.name in text and tol.module in text
        assert " ".join(tol.meaning.split()) in text
        assert f"     - {tol.unit}" in text


def test_the_developing_page_shows_the_table():
    page = (ROOT / "docs" / "developing.rst").read_text(encoding="utf-8")
    assert "\n.. tolerance-table::\n" in page


def test_no_tolerance_hides_under_another_name():
    assert tolerances.suspects() == [], (
        "small float constants the tolerance rule misses: name them *_TOLERANCE (or add "
        "them to ALSO in docs/_ext/tolerances.py) so the table lists them"
    )


def test_suspects_and_units_are_recognised(tmp_path):
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "__init__.py").write_text(
        "#: A gap (unit: mm).\nGAP_TOLERANCE = 0.1\n"
        "#: Something small.\nWOBBLE = 1e-7\n"
        "#: A count, not a tolerance.\nLIMIT = 3\n",
        encoding="utf-8",
    )
    (found,) = tolerances.collect(package)
    assert (found.name, found.unit, found.value) == ("GAP_TOLERANCE", "mm", "0.1")
    assert tolerances.suspects(package) == ["pkg.WOBBLE"]
    assert tolerances.unit_of("holds to this (inch): geometry") == "inch"
    assert tolerances.unit_of("differ by less than this (radians, about 0.06°)") == "radians"
    assert tolerances.unit_of("overlap area (scene units²) above") == "scene units²"
    assert tolerances.unit_of("a tolerance (about 1e-6)") is None
