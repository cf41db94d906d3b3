"""The mode formats of other enumerators: writers and readers, one registry entry each.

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

``to_<format>`` and ``from_<format>`` convert between a
:class:`~apo_sym.modes.ModeSet` and the format's own values (strings, arrays,
code rows); :data:`MODE_FORMATS` maps each format name to a :class:`ModeFormat`
that writes a mode set as lines of text, one per mode, and reads such lines back
(:func:`write_modes`, :func:`read_modes`).  A new format is one entry there: the
``apo-sym modes --format`` choices are its keys.
"""

from __future__ import annotations

import itertools
import numbers
from collections.abc import Callable, Iterable, Sequence, Sized
from dataclasses import dataclass
from typing import Any

from apo_sym.errors import InvalidInputError
from apo_sym.modes.enumeration import ModeSet

__all__ = [
    "FORMATS",
    "MODE_FORMATS",
    "MODE_ITERATOR_LIMIT",
    "ModeFormat",
    "from_contact_modes",
    "from_matlab",
    "from_modus",
    "read_modes",
    "to_contact_modes",
    "to_matlab",
    "to_modus",
    "write_modes",
]

ModeKey = tuple[str, tuple[tuple[int, ...], ...]]

#: Most modes (rows, strings or lines) read from an iterator that is not a sized
#: collection: an endless iterator is refused instead of filling the memory.
MODE_ITERATOR_LIMIT = 100_000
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
        For a value that is not a string, a string of the wrong length or with a
        character outside ``0 - +``, or a bad *n* or *k*.
    """
    _check_counts(n, k)
    out = []
    for index, s in enumerate(_items(strings, "modus strings")):
        if not isinstance(s, str):
            raise InvalidInputError(f"modus string {index} must be a str, got {_short(s)}")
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


def _check_counts(n: Any, k: Any) -> None:
    for name, value, least in (("n", n, 1), ("k", k, 0)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < least:
            raise InvalidInputError(f"{name} must be an int >= {least}, got {_short(value)}")


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:55] + "..."


def _items(values: Any, what: str) -> list[Any]:
    """The items of a list, tuple, NumPy array or other iterable of rows (not a string)."""
    if hasattr(values, "tolist") and not isinstance(values, (list, tuple)):
        values = values.tolist()
    if isinstance(values, (str, bytes)) or not isinstance(values, Iterable):
        raise InvalidInputError(f"{what} must be a list of rows, got {_short(values)}")
    if isinstance(values, Sized):
        return list(values)
    items = list(itertools.islice(values, MODE_ITERATOR_LIMIT + 1))
    if len(items) > MODE_ITERATOR_LIMIT:
        raise InvalidInputError(
            f"{what}: the iterator gave more than MODE_ITERATOR_LIMIT = {MODE_ITERATOR_LIMIT} "
            "items (an endless iterator?); pass a list"
        )
    return items


def _row(value: Any, what: str) -> list[Any]:
    """One row of a mode array: a sequence of entries (not a string)."""
    if hasattr(value, "tolist") and not isinstance(value, (list, tuple)):
        value = value.tolist()
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise InvalidInputError(f"{what} must be a sequence of entries, got {_short(value)}")
    return list(value)


def _sign_entry(value: Any, allowed: tuple[int, ...]) -> int | None:
    """*value* as one of the ints *allowed* (an integral int or float), else None."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return None
    try:
        as_int = int(value)
    except (OverflowError, ValueError):  # inf, nan
        return None
    return as_int if as_int == value and as_int in allowed else None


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
    chunks = list(modes.chunks())
    if k == 0:
        kept = np.concatenate([c.kept for c in chunks]) if chunks else np.zeros((0, n), bool)
        return np.where(kept, "c", "s").astype("<U1")
    if not chunks:
        return np.zeros((0, n * (1 + k)), dtype=np.int64)
    return np.concatenate([c.signs for c in chunks]).astype(np.int64)


def from_contact_modes(array: Any, n: int, k: int = 0) -> list[ModeKey]:
    """Parse contact_modes arrays (``'c'``/``'s'`` rows, or ±1/0 rows) into mode keys.

    >>> from_contact_modes([["c", "s"]], 2)
    [('0-', ((), ()))]
    >>> from_contact_modes([[0, 1, -1, 0]], 2, 1)
    [('0-', ((-1,), ()))]

    Raises
    ------
    InvalidInputError
        For a row of the wrong length or with an entry outside the format.
    """
    _check_counts(n, k)
    out = []
    for index, raw in enumerate(_items(array, "contact_modes rows")):
        r = _row(raw, f"contact_modes row {index}")
        if k == 0:
            if len(r) != n or any(c not in ("c", "s") for c in r):
                raise InvalidInputError(f"cs row {_short(r)}: expected {n} entries of 'c' and 's'")
            out.append(("".join("0" if c == "c" else "-" for c in r), ((),) * n))
            continue
        signs = [_sign_entry(v, (-1, 0, 1)) for v in r]
        if len(r) != n * (1 + k) or None in signs:
            raise InvalidInputError(
                f"ss row {_short(r)}: expected {n * (1 + k)} entries of -1, 0, 1"
            )
        if any(v not in (0, 1) for v in signs[:n]):
            raise InvalidInputError(f"ss row {_short(r)}: contact entries must be 0 (kept) or 1")
        cs = "".join("-" if v else "0" for v in signs[:n])
        tangents = []
        for i, c in enumerate(cs):
            t = tuple(signs[n + i * k : n + (i + 1) * k])
            if c == "-" and any(t):
                raise InvalidInputError(
                    f"ss row {_short(r)}: separating contact {i} has tangent signs"
                )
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

    Raises
    ------
    InvalidInputError
        For a row that is not a sequence of the codes 0, 1, 2, 3.
    """
    out = []
    for index, raw in enumerate(_items(codes, "MATLAB code rows")):
        parts = []
        for v in _row(raw, f"MATLAB code row {index}"):
            code = _sign_entry(v, (0, 1, 2, 3))
            if code is None:
                raise InvalidInputError(f"MATLAB code {_short(v)}: expected 0, 1, 2 or 3")
            parts.append(_FROM_MATLAB[code])
        out.append(("".join(c for c, _ in parts), tuple(t for _, t in parts)))
    return out


# --- the registry: each format as lines of text ------------------------------------------


@dataclass(frozen=True)
class ModeFormat:
    """One mode format: how a mode set is written as lines of text and read back."""

    name: str
    #: ``write(modes)``: one line per mode.
    write: Callable[[ModeSet], list[str]]
    #: ``read(lines, n, k)``: the mode keys of lines written for *n* contacts, *k*
    #: tangent rows each.
    read: Callable[[Sequence[str], int, int], list[ModeKey]]
    #: What a line holds, in a few words.
    description: str


def _write_apo(modes: ModeSet) -> list[str]:
    return [
        "\t".join(
            [m.string, f"dim={m.dim}", f"state={m.state or '-'}", ",".join(map(str, m.witness))]
        )
        for m in modes
    ]


def _read_apo(lines: Sequence[str], n: int, k: int) -> list[ModeKey]:
    return from_modus([line.split("\t", 1)[0] for line in lines], n, k)


def _write_contact_modes(modes: ModeSet) -> list[str]:
    return _joined(to_contact_modes(modes).tolist())


def _read_contact_modes(lines: Sequence[str], n: int, k: int) -> list[ModeKey]:
    rows = [line.split() for line in lines] if k == 0 else _integer_rows(lines, "contact_modes")
    return from_contact_modes(rows, n, k)


def _write_matlab(modes: ModeSet) -> list[str]:
    return _joined(to_matlab(modes))


def _read_matlab(lines: Sequence[str], n: int, k: int) -> list[ModeKey]:
    return from_matlab(_integer_rows(lines, "matlab"))


def _joined(rows: Iterable[Iterable[Any]]) -> list[str]:
    return [" ".join(str(v) for v in row) for row in rows]


def _integer_rows(lines: Sequence[str], fmt: str) -> list[list[int]]:
    try:
        return [[int(v) for v in line.split()] for line in lines]
    except ValueError:
        raise InvalidInputError(f"{fmt} lines must hold integers separated by spaces") from None


#: The mode formats, by name: each writes a mode set as lines and reads them back.
MODE_FORMATS: dict[str, ModeFormat] = {
    f.name: f
    for f in (
        ModeFormat(
            "apo",
            _write_apo,
            _read_apo,
            "the mode string, dim=, state= and the exact witness, tab-separated",
        ),
        ModeFormat(
            "modus",
            to_modus,
            from_modus,
            "0/- per contact, then +/-/0 per tangent row of the kept contacts",
        ),
        ModeFormat(
            "contact_modes",
            _write_contact_modes,
            _read_contact_modes,
            "c/s per contact, or 1/0 per contact then the tangent signs",
        ),
        ModeFormat(
            "matlab",
            _write_matlab,
            _read_matlab,
            "one code per contact: 0 separate, 1 fixed, 2 right, 3 left (planar friction)",
        ),
    )
}

#: The names of the mode formats, in the order of :data:`MODE_FORMATS`.
FORMATS: tuple[str, ...] = tuple(MODE_FORMATS)


def _format(fmt: str) -> ModeFormat:
    try:
        return MODE_FORMATS[fmt]
    except KeyError:
        known = ", ".join(MODE_FORMATS)
        raise InvalidInputError(f"unknown mode format {fmt!r} (known: {known})") from None


def write_modes(modes: ModeSet, fmt: str = "apo") -> list[str]:
    """The lines of *modes* in the format *fmt*, one per mode.

    >>> from apo_sym.modes import contact_modes
    >>> write_modes(contact_modes([((0, 0), (0, 1))], friction=True), "matlab")
    ['1', '2', '3', '0']

    Raises
    ------
    InvalidInputError
        For an unknown format, or modes the format cannot express.
    """
    return _format(fmt).write(modes)


def read_modes(lines: Iterable[str], fmt: str, n: int, k: int = 0) -> list[ModeKey]:
    """The mode keys of *lines* written in the format *fmt* for *n* contacts, *k* tangents each.

    >>> read_modes(["1", "2", "0"], "matlab", 1, 1)
    [('0', ((0,),)), ('0', ((1,),)), ('-', ((),))]

    Raises
    ------
    InvalidInputError
        For an unknown format, a line that is not a string or not of the format.
    """
    reader = _format(fmt).read
    _check_counts(n, k)
    items = _items(lines, "lines")
    for index, line in enumerate(items):
        if not isinstance(line, str):
            raise InvalidInputError(f"line {index} must be a str, got {_short(line)}")
    return reader(items, n, k)
