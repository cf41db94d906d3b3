"""Certificates of Theorems A, B and C: deterministic JSON, written and re-verified.

Each ``*_certificate`` function computes one certificate as plain JSON data
(exact numbers as strings such as ``"3/5"``); :func:`write_json` writes it with
sorted keys and no timestamps, so a regeneration is byte-identical.  The
``verify_*`` functions take certificate data *read back from disk* and re-check
every claim from the witnesses alone: each witness is recomputed with
:func:`~apo_sym.core.cone.polyhedral_cone` and :func:`~apo_sym.classify`, and every
count is recounted.  A failed check raises :class:`~apo_sym.errors.VerificationError`.

Files (in a certificate directory):

``theorem_a.json``
    The cone types of ``R^2`` and ``R^3`` with fewest-rows witnesses.
``theorem_b.json``
    The 34 candidate invariants, the lemma ruling out each impossible one, a row
    witness for each of the 22 others, and which 4 need a contact at infinity.
``theorem_c.json``
    Per state, the lower bound on the number of contacts and a witness at it.
``states.json``
    The 18 states in Table 1 order with a minimum-contact witness each.
``corroboration.json``
    Written by the full run only: an exhaustive census of small row sets.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from fractions import Fraction
from pathlib import Path
from typing import Any

from apo_sym.core.classification import classify
from apo_sym.core.cone import Vector, polyhedral_cone
from apo_sym.core.states import STATE_TABLE, State
from apo_sym.errors import ApoSymError, VerificationError
from apo_sym.exact import parse_rational, rational_str
from apo_sym.proofs.enumeration import (
    LEMMAS,
    CensusResult,
    PairInvariants,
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
    "verify_states",
    "verify_theorem_a",
    "verify_theorem_b",
    "verify_theorem_c",
    "write_json",
]

#: The certificate files every run writes (the full run adds ``corroboration.json``).
CERTIFICATE_FILES = ("theorem_a.json", "theorem_b.json", "theorem_c.json", "states.json")

#: The keys of one entry of ``states.json``.
STATE_KEYS = ("astar_face_dims", "min_contacts", "name", "rank", "t_face_dims", "witness")

Json = Any


# -- writing -------------------------------------------------------------------------------


def write_json(path: Path, data: Json) -> None:
    """Write *data* deterministically: sorted keys, one-space indent, final newline.

    The file is written atomically (``apo_sym._io.atomic_write``): a failed
    write leaves the previous file in place.
    """
    from apo_sym._io import atomic_write

    atomic_write(path, json.dumps(data, sort_keys=True, indent=1) + "\n")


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
    row_witnesses: dict[PairInvariants, tuple[Vector, ...]],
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
    return {"theorem": "B", "lemmas": LEMMAS, "candidates": entries, "counts": _b_counts(entries)}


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
    return {"theorem": "C", "states": entries}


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


def _classify_witness(data: Json, what: str) -> Any:
    contacts = _parse_vectors(data, 4, what)
    try:
        return classify([((px, py), (nx, ny)) for px, py, nx, ny in contacts])
    except ApoSymError as exc:
        raise VerificationError(
            f"{what}: witness is not a valid contact configuration ({exc})"
        ) from exc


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
    """Re-check Theorem B: lemmas, row witnesses, exclusions, and that 18 states remain."""
    entries = cert["candidates"]
    cands = candidate_invariants()
    _check([e["invariants"] for e in entries] == [c.as_list() for c in cands], "B: candidate list")
    _check(cert["lemmas"] == LEMMAS, "theorem B: lemma statements differ from the library's")
    states_found = []
    for cand, e in zip(cands, entries, strict=True):
        what = f"theorem B, candidate {cand.as_list()}"
        _check(e["lemmas"] == list(impossibility_lemmas(cand)), f"{what}: lemma labels")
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
        rows = _parse_vectors(e["row_witness"], 3, what)
        _check(pair_invariants(rows) == cand, f"{what}: row witness has other invariants")
        at_infinity = e["status"] == "contact at infinity"
        _check(at_infinity == needs_contact_at_infinity(cand), f"{what}: exclusion status")
        if at_infinity:
            _check_face_in_t(rows, what)
            continue
        _check(e["status"] == "contact state", f"{what}: unknown status {e['status']!r}")
        result = _classify_witness(e["contact_witness"], what)
        _check(result.name == e["state"], f"{what}: contact witness classifies as {result.name}")
        _check(pair_invariants([c.row for c in result.contacts]) == cand, f"{what}: witness pair")
        states_found.append(e["state"])
    _check(
        sorted(states_found) == sorted(s.value for s in State),
        f"theorem B: contact states {states_found} are not the 18 of Table 1, once each",
    )
    _check(cert["counts"] == _b_counts(entries), "theorem B: counts do not match the entries")


def _check_face_in_t(rows: list[tuple[Fraction, ...]], what: str) -> None:
    """The excluded witnesses: a row (0, 0, c), and A* has a 2-D face inside T."""
    _check(any(r[0] == 0 and r[1] == 0 for r in rows), f"{what}: no row at infinity")
    astar = polyhedral_cone(rows, ambient_dim=3)
    gens = astar.lines + astar.rays
    in_t = astar.dim == 2 and all(g[2] == 0 for g in gens)
    boundary_is_t = (
        astar.dim == 3 and astar.lineality_dim == 2 and all(g[2] == 0 for g in astar.lines)
    )
    _check(in_t or boundary_is_t, f"{what}: A* has no 2-D face inside T")


def verify_theorem_c(cert: Json) -> None:
    """Re-check Theorem C: each bound from the state's rank and dimension; a witness at it."""
    entries = cert["states"]
    _check([e["name"] for e in entries] == [s.value for s in State], "theorem C: state list")
    for state, e in zip(State, entries, strict=True):
        what = f"theorem C, state {state.value}"
        info = STATE_TABLE[state]
        lin = 3 - max(info.astar_face_dims)
        _check((e["rank"], e["generated_lineality"]) == (info.rank, lin), f"{what}: invariants")
        _check(e["rows_in_lineality"] == (lin + 1 if lin else 0), f"{what}: rows in lineality")
        _check(e["rows_outside_lineality"] == info.rank - lin, f"{what}: rows outside lineality")
        bound = e["rows_in_lineality"] + e["rows_outside_lineality"]
        _check(e["lower_bound"] == bound == min_generators(info.rank, lin), f"{what}: bound")
        result = _classify_witness(e["witness"], what)
        _check(result.state is state, f"{what}: witness classifies as {result.name}")
        _check(
            len(result.contacts) == bound, f"{what}: witness has {len(result.contacts)} contacts"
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
        _check(len(e["witness"]) == e["min_contacts"], f"{what}: witness size")
        result = _classify_witness(e["witness"], what)
        _check(result.state is state, f"{what}: witness classifies as {result.name}")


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


def verify_certificates(out_dir: Path) -> list[str]:
    """Re-read every certificate in *out_dir* and verify it; returns one line per file.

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
    for name, check in checks:
        try:
            check(read_json(out_dir / name))
        except (KeyError, TypeError, ValueError) as exc:
            raise VerificationError(f"{name}: malformed certificate ({exc!r})") from exc
        done.append(f"{name}: verified")
    return done
