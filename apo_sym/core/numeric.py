"""The floating-point classifier: many configurations at once, with one tolerance.

:func:`classify_batch` runs the decision procedure of :mod:`apo_sym.core.decision`
(the state as a function of the signs of minors of the contact rows and normals)
on float arrays, vectorised over configurations.  Two implementations give
identical results up to :data:`NUMPY_QUADRUPLE_LIMIT` slots (see "Many
contacts" for above): the compiled kernel (``apo_sym/core/_kernel.c``, built by
``pip install``; several configurations per vector register, ``workers`` threads)
and the NumPy reference (every minor of a block is one NumPy operation).
:func:`active_backend` says which one runs.

Normalisation
-------------
Before any minor is taken, each configuration is brought to a standard scale by
changes that leave its state unchanged exactly:

* every normal is scaled by a power of two (exact) so that its larger entry lies
  in ``[1/2, 1)``, then divided by its length;
* the points of a configuration are scaled by one power of two so that the
  largest entry lies in ``[1/2, 1)``, then divided by ``ℓ``, the largest distance
  of a contact point from the origin (``ℓ = 1`` when all points are the origin).

Powers of two (:func:`numpy.frexp`, :func:`numpy.ldexp`) are exact, so nothing
overflows or underflows at any magnitude of the input (1e-300 or 1e300 alike),
and the squares taken afterwards are of numbers at most 1.

The tolerance
-------------
``tol`` is an angle and a distance relative to ``ℓ``, and means exactly this for
every degeneracy the decision tests (the line of action of a contact is the line
through its point along its normal):

* two normals are parallel (or opposite) when the sine of their angle is at most
  ``tol``;
* two contacts with parallel normals share their line of action when the two
  lines are at most ``tol · ℓ`` apart;
* three lines of action are concurrent when one passes within ``tol · ℓ`` of the
  crossing of the other two (the pair crossing at the largest angle), or when the
  three normals are pairwise parallel.

``ℓ`` is measured from the origin, not from the points' centroid, because that is
the magnitude rounding errors of the coordinates are proportional to: three
points that coincide up to rounding (``0.3`` and ``0.1 + 0.2``) coincide within
``tol``.  The remaining tests (signs of dot products of rows, or of crosses whose
factors are already non-zero) are bounded away from zero and use no tolerance.
Rounding in the computation itself is about 1e-15 on these quantities, hence
:data:`MIN_TOLERANCE`.

``tol = 0`` decides exactly at the floats' binary values: a configuration none of
whose quantities falls below :data:`MIN_TOLERANCE` is decided by the floats (its
signs are certain), every other one exactly (:func:`decide_exactly`).

Undecided patterns
------------------
Each test uses the tolerance on its own, so near two degeneracies at once the
tolerant signs can form a pattern that no configuration has.  Such a
configuration is decided exactly from its floats' binary values instead (a
Python loop over those configurations only; :attr:`BatchDecision.exactly_decided`
lists them).

Many contacts
-------------
Blocks shrink with the number of contact slots ``m`` so that their work arrays
stay below :data:`BLOCK_BYTES` (:func:`block_size`).  The compiled kernel does
not enumerate quadruples: the contacts ``h`` completing a triple to a positive
circuit of four are the intersection of three bit sets of the triples' signs, so
its work grows as ``m³`` (the NumPy reference enumerates them, with the same
result).  Above :data:`QUADRUPLE_LIMIT` slots each configuration is decided
exactly at its floats' binary values by
:func:`~apo_sym.core.decision.decide_rows_lp` (one exact LP and two angular
sorts), so ``tol`` is not applied there.  The NumPy reference enumerates
quadruples, whose work grows as ``m⁴`` (3.6 s of CPU per configuration at
``m = 64``): without the compiled kernel, and above ``m = 64`` slots where the
kernel does not run, it takes that exact route already above
:data:`NUMPY_QUADRUPLE_LIMIT` slots, where enumeration stops paying
(``benchmarks/numpy_fallback.py``).  Between the two limits the two backends
therefore agree wherever ``tol`` changes no sign (every input whose
degeneracies are exact, e.g. grid coordinates); near a degeneracy the NumPy
backend answers exactly at the floats' binary values.

For exact input use :func:`apo_sym.classify`, which runs the same procedure on
integers and never rounds.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from itertools import combinations
from typing import Any

import numpy as np

from apo_sym.core._batchfront import (
    batch_arrays,
    check_workers,
    contact_presence,
    dask_map,
    is_dask,
    use_kernel,
)
from apo_sym.core.decision import SIGNATURES, Decision, decide_rows, integer_row_function
from apo_sym.core.states import State
from apo_sym.errors import InvalidInputError

__all__ = [
    "BACKENDS",
    "BLOCK_BYTES",
    "CHUNK_SIZE",
    "DEFAULT_TOLERANCE",
    "MIN_TOLERANCE",
    "NUMPY_QUADRUPLE_LIMIT",
    "QUADRUPLE_LIMIT",
    "STATE_CODES",
    "BatchDecision",
    "active_backend",
    "block_size",
    "check_tol",
    "classify_batch",
    "classify_batch_codes",
    "decide_batch",
    "decide_exactly",
]

#: Default tolerance: the sine of an angle and a distance relative to ``ℓ`` (module text)
#: (unit: dimensionless).
DEFAULT_TOLERANCE: float = 1e-9

#: Smallest positive tolerance: below it float rounding (about 1e-15 on the
#: normalised quantities) could decide a sign, so ``tol`` must be 0 or at least this
#: (unit: dimensionless).
MIN_TOLERANCE: float = 1e-12

#: Configurations per block at small m: the work arrays of one block stay in the CPU cache.
CHUNK_SIZE: int = 4096

#: Upper bound on the work arrays of one block (bytes); blocks shrink with m to keep it.
BLOCK_BYTES: int = 256 * 2**20

#: Up to this many contact slots the numeric classifier decides with the tolerance
#: (pairs, triples and quadruples of contacts; the compiled kernel evaluates the
#: quadruples as intersections of bit sets).  Above it each configuration is decided
#: exactly at its floats' binary values by
#: :func:`~apo_sym.core.decision.decide_rows_lp` (``tol`` is then not applied).
QUADRUPLE_LIMIT: int = 64

#: Without the compiled kernel, the NumPy reference enumerates pairs, triples and
#: quadruples only up to this many contact slots (unit: contacts per configuration);
#: above it each configuration takes the exact LP route as above :data:`QUADRUPLE_LIMIT`.
#: Measured by ``benchmarks/numpy_fallback.py``: the enumeration costs 0.8 of the LP
#: route's CPU time at m = 20 and 1.7 times it at m = 24 (3 times at m = 32).
NUMPY_QUADRUPLE_LIMIT: int = 20

#: Integer code -> state; the codes returned by :func:`classify_batch_codes`.
STATE_CODES: tuple[State, ...] = tuple(State)

_NAMES = np.array([s.value for s in STATE_CODES])
_UNDECIDED = -1

try:  # the compiled kernel (apo_sym/core/_kernel.c), built by ``pip install``
    from apo_sym.core import _kernel
except ImportError:  # not built: the NumPy implementation decides
    _kernel = None  # type: ignore[assignment]

#: The implementations :func:`decide_batch` can run (``backend=``).
BACKENDS: tuple[str, ...] = ("auto", "compiled", "numpy")


def active_backend() -> str:
    """``"compiled"`` if the compiled kernel is importable, else ``"numpy"``.

    Both give bit-identical results up to :data:`NUMPY_QUADRUPLE_LIMIT` contact slots
    (above it see the module text, "Many contacts"); ``backend="auto"`` uses the
    compiled one when it is available (and the number of slots is at most 64).

    >>> active_backend() in ("compiled", "numpy")
    True
    """
    return "numpy" if _kernel is None else "compiled"


def _code_table() -> np.ndarray:
    table = np.full((4, 4, 3, 3), _UNDECIDED, dtype=np.int8)
    for signature, state in SIGNATURES.items():
        table[signature] = STATE_CODES.index(state)
    return table


_CODE_TABLE = _code_table()


@dataclass(frozen=True)
class BatchDecision:
    """Result of :func:`decide_batch` for ``N`` configurations of ``m`` contact slots.

    Attributes
    ----------
    codes
        ``(N,)`` int8 state codes (indices into :data:`STATE_CODES`).
    maintained
        ``(N, m)`` bool: contact kept closed by every feasible motion.
    maintained_by_translations
        ``(N, m)`` bool: contact kept closed by every feasible translation.
    exactly_decided
        Indices of the configurations whose tolerant signs fit no state and which
        were therefore decided exactly (see "Undecided patterns").
    """

    codes: np.ndarray
    maintained: np.ndarray
    maintained_by_translations: np.ndarray
    exactly_decided: np.ndarray

    @property
    def names(self) -> np.ndarray:
        """``(N,)`` state names."""
        return _NAMES[self.codes]


def classify_batch(
    points: Any,
    normals: Any,
    *,
    tol: float = DEFAULT_TOLERANCE,
    workers: int = 1,
    backend: str = "auto",
) -> Any:
    """Classify ``N`` float configurations of up to ``m`` contacts each.

    Parameters
    ----------
    points, normals
        Arrays of shape ``(N, m, 2)``.  Contact ``j`` of configuration ``k`` is the
        point ``points[k, j]`` with normal ``normals[k, j]`` (pointing into the
        manipulated object, any non-zero length).  A contact whose point and normal
        are all NaN is absent, so configurations with fewer contacts share a batch.
    tol
        Tolerance on the normalised minors (see the module docstring); ``0`` decides
        exactly at the floats' binary values.
    workers
        Threads to run blocks of configurations on (the GIL is released).
    backend
        ``"auto"`` (the compiled kernel if built, see :func:`active_backend`),
        ``"compiled"`` (refuse if it is not built) or ``"numpy"`` (the reference).

    Returns
    -------
    numpy.ndarray
        ``(N,)`` array of state names such as ``"A1"``.  For Dask arrays (chunked
        along configurations only), a Dask array of the same chunks.

    Raises
    ------
    InvalidInputError
        For arrays of the wrong shape or type, or a negative tolerance.
    InvalidContactError
        For inf, NaN in only part of a contact, or a zero normal.

    Examples
    --------
    >>> import numpy as np
    >>> nan = np.nan
    >>> points = np.array([[[0, 0], [3, 0]], [[0, 0], [nan, nan]]])
    >>> normals = np.array([[[0, 1], [0, 1]], [[0, 1], [nan, nan]]])
    >>> classify_batch(points, normals)
    array(['A1', 'A'], dtype='<U2')
    >>> classify_batch(points + [[[0, 0], [0, 1e-12]]], normals)   # within tol: still A1
    array(['A1', 'A'], dtype='<U2')
    """
    if is_dask(points) or is_dask(normals):
        return _dask_map(points, normals, tol, workers, backend, names=True)
    return _NAMES[classify_batch_codes(points, normals, tol=tol, workers=workers, backend=backend)]


def classify_batch_codes(
    points: Any,
    normals: Any,
    *,
    tol: float = DEFAULT_TOLERANCE,
    workers: int = 1,
    backend: str = "auto",
) -> Any:
    """Like :func:`classify_batch`, returning int8 codes into :data:`STATE_CODES`.

    >>> import numpy as np
    >>> codes = classify_batch_codes(np.zeros((1, 1, 2)), np.array([[[0.0, 2.0]]]))
    >>> STATE_CODES[codes[0]]
    <State.A: 'A'>
    """
    if is_dask(points) or is_dask(normals):
        return _dask_map(points, normals, tol, workers, backend, names=False)
    return decide_batch(
        points, normals, tol=tol, with_maintained=False, workers=workers, backend=backend
    ).codes


def decide_batch(
    points: Any,
    normals: Any,
    *,
    tol: float = DEFAULT_TOLERANCE,
    with_maintained: bool = True,
    workers: int = 1,
    backend: str = "auto",
) -> BatchDecision:
    """The state codes and the maintained contacts of a batch (see :func:`classify_batch`).

    With ``with_maintained=False`` the two masks are empty ``(N, 0)`` arrays.

    >>> import numpy as np
    >>> d = decide_batch(np.zeros((1, 2, 2)), np.array([[[0.0, 1.0], [0.0, -1.0]]]))
    >>> d.names, d.maintained
    (array(['C'], dtype='<U2'), array([[ True,  True]]))
    """
    p, n = _arrays(points, normals)
    tol = check_tol(tol)
    count, m = p.shape[:2]
    workers = check_workers(workers)
    compiled = _use_kernel(backend, m) and m <= QUADRUPLE_LIMIT
    enumerate_up_to = QUADRUPLE_LIMIT if compiled else NUMPY_QUADRUPLE_LIMIT
    exact_mode = tol == 0.0
    band = MIN_TOLERANCE if exact_mode else tol  # tol = 0: floats decide where no minor is near 0
    width = m if with_maintained else 0
    present = None
    out = None
    if compiled:  # the kernel finds absent contacts itself, and any invalid one
        p = np.ascontiguousarray(p)
        n = np.ascontiguousarray(n)
        out = _kernel.decide(p, n, None, band, _CODE_TABLE, with_maintained, exact_mode, workers)
    if out is None:  # not compiled, or an invalid contact: validate (naming it) in NumPy
        present = _presence(p, n)
    if compiled and out is None:
        out = _kernel.decide(p, n, present, band, _CODE_TABLE, with_maintained, exact_mode, workers)
    if out is not None:
        codes, z, zn, unsure = out
        if exact_mode:
            codes[unsure] = _UNDECIDED
        keep, keep_t = (z, zn) if with_maintained else (np.zeros((count, 0), dtype=bool),) * 2
    elif m > enumerate_up_to:  # many contacts: every configuration by the scalable route
        codes = np.full(count, _UNDECIDED, dtype=np.int8)
        keep = np.zeros((count, width), dtype=bool)
        keep_t = np.zeros((count, width), dtype=bool)
    else:
        codes = np.empty(count, dtype=np.int8)
        keep = np.zeros((count, width), dtype=bool)
        keep_t = np.zeros((count, width), dtype=bool)
        step = block_size(m)
        valid = present
        assert valid is not None  # out is None: validated above

        def run(start: int) -> None:
            block = slice(start, min(start + step, count))
            c, z, zn, unsure = _decide_block(p[block], n[block], valid[block], band, exact_mode)
            if exact_mode:
                c[unsure] = _UNDECIDED
            codes[block] = c
            if with_maintained:
                keep[block], keep_t[block] = z, zn

        starts = range(0, count, step)
        if workers == 1 or len(starts) <= 1:
            for start in starts:
                run(start)
        else:
            from concurrent.futures import ThreadPoolExecutor

            with ThreadPoolExecutor(max_workers=workers) as pool:
                list(pool.map(run, starts))
    undecided = np.flatnonzero(codes == _UNDECIDED)
    if undecided.size and present is None:
        present = ~np.isnan(p).any(axis=2)  # the kernel found every contact valid
    for k in undecided:  # rare: see "Undecided patterns"; or tol = 0; or many contacts
        assert present is not None  # set above whenever a configuration is undecided
        decision = decide_exactly(p[k][present[k]], n[k][present[k]])
        codes[k] = STATE_CODES.index(decision.state)
        if with_maintained:
            slots = np.flatnonzero(present[k])
            keep[k], keep_t[k] = False, False
            keep[k, slots[list(decision.maintained)]] = True
            keep_t[k, slots[list(decision.maintained_by_translations)]] = True
    return BatchDecision(codes, keep, keep_t, undecided)


def _use_kernel(backend: Any, m: int) -> bool:
    kernel = use_kernel(backend, BACKENDS, _kernel, "compiled kernel")
    return kernel and m <= _kernel.MAX_M


def _dask_map(points: Any, normals: Any, tol: Any, workers: int, backend: str, names: bool) -> Any:
    """Map the classifier over the chunks of Dask arrays chunked along configurations."""
    tol = check_tol(tol)  # the arguments are checked now, not when a block is computed
    check_workers(workers)
    _use_kernel(backend, 0)

    def block(p: np.ndarray, n: np.ndarray) -> np.ndarray:
        codes = classify_batch_codes(p, n, tol=tol, workers=workers, backend=backend)
        return _NAMES[codes] if names else codes

    return dask_map(points, normals, 2, block, _NAMES.dtype if names else np.dtype(np.int8))


def block_size(m: int) -> int:
    """Configurations per block for ``m`` contact slots: :data:`CHUNK_SIZE`, or fewer so
    that one block's work arrays stay within :data:`BLOCK_BYTES`.

    >>> block_size(4), block_size(32)
    (4096, 106)
    """
    pairs, triples = m * (m - 1) // 2, m * (m - 1) * (m - 2) // 6
    quads = triples * (m - 3) // 4
    per_configuration = 64 + 64 * m + 160 * pairs + 320 * triples + 24 * quads
    return int(max(1, min(CHUNK_SIZE, BLOCK_BYTES // per_configuration)))


def decide_exactly(points: Any, normals: Any) -> Decision:
    """The exact decision of one float configuration, at the floats' exact binary values.

    The reference the numeric classifier is checked against (``Fraction(x)`` of a
    float is exact).  ``points`` and ``normals`` have shape ``(m, 2)``.

    >>> decide_exactly([[0.0, 0.0], [0.1, 0.0]], [[0.0, 1.0], [0.0, 1.0]]).state
    <State.A1: 'A1'>
    """
    points = np.asarray(points, dtype=float)
    normals = np.asarray(normals, dtype=float)
    row = integer_row_function()
    rows = []
    for (px, py), (nx, ny) in zip(points.tolist(), normals.tolist(), strict=True):
        parts = (x.as_integer_ratio() for x in (px, py, nx, ny))
        rows.append(row(*(v for pair in parts for v in pair)))
    return decide_rows(rows)


def check_tol(tol: Any) -> float:
    """Validate a tolerance: ``0`` (decide exactly) or a real number in
    ``[MIN_TOLERANCE, 1)``.

    >>> check_tol(1e-6)
    1e-06

    Raises
    ------
    InvalidInputError
        For a non-number (a string included), a number outside the range, NaN.
    """
    if isinstance(tol, bool) or not isinstance(tol, numbers.Real):
        raise InvalidInputError(
            f"tol must be a real number, got {type(tol).__name__} {_short(tol)}"
        )
    try:
        value = float(tol)
    except (OverflowError, ValueError, TypeError):
        value = math.inf
    if not (math.isfinite(value) and 0 <= value < 1):
        raise InvalidInputError(f"tol must be finite and in [0, 1), got {_short(tol)}")
    if 0 < value < MIN_TOLERANCE:
        raise InvalidInputError(
            f"tol must be 0 (decide exactly) or at least MIN_TOLERANCE = {MIN_TOLERANCE:g} "
            f"(the rounding floor of the float computation), got {_short(tol)}"
        )
    return value


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _arrays(points: Any, normals: Any) -> tuple[np.ndarray, np.ndarray]:
    return batch_arrays(points, normals, 2)


#: The mask of present contacts; InvalidContactError for a malformed one.
_presence = contact_presence


@cache
def _index_plan(m: int) -> dict[str, Any]:
    """Index arrays of the pairs, triples and quadruples of ``m`` contacts."""
    pairs = list(combinations(range(m), 2))
    triples = list(combinations(range(m), 3))
    quads = list(combinations(range(m), 4))
    pair_at = {p: k for k, p in enumerate(pairs)}
    triple_at: dict[tuple[int, ...], int] = {t: k for k, t in enumerate(triples)}

    def cols(items: Sequence[tuple[int, ...]], i: int) -> np.ndarray:
        return np.array([k for k, t in enumerate(items) if i in t], dtype=np.intp)

    def arr(values: list[int]) -> np.ndarray:
        return np.array(values, dtype=np.intp)

    return {
        "pi": arr([i for i, _ in pairs]),
        "pj": arr([j for _, j in pairs]),
        "ti": arr([t[0] for t in triples]),
        "tj": arr([t[1] for t in triples]),
        "tk": arr([t[2] for t in triples]),
        "ij": arr([pair_at[i, j] for i, j, _ in triples]),
        "jk": arr([pair_at[j, k] for _, j, k in triples]),
        "ik": arr([pair_at[i, k] for i, _, k in triples]),
        # the four 3-subsets of i<j<k<l in the order jkl, ikl, ijl, ijk
        "q": [arr([triple_at[tuple(x for x in q if x != q[s])] for q in quads]) for s in range(4)],
        "members": [(cols(pairs, i), cols(triples, i), cols(quads, i)) for i in range(m)],
    }


def _rows(p: np.ndarray, n: np.ndarray, present: np.ndarray) -> tuple[np.ndarray, ...]:
    """Normalised rows ``(a, b, c)``, each of shape ``(m, size)``; absent contacts are zero.

    The contact axis comes first so that every per-contact or per-subset quantity is
    a contiguous vector and reductions over subsets are element-wise operations.
    Each normal and each configuration's points are first scaled by a power of two
    (exact, :func:`numpy.frexp`/:func:`numpy.ldexp`), so no square below overflows
    or underflows whatever the magnitude of the input.
    """
    # these may be views of the caller's arrays (Fortran order): never written below
    px, py = np.ascontiguousarray(p.transpose(2, 1, 0))
    nx, ny = np.ascontiguousarray(n.transpose(2, 1, 0))
    here = np.ascontiguousarray(present.T)
    if not here.all():  # absent contacts: zero rows, left out of the scale (new arrays)
        px, py, ny = (np.where(here, v, 0.0) for v in (px, py, ny))
        nx = np.where(here, nx, 1.0)
    # normals: largest entry into [1/2, 1) by a power of two, then unit length
    shift = np.frexp(np.maximum(np.abs(nx), np.abs(ny)))[1]
    nx, ny = np.ldexp(nx, -shift), np.ldexp(ny, -shift)
    length = np.sqrt(nx * nx + ny * ny)
    nx, ny = nx / length, ny / length
    nx[~here] = 0.0
    # points: per configuration, largest entry into [1/2, 1), then divided by ℓ
    shift = np.frexp(np.maximum(np.abs(px), np.abs(py)).max(axis=0, initial=0.0))[1]
    px, py = np.ldexp(px, -shift), np.ldexp(py, -shift)
    ell = np.sqrt((px * px + py * py).max(axis=0, initial=0.0))
    ell[ell == 0] = 1.0
    qx, qy = px / ell, py / ell
    return nx, ny, ny * qx - nx * qy


def _decide_block(
    p: np.ndarray, n: np.ndarray, present: np.ndarray, tol: float, want_unsure: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None]:
    """Codes, maintained masks and the *unsure* flag of one block.

    A configuration is unsure when some minor counted as zero: with ``tol`` at the
    rounding floor (the ``tol = 0`` mode) such a configuration is decided exactly.
    """
    m = present.shape[1]
    plan = _index_plan(m)
    a, b, c = _rows(p, n, present)
    pi, pj = plan["pi"], plan["pj"]
    ai, bi, ci, aj, bj, cj = a[pi], b[pi], c[pi], a[pj], b[pj], c[pj]
    x0, x1, x2 = bi * cj - ci * bj, ci * aj - ai * cj, ai * bj - bi * aj
    ndot = ai * aj + bi * bj
    sine = np.abs(x2)  # |sin| of the angle between the two normals
    par_n = sine <= tol  # the normals are parallel or opposite
    # the two rows are parallel: same line of action (angle and distance within tol)
    indep = ~par_n | (x0 * x0 + x1 * x1 > tol * tol)
    circ2 = ~indep & (ndot + ci * cj < 0)
    circ2_n = par_n & (ndot < 0)
    nsign = (x2 > tol).view(np.int8) - (x2 < -tol).view(np.int8)

    ti, ij, jk, ik = plan["ti"], plan["ij"], plan["jk"], plan["ik"]
    det = a[ti] * x0[jk] + b[ti] * x1[jk] + c[ti] * x2[jk]
    # three lines concur: one passes within tol of the crossing of the other two
    # (|D| / |sin| is that distance for the pair of the largest sine), or all three
    # normals are parallel
    smax = np.maximum(np.maximum(sine[ij], sine[jk]), sine[ik])
    flat = (np.abs(det) <= tol * smax) | (smax <= tol)

    def xdot(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return x0[u] * x0[v] + x1[u] * x1[v] + x2[u] * x2[v]

    circ3 = flat & indep[ij] & indep[jk] & indep[ik]
    circ3 &= (xdot(ij, jk) > 0) & (xdot(jk, ik) < 0) & (xdot(ik, ij) < 0)
    s_ij = nsign[ij]
    circ3_n = (s_ij != 0) & (s_ij == nsign[jk]) & (s_ij == -nsign[ik])

    dsign = ((det > 0).view(np.int8) - (det < 0).view(np.int8)) * (~flat).view(np.int8)
    q_jkl, q_ikl, q_ijl, q_ijk = (dsign[q] for q in plan["q"])
    circ4 = (q_jkl != 0) & (q_jkl == -q_ikl) & (q_jkl == q_ijl) & (q_jkl == -q_ijk)

    z = np.empty(a.shape, dtype=bool)
    zn = np.empty(a.shape, dtype=bool)
    for i, (pc, tc, qc) in enumerate(plan["members"]):
        z[i] = circ2[pc].any(axis=0) | circ3[tc].any(axis=0) | circ4[qc].any(axis=0)
        # a positive circuit of rows projects to a positive dependence of their normals
        zn[i] = z[i] | circ2_n[pc].any(axis=0) | circ3_n[tc].any(axis=0)

    any_present = present.any(axis=1).view(np.int8)
    rank = np.where((~flat).any(axis=0), 3, np.where(indep.any(axis=0), 2, any_present))
    z_triple = z[ti] & z[plan["tj"]] & z[plan["tk"]] & ~flat
    lin = np.where(
        circ4.any(axis=0) | z_triple.any(axis=0),
        3,
        np.where(circ3.any(axis=0) | (z[pi] & z[pj] & indep).any(axis=0), 2, z.any(axis=0)),
    )
    rank_n = np.where((nsign != 0).any(axis=0), 2, any_present)
    zn_pair = zn[pi] & zn[pj] & (nsign != 0)
    lin_n = np.where(circ3_n.any(axis=0) | zn_pair.any(axis=0), 2, zn.any(axis=0))
    unsure = None
    if want_unsure:  # a minor of present contacts counted as zero
        here = present.T
        pair_real = here[pi] & here[pj]
        triple_real = pair_real[ij] & here[plan["tk"]]
        unsure = (par_n & pair_real).any(axis=0) | (flat & triple_real).any(axis=0)
    return _CODE_TABLE[rank, lin, rank_n, lin_n], z.T, zn.T, unsure
