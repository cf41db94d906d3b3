"""The spatial transition graph the 3-D planner looks transitions up in.

Deriving the spatial graph and executing every outcome
(:func:`apo_sym.transitions.run_spatial_transitions`, ``apo-sym prove --spatial``)
takes minutes, so the planner reads its committed, verified result: the certificate
``proofs/spatial/spatial_transitions.json`` (:data:`SPATIAL_GRAPH_FILE`), whose
edges run in the assembly direction with their macro labels (``T1``: S to A,
translate to touch; ``R…``: screws).  :func:`spatial_edges` reads it once per
process; :func:`spatial_edge` finds the edge ``source → target`` of one kind.

Examples
--------
>>> edges = spatial_edges()
>>> spatial_edge(edges, "S", "A1", "T").macro
'T4'
>>> spatial_edge(edges, "A2", "S", "T") is None   # detaching is an edge taken backwards
True
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path

from apo_sym.errors import InputFileError

__all__ = ["SPATIAL_GRAPH_FILE", "SpatialEdge", "spatial_edge", "spatial_edges"]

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


@functools.cache
def _load(path: str) -> tuple[SpatialEdge, ...]:
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
        return tuple(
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
    except OSError as exc:
        raise InputFileError(
            f"cannot read the spatial transition graph {path}: {exc.strerror}; "
            "run `apo-sym prove --spatial` to derive it"
        ) from None
    except (ValueError, KeyError, TypeError) as exc:
        raise InputFileError(f"{path}: not a spatial transition certificate ({exc!r})") from None


def spatial_edges(path: str | Path | None = None) -> tuple[SpatialEdge, ...]:
    """The edges of the spatial graph certificate at *path* (default
    :data:`SPATIAL_GRAPH_FILE`), read once per process.

    Raises
    ------
    InputFileError
        The file is missing or is not a spatial transition certificate.
    """
    return _load(str(SPATIAL_GRAPH_FILE if path is None else path))


def spatial_edge(
    edges: tuple[SpatialEdge, ...], source: str, target: str, motion: str
) -> SpatialEdge | None:
    """The edge ``source → target`` of kind *motion* (``"T"``/``"R"``), or None."""
    for e in edges:
        if (e.source, e.target, e.motion) == (source, target, motion):
            return e
    return None
