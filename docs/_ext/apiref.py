"""Generate the API and command-line reference from the code itself.

At ``builder-inited`` this writes ``docs/api/generated/`` (``.inc`` files are
fragments included by checked-in pages, not pages of their own):

* ``modules.inc`` — a toctree with one page per subpackage, in data-flow order;
* ``<subpackage>.rst`` — the subpackage's docstring and, module by module, an
  autodoc entry for every name in its ``__all__``, under the module that defines
  it (so ``#:`` comments and references inside the module resolve);
* ``summary.inc`` — an autosummary table of ``apo_sym.__all__``;
* ``cli.inc`` — the ``--help`` text of ``apo-sym`` and of every sub-command;
* ``table1.inc`` — Table 1 as a table, from :data:`apo_sym.STATE_TABLE`;
* ``benchmark.inc`` and ``agreement.inc`` — the tables of the recorded runs of
  ``benchmarks/classify.py`` and ``benchmarks/agreement.py`` (``docs/data/``).

A reference to a re-exported public name, ``apo_sym.<name>`` (or plain ``<name>``),
is resolved to the entry in its module by a ``missing-reference`` handler.

Nothing here lists a module or a name by hand, so a module another branch adds
(with an ``__all__``) appears in the reference without touching the docs.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import importlib
import inspect
import json
import os
import pkgutil
import sys
import types
import typing
from enum import Enum
from pathlib import Path

from sphinx.pycode import ModuleAnalyzer, PycodeError

#: The parts of the package in the order data flows through it; others follow alphabetically.
FLOW_ORDER = (
    "errors",
    "exact",
    "linalg",
    "core",
    "modes",
    "spatial",
    "proofs",
    "geometry",
    "solids",
    "transitions",
    "apo",
    "robot",
    "physics",
    "viz",
    "cli",
)

#: Width of the generated ``--help`` text, fixed so the page does not depend on the terminal.
HELP_COLUMNS = "88"


def public_parts(package) -> list:
    """The subpackages and top-level modules of *package* that declare ``__all__``."""
    found = []
    for info in pkgutil.iter_modules(package.__path__):
        if info.name.startswith("_"):
            continue  # __main__ would run the command line; private modules stay private
        module = importlib.import_module(f"{package.__name__}.{info.name}")
        if hasattr(module, "__all__"):
            found.append(module)

    def key(module):
        short = module.__name__.rsplit(".", 1)[-1]
        rank = FLOW_ORDER.index(short) if short in FLOW_ORDER else len(FLOW_ORDER)
        return rank, short

    return sorted(found, key=key)


def part_modules(part) -> list:
    """The modules of a subpackage: those its ``__init__`` imports, in that order, then the rest."""
    if not hasattr(part, "__path__"):
        return [part]
    source = Path(part.__file__).read_text(encoding="utf-8")
    body = ast.parse(source).body  # its own modules: `from .x import` (not `from ..linalg`)
    order = [n.module for n in body if isinstance(n, ast.ImportFrom) and n.level == 1]
    # then the public modules the package does not import (kept out of its import cost)
    order += sorted(info.name for info in pkgutil.iter_modules(part.__path__))
    modules = []
    for name in order:
        if name and not name.startswith("_"):
            module = importlib.import_module(f"{part.__name__}.{name}")
            if hasattr(module, "__all__") and module not in modules:
                modules.append(module)
    return modules


def _is_alias(obj) -> bool:
    """A type alias such as ``tuple[Fraction, ...]`` (which ``inspect.isclass`` accepts)."""
    return (
        isinstance(obj, types.GenericAlias | types.UnionType) or typing.get_origin(obj) is not None
    )


def _directive(obj) -> tuple[str, list[str]]:
    if inspect.isclass(obj) and issubclass(obj, BaseException):
        return "autoexception", [":show-inheritance:"]
    if inspect.isclass(obj) and issubclass(obj, Enum):
        return "autoclass", [":members:", ":undoc-members:", ":member-order: bysource"]
    if inspect.isclass(obj) and dataclasses.is_dataclass(obj):  # fields: one target each
        return "autoclass", [":members:", ":undoc-members:", ":member-order: bysource"]
    if inspect.isclass(obj):
        return "autoclass", [":members:", ":member-order: bysource"]
    if inspect.isfunction(obj) or inspect.isbuiltin(obj):
        return "autofunction", []
    return "autodata", []


def _heading(text: str, char: str) -> list[str]:
    return [text, char * len(text), ""]


def public_aliases(parts) -> dict[str, str]:
    """``{public name: documented full name}``: every name is documented where defined."""
    aliases: dict[str, str] = {}
    for part in parts:
        for module in part_modules(part):
            for attr in module.__all__:
                obj = getattr(module, attr)
                defined_in = getattr(obj, "__module__", None)
                if defined_in != module.__name__ and defined_in in sys.modules:
                    home = sys.modules[defined_in]
                    private = any(p.startswith("_") for p in defined_in.split("."))
                    if attr in getattr(home, "__all__", ()) and not private:
                        continue  # re-exported: documented by its (public) definer
                aliases.setdefault(attr, f"{module.__name__}.{attr}")
    return aliases


def _entries(module, aliases: dict[str, str]) -> list[str]:
    lines = []
    for attr in module.__all__:
        full = f"{module.__name__}.{attr}"
        if aliases.get(attr) != full:
            continue  # defined (and documented) elsewhere, re-exported here
        obj = getattr(module, attr)
        if _is_alias(obj):  # autodoc cannot format a generic alias: state it plainly
            lines += [f".. py:data:: {attr}", "", f"   Type alias of ``{obj!r}``.", ""]
            continue
        directive, options = _directive(obj)
        lines += [f".. {directive}:: {full}", *(f"   {o}" for o in options), ""]
    return lines


def part_page(part, aliases: dict[str, str]) -> str:
    """The reference page of one subpackage (or top-level module): each module's names."""
    name = part.__name__
    lines = [f".. This file is generated by docs/_ext/apiref.py from {name}.__all__.", ""]
    lines += _heading(f"``{name}``", "=")
    lines += [f".. automodule:: {name}", "   :no-members:", ""]
    modules = part_modules(part)
    if modules == [part]:
        return "\n".join(lines + _entries(part, aliases))
    lines += [f"Import every name below from ``{name}``.", ""]
    for module in modules:
        lines += _heading(f"``{module.__name__}``", "-")
        lines += [f".. automodule:: {module.__name__}", "   :no-members:", ""]
        if not set(module.__all__) & set(part.__all__):
            lines += [f"Not re-exported by ``{name}``: import from ``{module.__name__}``.", ""]
        lines += _entries(module, aliases)
    return "\n".join(lines)


def summary_page(package, documented: dict[str, str]) -> str:
    """An autosummary table of everything ``apo_sym`` exports (type aliases listed after it)."""
    names = sorted(package.__all__, key=str.lower)
    aliases = [n for n in names if _is_alias(getattr(package, n))]
    lines = [".. This file is generated by docs/_ext/apiref.py from apo_sym.__all__.", ""]
    lines += [f".. currentmodule:: {package.__name__}", ""]
    lines += [".. autosummary::", "   :nosignatures:", ""]
    # Named by defining module (relative to apo_sym), so ``#:`` comments are found.
    prefix = package.__name__ + "."
    lines += [
        f"   ~{documented[name].removeprefix(prefix)}" for name in names if name not in aliases
    ]
    if aliases:  # autosummary mistakes generic aliases for classes
        lines += ["", "Type aliases: " + ", ".join(f":data:`{n}`" for n in aliases) + "."]
    return "\n".join(lines) + "\n"


def modules_toctree(parts) -> str:
    # Included from api/index.rst, so the entries are relative to api/.
    lines = [".. toctree::", "   :maxdepth: 2", ""]
    lines += [f"   generated/{m.__name__}" for m in parts]
    return "\n".join(lines) + "\n"


def cli_page(cli) -> str:
    """``apo-sym --help`` and the help of every sub-command, as generated by argparse."""
    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = HELP_COLUMNS
    try:
        parser = cli.build_parser()
        (sub,) = (a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
        sections = [("apo-sym", parser.format_help())]
        sections += [(f"apo-sym {n}", p.format_help()) for n, p in sorted(sub.choices.items())]
    finally:
        if old is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = old
    lines = [".. This file is generated by docs/_ext/apiref.py from apo_sym.cli.main.", ""]
    for title, text in sections:
        lines += _heading(f"``{title}``", "-")
        lines += [".. code-block:: text", ""]
        lines += [f"   {line}".rstrip() for line in text.rstrip().splitlines()]
        lines += [""]
    return "\n".join(lines)


def table1_page(states) -> str:
    """Table 1 (rank and face dimensions of the 18 states) from ``STATE_TABLE``."""

    def dims(values) -> str:
        return ", ".join(map(str, values))

    lines = [".. This file is generated by docs/_ext/apiref.py from apo_sym.STATE_TABLE.", ""]
    lines += [".. list-table::", "   :header-rows: 1", "   :widths: 8 8 8 14 14 48", ""]
    header = ["state", "rank", "d = 3 − r", "faces of A*", "faces of A* ∩ T", "in words"]
    lines += ["   * - " + header[0], *(f"     - {h}" for h in header[1:])]
    for state, info in states.STATE_TABLE.items():
        cells = [
            str(info.rank),
            str(info.lineality_dim),
            dims(info.astar_face_dims),
            dims(info.t_face_dims),
            info.description,
        ]
        lines += [f"   * - **{state.value}**", *(f"     - {c}" for c in cells)]
    return "\n".join(lines) + "\n"


#: The recorded output of ``benchmarks/classify.py``, relative to the docs source.
BENCHMARK_RECORD = Path("data") / "benchmark-classify.json"
#: The recorded output of ``benchmarks/agreement.py``, relative to the docs source.
AGREEMENT_RECORD = Path("data") / "agreement.json"


def benchmark_page(record: dict) -> str:
    """Configurations per second and ratios per number of contacts, from the JSON record."""
    rate = record["configs_per_second"]
    ratios = record["ratios"]
    header = [
        "m",
        "numeric",
        "exact",
        "cdd, one DD",
        "cdd, state",
        "exact / cdd",
        "numeric / exact",
    ]
    lines = [f".. This file is generated by docs/_ext/apiref.py from {BENCHMARK_RECORD}.", ""]
    lines += [".. list-table::", "   :header-rows: 1", "   :align: right", ""]
    lines += ["   * - " + header[0], *(f"     - {h}" for h in header[1:])]
    for m in sorted(rate, key=int):
        r, q = rate[m], ratios[m]
        cells = [f"{r['numeric']:,}", f"{r['exact']:,}", f"{r['cdd_one_dd']:,}"]
        cells += [f"{r['cdd_state']:,}", f"{q['exact_over_cdd_one_dd']:.1f}×"]
        cells += [f"{q['numeric_over_exact']:.0f}×"]
        lines += [f"   * - {m}", *(f"     - {c}" for c in cells)]
    return "\n".join(lines) + "\n"


def agreement_page(record: dict) -> str:
    """Per sample: configurations, agreement, states seen, exact fallbacks."""
    header = ["sample", "configurations", "agree", "agreement", "states seen", "exact fallback"]
    lines = [f".. This file is generated by docs/_ext/apiref.py from {AGREEMENT_RECORD}.", ""]
    lines += [".. list-table::", "   :header-rows: 1", ""]
    lines += ["   * - " + header[0], *(f"     - {h}" for h in header[1:])]
    rows = [(name, s) for name, s in record["samples"].items()]
    rows.append(("total", {**record["total"], "states": range(record["total"]["states_seen"])}))
    for name, sample in rows:
        n, agree = sample["configurations"], sample["agree"]
        cells = [f"{n:,}", f"{agree:,}", f"{agree / n:.6f}", str(len(sample["states"]))]
        cells += [f"{sample['exactly_decided']:,}" if "exactly_decided" in sample else ""]
        lines += [f"   * - {name}", *(f"     - {c}" for c in cells)]
    return "\n".join(lines) + "\n"


def _write(path: Path, text: str) -> None:
    # Rewrite only on change, so an incremental build re-reads only what changed.
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")


def generate(app) -> None:
    package = importlib.import_module("apo_sym")
    cli = importlib.import_module("apo_sym.cli.main")
    states = importlib.import_module("apo_sym.core.states")
    out = Path(app.srcdir) / "api" / "generated"
    out.mkdir(parents=True, exist_ok=True)
    parts = public_parts(package)
    app.env.apo_sym_aliases = aliases = public_aliases(parts)
    app.env.apo_sym_modules = {
        m.__name__.rsplit(".", 1)[-1] for part in parts for m in [part, *part_modules(part)]
    }
    wanted = {"modules.inc", "summary.inc", "cli.inc", "table1.inc", "benchmark.inc"}
    wanted.add("agreement.inc")
    for part in parts:
        wanted.add(f"{part.__name__}.rst")
        _write(out / f"{part.__name__}.rst", part_page(part, aliases))
    _write(out / "modules.inc", modules_toctree(parts))
    _write(out / "summary.inc", summary_page(package, aliases))
    _write(out / "cli.inc", cli_page(cli))
    _write(out / "table1.inc", table1_page(states))
    record = json.loads((Path(app.srcdir) / BENCHMARK_RECORD).read_text(encoding="utf-8"))
    _write(out / "benchmark.inc", benchmark_page(record))
    agreement = json.loads((Path(app.srcdir) / AGREEMENT_RECORD).read_text(encoding="utf-8"))
    _write(out / "agreement.inc", agreement_page(agreement))
    for stale in [*out.glob("*.rst"), *out.glob("*.inc")]:
        if stale.name not in wanted:
            stale.unlink()  # a module that was removed or renamed


def resolve_public_name(app, env, node, contnode):
    """Resolve a re-exported name, however it is spelled, to the entry that documents it.

    ``apo_sym.X.attr``, ``X.attr`` and ``apo_sym.<module>.X.attr`` (how autodoc spells
    an annotation naming X inside a module that imported it) all go to the module
    that defines ``X``.
    """
    if node.get("refdomain") != "py":
        return None
    aliases = getattr(env, "apo_sym_aliases", {})
    parts = node["reftarget"].split(".")
    for i, part in enumerate(parts):
        if part in aliases and all(p == "apo_sym" or p in env.apo_sym_modules for p in parts[:i]):
            target = ".".join([aliases[part], *parts[i + 1 :]])
            break
    else:
        return None
    py = env.get_domain("py")
    return py.resolve_xref(
        env, node["refdoc"], app.builder, node["reftype"], target, node, contnode
    )


def data_docstrings(app, what, name, obj, options, lines) -> None:
    """A constant is described by its ``#:`` comment, never by its type's docstring.

    autodoc (and autosummary, for a name it reaches through a re-export) falls back to
    ``type(obj).__doc__`` — "Built-in immutable sequence." for a tuple.  Replace that by
    the comment in the defining module, or by nothing when there is none.
    """
    if what not in ("data", "attribute") or inspect.isclass(obj) or not lines:
        return
    doc = type(obj).__doc__  # a descriptor, not text, for a named tuple's field getter
    own = inspect.cleandoc(doc).splitlines() if isinstance(doc, str) else []
    if not own or lines[0].strip() != own[0].strip():
        return
    modname, _, attr = name.rpartition(".")
    try:
        comment = ModuleAnalyzer.for_module(modname).find_attr_docs().get(("", attr), [])
    except PycodeError:
        comment = []
    lines[:] = list(comment)


def setup(app):
    app.connect("builder-inited", generate)
    app.connect("autodoc-process-docstring", data_docstrings, priority=400)
    app.connect("missing-reference", resolve_public_name)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
