"""Modes and mode sets: compact, with witnesses on demand.

A :class:`ModeSet` keeps the modes of each decoupled component as sign arrays
(a private ``Block`` per component) and the modes of the whole configuration as
their product, never as one Python object per mode until one is asked for:
``len`` is a product, ``ms[i]`` decodes one index, iteration builds the
:class:`Mode` objects chunk by chunk, and :meth:`ModeSet.chunks` streams the sign
arrays themselves.  A witness is lifted from the components' coordinates to twist
space when a mode is built, and checked exactly against every row first.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from functools import cached_property
from typing import Any, overload

import numpy as np

from apo_sym.errors import InvalidInputError, VerificationError
from apo_sym.modes._blocks import Block, exact_array, primitive_rows, products
from apo_sym.modes.matrix import SnappedEntry

__all__ = ["Mode", "ModeChunk", "ModeSet"]

IntVec = tuple[int, ...]
_SIGN_CHAR = {1: "+", -1: "-", 0: "0"}
#: Modes built per step of an iteration (bounded memory, vectorised lifting and checks).
CHUNK = 4096


@dataclass(frozen=True)
class Mode:
    """One contact mode.

    Attributes
    ----------
    contacts
        One character per contact: ``'0'`` kept, ``'-'`` separating (modus convention).
    tangents
        Per contact, the signs (``1``, ``-1``, ``0``) of its tangent rows at the
        witness; ``()`` for a separating contact or when there are no tangents.
    witness
        A twist realising the mode: a primitive integer vector, checked exactly.
    dim
        Dimension of the mode's cell (a relatively open polyhedral cone).
    state
        For planar cs modes made by :func:`apo_sym.modes.contact_modes`: the contact
        state (of the 18) of the kept contacts; otherwise ``None``.
    """

    contacts: str
    tangents: tuple[tuple[int, ...], ...]
    witness: IntVec
    dim: int
    state: str | None = None

    @property
    def kept(self) -> tuple[int, ...]:
        """Indices of the kept contacts."""
        return tuple(i for i, c in enumerate(self.contacts) if c == "0")

    @property
    def separating(self) -> tuple[int, ...]:
        """Indices of the separating contacts."""
        return tuple(i for i, c in enumerate(self.contacts) if c == "-")

    @property
    def key(self) -> tuple[str, tuple[tuple[int, ...], ...]]:
        """``(contacts, tangents)``: what identifies the mode."""
        return (self.contacts, self.tangents)

    @property
    def string(self) -> str:
        """The modus string: the cs string, then ``+``/``-``/``0`` for the kept contacts' tangents.

        >>> Mode("0-", ((1, 0), ()), (1, 0, 0), 2).string
        '0-+0'
        """
        return self.contacts + "".join(_SIGN_CHAR[s] for t in self.tangents for s in t)

    def __str__(self) -> str:
        return self.string


@dataclass(frozen=True)
class ModeChunk:
    """Consecutive modes of a set as arrays (:meth:`ModeSet.chunks`): no Python object per mode.

    Attributes
    ----------
    start
        Index of the first mode of the chunk in its set.
    kept
        ``(G, n)`` bool: contact kept (``'0'``) or separating (``'-'``).
    tangents
        ``(G, n·k)`` int8: the sign of each tangent row (0 for separating contacts).
    dims
        ``(G,)`` int64: the dimension of each mode's cell.
    """

    start: int
    kept: np.ndarray
    tangents: np.ndarray
    dims: np.ndarray

    def __len__(self) -> int:
        return len(self.dims)

    @property
    def signs(self) -> np.ndarray:
        """``(G, n(1+k))`` int8 in contact_modes' layout: 1 separating / 0 kept, then signs."""
        return np.concatenate([(~self.kept).astype(np.int8), self.tangents], axis=1)


@dataclass(frozen=True, eq=False)
class Product:
    """The structure behind a mode set: the components' blocks and the way to twists."""

    #: One block per component, its modes ordered.
    blocks: tuple[Block, ...]
    #: The global contact index of each of a block's contacts.
    owners: tuple[tuple[int, ...], ...]
    #: Sorted product indices left out (the zero twist's mode, the all-separating mode).
    excluded: tuple[int, ...]
    #: ``x = lift · y`` (+ shift, then made primitive) from the stacked component witnesses.
    lift: np.ndarray
    shift: np.ndarray | None
    #: Dimension of the twists no row sees (added to every mode's dimension).
    free: int
    #: The ``≥ 0`` contact rows and the tangent rows as integers, for the checks.
    check_rows: np.ndarray
    n: int
    k: int
    states: Callable[[str], str] | None = None

    @cached_property
    def sizes(self) -> tuple[int, ...]:
        return tuple(len(b) for b in self.blocks)

    @cached_property
    def total(self) -> int:
        out = 1
        for s in self.sizes:
            out *= s
        return out - len(self.excluded)

    def index(self, position: int) -> int:
        """The product index of the mode at *position* (skipping the excluded)."""
        g = position
        for e in self.excluded:
            if g >= e:
                g += 1
        return g

    def position(self, g: int) -> int | None:
        if g in self.excluded:
            return None
        return g - sum(1 for e in self.excluded if e < g)

    def digits(self, products_: np.ndarray) -> list[np.ndarray]:
        if not self.blocks:
            return []
        return list(np.unravel_index(products_, self.sizes)) if len(products_) else []

    def chunk(self, start: int, stop: int) -> ModeChunk:
        """The modes at positions ``start … stop − 1`` as arrays."""
        g = self._products(start, stop)
        kept, tangents, dims, _ = self._arrays(g, witnesses=False)
        return ModeChunk(start, kept, tangents, dims)

    def _products(self, start: int, stop: int) -> np.ndarray:
        g = np.arange(start, stop, dtype=np.int64)
        for e in self.excluded:
            g[g >= e] += 1
        return g

    def _arrays(
        self, g: np.ndarray, *, witnesses: bool
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None]:
        count = len(g)
        kept = np.zeros((count, self.n), dtype=bool)
        tangents = np.zeros((count, self.n * self.k), dtype=np.int8)
        dims = np.full(count, self.free, dtype=np.int64)
        parts = []
        for block, owner, digit in zip(self.blocks, self.owners, self.digits(g), strict=True):
            kept[:, list(owner)] = block.kept[digit]
            if self.k:
                columns = [c * self.k + j for c in owner for j in range(self.k)]
                tangents[:, columns] = block.tangents[digit]
            dims += block.dims[digit]
            if witnesses:
                parts.append(block.y[digit])
        x = None
        if witnesses:
            x = self._twists(parts, count)
        return kept, tangents, dims, x

    def _twists(self, parts: list[np.ndarray], count: int) -> np.ndarray:
        """Lift stacked component witnesses to primitive twists, and check them exactly."""
        width = self.lift.shape[0]
        if parts and sum(p.shape[1] for p in parts):
            if any(p.dtype == object for p in parts):
                parts = [p.astype(object) for p in parts]
            y = np.concatenate(parts, axis=1)
            x = products(y, self.lift.T)
        else:
            x = np.zeros((count, width), dtype=np.int64)
        if self.shift is not None:
            big = int(np.abs(x).max(initial=0)) + int(np.abs(self.shift).max(initial=0))
            if x.dtype == object or self.shift.dtype == object or big >= 2**62:
                x = x.astype(object) + self.shift.astype(object)
            else:
                x = x + self.shift
        return primitive_rows(x)

    def check(self, kept: np.ndarray, tangents: np.ndarray, x: np.ndarray) -> None:
        """Every twist realises its mode (contact rows ``≥ 0``, zero exactly on kept ones)."""
        values = products(x, self.check_rows.T)
        normal = values[:, : self.n]
        bad = (normal < 0) | ((normal == 0) != kept)
        if self.k:
            t = np.sign(values[:, self.n :]).astype(np.int8)
            mask = np.repeat(kept, self.k, axis=1)
            bad_t = (np.where(mask, t, 0) != tangents).any(axis=1)
        else:
            bad_t = np.zeros(len(x), dtype=bool)
        wrong = np.flatnonzero(bad.any(axis=1) | bad_t)
        if wrong.size:
            raise VerificationError(
                f"the witness {tuple(x[wrong[0]].tolist())} does not realise its mode"
            )

    def modes(self, start: int, stop: int) -> list[Mode]:
        """The modes at positions ``start … stop − 1``, built and checked."""
        g = self._products(start, stop)
        kept, tangents, dims, x = self._arrays(g, witnesses=True)
        assert x is not None
        self.check(kept, tangents, x)
        return _as_modes(kept, tangents, dims, x, self.k, self.states)

    def find(self, kept: Sequence[bool], tangents: Sequence[int]) -> int | None:
        """The position of the mode with these signs, or ``None``."""
        g = 0
        for lookup, owner, size in zip(self.lookups, self.owners, self.sizes, strict=True):
            local = lookup.get(_local_key(kept, tangents, owner, self.k))
            if local is None:
                return None
            g = g * size + local
        return self.position(g)

    @cached_property
    def lookups(self) -> list[dict[bytes, int]]:
        """Per block, its modes' sign rows (as bytes) to their local index."""
        out = []
        for block in self.blocks:
            rows = np.concatenate([block.kept.astype(np.int8), block.tangents], axis=1)
            out.append({r.tobytes(): i for i, r in enumerate(rows)})
        return out


def _local_key(
    kept: Sequence[bool], tangents: Sequence[int], owner: Sequence[int], k: int
) -> bytes:
    local_kept = [bool(kept[c]) for c in owner]
    local_t = [tangents[c * k + j] for c in owner for j in range(k)]
    return np.array([*local_kept, *local_t], dtype=np.int8).tobytes()


def _as_modes(
    kept: np.ndarray,
    tangents: np.ndarray,
    dims: np.ndarray,
    x: np.ndarray,
    k: int,
    states: Callable[[str], str] | None,
) -> list[Mode]:
    count, n = kept.shape
    if not count:
        return []
    cs = _char_rows(kept)
    if k:
        # each contact's k signs as one base-3 code, its tuple looked up (shared tuples)
        digits = (tangents.reshape(count, n, k).astype(np.int64) + 1) * (3 ** np.arange(k))
        codes = np.where(kept, digits.sum(axis=2), -1).tolist()
        table = _sign_tuples(k)
        look = table.__getitem__
        tans = [tuple(map(look, row)) for row in codes]
    else:
        tans = [((),) * n] * count
    names = list(map(states, cs)) if states else [None] * count
    return list(map(Mode, cs, tans, map(tuple, x.tolist()), dims.tolist(), names))


def _char_rows(kept: np.ndarray) -> list[str]:
    """The cs string of each row of *kept*: one NumPy view, no Python loop per character."""
    count, n = kept.shape
    if n == 0:
        return [""] * count
    codes = np.where(kept, ord("0"), ord("-")).astype(np.uint32)
    return np.ascontiguousarray(codes).view(f"<U{n}").ravel().tolist()


_SIGN_TUPLES: dict[int, list[tuple[int, ...]]] = {}


def _sign_tuples(k: int) -> list[tuple[int, ...]]:
    """The tuple of k signs of each base-3 code (index −1: the separating contact's ``()``)."""
    if k not in _SIGN_TUPLES:
        table = []
        for code in range(3**k):
            table.append(tuple((code // 3**j) % 3 - 1 for j in range(k)))
        _SIGN_TUPLES[k] = [*table, ()]  # code -1 reads the last entry
    return _SIGN_TUPLES[k]


@dataclass(frozen=True)
class ModeSet(Sequence[Mode]):
    """The modes of a contact configuration, with the exact rows they were computed from.

    The modes are kept compact (sign arrays per decoupled component, their product
    for the whole set); a :class:`Mode`, with its witness lifted and checked, is
    built when it is asked for.  Order: one component's modes by increasing
    dimension, then number of separating contacts; decoupled components in the
    lexicographic order of the product (the last component varies fastest).

    Attributes
    ----------
    rows, tangent_rows
        The contact rows and tangent rows as exact Fractions, in the ``feasible``
        convention of the input.
    feasible
        ``"le"`` (``N x ≤ 0`` feasible) or ``"ge"``.
    k
        Tangent rows per contact (0: cs modes only).
    rule
        How the input was made exact (``"exact input"`` or the float rule).
    snapped
        The float entries the rule moved.
    """

    rows: tuple[tuple[Fraction, ...], ...]
    tangent_rows: tuple[tuple[Fraction, ...], ...]
    feasible: str
    k: int
    rule: str
    snapped: tuple[SnappedEntry, ...] = ()
    # The private structure of the modes (a Product).
    _product: Any = field(default=None, repr=False, compare=False)

    @overload
    def __getitem__(self, index: int) -> Mode: ...
    @overload
    def __getitem__(self, index: slice) -> tuple[Mode, ...]: ...
    def __getitem__(self, index):
        if isinstance(index, slice):
            return tuple(self[i] for i in range(*index.indices(len(self))))
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)):
            raise TypeError(f"mode indices must be integers, got {type(index).__name__}")
        size = len(self)
        i = int(index) + size if index < 0 else int(index)
        if not 0 <= i < size:
            raise IndexError(f"mode index {index} out of range for {size} modes")
        if "modes" in self.__dict__:
            return self.__dict__["modes"][i]
        return self._product.modes(i, i + 1)[0]

    def __len__(self) -> int:
        return self._product.total

    def __iter__(self) -> Iterator[Mode]:
        if "modes" in self.__dict__:
            yield from self.__dict__["modes"]
            return
        for start in range(0, len(self), CHUNK):
            yield from self._product.modes(start, min(start + CHUNK, len(self)))

    def __repr__(self) -> str:
        return (
            f"ModeSet({len(self)} modes of {self.n_contacts} contacts, k={self.k}, "
            f"feasible={self.feasible!r}, rule={self.rule!r})"
        )

    @cached_property
    def modes(self) -> tuple[Mode, ...]:
        """Every mode as a :class:`Mode` (built once, then kept)."""
        return tuple(iter(self))

    def chunks(self, size: int = 65536) -> Iterator[ModeChunk]:
        """The modes as :class:`ModeChunk` arrays of at most *size* modes: no Mode objects.

        >>> from apo_sym.modes import contact_modes
        >>> [c.signs.tolist() for c in contact_modes([((0, 0), (0, 1))], friction=True).chunks()]
        [[[0, 0], [0, 1], [0, -1], [1, 0]]]
        """
        if isinstance(size, bool) or not isinstance(size, int) or size < 1:
            raise InvalidInputError(f"size must be a positive int, got {size!r}")
        for start in range(0, len(self), size):
            yield self._product.chunk(start, min(start + size, len(self)))

    def witness(self, index: int) -> IntVec:
        """The witness of mode *index*: lifted to twist space and checked against every row."""
        return self[index].witness

    @property
    def n_contacts(self) -> int:
        """Number of contacts."""
        return len(self.rows)

    @property
    def twist_dim(self) -> int:
        """Dimension ``d`` of twist space."""
        return len(self.rows[0])

    def strings(self) -> list[str]:
        """The modus strings of the modes (:attr:`Mode.string`)."""
        out = []
        for chunk in self.chunks():
            out.extend(_strings(chunk, self.k))
        return out

    def letters(self) -> list[str]:
        """Planar frictional modes as MATLAB-convention letters, one per contact.

        ``s`` separating, ``f`` fixed (sticking), ``r`` sliding along ``+t``, ``l``
        along ``−t`` (``t = (ny, −nx)``).  Needs exactly one tangent row per contact.

        >>> from apo_sym.modes import contact_modes
        >>> sorted(contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))], friction=True).letters())
        ['ff', 'fs', 'll', 'ls', 'rr', 'rs', 'sf', 'sl', 'sr', 'ss']
        """
        if self.k != 1:
            raise InvalidInputError(
                f"letters need one tangent row per contact (planar friction), got k={self.k}"
            )
        table = np.array(["l", "f", "r"])
        out = []
        for chunk in self.chunks():
            chars = np.where(chunk.kept, table[chunk.tangents + 1], "s")
            out.extend("".join(row) for row in chars.tolist())
        return out

    def find(self, key: str) -> Mode:
        """The mode with modus string *key*.

        Raises
        ------
        InvalidInputError
            When no mode has that string.
        """
        from apo_sym.modes.formats import from_modus

        try:
            [(cs, tangents)] = from_modus([key], self.n_contacts, self.k)
        except InvalidInputError:
            raise InvalidInputError(f"no mode {key!r} in this set") from None
        kept = [c == "0" for c in cs]
        flat = [s for t in tangents for s in (t or (0,) * self.k)]
        position = self._product.find(kept, flat)
        if position is None:
            raise InvalidInputError(f"no mode {key!r} in this set")
        return self[position]

    @cached_property
    def graph(self) -> Any:
        """The face lattice of the modes as a :class:`networkx.DiGraph`.

        Nodes are mode indices (attributes ``mode``, ``string``, ``dim``); an edge
        ``a → b`` says that mode ``a``'s cell is a facet of mode ``b``'s closure
        (``a`` lies in the closure of ``b`` and has one dimension less): the
        transitions between modes by making or breaking one contact or starting or
        stopping one slip.

        Cost: quadratic in the number of modes of each independent component; the
        modes of decoupled components form a product, whose lattice is the product
        of theirs, built in time linear in its edges.
        """
        import networkx as nx

        g = nx.DiGraph()
        for i, m in enumerate(self):
            g.add_node(i, mode=m, string=m.string, dim=m.dim)
        p = self._product
        below_per_block = []
        for block in p.blocks:
            below: dict[int, list[int]] = {}
            for a, b in _hasse_edges(_local_modes(block, p.k), p.k):
                below.setdefault(b, []).append(a)
            below_per_block.append(below)
        for i in range(len(self)):
            digits = [int(d[0]) for d in p.digits(np.array([p.index(i)]))]
            for c, below in enumerate(below_per_block):
                for a in below.get(digits[c], ()):
                    other = [*digits[:c], a, *digits[c + 1 :]]
                    g_index = 0
                    for d, size in zip(other, p.sizes, strict=True):
                        g_index = g_index * size + d
                    j = p.position(g_index)
                    if j is not None:
                        g.add_edge(j, i)
        return g

    def adjacency(self) -> Any:
        """The mode adjacency graph: :attr:`graph` as an undirected :class:`networkx.Graph`."""
        return self.graph.to_undirected()


def _strings(chunk: ModeChunk, k: int) -> list[str]:
    out = []
    kept = chunk.kept.tolist()
    tangents = chunk.tangents.tolist()
    for kept_row, t_row in zip(kept, tangents, strict=True):
        cs = "".join("0" if c else "-" for c in kept_row)
        signs = "".join(
            _SIGN_CHAR[t_row[i * k + j]] for i, c in enumerate(kept_row) if c for j in range(k)
        )
        out.append(cs + signs)
    return out


def _local_modes(block: Block, k: int) -> list[Mode]:
    """A block's modes as Mode objects of its own contacts (witnesses in its coordinates)."""
    x = block.y if block.y.size else np.zeros((len(block), 0), dtype=np.int64)
    return _as_modes(block.kept, block.tangents, block.dims, x, k, None)


def make_product(
    blocks: list[Block],
    owners: list[tuple[int, ...]],
    lift: list[IntVec],
    shift: IntVec | None,
    free: int,
    check_rows: list[IntVec],
    n: int,
    k: int,
    *,
    include_zero: bool,
    include_separating: bool,
    states: Callable[[str], str] | None,
) -> Product:
    """The product of the components' blocks, with the zero/all-separating modes left out."""
    sizes = [len(b) for b in blocks]
    excluded = []
    for wanted, find in ((include_zero, _zero_mode), (include_separating, _all_separating)):
        parts = [find(b) for b in blocks]
        if not wanted and all(p is not None for p in parts):
            excluded.append(_product_index(parts, sizes))
    d = len(lift)
    rank = len(lift[0]) if lift else 0
    lift_array = exact_array(lift, rank) if rank else np.zeros((d, 0), dtype=np.int64)
    shift_array = exact_array([shift], d)[0] if shift else None
    return Product(
        tuple(blocks),
        tuple(owners),
        tuple(sorted(set(excluded))),
        lift_array,
        shift_array,
        free,
        exact_array(check_rows, d),
        n,
        k,
        states,
    )


def _product_index(parts: list[int], sizes: list[int]) -> int:
    g = 0
    for p, s in zip(parts, sizes, strict=True):
        g = g * s + p
    return g


def _zero_mode(block: Block) -> int | None:
    found = np.flatnonzero(block.kept.all(axis=1) & ~block.tangents.any(axis=1))
    return int(found[0]) if found.size else None


def _all_separating(block: Block) -> int | None:
    found = np.flatnonzero(~block.kept.any(axis=1))
    return int(found[0]) if found.size else None


# --- the mode graph ----------------------------------------------------------------------


def _code(m: Mode, k: int) -> tuple[int, int, int, int]:
    """Bit masks (kept, tangent-defined, tangent-positive, tangent-negative) of a mode."""
    kept = defined = pos = neg = 0
    for i, (c, t) in enumerate(zip(m.contacts, m.tangents, strict=True)):
        if c == "0":
            kept |= 1 << i
            for j, s in enumerate(t):
                bit = 1 << (i * k + j)
                defined |= bit
                if s > 0:
                    pos |= bit
                elif s < 0:
                    neg |= bit
    return kept, defined, pos, neg


def _below(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> bool:
    """Is mode a in the closure of mode b?

    Contacts kept by b are kept by a, and where b defines a tangent sign, a's sign is
    0 or b's.
    """
    if b[0] & ~a[0]:
        return False
    return not (a[2] & b[1] & ~b[2]) and not (a[3] & b[1] & ~b[3])


def _hasse_edges(modes: Sequence[Mode], k: int) -> list[tuple[int, int]]:
    """Facet edges (a, b): a in the closure of b, one dimension less (pairwise test)."""
    coded = [_code(m, k) for m in modes]
    by_dim: dict[int, list[int]] = {}
    for i, m in enumerate(modes):
        by_dim.setdefault(m.dim, []).append(i)
    edges = []
    for dim, upper in by_dim.items():
        for b in upper:
            for a in by_dim.get(dim - 1, ()):
                if _below(coded[a], coded[b]):
                    edges.append((a, b))
    return edges
