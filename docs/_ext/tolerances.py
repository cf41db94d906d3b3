"""The ``tolerance-table`` directive: every tolerance constant of apo_sym, found in the code.

A *tolerance* is a named number that decides something numerically: a threshold
below or above which two things count as equal, in contact, penetrating or accepted,
or the step a computed value is rounded to before it is used.  The rule that finds
them reads the source of every module of ``apo_sym`` (nothing is imported) and takes
each module-level constant whose name

* contains ``TOLERANCE`` or ends in ``_TOL``, ``_EPS``, ``EPSILON``, ``_FLOOR`` or
  ``_GATE`` (thresholds), or ends in ``_RESOLUTION`` or ``_DENOMINATOR`` (rounding
  steps), or
* is one of :data:`ALSO` (thresholds whose names do not say so).

Its meaning is its ``#:`` comment (the one autodoc shows), and its unit is written
there: ``(unit: …)``, or a unit of :data:`UNITS` in parentheses, as in "holds to
this (inch)".  A small float constant that the rule misses is listed by
:func:`suspects`, so a tolerance under another name cannot slip past the table
(``tests/test_docs_tolerances.py`` checks both).

Only the standard library is used outside :func:`setup`, so the test runs without Sphinx.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

#: The package whose constants are listed.
PACKAGE = Path(__file__).resolve().parents[2] / "apo_sym"
#: Name patterns of tolerance constants (thresholds, then rounding steps).
NAME_RULE = re.compile(
    r"^_?[A-Z][A-Z0-9_]*(?:TOLERANCE[A-Z0-9_]*|_TOL|_EPS|EPSILON|_FLOOR|_GATE"
    r"|_RESOLUTION|_DENOMINATOR)$"
)
#: Tolerances whose names do not follow :data:`NAME_RULE`.
ALSO = frozenset({"DEPTH_SAMPLE_SPACING", "SPATIAL_BAND"})
#: Units recognised in parentheses in a comment, longest first ("(scene units²)").
UNITS = ("scene units²", "scene units", "data units", "inches", "inch", "mm", "radians", "degrees")
#: Non-integer constants below this in magnitude look like tolerances (the largest is 0.02).
SUSPECT_BELOW = 0.03

_EXPLICIT_UNIT = re.compile(r"\(unit:\s*((?:[^()]|\([^()]*\))*)\)")
_PARENTHESES = re.compile(r"\(([^()]*)\)")


@dataclass(frozen=True)
class Tolerance:
    """One tolerance constant as written in the source."""

    module: str  #: dotted name of the defining module
    name: str
    value: str  #: the source text of the value, e.g. ``1e-9`` or ``Decimal("0.01")``
    meaning: str  #: the ``#:`` comment, lines joined
    unit: str | None  #: from the comment; ``None`` when it states none
    public: bool  #: listed in its module's ``__all__`` (so it has a reference entry)


def unit_of(comment: str) -> str | None:
    """The unit a ``#:`` comment states: ``(unit: …)``, else a parenthesised unit."""
    if explicit := _EXPLICIT_UNIT.search(comment):
        return " ".join(explicit.group(1).split())
    for group in _PARENTHESES.finditer(comment):
        inner = group.group(1).strip()
        for unit in UNITS:
            if inner == unit or inner.startswith((unit + ",", unit + ";", unit + " ")):
                return unit
    return None


def _modules(package: Path):
    for path in sorted(package.rglob("*.py")):
        parts = path.relative_to(package.parent).with_suffix("").parts
        if parts[-1] == "__init__":
            parts = parts[:-1]
        yield ".".join(parts), path


def _assignments(tree: ast.Module):
    """``(name, node)`` for each module-level assignment to one name."""
    for node in tree.body:
        if isinstance(node, ast.Assign) and len(node.targets) == 1:
            target = node.targets[0]
        elif isinstance(node, ast.AnnAssign) and node.value is not None:
            target = node.target
        else:
            continue
        if isinstance(target, ast.Name):
            yield target.id, node


def _comment(lines: list[str], lineno: int) -> str:
    """The ``#:`` lines right above line *lineno* (1-based), as one paragraph."""
    found = []
    i = lineno - 2
    while i >= 0 and lines[i].lstrip().startswith("#:"):
        found.insert(0, lines[i].lstrip()[2:].strip())
        i -= 1
    return " ".join(found)


def _dunder_all(tree: ast.Module) -> set[str]:
    for name, node in _assignments(tree):
        if name == "__all__":
            try:
                return set(ast.literal_eval(node.value))
            except ValueError:
                return set()
    return set()


def is_tolerance_name(name: str) -> bool:
    return bool(NAME_RULE.match(name)) or name in ALSO


def collect(package: Path = PACKAGE) -> list[Tolerance]:
    """Every tolerance constant of *package*, by module name, in source order."""
    found = []
    for module, path in _modules(package):
        source = path.read_text(encoding="utf-8")
        tree = ast.parse(source)
        lines = source.splitlines()
        public = _dunder_all(tree)
        for name, node in _assignments(tree):
            if is_tolerance_name(name):
                comment = _comment(lines, node.lineno)
                value = ast.get_source_segment(source, node.value) or ""
                found.append(
                    Tolerance(module, name, value, comment, unit_of(comment), name in public)
                )
    return found


def _number(node: ast.expr) -> float | None:
    """The value of a number literal, ``-x``, ``Fraction(...)`` or ``Decimal("...")``."""
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
        if node.func.id in ("Fraction", "F", "Decimal") and not node.keywords:
            try:
                return float(Fraction(*(ast.literal_eval(a) for a in node.args)))
            except (ValueError, TypeError, ZeroDivisionError):
                return None
    try:
        value = ast.literal_eval(node)
    except ValueError:
        return None
    return float(value) if isinstance(value, int | float) and not isinstance(value, bool) else None


def suspects(package: Path = PACKAGE) -> list[str]:
    """Module-level constants that look like tolerances but that the rule misses.

    A non-integer constant of magnitude below :data:`SUSPECT_BELOW` (``1e-9``,
    ``Fraction(1, 1000)``) is a threshold far more often than not: name it by the
    rule, add it to :data:`ALSO`, or, if it is no tolerance, give it a larger unit.
    """
    found = []
    for module, path in _modules(package):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for name, node in _assignments(tree):
            if not name.lstrip("_").isupper() or is_tolerance_name(name):
                continue
            value = _number(node.value)
            if value is not None and value != int(value) and abs(value) < SUSPECT_BELOW:
                found.append(f"{module}.{name}")
    return found


def _cell(text: str) -> str:
    return " ".join(text.split()) or "—"


def table_lines(tolerances: list[Tolerance]) -> list[str]:
    """The reStructuredText of the table: constant, value, unit, meaning."""
    lines = [".. list-table::", "   :header-rows: 1", "   :widths: 26 12 12 50", ""]
    lines += ["   * - Constant", "     - Value", "     - Unit", "     - Meaning"]
    for tol in tolerances:
        full = f"{tol.module}.{tol.name}"
        name = f":data:`~{full}`" if tol.public else f"``{tol.name}``"
        lines += [f"   * - {name}", "", f"       ``{tol.module}``"]
        lines += [f"     - ``{_cell(tol.value)}``", f"     - {_cell(tol.unit or '')}"]
        lines += [f"     - {_cell(tol.meaning)}"]
    return [*lines, ""]


def setup(app):
    from docutils import nodes
    from docutils.statemachine import StringList
    from sphinx.util.docutils import SphinxDirective

    class ToleranceTable(SphinxDirective):
        """Render :func:`collect` as one table."""

        def run(self) -> list[nodes.Node]:
            from apiref import FLOW_ORDER  # the subpackages in data-flow order

            def layer(tol: Tolerance) -> int:
                part = tol.module.split(".")[1]
                return FLOW_ORDER.index(part) if part in FLOW_ORDER else len(FLOW_ORDER)

            tolerances = sorted(collect(), key=layer)  # stable: source order within
            for path in {PACKAGE / Path(*t.module.split(".")[1:]) for t in tolerances}:
                for candidate in (path.with_suffix(".py"), path / "__init__.py"):
                    if candidate.exists():
                        self.env.note_dependency(str(candidate))
            container = nodes.section()
            container.document = self.state.document
            source = StringList(table_lines(tolerances), source="apo_sym (tolerance constants)")
            self.state.nested_parse(source, 0, container)
            return container.children

    app.add_directive("tolerance-table", ToleranceTable)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
