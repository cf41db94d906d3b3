"""The spatial transition graph the 3-D planner looks transitions up in.

Deriving the spatial graph and executing every outcome
(:func:`apo_sym.transitions.run_spatial_transitions`, ``apo-sym prove --spatial``)
takes minutes, so the planner reads its committed, verified result: the certificate
``proofs/spatial/spatial_transitions.json`` (:data:`SPATIAL_GRAPH_FILE`), whose
edges run in the assembly direction with their macro labels (``T1``: S to A,
translate to touch; ``R…``: screws).  :func:`spatial_edges` reads it once per
process; :func:`spatial_edge` finds the edge ``source → target`` of one kind.

The certificate also lists under ``skipped`` the outcomes that were derived and
executed (M5 runs before M4) but dropped by M4 because they do not decrease the
contacts gradually — a peg reaching the bottom and a side of its hole at once.  Those
entries run in the **disassembly** direction (``from`` is the witness scene's state,
where the motion starts; ``to`` where it ends), so :func:`spatial_skipped` turns them
round: a :class:`SpatialSkipped` ``source → target`` is the assembly direction, as an
edge is.  :func:`spatial_skipped_outcome` finds one.

Examples
--------
>>> edges = spatial_edges()
>>> spatial_edge(edges, "S", "A1", "T").macro
'T4'
>>> spatial_edge(edges, "A2", "S", "T") is None   # detaching is an edge taken backwards
True
>>> spatial_skipped_outcome(spatial_skipped(), "S", "B3", "T").kind   # derived, not gradual
'detach'
"""

from __future__ import annotations

import functools
import json
import os
from dataclasses import dataclass
from pathlib import Path

from apo_sym.errors import InputFileError

__all__ = [
    "SPATIAL_GRAPH_FILE",
    "SpatialEdge",
    "SpatialSkipped",
    "spatial_edge",
    "spatial_edges",
    "spatial_skipped",
    "spatial_skipped_outcome",
]

#: The certificate of the spatial transition graph the planner reads (in the source tree).
SPATIAL_GRAPH_FILE = (
    Path(__file__).resolve().parents[2] / "proofs" / "spatial" / ("spatial_transitions.json")
)


@dataclass(frozen=True)
class SpatialEdge:
    """An edge of the spatial graph (assembly direction): states by name, ``motion``
    ``"T"`` (translation) or ``"R"`` (screw), the macro label and the outcome's kind
    (``detach``, ``run-off``, ``screw``) and kept-contact count."""

    source: str
    target: str
    motion: str
    macro: str
    kind: str
    kept: int


@dataclass(frozen=True)
class SpatialSkipped:
    """An outcome derived and executed but skipped by M4 (not a gradual decrease), in
    the assembly direction: ``source → target`` (the certificate's ``to → from``),
    ``motion`` ``"T"`` or ``"R"`` and the outcome's kind."""

    source: str
    target: str
    motion: str
    kind: str


def _load(path: str) -> tuple[tuple[SpatialEdge, ...], tuple[SpatialSkipped, ...]]:
    """The certificate at *path*, read again only when the file changed (its stamp)."""
    try:
        st = os.stat(path)
    except OSError as exc:
        raise InputFileError(
            f"cannot read the spatial transition graph {path}: {exc.strerror}; "
            "run `apo-sym prove --spatial` to derive it"
        ) from None
    return _read(path, (st.st_mtime_ns, st.st_size, st.st_ino))


@functools.cache
def _read(
    path: str, stamp: tuple[int, int, int]
) -> tuple[tuple[SpatialEdge, ...], tuple[SpatialSkipped, ...]]:
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
        edges = tuple(
            SpatialEdge(
                str(t["source"]),
                str(t["target"]),
                str(t["motion"]),
                str(t["macro"]),
                str(t["kind"]),
                len(t["kept"]),
            )
            for t in data["transitions"]
        )
        skipped = tuple(  # the disassembly direction turned round
            SpatialSkipped(str(o["to"]), str(o["from"]), str(o["motion"]), str(o["kind"]))
            for o in data["skipped"]
        )
        return edges, skipped
    except OSError as exc:
        raise InputFileError(
            f"cannot read the spatial transition graph {path}: {exc.strerror}; "
            "run `apo-sym prove --spatial` to derive it"
        ) from None
    except (ValueError, KeyError, TypeError) as exc:
        raise InputFileError(f"{path}: not a spatial transition certificate ({exc!r})") from None


def spatial_edges(path: str | Path | None = None) -> tuple[SpatialEdge, ...]:
    """The edges of the spatial graph certificate at *path* (default
    :data:`SPATIAL_GRAPH_FILE`), read once per process
    (again if the file changes).

    Raises
    ------
    InputFileError
        The file is missing or is not a spatial transition certificate.
    """
    return _load(str(SPATIAL_GRAPH_FILE if path is None else path))[0]


def spatial_skipped(path: str | Path | None = None) -> tuple[SpatialSkipped, ...]:
    """The outcomes skipped by M4 in the certificate at *path* (default
    :data:`SPATIAL_GRAPH_FILE`), in the assembly direction (module text).

    Raises
    ------
    InputFileError
        The file is missing or is not a spatial transition certificate.
    """
    return _load(str(SPATIAL_GRAPH_FILE if path is None else path))[1]


def spatial_edge(
    edges: tuple[SpatialEdge, ...], source: str, target: str, motion: str
) -> SpatialEdge | None:
    """The edge ``source → target`` of kind *motion* (``"T"``/``"R"``), or None."""
    for e in edges:
        if (e.source, e.target, e.motion) == (source, target, motion):
            return e
    return None


def spatial_skipped_outcome(
    skipped: tuple[SpatialSkipped, ...], source: str, target: str, motion: str
) -> SpatialSkipped | None:
    """The skipped outcome ``source → target`` (assembly direction) of kind *motion*."""
    for o in skipped:
        if (o.source, o.target, o.motion) == (source, target, motion):
            return o
    return None
