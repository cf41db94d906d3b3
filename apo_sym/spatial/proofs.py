"""``apo-sym prove --spatial``: certificates, report and verification of the spatial partition.

Files written to the output directory (atomically):

* ``spatial_lemmas.json`` — the lemmas and the SMT-LIB scripts of their algebraic facts;
* ``spatial_partition.json`` — all 280 candidate pairs with their status and evidence;
* ``spatial_states.json`` — every spatial state with its polyhedral witness scene and
  its minimum number of contacts;
* ``REPORT.md`` — the theorem and its proof, rendered from the three files.

:func:`verify_spatial` re-reads the files and checks every claim exactly; the
standalone ``proofs/spatial/check_spatial.py`` does the same without apo_sym.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path
from typing import Any

from apo_sym._io import atomic_write, write_json
from apo_sym.errors import ApoSymError, VerificationError
from apo_sym.exact import parse_rational, rational_str
from apo_sym.linalg import cross3
from apo_sym.spatial.classification import (
    classify,
    classify_by_double_description,
    signature_of_rows,
)
from apo_sym.spatial.contact import SpatialContact
from apo_sym.spatial.states import (
    CONTACT_LEMMAS,
    GENERAL_LEMMAS,
    SPATIAL_STATES,
    SpatialSignature,
    candidate_signatures,
    contact_lemmas_violated,
    general_lemmas_violated,
    spatial_state,
)
from apo_sym.spatial.witnesses import (
    SEARCH_SEED,
    SpatialScene,
    build_scene,
    min_contacts_lower_bound,
    search_infinity_witnesses,
    search_witnesses,
    verify_scene,
)

__all__ = [
    "SPATIAL_FILES",
    "load_spatial_states",
    "run_spatial_proofs",
    "verify_spatial",
]

Json = Any
Progress = Callable[[int, int], None]

#: The certificate files, in the order they are written.
SPATIAL_FILES = ("spatial_lemmas.json", "spatial_partition.json", "spatial_states.json")


def load_spatial_states(path: Path | str) -> Json:
    """Read ``spatial_states.json`` and re-verify it (the reader of what the proofs write).

    Raises
    ------
    VerificationError
        If the file is missing, not JSON, not laid out as a spatial state
        certificate, or does not verify.
    """
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise VerificationError(f"cannot read spatial states {path}: {exc}") from exc
    try:
        verify_states(data)
    except (KeyError, TypeError, IndexError, ValueError, AttributeError) as exc:
        # another file's layout (the planar states.json, for one): not these certificates
        raise VerificationError(
            f"{path} is not a spatial state certificate ({type(exc).__name__}: {exc})"
        ) from None
    return data


def _read_json(path: Path) -> Json:
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise VerificationError(f"certificate {path} is missing") from exc
    except json.JSONDecodeError as exc:
        raise VerificationError(f"certificate {path} is not valid JSON: {exc}") from exc


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise VerificationError(message)


# ---------------------------------------------------------------- certificates


def lemmas_certificate() -> Json:
    """The lemmas and their machine-checked facts."""
    from apo_sym.spatial.lemmas import FACTS

    return {
        "general": dict(GENERAL_LEMMAS),
        "contact": dict(CONTACT_LEMMAS),
        "facts": [fact.certificate() for fact in FACTS.values()],
    }


def _sig_json(sig: SpatialSignature) -> Json:
    return {
        "R": sig.rank,
        "L": sig.lineality,
        "P": sig.normal_rank,
        "Lambda": sig.normal_lineality,
        "astar_face_dims": list(sig.astar_face_dims),
        "translation_face_dims": list(sig.t_face_dims),
    }


def _scene_json(scene: SpatialScene) -> Json:
    return {
        "object_vertices": [list(v) for v in scene.object_vertices],
        "contacts": [[list(p), list(n)] for p, n in scene.contacts],
        "environment": [[list(v) for v in body] for body in scene.environment],
        "kinds": list(scene.kinds),
    }


def _scene_from_json(data: Json) -> SpatialScene:
    try:
        return SpatialScene(
            tuple(tuple(int(x) for x in v) for v in data["object_vertices"]),  # type: ignore[misc]
            tuple(
                (tuple(int(x) for x in p), tuple(int(x) for x in n))  # type: ignore[misc]
                for p, n in data["contacts"]
            ),
            tuple(tuple(tuple(int(x) for x in v) for v in b) for b in data["environment"]),  # type: ignore[misc]
            tuple(str(k) for k in data["kinds"]),
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise VerificationError(f"malformed scene: {exc}") from exc


def states_certificate(witnesses: dict[SpatialSignature, list]) -> Json:
    """Every state with its scene (built from its witness lines) and minimum contacts."""
    out = []
    for state in SPATIAL_STATES:
        lines = witnesses.get(state.signature)
        if lines is None:
            raise VerificationError(f"no witness for state {state.name}")
        scene = build_scene(lines)
        contacts = [SpatialContact(p, n) for p, n in scene.contacts]
        c = classify(contacts)
        bound = min_contacts_lower_bound(state.signature)
        out.append(
            {
                "name": state.name,
                "signature": _sig_json(state.signature),
                "description": state.description,
                "lower_bound": bound,
                "min_contacts": len(contacts) if len(contacts) == bound else None,
                "witness_contacts": len(contacts),
                "closed": list(c.maintained),
                "closed_by_translations": list(c.maintained_by_translations),
                "scene": _scene_json(scene),
                "lines": [[list(p), list(n)] for p, n in lines],
            }
        )
    return {"seed": SEARCH_SEED, "states": out}


def partition_certificate(infinity: dict[SpatialSignature, list]) -> Json:
    """All 280 candidates with their status: impossible, at infinity, or a state."""
    names = {s.signature: s.name for s in SPATIAL_STATES}
    entries = []
    for sig in candidate_signatures():
        entry = {"signature": _sig_json(sig)}
        general = general_lemmas_violated(sig)
        contact = contact_lemmas_violated(sig)
        if general:
            entry.update(status="impossible", lemmas=list(general))
        elif contact:
            rows = infinity.get(sig)
            if rows is None:
                raise VerificationError(f"no rows at infinity realise {tuple(sig)}")
            entry.update(
                status="contact at infinity",
                lemmas=list(contact),
                rows=[[rational_str(Fraction(x)) for x in r] for r in rows],
            )
        else:
            entry.update(status="contact state", state=names[sig])
        entries.append(entry)
    counts = {"candidates": len(entries)}
    for e in entries:
        counts[e["status"]] = counts.get(e["status"], 0) + 1
    return {"candidates": entries, "counts": counts}


# ---------------------------------------------------------------- verification


def _sig_from_json(data: Json) -> SpatialSignature:
    sig = SpatialSignature(data["R"], data["L"], data["P"], data["Lambda"])
    _check(
        list(sig.astar_face_dims) == data["astar_face_dims"]
        and list(sig.t_face_dims) == data["translation_face_dims"],
        f"face dimensions of {tuple(sig)} are inconsistent",
    )
    return sig


def verify_lemmas(cert: Json) -> None:
    """The lemma texts and the facts are exactly the library's; each fact is proved (z3).

    A fact is proved when its negation is ``unsat``; its hypotheses alone must be
    ``sat``, so that it does not hold vacuously.
    """
    from apo_sym.spatial.lemmas import FACTS, check_fact

    _check(cert["general"] == GENERAL_LEMMAS, "general lemma texts differ from the library's")
    _check(cert["contact"] == CONTACT_LEMMAS, "contact lemma texts differ from the library's")
    labels = [f.get("label") for f in cert["facts"]]
    _check(labels == list(FACTS), f"the facts are {labels}, the library's are {list(FACTS)}")
    for got, fact in zip(cert["facts"], FACTS.values(), strict=True):
        _check(got == fact.certificate(), f"fact {fact.label!r} differs from the library's")
        answer = check_fact(fact.script)
        _check(answer == "unsat", f"fact {fact.label!r}: z3 answered {answer}, not unsat")
        answer = check_fact(fact.hypotheses_script)
        _check(answer == "sat", f"fact {fact.label!r}: its hypotheses are {answer}, not sat")


def _is_contact_row(r: tuple[Fraction, ...]) -> bool:
    n, m = r[:3], r[3:]
    return any(n) and sum(a * b for a, b in zip(n, m, strict=True)) == 0


def verify_partition(cert: Json, states: Json) -> None:
    """Each candidate's status follows from the lemmas and is backed by its evidence."""
    entries = cert["candidates"]
    sigs = [_sig_from_json(e["signature"]) for e in entries]
    _check(sorted(sigs) == sorted(candidate_signatures()), "candidate list is not the 280 pairs")
    state_names = {s["name"] for s in states["states"]}
    counts: dict[str, int] = {"candidates": len(entries)}
    for sig, e in zip(sigs, entries, strict=True):
        general, contact = general_lemmas_violated(sig), contact_lemmas_violated(sig)
        counts[e["status"]] = counts.get(e["status"], 0) + 1
        # closed contacts for Λ = 2, 3 (L <= 5, 6) follows from lineality and span
        _check(
            bool(general) or sig.lineality <= sig.normal_lineality + 3,
            f"{tuple(sig)}: passes the general lemmas with L > Λ + 3",
        )
        if e["status"] == "impossible":
            _check(bool(general) and e["lemmas"] == list(general), f"{tuple(sig)}: lemmas")
        elif e["status"] == "contact at infinity":
            _check(not general and e["lemmas"] == list(contact), f"{tuple(sig)}: lemmas")
            rows = [tuple(parse_rational(x) for x in r) for r in e["rows"]]
            _check(all(len(r) == 6 for r in rows), f"{tuple(sig)}: rows must have 6 entries")
            pure = [r for r in rows if not any(r[:3])]
            _check(bool(pure), f"{tuple(sig)}: no pure moment among the rows")
            _check(
                all(any(r[3:]) for r in pure)
                and all(_is_contact_row(r) for r in rows if any(r[:3])),
                f"{tuple(sig)}: a row is neither a contact row nor a pure moment",
            )
            _check(signature_of_rows(rows) == sig, f"{tuple(sig)}: rows have another signature")
        elif e["status"] == "contact state":
            _check(not general and not contact, f"{tuple(sig)}: a lemma rules this state out")
            _check(e["state"] == spatial_state(sig).name, f"{tuple(sig)}: wrong state name")
            _check(e["state"] in state_names, f"{tuple(sig)}: state has no witness")
        else:
            raise VerificationError(f"{tuple(sig)}: unknown status {e['status']!r}")
    _check(cert["counts"] == counts, f"candidate counts {cert['counts']}, should be {counts}")


def _scene_realises_lines(lines: Json, scene: SpatialScene) -> bool:
    """The scene's contacts are the witness *lines* scaled by one ``s > 0`` (same normals).

    Scaling space by ``s`` maps the row ``(n, m)`` to ``(n, s m)``, an invertible map
    that keeps ``T``: it changes no state.
    """
    if len(lines) != len(scene.contacts):
        return False
    pairs = []
    for (p, n), (q, k) in zip(lines, scene.contacts, strict=True):
        if tuple(n) != tuple(k):
            return False
        pairs += zip(cross3(p, n), cross3(q, k), strict=True)
    ratios = {Fraction(y, x) for x, y in pairs if x}
    zeros_kept = all(y == 0 for x, y in pairs if not x)
    return zeros_kept and len(ratios) <= 1 and min(ratios, default=1) > 0


def verify_states(cert: Json) -> None:
    """Each state's scene is physical and classifies to the state, exactly, two ways."""
    names = [s["name"] for s in cert["states"]]
    _check(names == [s.name for s in SPATIAL_STATES], "state list differs from SPATIAL_STATES")
    for entry in cert["states"]:
        sig = _sig_from_json(entry["signature"])
        scene = _scene_from_json(entry["scene"])
        verify_scene(scene)
        _check(
            _scene_realises_lines(entry["lines"], scene),
            f"{entry['name']}: the witness lines are not the scene's contact lines",
        )
        contacts = [SpatialContact(p, n) for p, n in scene.contacts]
        c, d = classify(contacts), classify_by_double_description(contacts)
        _check(c.signature == sig == d.signature, f"{entry['name']}: scene has another state")
        _check(
            list(c.maintained) == entry["closed"] == list(d.maintained)
            and list(c.maintained_by_translations)
            == entry["closed_by_translations"]
            == list(d.maintained_by_translations),
            f"{entry['name']}: closed contacts differ",
        )
        bound = min_contacts_lower_bound(sig)
        _check(entry["lower_bound"] == bound, f"{entry['name']}: wrong lower bound")
        _check(entry["witness_contacts"] == len(contacts), f"{entry['name']}: contact count")
        expected_min = bound if len(contacts) == bound else None
        _check(entry["min_contacts"] == expected_min, f"{entry['name']}: minimum not proved")


def verify_spatial(out_dir: Path) -> list[str]:
    """Re-read and check every spatial certificate in *out_dir*; a summary per file."""
    d = Path(out_dir)
    lemmas = _read_json(d / "spatial_lemmas.json")
    partition = _read_json(d / "spatial_partition.json")
    states = _read_json(d / "spatial_states.json")
    try:
        verify_lemmas(lemmas)
        verify_partition(partition, states)
        verify_states(states)
    except (KeyError, TypeError, ValueError) as exc:
        raise VerificationError(f"malformed spatial certificate: {exc!r}") from exc
    c = partition["counts"]
    return [
        f"{len(lemmas['facts'])} facts proved (negation unsat, hypotheses sat)",
        f"{len(states['states'])} state scenes",
        f"{c['candidates']} candidates: {c.get('impossible', 0)} impossible, "
        f"{c.get('contact at infinity', 0)} at infinity, {c.get('contact state', 0)} states",
    ]


# ---------------------------------------------------------------- the run


def _reused_witnesses(out_dir: Path) -> tuple[dict, dict] | None:
    try:
        states = _read_json(out_dir / "spatial_states.json")
        partition = _read_json(out_dir / "spatial_partition.json")
    except VerificationError:
        return None
    if states.get("seed") != SEARCH_SEED:
        return None
    try:
        lines = {}
        for entry in states["states"]:
            lines[_sig_from_json(entry["signature"])] = [
                (tuple(int(x) for x in p), tuple(int(x) for x in n)) for p, n in entry["lines"]
            ]
        infinity = {}
        for e in partition["candidates"]:
            if e["status"] == "contact at infinity":
                rows = [tuple(parse_rational(x) for x in r) for r in e["rows"]]
                infinity[_sig_from_json(e["signature"])] = rows
    except (KeyError, TypeError, ValueError, ApoSymError):
        return None  # not reusable: search afresh
    return lines, infinity


def run_spatial_proofs(
    out_dir: Path,
    quick: bool = False,
    say: Callable[[str], None] | None = None,
    progress: Progress | None = None,
) -> list[str]:
    """Write, report and verify the spatial certificates in *out_dir*.

    With ``quick=True`` the witness configurations of certificates already in
    *out_dir* are reused (their scenes are rebuilt and everything is re-verified);
    without them, or without ``quick``, the witnesses are searched afresh.
    """
    from apo_sym.spatial.report import render_spatial_report

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    log = say or (lambda _msg: None)
    reused = _reused_witnesses(out_dir) if quick else None
    if reused is not None:
        witnesses, infinity = reused
        log("reusing the witness configurations in the output directory (quick mode)")
    else:
        log("searching witnesses for the spatial states")
        witnesses = search_witnesses(progress=progress)
        log("searching rows at infinity")
        infinity = search_infinity_witnesses()
    write_json(out_dir / "spatial_lemmas.json", lemmas_certificate())
    write_json(out_dir / "spatial_partition.json", partition_certificate(infinity))
    log("building and classifying the witness scenes")
    write_json(out_dir / "spatial_states.json", states_certificate(witnesses))
    log("verifying the certificates from the written files")
    summary = verify_spatial(out_dir)
    text = render_spatial_report(
        _read_json(out_dir / "spatial_lemmas.json"),
        _read_json(out_dir / "spatial_partition.json"),
        _read_json(out_dir / "spatial_states.json"),
    )
    atomic_write(out_dir / "REPORT.md", text)
    return summary
