"""Bounded reading and atomic writing of files: the edges where input arrives and output leaves.

Reading: :func:`read_text_limited` reads at most a given number of bytes (so
``/dev/zero`` or a runaway file is refused at once instead of exhausting memory),
accepts a UTF-8 byte-order mark and names the file in every error.
:func:`check_structure` bounds the nesting depth and the number of values of
parsed JSON/YAML data, counting shared (aliased) values every time they occur, so
a "billion laughs" file is refused before anything walks it.

Writing: :func:`atomic_write` writes to a temporary file in the target's directory,
checks it and renames it into place, so a reader sees the old file or the new
complete one, never a truncated one.  :class:`AtomicOutputs` does the same for a
group of files: nothing is renamed until every file of the group has been written
and verified, so a failed run leaves all previous outputs untouched;
:func:`staged_directory` gives a whole run (which writes, then re-reads and
verifies its files) a staging directory whose files are renamed into the output
directory only when the run has succeeded.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from apo_sym.errors import ApoSymError, InputFileError, OutputError, VerificationError

__all__ = [
    "INPUT_DEPTH_LIMIT",
    "INPUT_VALUES_LIMIT",
    "AtomicOutputs",
    "atomic_path",
    "atomic_write",
    "check_structure",
    "read_json_list",
    "read_text_limited",
    "staged_directory",
]

#: Deepest nesting of lists and mappings accepted in a JSON or YAML input file.
INPUT_DEPTH_LIMIT = 100
#: Most values (numbers, strings, lists, mappings; aliases counted at every use) in
#: one parsed input file.
INPUT_VALUES_LIMIT = 2_000_000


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


def read_json_list(path: Path, what: str) -> list:
    """A generated file holding a JSON list of *what* entries (a certificate, the
    transitions): anything else is a :class:`~apo_sym.errors.VerificationError`."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise VerificationError(f"{path}: not valid JSON ({exc.msg}, line {exc.lineno})") from None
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


_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_PNG_END = b"\x00\x00\x00\x00IEND\xaeB`\x82"


def check_output_file(final: Path, written: Path) -> None:
    """Check that *written* (to become *final*) is a complete file of its kind.

    By the suffix of *final*: a PNG has its signature and its closing ``IEND``
    chunk, an SVG or GraphML file is well-formed XML, a JSON file parses; any file
    is non-empty.  Raises :class:`~apo_sym.errors.OutputError` otherwise.
    """
    data = Path(written).read_bytes()
    suffix = Path(final).suffix.lower()
    problem = None
    if not data:
        problem = "the written file is empty"
    elif suffix == ".png" and not (data.startswith(_PNG_SIGNATURE) and data.endswith(_PNG_END)):
        problem = "the written PNG is incomplete"
    elif suffix in (".svg", ".graphml"):
        import xml.etree.ElementTree as ET

        try:
            ET.fromstring(data)
        except ET.ParseError as exc:
            problem = f"the written XML is malformed ({exc})"
    elif suffix == ".json":
        import json

        try:
            json.loads(data)
        except ValueError as exc:
            problem = f"the written JSON is malformed ({exc})"
    if problem is not None:
        raise OutputError(problem)


def _temporary(path: Path) -> Path:
    fd, name = tempfile.mkstemp(
        prefix=f".{path.name}.", suffix=f".tmp{path.suffix}", dir=path.parent
    )
    os.close(fd)
    return Path(name)


def _fail(path: Path, exc: BaseException) -> OutputError:
    if isinstance(exc, OSError):
        reason = exc.strerror or str(exc)
    else:
        reason = str(exc) or type(exc).__name__
    return OutputError(f"cannot write {path}: {reason} (the previous file, if any, is kept)")


class AtomicOutputs:
    """A group of output files written to temporaries and renamed into place together.

    Use as a context manager: :meth:`write` (bytes or text) or :meth:`path` (a
    temporary path for writers that want a file name, e.g. matplotlib) stage each
    file; leaving the block normally verifies and renames every staged file; an
    exception removes the temporaries and leaves every previous output untouched.

    Parameters
    ----------
    verify
        Check called as ``verify(final_path, temporary_path)`` for every staged
        file before anything is renamed; it raises to refuse the group.  By
        default ``check_output_file``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with AtomicOutputs() as out:
    ...     _ = out.write(d / "a.txt", "one")
    ...     _ = out.write(d / "b.txt", b"two")
    >>> sorted(p.name for p in d.iterdir())
    ['a.txt', 'b.txt']
    >>> with AtomicOutputs() as out:  # doctest: +ELLIPSIS
    ...     _ = out.write(d / "a.txt", "changed")
    ...     raise ValueError("boom")
    Traceback (most recent call last):
    ...
    ValueError: boom
    >>> (d / "a.txt").read_text(), sorted(p.name for p in d.iterdir())
    ('one', ['a.txt', 'b.txt'])
    """

    def __init__(self, verify: Callable[[Path, Path], None] | None = check_output_file) -> None:
        self._staged: dict[Path, Path] = {}
        self._verify = verify

    def __enter__(self) -> AtomicOutputs:
        return self

    def path(self, path: str | Path) -> Path:
        """A temporary path (same directory and suffix) to write the final *path* to."""
        final = Path(path)
        if final in self._staged:
            return self._staged[final]
        try:
            final.parent.mkdir(parents=True, exist_ok=True)
            tmp = _temporary(final)
        except OSError as exc:
            raise _fail(final, exc) from None
        self._staged[final] = tmp
        return tmp

    def write(self, path: str | Path, content: str | bytes) -> Path:
        """Stage *content* for *path* (text is written as UTF-8); returns the final path."""
        final = Path(path)
        tmp = self.path(final)
        data = content.encode("utf-8") if isinstance(content, str) else content
        try:
            with open(tmp, "wb") as handle:
                handle.write(data)
                handle.flush()
                os.fsync(handle.fileno())
        except OSError as exc:
            raise _fail(final, exc) from None
        if tmp.stat().st_size != len(data):
            raise _fail(final, OSError(0, f"wrote {tmp.stat().st_size} of {len(data)} bytes"))
        return final

    def commit(self) -> list[Path]:
        """Verify every staged file, then rename all into place; returns the final paths."""
        for final, tmp in self._staged.items():
            try:
                if tmp.stat().st_size == 0:
                    raise OutputError("the written file is empty")
                if self._verify is not None:
                    self._verify(final, tmp)
            except (ApoSymError, OSError, ValueError) as exc:
                raise _fail(final, exc) from None
        done = []
        for final, tmp in self._staged.items():
            try:
                os.replace(tmp, final)
            except OSError as exc:
                raise _fail(final, exc) from None
            done.append(final)
        self._staged.clear()
        return done

    def discard(self) -> None:
        """Remove every staged temporary file."""
        for tmp in self._staged.values():
            with contextlib.suppress(OSError):
                tmp.unlink()
        self._staged.clear()

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            try:
                self.commit()
            finally:
                self.discard()
        else:
            self.discard()


def atomic_write(
    path: str | Path,
    content: str | bytes,
    verify: Callable[[Path, Path], None] | None = check_output_file,
) -> Path:
    """Write *content* to *path* atomically (temporary file, optional check, rename).

    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "x.json"
    >>> atomic_write(p, '{"a": 1}').read_text()
    '{"a": 1}'
    """
    with AtomicOutputs(verify) as out:
        out.write(path, content)
    return Path(path)


@contextlib.contextmanager
def atomic_path(
    path: str | Path, verify: Callable[[Path, Path], None] | None = None
) -> Iterator[Path]:
    """A temporary path to write; renamed to *path* when the block ends without error."""
    with AtomicOutputs(verify) as out:
        yield out.path(path)


@contextlib.contextmanager
def staged_directory(out_dir: str | Path, remove: tuple[str, ...] = ()) -> Iterator[Path]:
    """A staging directory for a run that writes into *out_dir*.

    The block writes (and may re-read and verify) its files in the yielded
    directory, a hidden subdirectory of *out_dir*.  When the block ends without
    error, every file is renamed to the same relative path in *out_dir* and the
    names in *remove* are deleted from *out_dir* (outputs the run deliberately did
    not produce); on error nothing in *out_dir* changes, and an *out_dir* the
    run created is removed again.

    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "certs"
    >>> with staged_directory(out) as d:
    ...     _ = (d / "a.json").write_text("{}")
    >>> [p.name for p in out.iterdir()]
    ['a.json']
    """
    out = Path(out_dir)
    created = not out.exists()
    try:
        out.mkdir(parents=True, exist_ok=True)
        stage = Path(tempfile.mkdtemp(prefix=".staging-", dir=out))
    except OSError as exc:
        raise _fail(out, exc) from None
    try:
        try:
            yield stage
        except BaseException:
            shutil.rmtree(stage, ignore_errors=True)
            if created:
                with contextlib.suppress(OSError):
                    out.rmdir()
            raise
        for src in sorted(stage.rglob("*")):
            if src.is_file():
                dst = out / src.relative_to(stage)
                try:
                    dst.parent.mkdir(parents=True, exist_ok=True)
                    os.replace(src, dst)
                except OSError as exc:
                    raise _fail(dst, exc) from None
        for name in remove:
            with contextlib.suppress(FileNotFoundError):
                (out / name).unlink()
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def write_json(path: str | Path, data: Any) -> Path:
    """Write *data* deterministically (sorted keys, one-space indent, final newline),
    atomically: the format of every certificate."""
    return atomic_write(path, json.dumps(data, sort_keys=True, indent=1) + "\n")
