"""The package layout: one-way imports between subpackages, read from the source.

Every ``import`` statement of the package is parsed (those inside functions too, so a
deferred import cannot hide an upward edge) and checked against the layer map below,
the one drawn in ``docs/overview.rst``.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

import apo_sym

PACKAGE = Path(apo_sym.__file__).resolve().parent

#: What each part of the package may import from the package (besides itself).
ALLOWED = {
    "errors": set(),
    "exact": {"errors"},
    "linalg": {"errors"},  # exact products, ranks, primitive vectors: the bottom layer's
    "_io": {"errors"},  # bounded reading and atomic writing, beside exact at the bottom
    "core": {"errors", "exact", "linalg", "_io"},  # _io: bounded reading of configuration files
    "modes": {"errors", "exact", "linalg", "_io", "core"},  # _io: the readers' path check
    "spatial": {"errors", "exact", "linalg", "_io", "core", "modes"},
    "proofs": {"errors", "exact", "linalg", "_io", "core"},
    "geometry": {"errors", "exact", "linalg", "core"},
    "solids": {"errors", "exact", "linalg", "_io", "core", "spatial"},  # 3-D geometry
    "robot": {"errors", "exact", "linalg"},
    "transitions": {"errors", "exact", "linalg", "_io", "core", "spatial", "geometry", "solids"},
    "apo": {"errors", "exact", "linalg", "_io", "core", "geometry", "solids", "transitions",
            "robot"},
    "apo3d": {"errors", "exact", "linalg", "_io", "core", "spatial", "geometry", "solids",
              "transitions", "apo", "robot"},  # the spatial planner, on the planar one's files
    # physics: the program run in MuJoCo; above the planners and the program model
    "physics": {"errors", "exact", "linalg", "_io", "core", "spatial", "geometry", "solids",
                "transitions", "apo", "apo3d", "robot"},
    "viz": {"errors", "exact", "linalg", "_io", "core", "modes", "spatial", "proofs", "geometry",
            "solids", "transitions", "apo", "apo3d", "robot", "physics"},
    "cli": {"errors", "exact", "linalg", "_io", "core", "modes", "spatial", "proofs", "geometry",
            "solids", "transitions", "apo", "apo3d", "robot", "physics", "viz"},
}  # fmt: skip

#: Third-party packages a part must not import (MuJoCo: every part but physics).
FORBIDDEN = {
    "core": {"shapely", "networkx", "matplotlib"},
    **{part: {"matplotlib"} for part in ALLOWED if part not in {"viz", "cli"}},
}
FORBIDDEN = {
    part: FORBIDDEN.get(part, set()) | (set() if part == "physics" else {"mujoco"})
    for part in ALLOWED
}


def _part(path: Path) -> str:
    rel = path.relative_to(PACKAGE)
    return rel.parts[0].removesuffix(".py") if len(rel.parts) > 1 else rel.stem


def _imports(path: Path) -> list[tuple[str, int]]:
    """Absolute module names imported by *path* (relative imports resolved)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    package = list(rel.parts[:-1])  # the package a relative import starts from
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out += [(alias.name, node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                name = ".".join([*base, node.module] if node.module else base)
            else:
                name = node.module or ""
            out.append((name, node.lineno))
            if name == "apo_sym":  # `from apo_sym import core`: each name may be a part
                out += [(f"apo_sym.{alias.name}", node.lineno) for alias in node.names]
    return out


def _edges():
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.name == "__main__.py" or path == PACKAGE / "__init__.py":
            continue
        for name, line in _imports(path):
            yield _part(path), name, f"{path.relative_to(PACKAGE.parent)}:{line}"


def test_every_part_is_in_the_layer_map():
    parts = {_part(p) for p in PACKAGE.rglob("*.py") if p.name != "__main__.py"} - {"__init__"}
    assert parts <= set(ALLOWED), f"add {sorted(parts - set(ALLOWED))} to ALLOWED"


def test_imports_flow_one_way():
    upward = []
    for part, name, where in _edges():
        if not name.startswith("apo_sym."):
            continue
        target = name.split(".")[1]
        if target != part and target not in ALLOWED[part]:
            upward.append(f"{where}: {part} imports {name}")
    assert not upward, "\n".join(upward)


def test_forbidden_third_party_imports():
    bad = [
        f"{where}: {part} imports {name}"
        for part, name, where in _edges()
        if name.split(".")[0] in FORBIDDEN.get(part, set())
    ]
    assert not bad, "\n".join(bad)


def test_nothing_imports_the_command_line():
    bad = [f"{where}: {name}" for part, name, where in _edges() if part != "cli" and
           name.startswith("apo_sym.cli")]  # fmt: skip
    assert not bad, "\n".join(bad)


@pytest.mark.parametrize("module", ["apo_sym"])
def test_import_is_cheap(module):
    """``import apo_sym`` loads none of the heavy dependencies."""
    heavy = ["sympy", "shapely", "networkx", "matplotlib", "jsonschema", "yaml", "numpy", "cdd"]
    heavy.append("mujoco")
    code = f"import sys, {module}; print(' '.join(m for m in {heavy!r} if m in sys.modules))"
    loaded = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.split()
    assert loaded == []


def test_top_level_namespace_is_small_and_resolves():
    names = [n for n in apo_sym.__all__ if n != "__version__"]
    assert 15 <= len(names) <= 32
    for name in names:
        assert getattr(apo_sym, name) is not None
    assert set(dir(apo_sym)) >= set(apo_sym.__all__)
    with pytest.raises(AttributeError):
        apo_sym.open_  # noqa: B018 - generic names live in their subpackage


#: Every subpackage, from the source tree (so a new one is checked without listing it).
SUBPACKAGES = sorted(p.parent.name for p in PACKAGE.glob("*/__init__.py"))

#: Names a subpackage re-exports beyond its modules' ``__all__``, and why.
SUPERSETS = {
    # apo_sym.linalg's, kept importable from core (their home before linalg existed)
    "core": {"primitive", "rank"},
}


def _public_modules(sub: str) -> list:
    """The public modules of a subpackage; the command line's sub-command modules (those
    with ``register``) are parts of the command, not of the API, and are left out."""
    import importlib
    import pkgutil

    package = importlib.import_module(f"apo_sym.{sub}")
    modules = []
    for info in pkgutil.iter_modules(package.__path__):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{package.__name__}.{info.name}")
        if sub == "cli" and hasattr(module, "register"):
            continue
        modules.append(module)
    return modules


@pytest.mark.parametrize("sub", SUBPACKAGES)
def test_subpackage_all_is_explicit_and_importable(sub):
    import importlib

    module = importlib.import_module(f"apo_sym.{sub}")
    assert len(set(module.__all__)) == len(module.__all__)
    for name in module.__all__:
        assert hasattr(module, name), f"apo_sym.{sub}.{name}"


@pytest.mark.parametrize("sub", SUBPACKAGES)
def test_subpackage_all_is_its_modules_all(sub):
    """A subpackage re-exports exactly its public modules' names (the same objects)."""
    import importlib

    package = importlib.import_module(f"apo_sym.{sub}")
    names: set[str] = set()
    for module in _public_modules(sub):
        assert hasattr(module, "__all__"), f"{module.__name__} has no __all__"
        names |= set(module.__all__)
        for name in set(module.__all__) & set(package.__all__):
            assert getattr(package, name) is getattr(module, name), f"{sub}.{name}"
    extra = SUPERSETS.get(sub, set())
    assert set(package.__all__) - extra == names, (
        f"missing {sorted(names - set(package.__all__))}, "
        f"undocumented {sorted(set(package.__all__) - extra - names)}"
    )


def test_core_keeps_the_linear_algebra_it_exported():
    from apo_sym import core, linalg

    assert core.primitive is linalg.primitive and core.rank is linalg.rank


def test_lazy_top_level_names_are_typed():
    """The ``TYPE_CHECKING`` block of ``apo_sym/__init__.py`` imports each lazy name
    from the subpackage it is loaded from, as an explicit re-export."""
    tree = ast.parse((PACKAGE / "__init__.py").read_text(encoding="utf-8"))
    block = next(
        n for n in tree.body if isinstance(n, ast.If) and ast.unparse(n.test) == "TYPE_CHECKING"
    )
    typed = {}
    for node in block.body:
        assert isinstance(node, ast.ImportFrom) and node.level == 1
        for alias in node.names:
            assert alias.asname == alias.name, f"{alias.name}: import it as {alias.name}"
            typed[alias.name] = node.module
    assert typed == apo_sym._LAZY


def test_the_package_ships_its_types():
    import tomllib

    assert (PACKAGE / "py.typed").is_file()
    config = tomllib.loads((PACKAGE.parent / "pyproject.toml").read_text(encoding="utf-8"))
    data = config["tool"]["setuptools"]["package-data"]["apo_sym"]
    assert "py.typed" in data
    assert all((PACKAGE / d).is_file() for d in data)
