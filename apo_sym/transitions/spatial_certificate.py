"""The spatial transition certificate ``spatial_transitions.json``: written, read, checked.

Each transition has the fields of the planar ``proofs/transitions.json`` —
``source``, ``target``, ``motion``, ``macro``, ``witness``, ``witness_after`` (the
contacts before and after the disassembly motion, six exact rationals each) — plus
``witness_scene`` (the state whose scene in ``spatial_states.json`` the motion runs
on), ``kind``, ``kept`` and the motion's exact parameters: the twist, and for a
translation its displacement, for a screw the axis point and direction, the pitch,
the Cayley parameter ``s`` (rotation of the quaternion ``(1, s ω)``), the advance
along the axis and the rotation matrix.  ``witness_scene`` names a certified witness
(a state) or one of the ``extra scenes`` the certificate carries in full
(:mod:`apo_sym.transitions.spatial_scenes`: the object, the body of every contact, the
contacts and their kinds).  ``proofs/spatial/check_spatial.py`` re-checks all of it
without importing apo_sym; :func:`verify_spatial_transitions` is the library's own
check.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from apo_sym._io import write_json
from apo_sym.errors import VerificationError
from apo_sym.exact import parse_rational, rational_str
from apo_sym.linalg import cross3, dot
from apo_sym.solids import ConvexPolyhedron
from apo_sym.spatial import classify, spatial_state
from apo_sym.spatial.witnesses import SpatialScene
from apo_sym.transitions.spatial_audit import audit_spatial_transitions, check_model_motion
from apo_sym.transitions.spatial_derivation import SPATIAL_MOTION_MODEL, SpatialOutcome
from apo_sym.transitions.spatial_graph import SpatialGraph
from apo_sym.transitions.spatial_scenes import ExtraScene, scene_from_bodies

__all__ = [
    "SPATIAL_TRANSITIONS_FILE",
    "load_spatial_transitions",
    "motion_json",
    "run_spatial_transitions",
    "spatial_transitions_certificate",
    "verify_spatial_transitions",
    "write_spatial_transitions",
]

#: The certificate's file name inside the spatial proofs directory.
SPATIAL_TRANSITIONS_FILE = "spatial_transitions.json"

Json = Any


def _strs(v: Sequence[Fraction]) -> list[str]:
    return [rational_str(Fraction(x)) for x in v]


def _contacts(cs: Sequence[tuple[Sequence[Fraction], Sequence[Fraction]]]) -> list[list[str]]:
    return [_strs((*p, *n)) for p, n in cs]


def motion_json(o: SpatialOutcome) -> Json:
    """The exact parameters of an outcome's finite motion."""
    m = o.motion
    out: Json = {"kind": m.kind, "twist": _strs(m.twist)}
    if m.motion == "T":
        out["direction"] = _strs(m.twist[:3])
        out["displacement"] = _strs(m.translation)
    else:
        out["axis_point"] = _strs(m.axis_point)
        out["axis_direction"] = _strs(m.omega)
        out["pitch"] = rational_str(m.pitch)
        out["cayley"] = rational_str(m.cayley)
        out["advance"] = _strs(m.translation)
        out["rotation"] = [_strs(r) for r in m.rotation]
    return out


def _outcome_json(o: SpatialOutcome) -> Json:
    """An outcome in the disassembly direction (a skipped or blocked one)."""
    return {
        "from": o.source.name,
        "to": o.target.name,
        "motion": o.motion.motion,
        "kind": o.kind,
        "witness_scene": o.witness,
    }


def _extra_json(e: ExtraScene) -> Json:
    sc = e.scene
    return {
        "name": e.name,
        "state": e.state.name,
        "family": e.family,
        "description": e.description,
        "object_vertices": [list(v) for v in sc.object_vertices],
        "contacts": [[list(p), list(n)] for p, n in sc.contacts],
        "environment": [[list(v) for v in body] for body in sc.environment],
        "kinds": list(sc.kinds),
    }


def spatial_transitions_certificate(
    graph: SpatialGraph,
    planar: Json | None = None,
    witnesses: Sequence[tuple[str, SpatialScene]] = (),
    extra: Sequence[ExtraScene] = (),
) -> Json:
    """The certificate of a derived graph (and of its relation to the planar graph, and
    with the *witnesses*, why the states in no edge are in none; with the *extra*
    scenes the derivation ran on besides the witnesses)."""
    from apo_sym.transitions.spatial_isolated import states_without_edges

    edges = []
    for e in graph.edges:
        o = e.outcome
        entry = {
            "source": e.source.name,
            "target": e.target.name,
            "motion": e.motion,
            "macro": e.macro,
            "witness": _contacts(o.before),
            "witness_after": _contacts(o.after),
            "witness_scene": o.witness,
            "kept": list(o.kept),
            "motions": e.motions,
            "executed": e.execution is not None,
            "sweep": e.execution.sweep if e.execution is not None else "not executed",
            **motion_json(o),
        }
        edges.append(entry)
    return {
        "model": SPATIAL_MOTION_MODEL,
        "direction": "edges in the assembly direction: witness is the disassembly motion's "
        "start (state target), witness_after its end (state source)",
        "executed": graph.executed,
        "counts": graph.counts(),
        "transitions": edges,
        "skipped": [_outcome_json(o) for o in graph.skipped],
        "blocked": [{**_outcome_json(o), "note": r.note} for o, r in graph.blocked],
        "sweep unproved": [{**_outcome_json(o), "note": r.note} for o, r in graph.unproved],
        "re-detected otherwise": [
            {**_outcome_json(o), "note": r.note} for o, r in graph.mismatched
        ],
        "planar": planar if planar is not None else [],
        "states without edges": states_without_edges(graph, witnesses) if witnesses else [],
        "extra scenes": [_extra_json(e) for e in extra],
    }


def write_spatial_transitions(out_dir: Path | str, cert: Json) -> Path:
    """Write the certificate atomically into *out_dir*."""
    return write_json(Path(out_dir) / SPATIAL_TRANSITIONS_FILE, cert)


def _parse(v: Sequence[str]) -> tuple[Fraction, ...]:
    return tuple(parse_rational(x, "certificate number") for x in v)


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise VerificationError(message)


def _verified_extra(e: Json) -> tuple[str, SpatialScene]:
    """An extra scene of the certificate, its contacts detected again from its bodies."""
    from apo_sym.spatial.proofs import _scene_from_json

    scene = _scene_from_json(e)
    bodies = list(dict.fromkeys(scene.environment))
    again = scene_from_bodies(scene.object_vertices, [ConvexPolyhedron(b) for b in bodies])
    _check(again == scene, f"extra scene {e['name']}: not the contacts its bodies make")
    _check(
        classify(scene.contacts).state is spatial_state(e["state"]),
        f"extra scene {e['name']}: contacts are not state {e['state']}",
    )
    return str(e["name"]), scene


def _malformed(exc: Exception) -> str:
    """One readable line for a certificate whose structure is wrong."""
    if isinstance(exc, KeyError):
        return f"missing field {exc.args[0]!r}"
    if isinstance(exc, IndexError):
        return "a contact index or list entry is out of range"
    return f"a field has the wrong type or value ({exc})"


def _check_shape(cert: Json, complete: bool) -> None:
    _check(isinstance(cert, dict), "malformed: not a JSON object")
    lists = ("transitions", *(("skipped", "blocked", "sweep unproved", "re-detected otherwise")
                              if complete else ()))  # fmt: skip
    for key in lists:
        value = cert.get(key)
        _check(isinstance(value, list) and all(isinstance(t, dict) for t in value),
               f"malformed: {key!r} is not a list of JSON objects")  # fmt: skip
    if complete:
        _check(isinstance(cert.get("counts"), dict), "malformed: 'counts' is not a JSON object")


def verify_spatial_transitions(
    cert: Json, scenes: dict[str, SpatialScene], *, complete: bool = True
) -> None:
    """Check every transition with the library's classifier, and (*complete*) that the
    certificate is the whole derivation
    (:func:`~apo_sym.transitions.spatial_audit.audit_spatial_transitions`).

    Every extra scene must be physical, its contacts those its bodies make
    (:func:`apo_sym.solids.detect_contacts`) and of its claimed state.  The witness
    must be the named scene's contacts (a witness or an extra scene) and classify to
    ``target``, the after-contacts to ``source``; the twist must lie in ``A*`` of the
    witness with the kept contacts tight (first order) and the others not kept, and the
    motion one the model takes on the scene
    (:func:`~apo_sym.transitions.spatial_audit.check_model_motion`).  With
    ``complete=False`` (a sample of the edges) the counts, M4 and M1's completeness are
    not checked.

    Raises
    ------
    VerificationError
        On the first scene or transition that fails.
    """
    try:
        _check_shape(cert, complete)
        scenes = dict(scenes)
        for e in cert.get("extra scenes", []):
            name, scene = _verified_extra(e)
            _check(name not in scenes, f"extra scene {name} is listed twice")
            scenes[name] = scene
        for t in cert["transitions"]:
            where = f"transition {t['macro']} ({t['source']} -> {t['target']})"
            _check(t["witness_scene"] in scenes, f"{where}: unknown witness scene")
            scene = scenes[t["witness_scene"]]
            before = [(_parse(c[:3]), _parse(c[3:])) for c in t["witness"]]
            after = [(_parse(c[:3]), _parse(c[3:])) for c in t["witness_after"]]
            _check(
                before
                == [(tuple(map(Fraction, p)), tuple(map(Fraction, n))) for p, n in scene.contacts],
                f"{where}: witness is not the scene's contacts",
            )
            _check(
                classify(before).state is spatial_state(t["target"]),
                f"{where}: the witness contacts are not state {t['target']}",
            )
            _check(
                classify(after).state is spatial_state(t["source"]),
                f"{where}: the contacts after the motion are not state {t['source']}",
            )
            x = _parse(t["twist"])
            rows = [(*n, *cross3(p, n)) for p, n in before]
            _check(all(dot(r, x) >= 0 for r in rows), f"{where}: twist not in A*")
            _check(all(dot(rows[i], x) == 0 for i in t["kept"]), f"{where}: kept contact opens")
            _check(t["motion"] == ("R" if any(x[3:]) else "T"), f"{where}: motion letter")
            _check(len(after) == len(t["kept"]), f"{where}: after-contacts are not the kept ones")
            check_model_motion(t, scene)
        if complete:
            audit_spatial_transitions(cert, scenes)
    except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
        raise VerificationError(
            f"malformed spatial transition certificate: {_malformed(exc)}"
        ) from exc


def load_spatial_transitions(path: Path | str, scenes: dict[str, SpatialScene]) -> Json:
    """Read ``spatial_transitions.json`` and verify it against the witness *scenes*.

    Raises
    ------
    VerificationError
        If the file is missing, not JSON, or does not verify.
    """
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise VerificationError(f"cannot read spatial transitions {path}: {exc}") from exc
    try:
        verify_spatial_transitions(data, scenes)
    except VerificationError as exc:
        raise VerificationError(f"spatial transitions {path}: {exc}") from exc
    return data


def _scenes(states: Json) -> list[tuple[str, SpatialScene]]:
    from apo_sym.spatial.proofs import _scene_from_json

    return [(e["name"], _scene_from_json(e["scene"])) for e in states["states"]]


def run_spatial_transitions(
    out_dir: Path | str, say: Callable[[str], None] | None = None, quick: bool = False
) -> list[str]:
    """Derive the spatial graph from ``spatial_states.json`` in *out_dir*; write and verify.

    Writes ``spatial_transitions.json`` and ``TRANSITIONS.md`` next to it.  Every
    derived outcome is executed on its polyhedral scene (rule M5,
    :mod:`apo_sym.transitions.spatial_execution`).  With ``quick=True`` a
    certificate and page already in *out_dir* are kept when the certificate
    verifies against the witness scenes (nothing is derived or executed again); the
    page is then rewritten from that certificate.
    """
    from apo_sym.spatial.proofs import load_spatial_states
    from apo_sym.transitions.graph import transition_graph
    from apo_sym.transitions.spatial_graph import spatial_transition_graph
    from apo_sym.transitions.spatial_relation import planar_labels, planar_relation
    from apo_sym.transitions.spatial_scenes import extra_scenes

    log = say or (lambda _msg: None)
    out = Path(out_dir)
    witnesses = _scenes(load_spatial_states(out / "spatial_states.json"))
    if quick and (out / "TRANSITIONS.md").exists():
        try:
            data = load_spatial_transitions(out / SPATIAL_TRANSITIONS_FILE, dict(witnesses))
        except VerificationError:
            data = None
        if data is None:
            log("the spatial transitions in the output directory do not verify: deriving them")
        else:
            log("reusing the verified spatial transitions in the output directory (quick mode)")
            _write_page(out, data)  # the page is the reused certificate's, never a stale one
            return _summary(data)
    log("deriving the planar graph (for the macro names and the relation)")
    planar = transition_graph(samples=1, seed=0)
    executor = _executor()
    log("generating the extra scenes (natural box scenes, embedded planar witnesses)")
    extra = extra_scenes()
    log(
        f"deriving the spatial transitions on {len(witnesses)} witnesses and {len(extra)} "
        "extra scenes, and executing them on the polyhedral scenes"
    )
    graph = spatial_transition_graph(
        [*witnesses, *((e.name, e.scene) for e in extra)],
        planar_labels=planar_labels(planar),
        execute=executor,
    )
    relation = planar_relation(planar, graph)
    cert = spatial_transitions_certificate(graph, relation, witnesses, extra)
    write_spatial_transitions(out, cert)
    data = load_spatial_transitions(out / SPATIAL_TRANSITIONS_FILE, dict(witnesses))
    _write_page(out, data)
    return _summary(data)


def _write_page(out: Path, data: Json) -> None:
    """``TRANSITIONS.md`` from the verified certificate (its macros read from its edges)."""
    from apo_sym._io import atomic_write
    from apo_sym.transitions.spatial_macros import spatial_macro_from_json
    from apo_sym.transitions.spatial_page import spatial_transitions_page

    macros = [spatial_macro_from_json(t) for t in data["transitions"]]
    atomic_write(out / "TRANSITIONS.md", spatial_transitions_page(data, macros))


def _summary(data: Json) -> list[str]:
    n_t = sum(t["motion"] == "T" for t in data["transitions"])
    c = data["counts"]
    derived = sum(k["derived"] for k in c.values())
    return [
        f"{len(data['transitions'])} spatial transitions ({n_t} T, "
        f"{len(data['transitions']) - n_t} R) from {derived} derived outcomes, "
        f"{sum(k['skipped'] for k in c.values())} skipped by M4, "
        + (
            f"{sum(k['executed'] for k in c.values())} executed, "
            f"{sum(k['blocked'] for k in c.values())} blocked"
            if data["executed"]
            else "not executed"
        )
    ]


def _executor() -> Callable:
    from apo_sym.transitions.spatial_execution import execute_outcome

    return execute_outcome
