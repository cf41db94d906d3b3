"""Completeness of the spatial transition certificate: counts, rule M4, M1, the model's motions.

:func:`verify_spatial_transitions` checks each listed transition on its scene;
:func:`audit_spatial_transitions` checks that the lists are the whole derivation:
the counts per motion kind are the lists' (derived = the edges' motions + skipped +
blocked + sweep unproved + re-detected otherwise), rule M4 holds among the edges and
the skipped outcomes, every translation M1 and M2 derive on every scene is listed (a
dropped edge fails even with its count edited), and every edge's motion is one the model
takes on its scene (M1's face point, one of M2's slides, one of M3's twists).
``proofs/spatial/check_spatial.py`` makes the same checks without apo_sym.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from functools import lru_cache
from typing import Any

from apo_sym.errors import VerificationError
from apo_sym.exact import parse_rational
from apo_sym.linalg import cross3
from apo_sym.spatial import spatial_state
from apo_sym.spatial.witnesses import SpatialScene
from apo_sym.transitions.spatial_cones import cone_faces, cone_generators
from apo_sym.transitions.spatial_derivation import (
    _ray_key,
    _screw_twists,
    _slide_directions,
    spatial_outcomes,
)
from apo_sym.transitions.spatial_graph import spatial_level
from apo_sym.transitions.spatial_motion import SceneGeometry

__all__ = ["audit_spatial_transitions", "check_model_motion"]

Json = Any
_KINDS = ("detach", "run-off", "screw")
_LISTS = ("skipped", "blocked", "sweep unproved", "re-detected otherwise")


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise VerificationError(message)


def _where(t: Json) -> str:
    return f"transition {t['macro']} ({t['source']} -> {t['target']})"


def check_model_motion(t: Json, scene: SpatialScene) -> None:
    """The edge's motion is one rule M1, M2 or M3 takes on *scene*.

    Raises
    ------
    VerificationError
        If it is not (a feasible but different direction or twist fails here).

    Examples
    --------
    >>> from apo_sym.spatial.witnesses import build_scene
    >>> scene = build_scene([((0, 0, 0), (0, 0, 1))])
    >>> up, tilted = ["0", "0", "1", "0", "0", "0"], ["1", "0", "1", "0", "0", "0"]
    >>> edge = {"kind": "detach", "kept": [], "macro": "T9", "source": "S", "target": "A"}
    >>> check_model_motion({**edge, "twist": up}, scene)
    >>> bad = {**edge, "twist": tilted}     # feasible, but not M1's direction
    >>> try:
    ...     check_model_motion(bad, scene)
    ... except VerificationError as exc:
    ...     print(exc)
    transition T9 (S -> A): the direction is not the sum of its face's rays (M1)
    """
    x = tuple(parse_rational(v, "twist entry") for v in t["twist"])
    normals = [tuple(map(Fraction, n)) for _, n in scene.contacts]
    if t["kind"] == "detach":
        face = next((f for f in cone_faces(normals, 3) if f.tight == frozenset(t["kept"])), None)
        _check(face is not None, f"{_where(t)}: the kept contacts are no face of A* ∩ T (M1)")
        _check(
            x[:3] == face.point,
            f"{_where(t)}: the direction is not the sum of its face's rays (M1)",
        )
    elif t["kind"] == "run-off":
        rays, lines = cone_generators(normals, 3)
        _check(not rays and bool(lines), f"{_where(t)}: a run-off where A* ∩ T is no subspace (M2)")
        _check(x[:3] in _slide_directions(lines), f"{_where(t)}: the direction is none of M2's")
    else:
        _check(x == _ray_key(x), f"{_where(t)}: the twist is not scaled to max-norm 1 (M3)")
        _check(
            x in _m3_twists(scene),
            f"{_where(t)}: the twist is none of M3's candidates",
        )


def _outcomes(cert: Json) -> list[tuple[str, str, str, str, str, int]]:
    """Every listed outcome, disassembly direction: (from, to, letter, kind, scene, motions)."""
    out = [(t["target"], t["source"], t["motion"], t["kind"], t["witness_scene"], t["motions"])
           for t in cert["transitions"]]  # fmt: skip
    for k in _LISTS:
        out += [
            (o["from"], o["to"], o["motion"], o["kind"], o["witness_scene"], 1) for o in cert[k]
        ]
    return out


def _check_counts(cert: Json) -> None:
    counts = cert["counts"]
    _check(sorted(counts) == sorted(_KINDS), f"counts are given for {sorted(counts)}")
    for kind in _KINDS:
        c, n = counts[kind], {k: sum(o["kind"] == kind for o in cert[k]) for k in _LISTS}
        motions = [t["motions"] for t in cert["transitions"] if t["kind"] == kind]
        _check(all(type(m) is int and m >= 1 for m in motions), f"{kind}: an edge's motions")
        for k in _LISTS:
            _check(c[k] == n[k], f"{kind}: count {k} is {c[k]}, the list has {n[k]}")
        derived = sum(motions) + sum(n.values())
        _check(c["derived"] == derived, f"{kind}: {c['derived']} derived, the lists give {derived}")
        _check(c["executed"] == derived - n["sweep unproved"], f"{kind}: executed count")


def _check_gradual(cert: Json) -> None:
    def level(name: str) -> int:
        return spatial_level(spatial_state(name))

    best: dict[tuple[str, str], int] = {}
    for a, b, letter, *_ in _outcomes(cert)[: len(cert["transitions"]) + len(cert["skipped"])]:
        best[a, letter] = max(best.get((a, letter), -1), level(b))
    for t in cert["transitions"]:
        _check(level(t["source"]) == best[t["target"], t["motion"]],
               f"{_where(t)}: another edge from {t['target']} keeps more contacts")  # fmt: skip
    for o in cert["skipped"]:
        _check(level(o["to"]) < best.get((o["from"], o["motion"]), -1),
               f"skipped {o['from']} -> {o['to']} ({o['motion']}, {o['witness_scene']}) is at "
               "the highest level: it is an edge (M4)")  # fmt: skip


@lru_cache(maxsize=512)
def _m3_twists(scene: SpatialScene) -> frozenset[tuple[Fraction, ...]]:
    """M3's candidate twists on a scene (scenes are immutable)."""
    normals = [tuple(map(Fraction, n)) for _, n in scene.contacts]
    rows = [
        (*n, *cross3(tuple(map(Fraction, p)), n))
        for (p, _), n in zip(scene.contacts, normals, strict=True)
    ]
    return frozenset(_screw_twists(SceneGeometry(scene), rows))


@lru_cache(maxsize=512)
def _translations(name: str, scene: SpatialScene) -> tuple[tuple[str, str, str], ...]:
    """(kind, source, target) of every translation M1–M2 derive on a scene (immutable)."""
    outcomes = spatial_outcomes(name, scene, screws=False)
    return tuple((o.kind, o.source.name, o.target.name) for o in outcomes)


def _check_translations(cert: Json, scenes: Mapping[str, SpatialScene]) -> None:
    """Per (kind, state, target) the listed translations are M1–M2's on the state's scenes."""
    derived: dict[tuple[str, str, str], list[str]] = {}
    for name, scene in scenes.items():
        for key in _translations(name, scene):
            derived.setdefault(key, []).append(name)
    listed: dict[tuple[str, str, str], int] = {}
    for a, b, _l, kind, _s, motions in _outcomes(cert):
        if kind != "screw":
            listed[kind, a, b] = listed.get((kind, a, b), 0) + motions
    for kind, a, b in sorted(set(derived) | set(listed)):
        got, on = listed.get((kind, a, b), 0), derived.get((kind, a, b), [])
        rule = "M1" if kind == "detach" else "M2"
        _check(got == len(on), f"the {kind} {a} -> {b} (assembly edge {b} -> {a}, T): {rule} "
               f"derives {len(on)} on {', '.join(on) or 'no scene'}, the certificate lists "
               f"{got} (a dropped or invented transition)")  # fmt: skip


def audit_spatial_transitions(cert: Json, scenes: Mapping[str, SpatialScene]) -> None:
    """The certificate's lists are the whole derivation on *scenes* (witnesses and extra);
    each edge's motion is checked by :func:`check_model_motion`.

    Raises
    ------
    VerificationError
        On a count that is not the lists', a breach of M4, or a translation M1 or M2
        derives but the certificate does not list.
    """
    _check_translations(cert, scenes)
    _check_counts(cert)
    _check_gradual(cert)
