"""Bounded reading of input files: the edge where input arrives.

:func:`read_text_limited` reads at most a given number of bytes (so ``/dev/zero``
or a runaway file is refused at once instead of exhausting memory), accepts a
UTF-8 byte-order mark and names the file in every error.  :func:`check_structure`
bounds the nesting depth and the number of values of parsed JSON/YAML data,
counting shared (aliased) values every time they occur, so a "billion laughs"
file is refused before anything walks it.  :func:`one_line` and
:func:`error_reason` turn any message into the one line an error shows.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from apo_sym.errors import InputFileError, InvalidInputError, VerificationError

__all__ = [
    "GENERATED_FILE_LIMIT",
    "INPUT_DEPTH_LIMIT",
    "INPUT_VALUES_LIMIT",
    "check_structure",
    "error_reason",
    "input_file",
    "one_line",
    "read_json_file",
    "read_json_list",
    "read_text_limited",
]

#: Deepest nesting of lists and mappings accepted in a JSON or YAML input file.
INPUT_DEPTH_LIMIT = 100
#: Most values (numbers, strings, lists, mappings; aliases counted at every use) in
#: one parsed input file.
INPUT_VALUES_LIMIT = 2_000_000
#: Largest generated JSON file read back (a certificate, ``transitions.json``), in bytes.
GENERATED_FILE_LIMIT = 64 * 2**20


def input_file(path: Any, what: str = "path") -> Path:
    """*path* (a ``str`` or :class:`os.PathLike`, not empty) as a :class:`~pathlib.Path`.

    The one check of a reader's path argument: anything else is one
    :class:`~apo_sym.errors.InvalidInputError` (a missing file is the reader's
    :class:`OSError`).

    >>> input_file("data/c.json").name
    'c.json'
    >>> input_file(None)
    Traceback (most recent call last):
    ...
    apo_sym.errors.InvalidInputError: path must be a str or os.PathLike file name, got NoneType
    """
    if isinstance(path, bytes):  # a file name as the OS gives it
        path = os.fsdecode(path)
    if not isinstance(path, str | os.PathLike):
        raise InvalidInputError(
            f"{what} must be a str or os.PathLike file name, got {type(path).__name__}"
        )
    if not os.fspath(path):
        raise InvalidInputError(f"{what} is empty: name the file")
    return Path(path)


def read_text_limited(path: str | Path, limit: int, what: str = "input file") -> str:
    """The UTF-8 text of *path*, refusing files larger than *limit* bytes.

    A leading byte-order mark is dropped.

    Raises
    ------
    InputFileError
        The file is larger than *limit* bytes or is not UTF-8 text.
    OSError
        The file cannot be opened or read.

    Examples
    --------
    >>> read_text_limited("/dev/zero", 1024)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    apo_sym.errors.InputFileError: /dev/zero: input file larger than 1024 bytes...
    """
    with open(path, "rb") as handle:
        data = handle.read(limit + 1)
    if len(data) > limit:
        raise InputFileError(f"{path}: {what} larger than {limit} bytes (the limit); refused")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputFileError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None


def one_line(text: str) -> str:
    """*text* as one printable line: each line break (and the blanks around it) becomes
    one space, any other control character its escape.

    Messages of dependencies (pyarrow's span lines, the bytes of a damaged file) and
    names with line breaks would otherwise break the one-line errors of the
    command line, or reach the terminal raw.

    >>> one_line("Parquet error:\\n  magic bytes not found\\n")
    'Parquet error: magic bytes not found'
    >>> one_line("unknown type: \\x0f")
    'unknown type: \\\\x0f'
    """
    joined = " ".join(part.strip() for part in text.splitlines() if part.strip())
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in joined)


def error_reason(exc: BaseException) -> str:
    """Why *exc* failed, on one line: an OSError's reason (without the path, which the
    caller names), else its message, else its type's name.

    >>> error_reason(FileNotFoundError(2, "No such file or directory", "x.npz"))
    'No such file or directory'
    """
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return one_line(str(exc)) or type(exc).__name__


def read_json_file(path: str | Path, what: str = "JSON file") -> Any:
    """The parsed content of the JSON file *path*, read with the limits of any input.

    At most :data:`GENERATED_FILE_LIMIT` bytes of UTF-8, nested at most
    :data:`INPUT_DEPTH_LIMIT` levels (:func:`check_structure`).

    Raises
    ------
    VerificationError
        The file is not valid JSON (a generated file that does not parse is not
        the file its writer wrote).
    InputFileError
        The file is too large, not UTF-8 or nested too deeply.
    OSError
        The file cannot be opened or read.
    """
    text = read_text_limited(path, GENERATED_FILE_LIMIT, what)
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise VerificationError(f"{path}: not valid JSON ({exc.msg}, line {exc.lineno})") from None
    except RecursionError:
        raise InputFileError(f"{path}: nested too deeply to read") from None
    except ValueError as exc:  # an integer of more digits than Python converts
        raise VerificationError(f"{path}: not valid JSON ({one_line(str(exc))})") from None
    check_structure(data, str(path))
    return data


def read_json_list(path: Path, what: str) -> list:
    """A generated file holding a JSON list of *what* entries (a certificate, the
    transitions), read by :func:`read_json_file`: anything else is a
    :class:`~apo_sym.errors.VerificationError`."""
    data = read_json_file(path, f"{what} file")
    if not isinstance(data, list):
        raise VerificationError(
            f"{path}: expected a list of {what} entries, got {type(data).__name__}"
        )
    return data


def check_structure(
    data: Any,
    source: str,
    *,
    depth_limit: int = INPUT_DEPTH_LIMIT,
    values_limit: int = INPUT_VALUES_LIMIT,
) -> None:
    """Refuse parsed data nested deeper than *depth_limit* or with more than *values_limit* values.

    The walk is iterative (no recursion) and counts a value shared by YAML aliases
    once per occurrence, i.e. the size of the data as any consumer would see it.

    >>> check_structure([[1, 2], {"a": 3}], "x.json")
    >>> nested = [[]]
    >>> for _ in range(200):
    ...     nested = [nested]
    >>> check_structure(nested, "x.json")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    apo_sym.errors.InputFileError: x.json: nested deeper than 100 levels; refused
    """
    stack: list[tuple[Any, int]] = [(data, 0)]
    count = 0
    while stack:
        value, depth = stack.pop()
        count += 1
        if count > values_limit:
            raise InputFileError(
                f"{source}: more than {values_limit} values (YAML aliases counted at every "
                "use); refused"
            )
        if isinstance(value, dict):
            children = [*value.keys(), *value.values()]
        elif isinstance(value, list | tuple):
            children = list(value)
        else:
            continue
        if depth >= depth_limit:
            raise InputFileError(f"{source}: nested deeper than {depth_limit} levels; refused")
        stack.extend((child, depth + 1) for child in children)
