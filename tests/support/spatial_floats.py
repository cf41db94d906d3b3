"""Float test data for the spatial tolerance model: the certificate witnesses, the planar
witnesses embedded in space, rotations and noise.

Expected answers are always the exact classifier's (never literal state names).
"""

from __future__ import annotations

import json
from functools import cache

import numpy as np

from apo_sym.spatial import classify

from .paths import ROOT

SPATIAL_STATES_JSON = ROOT / "proofs" / "spatial" / "spatial_states.json"
PLANAR_STATES_JSON = ROOT / "proofs" / "states.json"


@cache
def witnesses() -> tuple[tuple[tuple, ...], ...]:
    """Each state's witness scene contacts ``((p), (n))`` as integers, in table order."""
    states = json.loads(SPATIAL_STATES_JSON.read_text(encoding="utf-8"))["states"]
    return tuple(
        tuple((tuple(p), tuple(n)) for p, n in entry["scene"]["contacts"]) for entry in states
    )


@cache
def witness_lines() -> tuple[tuple[tuple, ...], ...]:
    """Each state's witness contact lines (the search's output), as integers."""
    states = json.loads(SPATIAL_STATES_JSON.read_text(encoding="utf-8"))["states"]
    return tuple(tuple((tuple(p), tuple(n)) for p, n in entry["lines"]) for entry in states)


@cache
def exact_answer(contacts: tuple) -> tuple:
    """``(signature, closed, closed_by_translations)`` of exact contacts."""
    return answer(classify(contacts))


def answer(result) -> tuple:
    """``(signature, maintained, maintained by translations)``, the contacts as sets."""
    return (
        result.signature,
        frozenset(result.maintained),
        frozenset(result.maintained_by_translations),
    )


def rotation(rng: np.random.Generator) -> np.ndarray:
    """A random float rotation matrix (determinant +1)."""
    q, r = np.linalg.qr(rng.standard_normal((3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def arrays(contacts) -> tuple[np.ndarray, np.ndarray]:
    """``(m, 3)`` float arrays of points and normals."""
    p = np.array([c[0] for c in contacts], dtype=float).reshape(-1, 3)
    n = np.array([c[1] for c in contacts], dtype=float).reshape(-1, 3)
    return p, n


def pairs(points: np.ndarray, normals: np.ndarray) -> list:
    return [(tuple(p), tuple(n)) for p, n in zip(points.tolist(), normals.tolist(), strict=True)]


def measured(contacts, rng: np.random.Generator, *, scale: float = 1.0, noise: float = 1e-9):
    """*contacts* with noise of relative size *noise*, rotated, scaled, normals rescaled,
    and permuted (new index ``k`` is old contact ``perm[k]``).

    Each point moves by *noise* times the configuration's size ``max |p|`` (the unit
    ``tol`` measures distances in; nothing when all points are at the origin) and each
    coordinate by *noise* times itself; each normal by *noise* times its length.
    """
    p, n = arrays(contacts)
    rot = rotation(rng)
    size = float(np.abs(p).max(initial=0.0))
    p = p * (1 + noise * rng.standard_normal(p.shape))
    p = p + noise * size * rng.standard_normal(p.shape)
    n = n + noise * np.linalg.norm(n, axis=1, keepdims=True) * rng.standard_normal(n.shape)
    p = p @ rot.T * scale
    n = (n @ rot.T) * rng.uniform(0.1, 10, size=(len(n), 1))
    perm = rng.permutation(len(p))
    return pairs(p[perm], n[perm]), perm


def permuted(indices: frozenset[int], perm: np.ndarray) -> frozenset[int]:
    """Indices of the old contacts *indices* after the permutation."""
    where = {int(old): new for new, old in enumerate(perm)}
    return frozenset(where[i] for i in indices)


def planar_witnesses() -> list[tuple[str, list]]:
    """The 18 planar witnesses ``(state name, [((px, py), (nx, ny))])`` as floats."""
    from apo_sym.proofs.records import load_states

    return [
        (
            r.state.value,
            [(tuple(map(float, c.point)), tuple(map(float, c.normal))) for c in r.witness],
        )
        for r in load_states(PLANAR_STATES_JSON)
    ]


def embed(planar: list, rot: np.ndarray | None = None) -> list:
    """Planar contacts at ``z = 0`` (points ``(x, y, 0)``, normals ``(nx, ny, 0)``), rotated."""
    p = np.array([(x, y, 0.0) for (x, y), _ in planar]).reshape(-1, 3)
    n = np.array([(a, b, 0.0) for _, (a, b) in planar]).reshape(-1, 3)
    if rot is not None:
        p, n = p @ rot.T, n @ rot.T
    return pairs(p, n)
