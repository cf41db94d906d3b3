"""Certificates of Theorems A, B and C: deterministic JSON, written and re-verified.

Each ``*_certificate`` function computes one certificate as plain JSON data
(exact numbers as strings such as ``"3/5"``); :func:`write_json` writes it with
sorted keys and no timestamps, so a regeneration is byte-identical.  The
``verify_*`` functions take certificate data *read back from disk* and re-check
every claim: each witness by enumerating all faces of its cones (cddlib's double
description through :func:`~apo_sym.core.cone.polyhedral_cone`, not the decision
procedure behind :func:`~apo_sym.classify`), the labels, exclusions and minima from
the SMT-LIB2 statements of :mod:`apo_sym.proofs.lemmas`, and the proof objects by
regenerating them (:func:`verify_proof_objects` runs them in z3).  A failed check
raises :class:`~apo_sym.errors.VerificationError`.

Files (in a certificate directory):

``theorem_a.json``
    The cone types of ``R^2`` and ``R^3`` with fewest-rows witnesses.
``theorem_b.json``
    The 34 candidate invariants, the lemma ruling out each impossible one, a row
    witness for each of the 22 others, and which 4 need a contact at infinity; the
    SMT-LIB2 statements and the digests of their proof objects.
``theorem_c.json``
    Per state, the lower bound on the number of contacts and a witness at it.
``states.json``
    The 18 states in Table 1 order with a minimum-contact witness each.
``corroboration.json``
    Written by the full run only: an exhaustive census of small row sets.
"""

from __future__ import annotations

import itertools
import json
from collections.abc import Callable, Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from apo_sym._io import write_json
from apo_sym.core.classification import OMEGA_ZERO
from apo_sym.core.cone import Vector, polyhedral_cone
from apo_sym.core.decision import Signature
from apo_sym.core.states import STATE_TABLE, State
from apo_sym.errors import ApoSymError, VerificationError
from apo_sym.exact import parse_rational, rational_str
from apo_sym.proofs.enumeration import (
    LEMMAS,
    CensusResult,
    candidate_invariants,
    cone_type_of_rows,
    cone_types,
    contact_from_row,
    impossibility_lemmas,
    min_generators,
    needs_contact_at_infinity,
    pair_invariants,
    state_min_contacts,
    type_witnesses,
)
from apo_sym.proofs.lemmas import (
    NORMAL_FORMS,
    STATEMENTS,
    candidates,
    holds_for,
    run_queries,
    statement_queries,
)

#: The statements of Theorem B's "no other state" half (``theorem_b.json``).
B_STATEMENTS = ("cand", "a", "b", "c", "inf")

__all__ = [
    "CERTIFICATE_FILES",
    "STATE_KEYS",
    "corroboration_certificate",
    "read_json",
    "states_certificate",
    "theorem_a_certificate",
    "theorem_b_certificate",
    "theorem_c_certificate",
    "verify_certificates",
    "verify_corroboration",
    "verify_proof_objects",
    "verify_states",
    "verify_theorem_a",
    "verify_theorem_b",
    "verify_theorem_c",
    "verify_witness_lists",
    "write_json",
]

#: The certificate files every run writes (the full run adds ``corroboration.json``).
CERTIFICATE_FILES = ("theorem_a.json", "theorem_b.json", "theorem_c.json", "states.json")

#: The keys of one entry of ``states.json``.
STATE_KEYS = ("astar_face_dims", "min_contacts", "name", "rank", "t_face_dims", "witness")

Json = Any


# -- writing -------------------------------------------------------------------------------


def read_json(path: Path) -> Json:
    """Read a certificate file; a missing or malformed file is a :class:`VerificationError`."""
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise VerificationError(f"certificate {path} is missing") from exc
    except json.JSONDecodeError as exc:
        raise VerificationError(f"certificate {path} is not valid JSON: {exc}") from exc


def _rows_json(rows: Sequence[Sequence[Fraction]]) -> list[list[str]]:
    return [[rational_str(x) for x in r] for r in rows]


def _contacts_json(rows: Sequence[Vector]) -> list[list[str]]:
    return [contact_from_row(r).as_strings() for r in rows]


def _witness(found: dict[Any, tuple[Vector, ...]], key: Any, what: str) -> tuple[Vector, ...]:
    if key not in found:
        raise VerificationError(f"the witness search found no configuration for {what}")
    return found[key]


def theorem_a_certificate() -> Json:
    """Theorem A: every cone type of ``R^2`` and ``R^3`` with a fewest-rows witness.

    >>> cert = theorem_a_certificate()
    >>> [t["name"] for t in cert["types"]["2"]]
    ['S', 'A', 'C', 'B', 'D', 'E']
    """
    types = {}
    for n in (2, 3):
        witnesses = type_witnesses(n)
        types[str(n)] = [
            {
                "name": t.name,
                "lineality_dim": t.lineality_dim,
                "dim": t.dim,
                "face_dims": list(t.face_dims),
                "min_rows": t.min_generators,
                "witness_rows": _rows_json(_witness(witnesses, t, f"cone type {t.name}")),
            }
            for t in cone_types(n)
        ]
    return {"theorem": "A", "counts": {n: len(v) for n, v in types.items()}, "types": types}


def theorem_b_certificate(
    row_witnesses: dict[Signature, tuple[Vector, ...]],
    contact_witnesses: dict[State, tuple[Vector, ...]],
) -> Json:
    """Theorem B: the status of every candidate invariant, with its evidence.

    Parameters
    ----------
    row_witnesses, contact_witnesses
        From :func:`~apo_sym.proofs.enumeration.pair_witnesses`.
    """
    entries = []
    for cand in candidate_invariants():
        lemmas = impossibility_lemmas(cand)
        state = cand.state
        entry: dict[str, Json] = {
            "invariants": cand.as_list(),
            "astar_face_dims": list(cand.astar_face_dims),
            "t_face_dims": list(cand.t_face_dims),
            "lemmas": list(lemmas),
            "row_witness": None,
            "contact_witness": None,
            "state": None,
        }
        if lemmas:
            entry["status"] = "impossible"
        else:
            entry["row_witness"] = _rows_json(
                _witness(row_witnesses, cand, f"candidate {cand.as_list()}")
            )
            if needs_contact_at_infinity(cand):
                entry["status"] = "contact at infinity"
            else:
                entry["status"] = "contact state"
                if state is None:
                    raise VerificationError(f"candidate {cand.as_list()} is in no Table 1 row")
                entry["state"] = state.value
                entry["contact_witness"] = _contacts_json(
                    _witness(contact_witnesses, state, f"state {state.value}")
                )
        entries.append(entry)
    return {
        "theorem": "B",
        "lemmas": LEMMAS,
        "statements": {k: STATEMENTS[k] for k in B_STATEMENTS},
        "normal_forms": [[list(x), list(xt)] for x, xt in NORMAL_FORMS],
        "proof_objects": {k: [q.line for q in statement_queries(k)] for k in B_STATEMENTS},
        "candidates": entries,
        "counts": _b_counts(entries),
    }


def _b_counts(entries: list[Json]) -> dict[str, int]:
    status = [e["status"] for e in entries]
    return {
        "candidates": len(entries),
        "impossible": status.count("impossible"),
        "realisable": len(entries) - status.count("impossible"),
        "contact at infinity": status.count("contact at infinity"),
        "contact states": status.count("contact state"),
    }


def theorem_c_certificate(contact_witnesses: dict[State, tuple[Vector, ...]]) -> Json:
    """Theorem C: per state, the bound ``r + [l > 0]`` and a contact witness attaining it."""
    entries = []
    for state, info in STATE_TABLE.items():
        lin = 3 - max(info.astar_face_dims)
        entries.append(
            {
                "name": state.value,
                "rank": info.rank,
                "generated_lineality": lin,
                "rows_in_lineality": lin + 1 if lin > 0 else 0,
                "rows_outside_lineality": info.rank - lin,
                "lower_bound": min_generators(info.rank, lin),
                "witness": _contacts_json(_witness(contact_witnesses, state, str(state))),
            }
        )
    return {
        "theorem": "C",
        "statement": STATEMENTS["minc"],
        "proof_objects": [q.line for q in statement_queries("minc")],
        "states": entries,
    }


def states_certificate(contact_witnesses: dict[State, tuple[Vector, ...]]) -> Json:
    """``states.json``: the 18 states in Table 1 order, each with a minimum-contact witness.

    >>> from apo_sym.proofs.enumeration import pair_witnesses
    >>> cert = states_certificate(pair_witnesses()[1])
    >>> cert[2]["name"], cert[2]["min_contacts"], cert[2]["witness"]
    ('A', 1, [['0', '0', '1', '0']])
    """
    return [
        {
            "name": state.value,
            "rank": info.rank,
            "astar_face_dims": list(info.astar_face_dims),
            "t_face_dims": list(info.t_face_dims),
            "min_contacts": state_min_contacts(state),
            "witness": _contacts_json(_witness(contact_witnesses, state, str(state))),
        }
        for state, info in STATE_TABLE.items()
    ]


def corroboration_certificate(result: CensusResult) -> Json:
    """The census of :func:`~apo_sym.proofs.enumeration.census` as JSON (full run only)."""
    order = candidate_invariants()
    return {
        "max_rows": result.max_rows,
        "configurations": result.configurations,
        "row_sets_per_invariant": [
            {
                "invariants": c.as_list(),
                "all_rows": result.counts.get(c, 0),
                "contact_rows": result.contact_counts.get(c, 0),
            }
            for c in order
        ],
        "fewest_contacts": {s.value: n for s, n in result.fewest_contacts.items()},
    }


# -- verification --------------------------------------------------------------------------


def _check(ok: bool, message: str) -> None:
    if not ok:
        raise VerificationError(message)


def _parse_vectors(data: Json, width: int, what: str) -> list[tuple[Fraction, ...]]:
    try:
        out = [tuple(parse_rational(x, what) for x in v) for v in data]
    except (ApoSymError, TypeError) as exc:
        raise VerificationError(f"{what}: not a list of exact rational strings ({exc})") from exc
    _check(all(len(v) == width for v in out), f"{what}: every entry needs {width} numbers")
    return out


def _face_dims(rows: Sequence[Vector], equalities: Sequence[Vector] = ()) -> tuple[int, ...]:
    """Dimensions of all faces of ``{x ∈ R^3 : rows·x ≥ 0, equalities·x = 0}``, enumerated.

    Each subset of the rows set to equality gives a face (cddlib's double description
    of it, through :func:`~apo_sym.core.cone.polyhedral_cone`), and every face arises so,
    from the rows tight on it.  Independent of the decision procedure behind ``classify``.
    """
    dims = set()
    for k in range(len(rows) + 1):
        for tight in itertools.combinations(range(len(rows)), k):
            ineqs = [r for i, r in enumerate(rows) if i not in tight]
            eqs = [rows[i] for i in tight] + list(equalities)
            dims.add(polyhedral_cone(ineqs, equalities=eqs, ambient_dim=3).dim)
    return tuple(sorted(dims))


def _witness_faces(data: Json, what: str) -> tuple[tuple[int, ...], tuple[int, ...], int]:
    """Faces of ``A*`` and ``A* ∩ T`` of a contact witness, and its number of contacts."""
    contacts = _parse_vectors(data, 4, what)
    _check(all(nx != 0 or ny != 0 for _, _, nx, ny in contacts), f"{what}: a zero normal")
    rows = [(nx, ny, px * ny - py * nx) for px, py, nx, ny in contacts]
    return _face_dims(rows), _face_dims(rows, [OMEGA_ZERO]), len(rows)


def verify_theorem_a(cert: Json) -> None:
    """Re-check Theorem A's certificate: all types present once, each witness of its type."""
    for n in (2, 3):
        entries = cert["types"][str(n)]
        expected = cone_types(n)
        _check(len(entries) == len(expected) == cert["counts"][str(n)], f"R^{n}: wrong type count")
        for t, e in zip(expected, entries, strict=True):
            what = f"theorem A, R^{n} type {e['name']}"
            _check(
                (e["lineality_dim"], e["dim"]) == (t.lineality_dim, t.dim), f"{what}: wrong type"
            )
            _check(
                e["face_dims"] == list(t.face_dims) and e["name"] == t.name, f"{what}: bad faces"
            )
            rows = _parse_vectors(e["witness_rows"], n, what)
            _check(cone_type_of_rows(rows, n) == t, f"{what}: witness has another type")
            _check(len(rows) == e["min_rows"] == t.min_generators, f"{what}: witness not at bound")


def verify_theorem_b(cert: Json) -> None:
    """Re-check Theorem B: statements, lemma labels, row and contact witnesses, exclusions.

    The proof objects are checked against a regeneration here (their digests) and run
    by :func:`verify_proof_objects`.
    """
    entries = cert["candidates"]
    cands = candidate_invariants()
    _check([e["invariants"] for e in entries] == [c.as_list() for c in cands], "B: candidate list")
    _check(cert["lemmas"] == LEMMAS, "theorem B: lemma statements differ from the library's")
    _check(
        cert["statements"] == {k: STATEMENTS[k] for k in B_STATEMENTS},
        "theorem B: the SMT-LIB2 statements differ from the library's",
    )
    _check(
        [tuple(c.as_list()) for c in cands] == list(candidates()),
        "theorem B: the candidates are not the values satisfying statement cand",
    )
    _check(
        cert["normal_forms"] == [[list(x), list(xt)] for x, xt in NORMAL_FORMS],
        "theorem B: normal forms",
    )
    states_found = []
    for cand, e in zip(cands, entries, strict=True):
        what = f"theorem B, candidate {cand.as_list()}"
        q = cand.as_list()
        broken = [k for k in ("a", "b", "c") if not holds_for(STATEMENTS[k], q)]
        _check(e["lemmas"] == broken == list(impossibility_lemmas(cand)), f"{what}: lemma labels")
        _check(
            (e["astar_face_dims"], e["t_face_dims"])
            == (list(cand.astar_face_dims), list(cand.t_face_dims)),
            f"{what}: face dimensions",
        )
        if e["status"] == "impossible":
            _check(
                bool(e["lemmas"]) and e["row_witness"] is None, f"{what}: impossible needs a lemma"
            )
            continue
        _check(not e["lemmas"], f"{what}: ruled out by a lemma, yet {e['status']!r}")
        rows = _parse_vectors(e["row_witness"], 3, what)
        _check(pair_invariants(rows) == cand, f"{what}: row witness has other invariants")
        _check(
            (_face_dims(rows), _face_dims(rows, [OMEGA_ZERO]))
            == (cand.astar_face_dims, cand.t_face_dims),
            f"{what}: the row witness has other faces",
        )
        at_infinity = e["status"] == "contact at infinity"
        criterion = not holds_for(STATEMENTS["inf"], q, "(define-fun atinf () Bool false)")
        _check(
            at_infinity == criterion == needs_contact_at_infinity(cand), f"{what}: exclusion status"
        )
        if at_infinity:
            _check(e["contact_witness"] is None, f"{what}: a contact witness at infinity")
            continue
        _check(e["status"] == "contact state", f"{what}: unknown status {e['status']!r}")
        astar, t, _ = _witness_faces(e["contact_witness"], what)
        _check((astar, t) == (cand.astar_face_dims, cand.t_face_dims), f"{what}: witness faces")
        state = (
            STATE_TABLE.get(State(e["state"])) if e["state"] in State._value2member_map_ else None
        )
        _check(
            state is not None and (state.astar_face_dims, state.t_face_dims) == (astar, t),
            f"{what}: the contact witness is not of state {e['state']}",
        )
        states_found.append(e["state"])
    _check(
        sorted(states_found) == sorted(s.value for s in State),
        f"theorem B: contact states {states_found} are not the 18 of Table 1, once each",
    )
    _check(cert["counts"] == _b_counts(entries), "theorem B: counts do not match the entries")
    for k in B_STATEMENTS:
        _check(
            cert["proof_objects"][k] == [x.line for x in statement_queries(k)],
            f"theorem B: the proof objects of statement {k!r} differ from a regeneration",
        )


def _least_count(rank: int, lineality: int) -> int:
    """The least ``m`` at which statement ``minc`` holds for ``(r, l)``."""
    for m in range(5):
        if holds_for(STATEMENTS["minc"], (rank, lineality, 0, 0), f"(define-fun m () Int {m})"):
            return m
    raise VerificationError(f"statement minc holds for no m <= 4 at r={rank}, l={lineality}")


def verify_theorem_c(cert: Json) -> None:
    """Re-check Theorem C: each bound from the proved statement; a witness at it (cddlib)."""
    entries = cert["states"]
    _check([e["name"] for e in entries] == [s.value for s in State], "theorem C: state list")
    _check(cert["statement"] == STATEMENTS["minc"], "theorem C: the statement differs")
    for state, e in zip(State, entries, strict=True):
        what = f"theorem C, state {state.value}"
        info = STATE_TABLE[state]
        lin = 3 - max(info.astar_face_dims)
        _check((e["rank"], e["generated_lineality"]) == (info.rank, lin), f"{what}: invariants")
        _check(e["rows_in_lineality"] == (lin + 1 if lin else 0), f"{what}: rows in lineality")
        _check(e["rows_outside_lineality"] == info.rank - lin, f"{what}: rows outside lineality")
        bound = _least_count(info.rank, lin)
        _check(
            e["lower_bound"] == bound == e["rows_in_lineality"] + e["rows_outside_lineality"],
            f"{what}: lower bound {e['lower_bound']}, the statement gives {bound}",
        )
        astar, t, count = _witness_faces(e["witness"], what)
        _check((astar, t) == (info.astar_face_dims, info.t_face_dims), f"{what}: witness faces")
        _check(count == bound, f"{what}: witness has {count} contacts")
    _check(
        cert["proof_objects"] == [x.line for x in statement_queries("minc")],
        "theorem C: the proof objects differ from a regeneration",
    )


def verify_states(cert: Json) -> None:
    """Re-check ``states.json``: format, Table 1 order, witnesses at the minimum, own state."""
    _check(isinstance(cert, list) and len(cert) == len(State), "states.json: need 18 entries")
    for state, e in zip(State, cert, strict=True):
        what = f"states.json, state {state.value}"
        _check(isinstance(e, dict) and tuple(sorted(e)) == STATE_KEYS, f"{what}: keys")
        info = STATE_TABLE[state]
        _check(e["name"] == state.value, f"{what}: out of Table 1 order ({e['name']})")
        _check(e["rank"] == info.rank, f"{what}: rank")
        _check(e["astar_face_dims"] == list(info.astar_face_dims), f"{what}: faces of A*")
        _check(e["t_face_dims"] == list(info.t_face_dims), f"{what}: faces of A* ∩ T")
        _check(e["min_contacts"] == state_min_contacts(state), f"{what}: min_contacts")
        astar, t, count = _witness_faces(e["witness"], what)
        _check((astar, t) == (info.astar_face_dims, info.t_face_dims), f"{what}: witness faces")
        _check(count == e["min_contacts"], f"{what}: witness size")


def verify_corroboration(cert: Json) -> None:
    """Check a census against Theorems B and C: nothing impossible, no state below its bound."""
    rows = cert["row_sets_per_invariant"]
    _check(sum(r["all_rows"] for r in rows) == cert["configurations"], "census: total")
    for cand, r in zip(candidate_invariants(), rows, strict=True):
        what = f"census, candidate {cand.as_list()}"
        _check(r["invariants"] == cand.as_list(), f"{what}: order")
        if impossibility_lemmas(cand):
            _check(r["all_rows"] == 0, f"{what}: an impossible candidate was realised")
        if needs_contact_at_infinity(cand) or cand.state is None:
            _check(r["contact_rows"] == 0, f"{what}: realised by contact rows")
    fewest = cert["fewest_contacts"]
    for state in State:
        bound = state_min_contacts(state)
        if bound <= cert["max_rows"]:  # the search grid holds a witness at the bound
            _check(state.value in fewest, f"census: {state.value} never seen")
        if state.value in fewest:
            seen = fewest[state.value]
            _check(seen == bound, f"census: {state.value} seen with {seen} rows, bound {bound}")


def verify_witness_lists(theorem_b: Json, theorem_c: Json, states: Json) -> None:
    """The contact witnesses of the three certificates are the same, state by state."""
    from_b = {
        e["state"]: e["contact_witness"]
        for e in theorem_b["candidates"]
        if e["status"] == "contact state"
    }
    from_c = {e["name"]: e["witness"] for e in theorem_c["states"]}
    from_s = {e["name"]: e["witness"] for e in states}
    _check(from_b == from_c == from_s, "the witness lists of theorem_b, theorem_c, states differ")


def verify_proof_objects(
    workers: int = 1, progress: Callable[[int, int], None] | None = None
) -> int:
    """Run every proof object of the library's statements in z3; each must be ``unsat``.

    The certificates' lists were compared with these queries by :func:`verify_theorem_b`
    and :func:`verify_theorem_c`; returns the number of queries run.
    """
    queries = [q for k in (*B_STATEMENTS, "minc") for q in statement_queries(k)]
    answers = run_queries([q.text for q in queries], workers, progress)
    for q, answer in zip(queries, answers, strict=True):
        _check(
            answer == "unsat",
            f"proof object {q.line} of statement {q.label!r} is {answer}, not unsat",
        )
    return len(queries)


def verify_certificates(
    out_dir: Path,
    *,
    run_proofs: bool = True,
    workers: int = 1,
    progress: Callable[[int, int], None] | None = None,
) -> list[str]:
    """Re-read every certificate in *out_dir* and verify it; returns one line per check.

    Parameters
    ----------
    out_dir
        The certificate directory.
    run_proofs
        Run the proof objects in z3 (else only compare them with a regeneration).
    workers
        Processes for the z3 queries.
    progress
        ``progress(done, total)`` for the queries.

    Raises
    ------
    VerificationError
        If a file is missing or malformed, or any claim fails.
    """
    out_dir = Path(out_dir)
    checks = [
        ("theorem_a.json", verify_theorem_a),
        ("theorem_b.json", verify_theorem_b),
        ("theorem_c.json", verify_theorem_c),
        ("states.json", verify_states),
    ]
    if (out_dir / "corroboration.json").exists():
        checks.append(("corroboration.json", verify_corroboration))
    done = []
    loaded = {}
    for name, check in checks:
        try:
            loaded[name] = read_json(out_dir / name)
            check(loaded[name])
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise VerificationError(f"{name}: malformed certificate ({exc!r})") from exc
        done.append(f"{name}: verified")
    try:
        verify_witness_lists(
            loaded["theorem_b.json"], loaded["theorem_c.json"], loaded["states.json"]
        )
    except (KeyError, TypeError) as exc:
        raise VerificationError(f"malformed witness lists ({exc!r})") from exc
    done.append("witness lists agree")
    if run_proofs:
        done.append(f"{verify_proof_objects(workers, progress)} proof objects unsat")
    return done
