"""Fuzzing the surfaces added since the first round: modes, spatial, batches, streams.

The targets here extend :data:`tests.support.fuzzing.TARGETS` (:data:`ALL_TARGETS`):
contact modes (:func:`~apo_sym.modes.enumerate_modes`,
:func:`~apo_sym.modes.contact_modes`) and their file formats, exact and toleranced
:func:`apo_sym.spatial.classify`, the planar and spatial batch classifiers with
odd array layouts, ``apo-sym classify`` streaming a ``.npy`` file (printed or
``--out``) and ``apo-sym modes``.  Besides the property every target keeps (an
answer or one :class:`~apo_sym.errors.ApoSymError`; on the command line one error
line), each checks what its answer must be:

- *differential*: against an independent exact path where one exists (the
  brute-force mode enumerator of :mod:`apo_sym.modes.reference`, the double
  description of the spatial cone, the exact planar classifier for the batch and
  streamed classifiers, the library for the command line);
- *invariances*: a positive scaling of each row (rows are homogeneous), a
  permutation of the contacts, a rotation (rational, so exact), translation and
  scaling of the configuration, and float input of an exact binary value;
- *inputs unchanged*: every argument compares equal to a deep copy taken before
  the call, arrays byte for byte.
"""

from __future__ import annotations

import functools
import json
import shutil
import tempfile
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import strategies as st

from . import fuzzing
from .fuzzing import TALLY, check_cli, guarded, leftovers, numbers

# --- inputs unchanged --------------------------------------------------------------------


def snapshot(value: Any, depth: int = 0) -> Any:
    """What the call may not change: containers by content, arrays by bytes and layout.

    Other objects count by identity: an iterator may be consumed, an ``object()``
    compares equal only to itself.
    """
    if depth > 50:
        return ("deep", id(value))
    if isinstance(value, np.ndarray):
        data = value.tobytes(order="A") if value.dtype.kind != "O" else id(value)
        return ("array", value.dtype.str, value.shape, value.strides, value.flags.writeable, data)
    if isinstance(value, list | tuple):
        return (type(value).__name__, id(value), [snapshot(v, depth + 1) for v in value])
    if isinstance(value, dict):
        return (
            "dict",
            id(value),
            [(snapshot(k), snapshot(v, depth + 1)) for k, v in value.items()],
        )
    if isinstance(value, int):
        return ("int", type(value).__name__, hash(value))  # 10**4000 has no repr
    if isinstance(value, float | complex | str | bytes | Fraction | np.generic) or value is None:
        return ("value", type(value).__name__, repr(value))
    return ("object", type(value).__name__, id(value))


def unchanged(target: str, case: Any, call: Callable[..., Any], *args: Any) -> Any:
    """``guarded(call(*args))``, then a failure if any argument changed."""
    before = [snapshot(a) for a in args]
    result = guarded(target, case, lambda: call(*args))
    for k, (b, a) in enumerate(zip(before, args, strict=True)):
        if snapshot(a) != b:
            TALLY.fail(target, case, f"argument {k} changed by the call")
    return result


# --- exact inputs and the transformations that must not change the answer ---------------

small = st.integers(-3, 3)
#: Positive row scales: exact, and binary floats from 2**-60 to 2**60.
scales = st.one_of(
    st.integers(1, 7),
    st.fractions(min_value=Fraction(1, 9), max_value=9).filter(lambda q: q > 0),
    st.integers(-60, 60).map(lambda e: Fraction(2) ** e),
    st.sampled_from([10**10, 10**20, Fraction(1, 10**12), 3 * 10**10]),
)
#: Rotations of the plane with rational entries (cos, sin): Pythagorean triples.
PLANAR_ROTATIONS = [
    (Fraction(c, h), Fraction(s, h))
    for c, s, h in [(1, 0, 1), (0, 1, 1), (3, 4, 5), (-5, 12, 13), (8, -15, 17), (-1, 0, 1)]
]


def rotation3(a: int, b: int, c: int, d: int) -> list[list[Fraction]]:
    """The rotation of the quaternion ``(a, b, c, d)``: rational for integer entries."""
    n = a * a + b * b + c * c + d * d
    m = [
        [a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
        [2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)],
        [2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d],
    ]
    return [[Fraction(v, n) for v in row] for row in m]


quaternions = st.tuples(small, small, small, small).filter(lambda q: any(q))


def _apply(m: list[list[Fraction]], v: Any) -> tuple[Fraction, ...]:
    return tuple(sum((r * x for r, x in zip(row, v, strict=True)), Fraction(0)) for row in m)


@st.composite
def exact_rows(draw: Callable) -> tuple[list[list[int]], list[list[int]], int]:
    """``(rows, tangents, k)``: 1-4 integer rows of 2-4 columns, 0-2 tangent rows each."""
    n = draw(st.integers(1, 4))
    k = draw(st.integers(0, 2 if n <= 2 else 1))
    d = draw(st.integers(2, 4 if n * (1 + k) <= 4 else 3))  # the brute force is exponential
    row = st.lists(small, min_size=d, max_size=d)
    rows = draw(st.lists(row, min_size=n, max_size=n))
    tangents = draw(st.lists(row, min_size=n * k, max_size=n * k))
    return rows, tangents, k


def _keys(ms: Any) -> list[tuple]:
    return sorted(m.key for m in ms)


def _permuted_key(key: tuple, order: list[int]) -> tuple:
    contacts, tangents = key
    return "".join(contacts[i] for i in order), tuple(tangents[i] for i in order)


def check_enumerate_modes(case: tuple[list, list, int, list, list[int]]) -> None:
    """Modes of exact rows: the brute force, row scaling, floats, permutation, formats."""
    from apo_sym.modes import enumerate_modes
    from apo_sym.modes.reference import brute_force_modes

    target = "enumerate_modes"
    rows, tangents, k, factors, order = case
    T = tangents if k else None
    ms = unchanged(target, case, lambda r, t: enumerate_modes(r, t, feasible="ge"), rows, T)
    if ms is None:
        return
    expected = sorted(brute_force_modes([[Fraction(v) for v in r] for r in rows], tangents, k))
    if _keys(ms) != expected:
        TALLY.fail(target, case, f"{len(ms)} modes, the brute force finds {len(expected)}")
        return
    n = len(rows)
    scaled = [[f * v for v in r] for r, f in zip(rows, factors[:n], strict=False)]
    tscaled = [[factors[(i + n) % len(factors)] * v for v in t] for i, t in enumerate(tangents)]
    variants = {"rows scaled": (scaled, tscaled)}
    binary = all(
        Fraction(2) ** -60 <= f <= 2**60 and f.denominator & (f.denominator - 1) == 0
        for f in map(Fraction, factors)
    )
    if binary:  # exact binary floats: their values are the rows'
        variants["float rows"] = (_floats(scaled), _floats(tscaled))
    for name, (r, t) in variants.items():
        other = guarded(target, case, lambda r=r, t=t: enumerate_modes(r, t or None, feasible="ge"))
        if other is not None and _keys(other) != expected:
            TALLY.fail(target, case, f"{name}: {len(other)} modes, not {len(expected)}")
    order = [i % n for i in order[:n]]
    if sorted(order) == list(range(n)):
        prow = [rows[i] for i in order]
        ptan = [tangents[i * k + j] for i in order for j in range(k)]
        other = guarded(target, case, lambda: enumerate_modes(prow, ptan or None, feasible="ge"))
        if other is not None and _keys(other) != sorted(_permuted_key(e, order) for e in expected):
            TALLY.fail(target, case, "permuting the contacts changed the modes")
    check_formats(target, case, ms)


def _floats(rows: list[list[Any]]) -> list[list[float]]:
    return [[float(v) for v in r] for r in rows]


def check_formats(target: str, case: Any, ms: Any) -> None:
    """Every mode format that takes these modes reads back what it wrote."""
    from apo_sym.errors import ApoSymError
    from apo_sym.modes import MODE_FORMATS, read_modes, write_modes

    for fmt in MODE_FORMATS:
        try:
            lines = write_modes(ms, fmt)
        except ApoSymError:
            continue  # documented: matlab codes need one tangent per contact
        back = guarded(target, case, lambda f=fmt, x=lines: read_modes(x, f, ms.n_contacts, ms.k))
        if back is not None and sorted(back) != _keys(ms):
            TALLY.fail(target, case, f"{fmt}: {len(back)} modes read back of {len(ms)}")


mode_cases = st.tuples(
    exact_rows(),
    st.lists(scales, min_size=8, max_size=8),
    st.permutations(range(4)),
).map(lambda t: (*t[0], t[1], list(t[2])))


# --- contact modes of planar and spatial contacts ---------------------------------------

planar_exact = st.lists(
    st.tuples(st.tuples(small, small), st.tuples(small, small).filter(any)), min_size=1, max_size=4
)


def _rigid2(contacts: list, rot: tuple, shift: tuple, scale: Fraction) -> list:
    c, s = rot
    moved = []
    for p, n in contacts:
        x, y = (Fraction(v) for v in p)
        q = (scale * (c * x - s * y) + shift[0], scale * (s * x + c * y) + shift[1])
        moved.append((q, (c * n[0] - s * n[1], s * n[0] + c * n[1])))
    return moved


def check_contact_modes(case: tuple[list, bool, int, tuple, Fraction, list[int]]) -> None:
    """Planar contact modes: rigid motions, scaling, permutation and floats change none."""
    from apo_sym.modes import contact_modes

    target = "contact_modes"
    contacts, friction, r, shift, scale, order = case
    ms = unchanged(target, case, lambda c: contact_modes(c, friction=friction), contacts)
    if ms is None:
        return
    expected = _keys(ms)
    moved = _rigid2(contacts, PLANAR_ROTATIONS[r], shift, scale)
    floats = [(tuple(map(float, p)), tuple(map(float, n))) for p, n in contacts]
    variants = {"moved": moved, "floats": floats}
    for name, cs in variants.items():
        other = guarded(target, case, lambda cs=cs: contact_modes(cs, friction=friction))
        if other is not None and _keys(other) != expected:
            TALLY.fail(target, case, f"{name}: {len(other)} modes, not {len(expected)}")
    n = len(contacts)
    order = [i for i in order if i < n]
    other = guarded(
        target, case, lambda: contact_modes([contacts[i] for i in order], friction=friction)
    )
    if other is not None and _keys(other) != sorted(_permuted_key(e, order) for e in expected):
        TALLY.fail(target, case, "permuting the contacts changed the modes")
    check_formats(target, case, ms)


contact_mode_cases = st.tuples(
    planar_exact,
    st.booleans(),
    st.integers(0, len(PLANAR_ROTATIONS) - 1),
    st.tuples(small, small),
    st.sampled_from([Fraction(1), Fraction(2), Fraction(1, 3), Fraction(10**12)]),
    st.permutations(range(4)),
)


def check_classify_motions(case: tuple[list, bool, int, tuple, Fraction, list[int]]) -> None:
    """Planar states: rigid motions, scaling, permutation and exact-valued floats change none."""
    from apo_sym import classify

    target = "classify motions"
    contacts, _, r, shift, scale, order = case
    first = unchanged(target, case, classify, contacts)
    if first is None:
        return
    n = len(contacts)
    floats = [(tuple(map(float, p)), tuple(map(float, v))) for p, v in contacts]
    variants = {
        "moved": _rigid2(contacts, PLANAR_ROTATIONS[r], shift, scale),
        "permuted": [contacts[i] for i in order if i < n],
        "floats": floats,
    }
    for name, cs in variants.items():
        other = guarded(target, case, lambda cs=cs: classify(cs))
        if other is not None and other.name != first.name:
            TALLY.fail(target, case, f"{name}: {other.name}, exactly {first.name}")


def check_hostile_modes(case: tuple[str, Any]) -> None:
    """Junk to the mode functions and readers: an answer or one ApoSymError, input intact."""
    from apo_sym import modes

    name, value = case
    call = {
        "enumerate_modes": lambda v: modes.enumerate_modes(v),
        "enumerate_modes T": lambda v: modes.enumerate_modes([[1, 0, 0], [0, 1, 0]], v),
        "contact_modes": lambda v: modes.contact_modes(v),
        "contact_modes friction": lambda v: modes.contact_modes(v, friction=True, planes=2),
        "from_modus": lambda v: modes.from_modus(v, 2, 1),
        "from_contact_modes": lambda v: modes.from_contact_modes(v, 2, 1),
        "from_matlab": lambda v: modes.from_matlab(v),
        "read_modes": lambda v: modes.read_modes(v, "apo", 2, 1),
        "as_exact_matrix": lambda v: modes.as_exact_matrix(v, "A"),
    }[name]
    unchanged(f"modes: {name}", case, call, value)


_row_items = st.one_of(numbers, numbers, fuzzing.junk, st.just(float("nan")))
hostile_matrices = st.one_of(
    st.lists(st.lists(_row_items, max_size=4), max_size=4),
    st.lists(st.lists(small, min_size=3, max_size=3), max_size=3),
    st.builds(
        lambda r: np.asfortranarray(np.array(r, dtype=float)),
        st.lists(
            st.lists(st.floats(-1e300, 1e300), min_size=3, max_size=3), min_size=1, max_size=3
        ),
    ),
    st.builds(lambda r: iter(r), st.lists(st.lists(small, min_size=3, max_size=3), max_size=3)),
    fuzzing.junk,
    fuzzing.contacts,
    st.lists(st.text(alphabet="0-+cs \t10", max_size=6), max_size=3),
    st.lists(st.lists(st.one_of(small, fuzzing.junk), max_size=5), max_size=3),
)
hostile_mode_cases = st.tuples(
    st.sampled_from(
        [
            "enumerate_modes",
            "enumerate_modes T",
            "contact_modes",
            "contact_modes friction",
            "from_modus",
            "from_contact_modes",
            "from_matlab",
            "read_modes",
            "as_exact_matrix",
        ]
    ),
    hostile_matrices,
)


# --- spatial classification --------------------------------------------------------------

spatial_exact = st.lists(
    st.tuples(
        st.tuples(st.integers(-2, 2), st.integers(-2, 2), st.integers(-2, 2)),
        st.tuples(st.integers(-1, 1), st.integers(-1, 1), st.integers(-1, 1)).filter(any),
    ),
    min_size=1,
    max_size=5,
)


def check_spatial(case: tuple[list, tuple, tuple, Fraction, list[int]]) -> None:
    """Exact spatial states: the double description, motions, permutation, toleranced floats."""
    from apo_sym import spatial

    target = "spatial.classify"
    contacts, q, shift, scale, order = case
    first = unchanged(target, case, spatial.classify, contacts)
    if first is None:
        return
    state = first.state.name
    checks: dict[str, Callable[[], Any]] = {
        "double description": lambda: spatial.classify_by_double_description(contacts),
    }
    m = rotation3(*q)
    moved = [
        (tuple(scale * v + s for v, s in zip(_apply(m, p), shift, strict=True)), _apply(m, n))
        for p, n in contacts
    ]
    checks["moved"] = lambda: spatial.classify(moved)
    n = len(contacts)
    perm = [i for i in order if i < n]
    checks["permuted"] = lambda: spatial.classify([contacts[i] for i in perm])
    floats = [(tuple(map(float, p)), tuple(map(float, v))) for p, v in contacts]
    checks["floats with a tolerance"] = lambda: spatial.classify(floats, tol=1e-6)
    for name, call in checks.items():
        other = guarded(target, case, call)
        if other is not None and other.state.name != state:
            TALLY.fail(target, case, f"{name}: {other.state.name}, exactly {state}")


spatial_cases = st.tuples(
    spatial_exact,
    quaternions,
    st.tuples(small, small, small),
    st.sampled_from([Fraction(1), Fraction(3), Fraction(1, 2), Fraction(10**15)]),
    st.permutations(range(5)),
)


def check_hostile_spatial(case: Any) -> None:
    from apo_sym import spatial

    unchanged("spatial.classify junk", case, spatial.classify, case)


def _triples(items: st.SearchStrategy) -> st.SearchStrategy:
    return st.one_of(
        st.tuples(items, items, items),
        st.tuples(items, items, items),
        st.lists(items, max_size=4),
        st.builds(lambda a, b, c: iter([a, b, c]), items, items, items),
        fuzzing.junk,
    )


_spatial_contact = st.one_of(
    st.tuples(_triples(fuzzing.coordinate), _triples(fuzzing.coordinate)),
    st.tuples(_triples(fuzzing.mostly_small), _triples(st.integers(-1, 1))),
    st.tuples(
        _triples(st.sampled_from([10**30, -(10**30), 10**400, 1e-300, 0.5])),
        _triples(st.integers(-2, 2)),
    ),
)
hostile_spatial = st.one_of(
    st.lists(_spatial_contact, max_size=6),
    st.builds(iter, st.lists(_spatial_contact, max_size=3)),
    fuzzing.junk,
)


# --- batch classifiers on odd layouts against the exact classifiers -------------------


def _layout(array: np.ndarray, kind: int) -> np.ndarray:
    if kind == 1:
        return np.asfortranarray(array)
    if kind == 2:  # a strided view of a bigger array
        big = np.zeros((array.shape[0], array.shape[1] * 2, array.shape[2]))
        big[:, ::2] = array
        return big[:, ::2]
    if kind == 3:
        array = array.copy()
        array.flags.writeable = False
    return array


@st.composite
def batch_cases(draw: Callable, dim: int) -> tuple[np.ndarray, np.ndarray, str]:
    """``(points, normals, backend)``: small exact values as floats, NaN-padded slots."""
    b = draw(st.integers(1, 4))
    m = draw(st.integers(1, 5))
    coords = st.integers(-2, 2) if dim == 3 else st.integers(-4, 4).map(lambda v: v / 2)
    P = np.array(
        draw(
            st.lists(
                st.lists(st.lists(coords, min_size=dim, max_size=dim), min_size=m, max_size=m),
                min_size=b,
                max_size=b,
            )
        ),
        dtype=float,
    )
    normal = st.lists(st.integers(-1, 1), min_size=dim, max_size=dim).filter(any)
    N = np.array(
        draw(st.lists(st.lists(normal, min_size=m, max_size=m), min_size=b, max_size=b)),
        dtype=float,
    )
    absent = draw(st.lists(st.tuples(st.integers(0, b - 1), st.integers(0, m - 1)), max_size=3))
    for i, j in absent:
        P[i, j] = N[i, j] = np.nan
    kind = draw(st.integers(0, 3))
    return _layout(P, kind), _layout(N, kind), draw(st.sampled_from(["auto", "numpy"]))


def _configurations(P: np.ndarray, N: np.ndarray) -> list[list[tuple]]:
    out = []
    for pts, nms in zip(P.tolist(), N.tolist(), strict=True):
        out.append(
            [
                (tuple(Fraction(v) for v in p), tuple(Fraction(v) for v in n))
                for p, n in zip(pts, nms, strict=True)
                if p[0] == p[0]
            ]
        )
    return out


def check_planar_batch(case: tuple[np.ndarray, np.ndarray, str]) -> None:
    """The planar batch classifier (kernel or NumPy) against exact classification."""
    from apo_sym import classify, classify_batch

    P, N, backend = case
    target = f"classify_batch {backend}"
    out = unchanged(target, case, lambda p, n: classify_batch(p, n, backend=backend), P, N)
    if out is None:
        return
    for i, contacts in enumerate(_configurations(P, N)):
        exact = guarded(target, case, lambda c=contacts: classify(c).name)
        if exact is not None and str(out[i]) != exact:
            TALLY.fail(target, case, f"configuration {i}: {out[i]}, exactly {exact}")


def check_spatial_batch(case: tuple[np.ndarray, np.ndarray, str]) -> None:
    """The spatial batch classifier against exact spatial classification."""
    from apo_sym import spatial

    P, N, _ = case
    target = "spatial.classify_batch"
    out = unchanged(target, case, spatial.classify_batch, P, N)
    if out is None:
        return
    for i, contacts in enumerate(_configurations(P, N)):
        if not contacts:
            continue
        exact = guarded(target, case, lambda c=contacts: spatial.classify(c).state.name)
        if exact is not None and str(out[i]) != exact:
            TALLY.fail(target, case, f"configuration {i}: {out[i]}, exactly {exact}")


# --- the command line: streamed classify and modes against the library -----------------


def _workdir() -> Path:
    return Path(tempfile.mkdtemp(prefix="apo-sym-fuzz-"))


def check_stream_cli(case: tuple[np.ndarray, np.ndarray, str, int, bool]) -> None:
    """``apo-sym classify x.npy [--chunk C] [--out y.npy]`` against exact classification."""
    from apo_sym import classify

    P, N, _, chunk, to_file = case
    target = "apo-sym classify stream"
    work = _workdir()
    try:
        data = np.concatenate([np.asarray(P), np.asarray(N)], axis=2)
        np.save(work / "in.npy", data)
        raw = (work / "in.npy").read_bytes()
        argv = ["classify", str(work / "in.npy"), "--chunk", str(chunk)]
        if to_file:
            argv += ["--out", str(work / "states.npy")]
        status, out, _ = check_cli(target, argv, case, streamed=True)
        if status != 0:
            TALLY.fail(target, case, f"exit status {status} on a valid file")
            return
        if to_file:
            names = np.load(work / "states.npy").tolist()
        else:
            names = [line.split("\t")[1] for line in out.splitlines()]
        expected = [classify(c).name for c in _configurations(np.asarray(P), np.asarray(N))]
        if names != expected:
            TALLY.fail(target, case, f"states {names}, exactly {expected}")
        if (work / "in.npy").read_bytes() != raw:
            TALLY.fail(target, case, "the input file changed")
        left = leftovers(work)
        if left:
            TALLY.fail(target, case, f"temporary files left: {left}")
    finally:
        shutil.rmtree(work, ignore_errors=True)


stream_cases = st.tuples(batch_cases(2), st.integers(1, 3), st.booleans()).map(
    lambda t: (*t[0], t[1], t[2])
)


def check_modes_cli(case: tuple[list, bool, str, bool]) -> None:
    """``apo-sym modes`` on a JSON file: its count and lines are the library's."""
    from apo_sym.errors import ApoSymError
    from apo_sym.modes import contact_modes, write_modes

    contacts, friction, fmt, as_json = case
    target = "apo-sym modes"
    work = _workdir()
    try:
        listed = [{"point": list(map(str, p)), "normal": list(map(str, n))} for p, n in contacts]
        doc = {"configurations": [{"label": "c", "contacts": listed}]}
        (work / "c.json").write_text(json.dumps(doc), encoding="utf-8")
        argv = ["modes", str(work / "c.json"), "--format", fmt]
        argv += ["--friction"] * friction + ["--json"] * as_json
        status, out, _ = check_cli(target, argv, case)
        try:
            ms = contact_modes(contacts, friction=friction)
            lines = write_modes(ms, fmt)
        except ApoSymError:
            if status != 2:
                TALLY.fail(target, case, f"exit status {status}; the library refuses")
            return
        if status != 0:
            TALLY.fail(target, case, f"exit status {status}; the library answers")
        elif as_json:
            got = json.loads(out)["configurations"][0]
            if [m["as"] for m in got["modes"]] != lines:
                TALLY.fail(target, case, "the JSON modes are not the library's")
        elif out.splitlines()[1:] != lines:
            TALLY.fail(target, case, "the printed modes are not the library's")
    finally:
        shutil.rmtree(work, ignore_errors=True)


modes_cli_cases = st.tuples(
    planar_exact,
    st.booleans(),
    st.sampled_from(["apo", "modus", "contact_modes", "matlab"]),
    st.booleans(),
)


# --- force balance ------------------------------------------------------------------------


@functools.cache
def _box_modes() -> Any:
    """The ss modes of a box on two table vertices (planar, friction)."""
    from apo_sym import modes

    return modes.contact_modes([((0, 0), (0, 1)), ((1, 0), (0, 1))], friction=True)


def check_force_balance(case: tuple[Any, Any, Any, Any]) -> None:
    """Force balance with odd wrenches, friction, limits and modes: an answer or one
    ApoSymError, inputs unchanged; a positive scaling of the wrench balances the
    same modes (contact forces are homogeneous)."""
    from apo_sym import modes

    wrench, mu, limit, pick = case
    ms, target = _box_modes(), "force balance"

    def balanced(w: Any, m: Any, lim: Any = None) -> list[str]:
        return [b.mode.string for b in modes.balanced_modes(ms, w, m, limit=lim)]

    got = unchanged(target, case, balanced, wrench, mu, limit)
    if got is not None and limit is None:
        scaled = guarded(target, case, lambda: balanced([3 * x for x in wrench], mu))
        if scaled is not None and scaled != got:
            TALLY.fail(target, case, f"wrench scaled by 3 balances {scaled}, not {got}")
    mode = ms[pick % len(ms)] if isinstance(pick, int) and not isinstance(pick, bool) else pick
    unchanged(target, case, lambda w, m: modes.force_balance(ms, mode, w, m), wrench, mu)


_wrench_items = st.one_of(small, st.fractions(-2, 2, max_denominator=5), fuzzing.junk)
force_balance_cases = st.tuples(
    st.one_of(
        st.lists(_wrench_items, min_size=3, max_size=3),
        st.lists(_wrench_items, max_size=7),
        fuzzing.junk,
    ),
    st.one_of(st.integers(0, 3), st.fractions(0, 2, max_denominator=5), fuzzing.junk),
    st.one_of(st.none(), st.integers(-1, 3), fuzzing.junk),
    st.one_of(st.integers(0, 30), fuzzing.junk),
)


TARGETS: dict[str, tuple[st.SearchStrategy, Callable[[Any], None]]] = {
    "enumerate_modes": (mode_cases, check_enumerate_modes),
    "contact_modes": (contact_mode_cases, check_contact_modes),
    "classify motions": (contact_mode_cases, check_classify_motions),
    "modes junk": (hostile_mode_cases, check_hostile_modes),
    "spatial.classify": (spatial_cases, check_spatial),
    "spatial.classify junk": (hostile_spatial, check_hostile_spatial),
    "classify_batch layouts": (batch_cases(2), check_planar_batch),
    "spatial.classify_batch": (batch_cases(3), check_spatial_batch),
    "apo-sym classify stream": (stream_cases, check_stream_cli),
    "apo-sym modes": (modes_cli_cases, check_modes_cli),
    "force balance": (force_balance_cases, check_force_balance),
}


def __getattr__(name: str) -> Any:
    """``ALL_TARGETS``: every fuzz target — the first round's
    (:mod:`tests.support.fuzzing`), these and the 3-D ones
    (:mod:`tests.support.fuzz_solids`, which use the helpers here, so it is
    gathered when first asked for, whichever module was imported first)."""
    if name == "ALL_TARGETS":
        from .fuzz_solids import TARGETS as SOLIDS_TARGETS

        return {**fuzzing.TARGETS, **TARGETS, **SOLIDS_TARGETS}
    raise AttributeError(name)
