"""Reading ``states.json`` back: each state's witness, re-verified on the way in.

The writer is :func:`~apo_sym.proofs.certificates.states_certificate`; this is its
reader, used by the figures and anyone who wants the witnesses as objects.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from apo_sym._io import read_json_list
from apo_sym.core.classification import Classification, classify
from apo_sym.core.contact import Contact
from apo_sym.core.states import STATE_TABLE, State
from apo_sym.errors import VerificationError

__all__ = ["StateRecord", "load_states"]


@dataclass(frozen=True)
class StateRecord:
    """One state of the certificate, re-verified: its witness and minimum contacts."""

    state: State
    min_contacts: int
    witness: tuple[Contact, ...]
    classification: Classification


# --- reading and verifying the state certificate ----------------------------------------


def load_states(path: Path | str) -> tuple[StateRecord, ...]:
    """Read ``states.json`` and re-verify every entry by classifying its witness.

    Raises
    ------
    VerificationError
        If the file is not the certificate's JSON format.
    VerificationError
        If a witness does not classify to its state, its rank or face dimensions
        disagree with the certificate or with Table 1, its size differs from the
        stated minimum, or the 18 states are not all present in Table 1's order.
    """
    path = Path(path)
    entries = read_json_list(path, "state")
    records = tuple(_record(entry, path, i) for i, entry in enumerate(entries))
    names = [r.state.value for r in records]
    expected = [s.value for s in State]
    if names != expected:
        raise VerificationError(
            f"{path}: states must be the 18 of Table 1 in order {expected}, got {names}"
        )
    return records


def _record(entry: Any, path: Path, index: int) -> StateRecord:
    where = f"{path}: entry {index}"
    keys = {"name", "rank", "astar_face_dims", "t_face_dims", "min_contacts", "witness"}
    if not isinstance(entry, dict) or not keys <= set(entry):
        raise VerificationError(f"{where}: expected an object with keys {sorted(keys)}")
    try:
        state = State(entry["name"])
        witness = tuple(Contact.from_strings(item) for item in entry["witness"])
        stated = (int(entry["rank"]), tuple(entry["astar_face_dims"]), tuple(entry["t_face_dims"]))
        min_contacts = int(entry["min_contacts"])
    except (ValueError, TypeError) as exc:
        raise VerificationError(f"{where}: {exc}") from None
    result = classify(witness)
    computed = (result.rank, result.astar_face_dims, result.t_face_dims)
    info = STATE_TABLE[state]
    table = (info.rank, info.astar_face_dims, info.t_face_dims)
    if result.state is not state:
        raise VerificationError(f"{where}: the witness of {state} classifies as {result.name}")
    if computed != stated or computed != table:
        raise VerificationError(
            f"{where}: {state} computed (rank, faces A*, faces A*∩T) = {computed}, "
            f"certificate says {stated}, Table 1 says {table}"
        )
    if len(witness) != min_contacts:
        raise VerificationError(
            f"{where}: the witness of {state} has {len(witness)} contacts, "
            f"but its minimum is stated as {min_contacts}"
        )
    return StateRecord(state, min_contacts, witness, result)
