"""Readers and writers of the mode formats of other enumerators, and ``.npz`` input.

======================  ======================================================
format                  a mode is written as
======================  ======================================================
``apo`` (this project)  :attr:`~apo_sym.modes.Mode.string`, its dimension and
                        exact witness
``modus`` (C++)         cs: ``0`` kept, ``-`` separating per contact; ss: the
                        cs string then ``+``/``-``/``0`` for the tangent rows
                        of the kept contacts, in order (``[N; T_c]``)
``contact_modes`` (Py)  cs: an array of ``'c'``/``'s'`` per contact; ss: an
                        integer array of length ``n (1 + k)``: per contact 1
                        separating / 0 kept, then per tangent row its sign
                        (0 for a separating contact's rows)
``matlab`` (2-D)        one code per contact: 0 separate, 1 fixed (sticking),
                        2 right sliding (``+t``), 3 left sliding (``−t``)
======================  ======================================================

The ``.npz`` layout is that of the contact_modes and CMGMP test matrices: ``A``
(``n × d``, ``A x ≤ 0`` feasible), ``b`` (zeros) and optionally ``T``
(``n·k × d``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from apo_sym.errors import InputFileError, InvalidInputError
from apo_sym.modes.enumeration import ModeSet, enumerate_modes
from apo_sym.modes.matrix import SNAP_TOLERANCE

__all__ = [
    "FORMATS",
    "from_contact_modes",
    "from_matlab",
    "from_modus",
    "load_npz",
    "modes_from_npz",
    "to_contact_modes",
    "to_matlab",
    "to_modus",
]

#: The mode formats the writers know.
FORMATS = ("apo", "modus", "contact_modes", "matlab")

ModeKey = tuple[str, tuple[tuple[int, ...], ...]]
_SIGN = {"+": 1, "-": -1, "0": 0}


def to_modus(modes: ModeSet) -> list[str]:
    """The modus strings (cs, then the kept contacts' tangent signs).

    >>> from apo_sym.modes import contact_modes
    >>> to_modus(contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))], friction=True))[:3]
    ['0000', '00++', '00--']
    """
    return [m.string for m in modes]


def from_modus(strings: Iterable[str], n: int, k: int = 0) -> list[ModeKey]:
    """Parse modus strings of *n* contacts with *k* tangent rows each into mode keys.

    >>> from_modus(["0-0", "00+0"], 2, 1)
    [('0-', ((0,), ())), ('00', ((1,), (0,)))]

    Raises
    ------
    InvalidInputError
        For a string of the wrong length or with a character outside ``0 - +``.
    """
    out = []
    for s in strings:
        s = s.strip()
        cs, rest = s[:n], s[n:]
        if len(cs) != n or set(cs) - {"0", "-"}:
            raise InvalidInputError(f"modus string {s!r}: expected {n} characters of 0 and -")
        kept = cs.count("0")
        if k == 0 and rest:
            # A cs string needs nothing more; an ss string of k = 0 has no tangents.
            raise InvalidInputError(f"modus string {s!r}: {len(rest)} characters too many")
        if k and len(rest) != kept * k:
            raise InvalidInputError(
                f"modus string {s!r}: expected {kept * k} tangent signs for {kept} kept contacts"
            )
        if set(rest) - set(_SIGN):
            raise InvalidInputError(f"modus string {s!r}: tangent signs must be +, - or 0")
        tangents: list[tuple[int, ...]] = []
        pos = 0
        for c in cs:
            if c == "0" and k:
                tangents.append(tuple(_SIGN[ch] for ch in rest[pos : pos + k]))
                pos += k
            else:
                tangents.append(())
        out.append((cs, tuple(tangents)))
    return out


def to_contact_modes(modes: ModeSet) -> Any:
    """contact_modes arrays: ``'c'``/``'s'`` (cs, ``k = 0``) or ±1/0 of length ``n(1+k)``.

    >>> from apo_sym.modes import contact_modes
    >>> ms = contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))], friction=True)
    >>> to_contact_modes(ms)[1].tolist()
    [0, 0, 1, 1]
    >>> to_contact_modes(contact_modes([((0, 0), (0, 1))])).tolist()
    [['c'], ['s']]
    """
    import numpy as np

    n, k = modes.n_contacts, modes.k
    if k == 0:
        return np.array(
            [["c" if c == "0" else "s" for c in m.contacts] for m in modes], dtype="<U1"
        )
    out = np.zeros((len(modes), n * (1 + k)), dtype=np.int64)
    for row, m in enumerate(modes):
        for i, (c, t) in enumerate(zip(m.contacts, m.tangents, strict=True)):
            if c == "-":
                out[row, i] = 1
            else:
                out[row, n + i * k : n + (i + 1) * k] = t
    return out


def from_contact_modes(array: Any, n: int, k: int = 0) -> list[ModeKey]:
    """Parse contact_modes arrays (``'c'``/``'s'`` rows, or ±1/0 rows) into mode keys.

    >>> from_contact_modes([["c", "s"]], 2)
    [('0-', ((), ()))]
    >>> from_contact_modes([[0, 1, -1, 0]], 2, 1)
    [('0-', ((-1,), ()))]
    """
    rows = array.tolist() if hasattr(array, "tolist") else list(array)
    out = []
    for r in rows:
        r = list(r)
        if k == 0:
            if len(r) != n or set(map(str, r)) - {"c", "s"}:
                raise InvalidInputError(f"cs row {r!r}: expected {n} entries of 'c' and 's'")
            out.append(("".join("0" if c == "c" else "-" for c in map(str, r)), ((),) * n))
            continue
        if len(r) != n * (1 + k) or any(int(v) != v or int(v) not in (-1, 0, 1) for v in r):
            raise InvalidInputError(f"ss row {r!r}: expected {n * (1 + k)} entries of -1, 0, 1")
        r = [int(v) for v in r]
        if any(v not in (0, 1) for v in r[:n]):
            raise InvalidInputError(f"ss row {r!r}: contact entries must be 0 (kept) or 1")
        cs = "".join("-" if v else "0" for v in r[:n])
        tangents = []
        for i, c in enumerate(cs):
            t = tuple(r[n + i * k : n + (i + 1) * k])
            if c == "-" and any(t):
                raise InvalidInputError(f"ss row {r!r}: separating contact {i} has tangent signs")
            tangents.append(t if c == "0" else ())
        out.append((cs, tuple(tangents)))
    return out


_MATLAB = {"-": 0, 0: 1, 1: 2, -1: 3}
_FROM_MATLAB = {0: ("-", ()), 1: ("0", (0,)), 2: ("0", (1,)), 3: ("0", (-1,))}


def to_matlab(modes: ModeSet) -> list[list[int]]:
    """MATLAB codes per contact (planar friction, one tangent row per contact).

    >>> from apo_sym.modes import contact_modes
    >>> to_matlab(contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))], friction=True))[:3]
    [[1, 1], [2, 2], [3, 3]]
    """
    if modes.k != 1:
        raise InvalidInputError(f"the MATLAB codes need one tangent row per contact, k={modes.k}")
    return [
        [
            _MATLAB["-"] if c == "-" else _MATLAB[t[0]]
            for c, t in zip(m.contacts, m.tangents, strict=True)
        ]
        for m in modes
    ]


def from_matlab(codes: Iterable[Sequence[int]]) -> list[ModeKey]:
    """Parse MATLAB code rows into mode keys.

    >>> from_matlab([[0, 2]])
    [('-0', ((), (1,)))]
    """
    out = []
    for row in codes:
        parts = []
        for v in row:
            if v not in _FROM_MATLAB:
                raise InvalidInputError(f"MATLAB code {v!r}: expected 0, 1, 2 or 3")
            parts.append(_FROM_MATLAB[int(v)])
        out.append(("".join(c for c, _ in parts), tuple(t for _, t in parts)))
    return out


def load_npz(path: str | Path) -> tuple[Any, Any, Any]:
    """``(A, b, T)`` from an ``.npz`` file (``T`` is ``None`` when absent).

    Raises
    ------
    InputFileError
        For an unreadable file, a missing ``A``, a non-zero ``b`` or bad shapes.
    """
    import numpy as np

    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {key: data[key] for key in data.files}
    except (OSError, ValueError) as exc:
        raise InputFileError(f"{path}: not a readable .npz file ({exc})") from None
    if "A" not in arrays:
        raise InputFileError(f"{path}: expected an array A (n x d, A x <= 0 feasible)")
    A = arrays["A"]
    if A.ndim != 2 or A.shape[0] == 0:
        raise InputFileError(f"{path}: A must be a non-empty 2-D array, got shape {A.shape}")
    b = arrays.get("b")
    if b is not None:
        if b.size not in (0, A.shape[0]) or np.any(b != 0):
            raise InputFileError(
                f"{path}: b must be zeros of length {A.shape[0]} (modes of a cone)"
            )
    T = arrays.get("T")
    if T is not None and T.size == 0:
        T = None
    if T is not None and (T.ndim != 2 or T.shape[1] != A.shape[1] or T.shape[0] % A.shape[0]):
        raise InputFileError(
            f"{path}: T must be (n*k) x {A.shape[1]} with n = {A.shape[0]}, got shape {T.shape}"
        )
    return A, b, T


def modes_from_npz(
    path: str | Path,
    *,
    friction: bool = True,
    include_zero: bool = True,
    include_separating: bool = True,
    snap: float | None = SNAP_TOLERANCE,
) -> ModeSet:
    """:func:`~apo_sym.modes.enumerate_modes` of the matrices in an ``.npz`` file (``A x ≤ 0``).

    With ``friction=False`` the tangent rows ``T`` are ignored (cs modes only).
    """
    A, _, T = load_npz(path)
    try:
        return enumerate_modes(
            A,
            T if friction else None,
            feasible="le",
            include_zero=include_zero,
            include_separating=include_separating,
            snap=snap,
        )
    except InvalidInputError as exc:
        raise InputFileError(f"{path}: {exc}") from None
