"""``.npy`` arrays read from files that may be damaged or hostile.

A ``.npy`` header says what the data holds; here it is read and checked before
any of the data: :func:`read_npy_header` refuses a damaged header and an array
of Python objects (a pickle, never unpickled), and the readers compare what the
header promises with the bytes that hold it, so a header promising a huge array
allocates nothing and a truncated file is refused at once.  :func:`open_npy`
memory-maps a file (the streamed configurations of
:mod:`apo_sym.core.configfile`); :func:`read_npy_bytes` reads the bytes of a
member of an ``.npz`` archive (the matrices of :mod:`apo_sym.modes.files`).
"""

from __future__ import annotations

import io
import math
import os
from pathlib import Path
from tokenize import TokenError
from typing import Any, BinaryIO

import numpy as np

from apo_sym._io import error_reason, one_line
from apo_sym.errors import InputFileError

__all__ = ["open_npy", "read_npy_bytes", "read_npy_header"]


#: What numpy's ``.npy`` header parser raises for a damaged or hostile header.
_HEADER_ERRORS = (ValueError, EOFError, OverflowError, SyntaxError, TypeError, TokenError)


def read_npy_header(handle: BinaryIO, source: str) -> tuple[tuple[int, ...], bool, Any]:
    """``(shape, fortran_order, dtype)`` from the ``.npy`` header at *handle*, left at the data.

    The data is not read: the caller compares what the header promises with what
    the file holds before reading any of it.

    Raises
    ------
    InputFileError
        Naming *source*, for a damaged header, a format version other than the
        1.0 and 2.0 that numpy writes for numeric arrays, and a dtype holding
        Python objects: such an array is a pickle, and is never unpickled.

    Examples
    --------
    >>> import io, numpy as np
    >>> buffer = io.BytesIO()
    >>> np.save(buffer, np.zeros((2, 3)))
    >>> _ = buffer.seek(0)
    >>> read_npy_header(buffer, "a.npy")
    ((2, 3), False, dtype('float64'))
    >>> buffer = io.BytesIO()
    >>> np.save(buffer, np.array([{}], dtype=object), allow_pickle=True)
    >>> _ = buffer.seek(0)
    >>> read_npy_header(buffer, "p.npy")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    apo_sym.errors.InputFileError: p.npy: the array holds Python objects (a pickle); refused...
    """
    from numpy.lib import format as npy

    try:
        version = npy.read_magic(handle)
        if version not in ((1, 0), (2, 0)):
            raise InputFileError(
                f"{source}: .npy format version {version[0]}.{version[1]} not read"
            )
        read = npy.read_array_header_1_0 if version == (1, 0) else npy.read_array_header_2_0
        shape, fortran, dtype = read(handle)
    except _HEADER_ERRORS as exc:
        reason = "a damaged header" if isinstance(exc, TokenError) else one_line(str(exc))
        raise InputFileError(f"{source}: not a readable .npy array ({reason})") from None
    if any(n < 0 for n in shape):
        raise InputFileError(f"{source}: not a readable .npy array (a negative dimension {shape})")
    if dtype.hasobject:
        raise InputFileError(
            f"{source}: the array holds Python objects (a pickle); refused, never unpickled"
        )
    return shape, fortran, dtype


def open_npy(path: str | Path) -> np.ndarray:
    """The array of a ``.npy`` file, memory-mapped once its header has been checked
    against the file's size: never read whole, never unpickled."""
    with open(path, "rb") as handle:
        if not handle.read(1):
            raise InputFileError(f"{path}: an empty file, not a .npy array")
        handle.seek(0)
        shape, _, dtype = read_npy_header(handle, str(path))
        _promised(shape, dtype, os.fstat(handle.fileno()).st_size - handle.tell(), str(path))
    try:
        return np.load(path, mmap_mode="r", allow_pickle=False)
    except (OSError, ValueError) as exc:  # e.g. a file that changed since its header was read
        raise InputFileError(f"{path}: not a readable .npy array ({error_reason(exc)})") from None


def read_npy_bytes(raw: bytes, source: str) -> np.ndarray:
    """The array of the ``.npy`` bytes *raw* (a member of an ``.npz`` archive), read-only.

    Its header is checked against the bytes that hold it before any is read, so a
    header promising a huge array allocates nothing; an array of Python objects is
    refused, never unpickled.

    >>> import io
    >>> buffer = io.BytesIO()
    >>> np.save(buffer, np.eye(2))
    >>> read_npy_bytes(buffer.getvalue(), "A").tolist()
    [[1.0, 0.0], [0.0, 1.0]]
    >>> read_npy_bytes(buffer.getvalue()[:-8], "m.npz: A")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    apo_sym.errors.InputFileError: m.npz: A: truncated: its header promises float64 (2, 2) ...

    Raises
    ------
    InputFileError
        Naming *source*, for a damaged, truncated or pickled array.
    """
    handle = io.BytesIO(raw)
    shape, fortran, dtype = read_npy_header(handle, source)
    start = handle.tell()
    count = _promised(shape, dtype, len(raw) - start, source)
    flat = np.frombuffer(raw, dtype=dtype, count=count, offset=start)
    return flat.reshape(shape, order="F" if fortran else "C")


def _promised(shape: tuple[int, ...], dtype: np.dtype, available: int, source: str) -> int:
    """The number of items the header promises, refusing more than *available* bytes hold."""
    count = math.prod(shape)
    if available < count * dtype.itemsize:
        raise InputFileError(
            f"{source}: truncated: its header promises {dtype} {shape} "
            f"({count * dtype.itemsize} bytes), the file holds {available}"
        )
    return count
