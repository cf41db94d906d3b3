"""The front end of the batch classifiers: argument checks, arrays and backend choice.

The planar classifier (:func:`apo_sym.core.numeric.classify_batch`, arrays
``(N, m, 2)``) and the spatial one (:func:`apo_sym.spatial.classify_batch`,
``(N, m, 3)``) take the same arguments and refuse bad ones with the same errors;
this module is where that is written, for a dimension ``dim``.  Each classifier
keeps its kernel and its decision; only the checks and the Dask mapping are here.

>>> nan = float("nan")
>>> p, n = batch_arrays([[[0, 0, 0], [nan] * 3]], [[[0, 0, 1], [nan] * 3]], 3)
>>> p.dtype, contact_presence(p, n).tolist()
(dtype('float64'), [[True, False]])
"""

from __future__ import annotations

import numbers
from collections.abc import Callable
from typing import Any

import numpy as np

from apo_sym.errors import InvalidContactError, InvalidInputError

__all__ = [
    "batch_arrays",
    "check_workers",
    "contact_presence",
    "dask_map",
    "is_dask",
    "use_kernel",
]


def check_workers(workers: Any) -> int:
    """*workers* as a positive int; InvalidInputError otherwise.

    >>> check_workers(2)
    2
    """
    if isinstance(workers, bool) or not isinstance(workers, numbers.Integral) or workers < 1:
        raise InvalidInputError(f"workers must be a positive int, got {workers!r}")
    return int(workers)


def use_kernel(backend: Any, backends: tuple[str, ...], kernel: Any, kernel_name: str) -> bool:
    """Whether *backend* (one of *backends*, the last the pure one) runs the kernel.

    *kernel* is the compiled module or ``None`` when it is not built; asking for
    ``"compiled"`` then is an error naming *kernel_name*.

    >>> use_kernel("auto", ("auto", "compiled", "numpy"), None, "compiled kernel")
    False
    """
    if backend not in backends:
        raise InvalidInputError(f"backend must be one of {', '.join(backends)}, got {backend!r}")
    if backend == "compiled" and kernel is None:
        raise InvalidInputError(
            f"backend='compiled' but the {kernel_name} is not built (reinstall with a C "
            f"compiler: pip install -e .); use backend='auto' or '{backends[-1]}'"
        )
    return backend != backends[-1] and kernel is not None


def _float_array(values: Any, what: str, dim: int) -> np.ndarray:
    shape = f"(N, m, {dim})"
    if np.ma.isMaskedArray(values):  # a masked entry is absent: NaN padding, never dropped
        if values.dtype.kind not in "fiu":
            raise InvalidInputError(f"{what} must be a real array, got dtype {values.dtype}")
        values = np.ma.filled(values.astype(np.float64), np.nan)
    try:
        array = np.asarray(values)
    except ValueError as exc:  # ragged nested sequences
        raise InvalidInputError(f"{what} must be an array of shape {shape}: {exc}") from None
    if array.dtype.kind not in "fiu":
        raise InvalidInputError(
            f"{what} must be a real float array of shape {shape}, got dtype {array.dtype}"
        )
    if array.ndim != 3 or array.shape[2] != dim:
        raise InvalidInputError(f"{what} must have shape {shape}, got {array.shape}")
    return array.astype(np.float64, copy=False)


def batch_arrays(points: Any, normals: Any, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """*points* and *normals* as float64 arrays of one shape ``(N, m, dim)``.

    Never a copy the caller could see written: a float64 input is returned as is
    and must not be modified.
    """
    p = _float_array(points, "points", dim)
    n = _float_array(normals, "normals", dim)
    if p.shape != n.shape:
        raise InvalidInputError(
            f"points and normals must have the same shape, got {p.shape} and {n.shape}"
        )
    return p, n


def contact_presence(p: np.ndarray, n: np.ndarray) -> np.ndarray:
    """The ``(N, m)`` mask of present contacts; InvalidContactError naming a malformed one.

    A contact is absent when its point and normal are all NaN; NaN in only some
    coordinates, an infinite one, or a zero normal is an error.
    """
    with np.errstate(over="ignore", invalid="ignore"):  # huge values take the slow path
        total = p.sum(axis=2) + n.sum(axis=2)
    if np.isfinite(total).all():  # fast path: every contact present and finite
        present = np.ones(total.shape, dtype=bool)
    else:
        nan = np.isnan(p).sum(axis=2) + np.isnan(n).sum(axis=2)
        present = nan == 0
        partial = (nan > 0) & (nan < 2 * p.shape[2])
        if partial.any():
            k, j = np.argwhere(partial)[0]
            raise InvalidContactError(
                f"configuration {k} contact {j}: NaN in only some of its coordinates; an "
                "absent contact has NaN in all of point and normal"
            )
        infinite = np.isinf(p).any(axis=2) | np.isinf(n).any(axis=2)
        if infinite.any():
            k, j = np.argwhere(infinite)[0]
            raise InvalidContactError(f"configuration {k} contact {j}: coordinates must be finite")
    zero = (n == 0).all(axis=2) & present
    if zero.any():
        k, j = np.argwhere(zero)[0]
        raise InvalidContactError(f"configuration {k} contact {j}: normal must be non-zero")
    return present


def is_dask(values: Any) -> bool:
    """Whether *values* is a Dask collection (told without importing Dask)."""
    return type(values).__module__.startswith("dask.")


def dask_map(
    points: Any,
    normals: Any,
    dim: int,
    block: Callable[[np.ndarray, np.ndarray], np.ndarray],
    dtype: np.dtype,
) -> Any:
    """``block`` mapped over Dask arrays chunked along configurations only.

    The shapes and dtypes are checked now, not when a block is computed; the
    caller checks its other arguments before.
    """
    import dask.array as da

    points, normals = da.asarray(points), da.asarray(normals)
    if points.ndim != 3 or points.shape[2] != dim or points.shape != normals.shape:
        raise InvalidInputError(
            f"points and normals must have one shape (N, m, {dim}), got {points.shape} and "
            f"{normals.shape}"
        )
    for what, array in (("points", points), ("normals", normals)):
        if array.dtype.kind not in "fiu":
            raise InvalidInputError(f"{what} must be a real array, got dtype {array.dtype}")
    # one block along the contact and coordinate axes; configurations as chunked
    points = points.rechunk({1: -1, 2: -1})
    normals = normals.rechunk(points.chunks)
    return da.map_blocks(
        block, points, normals, drop_axis=[1, 2], dtype=dtype, meta=np.empty((0,), dtype=dtype)
    )
