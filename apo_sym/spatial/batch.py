"""The spatial batch classifier: many float configurations at once, with one tolerance.

:func:`classify_batch` runs the tolerant decision of :mod:`apo_sym.spatial.tolerance`
on arrays of shape ``(N, m, 3)``.  Two implementations give bit-identical results:
the compiled kernel (``apo_sym/spatial/_kernel.c``, built by ``pip install``;
``workers`` threads with the GIL released) and the pure-Python reference
:func:`~apo_sym.spatial.tolerance.decide_configuration`.  :func:`active_spatial_backend`
says which one runs.  Configurations the floats leave undecided, and every
configuration when ``tol = 0``, are decided exactly at the floats' binary values
(:attr:`SpatialBatchDecision.exactly_decided`).

:func:`classify_floats` is the same decision for one configuration of
:class:`~apo_sym.spatial.SpatialContact` objects; :func:`apo_sym.spatial.classify`
uses it for float input, so the two always agree.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from apo_sym.core._batchfront import (
    batch_arrays,
    check_workers,
    contact_presence,
    dask_map,
    is_dask,
    use_kernel,
)
from apo_sym.spatial.contact import SpatialContact
from apo_sym.spatial.states import SPATIAL_STATES, SpatialSignature, spatial_state
from apo_sym.spatial.tolerance import (
    DEFAULT_SPATIAL_TOLERANCE,
    SPATIAL_BAND,
    decide_configuration,
)

if TYPE_CHECKING:
    from apo_sym.spatial.classification import SpatialClassification

__all__ = [
    "SPATIAL_BACKENDS",
    "SPATIAL_STATE_CODES",
    "SpatialBatchDecision",
    "active_spatial_backend",
    "classify_batch",
    "classify_batch_codes",
    "classify_floats",
    "decide_batch",
]

#: Integer code -> state; the codes returned by :func:`classify_batch_codes`.
SPATIAL_STATE_CODES = SPATIAL_STATES

#: The implementations :func:`decide_batch` can run (``backend=``).
SPATIAL_BACKENDS: tuple[str, ...] = ("auto", "compiled", "reference")

_NAMES = np.array([s.name for s in SPATIAL_STATE_CODES])
_UNDECIDED = -1

try:  # the compiled kernel (apo_sym/spatial/_kernel.c), built by ``pip install``
    from apo_sym.spatial import _kernel
except ImportError:  # not built: the reference decides
    _kernel = None


def _code_table() -> np.ndarray:
    table = np.full((7, 7, 4, 4), _UNDECIDED, dtype=np.int8)
    for code, state in enumerate(SPATIAL_STATE_CODES):
        table[tuple(state.signature)] = code
    return table


_CODE_TABLE = _code_table()


def active_spatial_backend() -> str:
    """``"compiled"`` if the compiled kernel is importable, else ``"reference"``.

    >>> active_spatial_backend() in ("compiled", "reference")
    True
    """
    return "reference" if _kernel is None else "compiled"


@dataclass(frozen=True)
class SpatialBatchDecision:
    """Result of :func:`decide_batch` for ``N`` configurations of ``m`` contact slots.

    Attributes
    ----------
    codes
        ``(N,)`` int8 state codes (indices into :data:`SPATIAL_STATE_CODES`).
    signatures
        ``(N, 4)`` int8: ``(R, L, P, Λ)`` of each configuration.
    maintained
        ``(N, m)`` bool: contact kept closed by every feasible motion.
    maintained_by_translations
        ``(N, m)`` bool: contact kept closed by every feasible translation.
    exactly_decided
        Indices of the configurations decided exactly at the floats' binary values
        (undecided by the floats within the tolerance, or ``tol = 0``).
    """

    codes: np.ndarray
    signatures: np.ndarray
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
    tol: float = DEFAULT_SPATIAL_TOLERANCE,
    workers: int = 1,
    backend: str = "auto",
) -> np.ndarray:
    """Classify ``N`` float configurations of up to ``m`` spatial contacts each.

    Parameters
    ----------
    points, normals
        Arrays of shape ``(N, m, 3)``.  Contact ``j`` of configuration ``k`` is the
        point ``points[k, j]`` with normal ``normals[k, j]`` (pointing into the
        manipulated object, any non-zero length).  A contact whose point and normal
        are all NaN is absent.  The arrays are never modified.
    tol
        The tolerance (:mod:`apo_sym.spatial.tolerance`); ``0`` decides every
        configuration exactly at the floats' binary values.
    workers
        Threads the compiled kernel runs on (the GIL is released).
    backend
        ``"auto"`` (the compiled kernel if built), ``"compiled"`` (refuse if it is not
        built) or ``"reference"`` (the pure-Python reference, identical and slow).  Above
        128 contact slots the reference decides.

    Returns
    -------
    numpy.ndarray
        ``(N,)`` state names.  For Dask arrays (chunked along configurations only),
        a Dask array of the same chunks, computed block by block.

    Raises
    ------
    InvalidInputError
        For arrays of the wrong shape or type, or an invalid tolerance.
    InvalidContactError
        For inf, NaN in only part of a contact, or a zero normal.

    Examples
    --------
    A box on three corners, one normal 1e-9 off vertical, and one contact alone:

    >>> import numpy as np
    >>> nan = np.nan
    >>> points = np.array([[[0, 0, 0], [2, 0, 0], [0, 2, 0]],
    ...                    [[0, 0, 0], [nan, nan, nan], [nan, nan, nan]]])
    >>> normals = np.array([[[0, 0, 1], [1e-9, 0, 1], [0, 0, 1]],
    ...                     [[0, 0, 1], [nan, nan, nan], [nan, nan, nan]]])
    >>> from apo_sym.spatial import classify
    >>> box = [((0, 0, 0), (0, 0, 1)), ((2, 0, 0), (0, 0, 1)), ((0, 2, 0), (0, 0, 1))]
    >>> names = classify_batch(points, normals)
    >>> names.tolist() == [classify(box).state.name, classify(box[:1]).state.name]
    True
    """
    if is_dask(points) or is_dask(normals):
        return _dask_map(points, normals, tol, workers, backend, names=True)
    return _NAMES[classify_batch_codes(points, normals, tol=tol, workers=workers, backend=backend)]


def classify_batch_codes(
    points: Any,
    normals: Any,
    *,
    tol: float = DEFAULT_SPATIAL_TOLERANCE,
    workers: int = 1,
    backend: str = "auto",
) -> np.ndarray:
    """Like :func:`classify_batch`, returning int8 codes into :data:`SPATIAL_STATE_CODES`.

    >>> import numpy as np
    >>> codes = classify_batch_codes(np.zeros((1, 1, 3)), np.array([[[0.0, 0.0, 2.0]]]))
    >>> SPATIAL_STATE_CODES[codes[0]].signature
    SpatialSignature(rank=1, lineality=0, normal_rank=1, normal_lineality=0)
    """
    if is_dask(points) or is_dask(normals):
        return _dask_map(points, normals, tol, workers, backend, names=False)
    decision = decide_batch(
        points, normals, tol=tol, workers=workers, backend=backend, with_maintained=False
    )
    return decision.codes


def decide_batch(
    points: Any,
    normals: Any,
    *,
    tol: float = DEFAULT_SPATIAL_TOLERANCE,
    workers: int = 1,
    backend: str = "auto",
    with_maintained: bool = True,
) -> SpatialBatchDecision:
    """Codes, signatures and maintained contacts of a batch (see :func:`classify_batch`).

    With ``with_maintained=False`` the two masks are empty ``(N, 0)`` arrays.

    >>> import numpy as np
    >>> d = decide_batch(np.zeros((1, 2, 3)), np.array([[[0.0, 0, 1], [0, 0, -1]]]))
    >>> d.signatures.tolist(), d.maintained.tolist()
    ([[1, 1, 1, 1]], [[True, True]])
    """
    from apo_sym.core import check_tol

    p, n = _arrays(points, normals)
    tol = check_tol(tol)
    workers = check_workers(workers)
    compiled = _use_kernel(backend)
    out = None
    if tol > 0 and compiled and p.shape[1] <= _kernel.MAX_M:  # it finds absent and invalid ones
        p, n = np.ascontiguousarray(p), np.ascontiguousarray(n)
        out = _kernel.decide(p, n, tol, SPATIAL_BAND, _CODE_TABLE, workers)
    if out is None:  # not compiled, tol = 0, or an invalid contact: validated (and named) here
        present = _presence(p, n)
        out = _reference(p, n, present, tol)
    exactly = _decide_undecided(p, n, *out)
    codes, sigs, closed, closed_t = out
    if not with_maintained:
        closed = closed_t = np.zeros((len(codes), 0), dtype=bool)
    return SpatialBatchDecision(codes, sigs, closed, closed_t, exactly)


def _dask_map(points: Any, normals: Any, tol: Any, workers: Any, backend: Any, names: bool) -> Any:
    """Map the classifier over the blocks of Dask arrays chunked along configurations."""
    from apo_sym.core import check_tol

    tol = check_tol(tol)  # the arguments are checked now, not when a block is computed
    check_workers(workers)
    _use_kernel(backend)
    dtype = _NAMES.dtype if names else np.dtype(np.int8)

    def block(p: np.ndarray, n: np.ndarray) -> np.ndarray:
        codes = classify_batch_codes(p, n, tol=tol, workers=workers, backend=backend)
        return _NAMES[codes] if names else codes

    return dask_map(points, normals, 3, block, dtype)


def _decide_undecided(p: np.ndarray, n: np.ndarray, codes, sigs, closed, closed_t) -> np.ndarray:
    """Decide the configurations with code -1 exactly, in place; returns their indices."""
    exactly = np.flatnonzero(codes == _UNDECIDED)
    for k in exactly:
        here = np.flatnonzero(~np.isnan(p[k]).any(axis=1))
        sig, z, zt = _exact_decision(p[k][here], n[k][here])
        sigs[k] = tuple(sig)
        codes[k] = _CODE_TABLE[tuple(sig)]
        closed[k], closed_t[k] = False, False
        closed[k, here[sorted(z)]] = True
        closed_t[k, here[sorted(zt)]] = True
    return exactly


def _reference(p: np.ndarray, n: np.ndarray, present: np.ndarray, tol: float) -> tuple:
    """The kernel's output computed by the reference (every code -1 when ``tol = 0``)."""
    count, m = present.shape
    codes = np.full(count, _UNDECIDED, dtype=np.int8)
    sigs = np.zeros((count, 4), dtype=np.int8)
    closed = np.zeros((count, m), dtype=bool)
    closed_t = np.zeros((count, m), dtype=bool)
    for k in range(count) if tol > 0 else ():
        here = present[k]
        d = decide_configuration(p[k][here].tolist(), n[k][here].tolist(), tol)
        sigs[k] = d.signature
        closed[k, here], closed_t[k, here] = d.maintained, d.maintained_by_translations
        codes[k] = _UNDECIDED if d.undecided else _CODE_TABLE[d.signature]
    return codes, sigs, closed, closed_t


def _exact_decision(
    points: np.ndarray, normals: np.ndarray
) -> tuple[SpatialSignature, frozenset[int], frozenset[int]]:
    """Signature and maintained contacts of one float configuration at its binary values.

    The points are scaled by one power of two and each normal by its own onto integers
    (exact; neither changes the state or the supports), so the rows are integer.
    """
    from apo_sym.spatial.classification import _normalise, decide_rows
    from apo_sym.spatial.screw import spatial_row_function

    row = spatial_row_function()
    ps = _integers(points.tolist())
    rows = [row(*p, *_integers([nm])[0]) for p, nm in zip(ps, normals.tolist(), strict=True)]
    return decide_rows(_normalise(rows))


def _integers(vectors: list[list[float]]) -> list[tuple[int, ...]]:
    """*vectors* of finite floats times one power of two that makes them all integers."""
    ratios = [[x.as_integer_ratio() for x in v] for v in vectors]
    shift = max((d.bit_length() - 1 for v in ratios for _, d in v), default=0)
    return [tuple(n << (shift - d.bit_length() + 1) for n, d in v) for v in ratios]


def classify_floats(
    contacts: Sequence[SpatialContact], tol: float | None = None
) -> SpatialClassification:
    """:func:`apo_sym.spatial.classify` of float contacts: the batch decision of one
    configuration (exact at the binary values when ``tol = 0``, or when an exact
    coordinate among them is too large for a float).

    >>> from apo_sym.spatial import SpatialContact
    >>> c = classify_floats([SpatialContact((0.0, 0, 0), (0, 0, 1)),
    ...                      SpatialContact((0.0, 0, 1e-12), (0, 0, -1))])
    >>> c.signature, c.maintained
    (SpatialSignature(rank=1, lineality=1, normal_rank=1, normal_lineality=1), (0, 1))
    """
    from apo_sym.spatial.classification import classify

    tol = DEFAULT_SPATIAL_TOLERANCE if tol is None else tol
    contacts = tuple(contacts)
    m = len(contacts)
    try:
        p = np.array([c.point for c in contacts], dtype=float).reshape(1, m, 3)
        n = np.array([c.normal for c in contacts], dtype=float).reshape(1, m, 3)
    except OverflowError:  # an exact coordinate beyond the floats
        return classify(contacts, tol=0)
    if tol == 0:
        return classify(contacts, tol=0)
    d = decide_batch(p, n, tol=tol)
    return _classification(
        d.signatures[0].tolist(),
        np.flatnonzero(d.maintained[0]).tolist(),
        np.flatnonzero(d.maintained_by_translations[0]).tolist(),
        contacts,
    )


def _classification(
    signature: Sequence[int],
    maintained: Sequence[int],
    maintained_t: Sequence[int],
    contacts: tuple[SpatialContact, ...],
) -> SpatialClassification:
    """The one place a :class:`~apo_sym.spatial.SpatialClassification` is built here."""
    from apo_sym.spatial.classification import SpatialClassification

    sig = SpatialSignature(*(int(x) for x in signature))
    return SpatialClassification(
        state=spatial_state(sig),
        signature=sig,
        maintained=tuple(sorted(int(i) for i in maintained)),
        maintained_by_translations=tuple(sorted(int(i) for i in maintained_t)),
        exact=all(c.exact for c in contacts),
        contacts=contacts,
    )


def _use_kernel(backend: Any) -> bool:
    return use_kernel(backend, SPATIAL_BACKENDS, _kernel, "spatial kernel")


def _arrays(points: Any, normals: Any) -> tuple[np.ndarray, np.ndarray]:
    return batch_arrays(points, normals, 3)


#: The mask of present contacts; InvalidContactError naming a malformed one.
_presence = contact_presence
