"""Atomic writing of output files: the edge where output leaves.

:func:`atomic_write` writes to a temporary file in the target's directory, checks
it (:func:`check_output_file`) and renames it into place, so a reader sees the old
file or the new complete one, never a truncated one.  :class:`AtomicOutputs` does
the same for a group of files: nothing is renamed until every file of the group
has been written and verified, and the renames are undone if one of them fails,
so a failed run leaves all previous outputs untouched; :func:`staged_directory`
gives a whole run (which writes, then re-reads and verifies its files) a staging
directory whose files are renamed into the output directory only when the run has
succeeded.  Outputs get the permissions of any new file (the umask applies).
"""

from __future__ import annotations

import contextlib
import errno
import itertools
import json
import os
import secrets
import shutil
import signal
import stat
import tempfile
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from apo_sym._io.inputs import one_line
from apo_sym.errors import ApoSymError, OutputError

__all__ = [
    "AtomicOutputs",
    "atomic_path",
    "atomic_write",
    "check_output_file",
    "naming_errors",
    "staged_directory",
    "write_json",
]

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_PNG_END = b"\x00\x00\x00\x00IEND\xaeB`\x82"

#: Random names tried for one temporary or backup file (one clash is already unlikely).
_NAME_ATTEMPTS = 100
#: Signals held back while a group of files is renamed into place and delivered
#: after, so that an interrupt cannot leave the group half committed.
_DEFERRED_SIGNALS = frozenset(
    getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name)
)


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
        try:
            json.loads(data)
        except ValueError as exc:
            problem = f"the written JSON is malformed ({exc})"
    if problem is not None:
        raise OutputError(problem)


def _fail(path: Path, exc: BaseException) -> OutputError:
    if isinstance(exc, OSError):
        reason = exc.strerror or str(exc)
    else:
        reason = str(exc) or type(exc).__name__
    return OutputError(
        f"cannot write {path}: {one_line(reason)} (nothing was replaced: the previous "
        "files, if any, are kept)"
    )


@contextlib.contextmanager
def naming_errors(path: str | Path) -> Iterator[None]:
    """In the block, an :class:`OSError` (a full disk) becomes an
    :class:`~apo_sym.errors.OutputError` naming the output *path*.

    >>> with naming_errors("figs/fig20.png"):  # doctest: +ELLIPSIS
    ...     raise OSError(28, "No space left on device")
    Traceback (most recent call last):
    ...
    apo_sym.errors.OutputError: cannot write figs/fig20.png: No space left on device (nothing...)
    """
    try:
        yield
    except OSError as exc:
        raise _fail(Path(path), exc) from None


def _free_names(path: Path, tag: str) -> Iterator[Path]:
    """Hidden names beside *path* for a temporary (``tag="tmp"``) or backup file."""
    for _ in range(_NAME_ATTEMPTS):
        yield path.parent / f".{path.name}.{secrets.token_hex(4)}.{tag}{path.suffix}"
    raise FileExistsError(errno.EEXIST, f"no free name for a .{tag} file", str(path))


def _temporary(path: Path) -> Path:
    """A new empty file beside *path*, created as any new file is (``0o666`` less the umask).

    Not :func:`tempfile.mkstemp`, whose ``0o600`` would become the output's mode.
    """
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
    for name in _free_names(path, "tmp"):
        try:
            os.close(os.open(name, flags, 0o666))
        except FileExistsError:
            continue
        return name
    raise AssertionError("unreachable")  # pragma: no cover


def _check_replaceable(final: Path) -> None:
    """Refuse a *final* path holding a device, pipe or socket (through any symlink).

    A rename would put a regular file in its place (``/dev/full`` or ``/dev/null``
    replaced, when the directory is writable), which is never what an output means.
    """
    try:
        st = os.stat(final)
    except OSError:  # nothing there (or a dangling link): a new file
        return
    if not (stat.S_ISREG(st.st_mode) or stat.S_ISDIR(st.st_mode)):
        raise OSError(
            errno.EINVAL, "not a regular file (a device, pipe or socket is never replaced)"
        )


def _kept_mode(final: Path) -> int | None:
    """The permission bits of the regular file at *final*, which its replacement keeps."""
    try:
        st = os.stat(final)
    except OSError:
        return None
    return stat.S_IMODE(st.st_mode) & 0o777 if stat.S_ISREG(st.st_mode) else None


def _backup(final: Path) -> Path | None:
    """A hard link to (or a copy of) the file at *final*, to restore it from; None if none."""
    if not os.path.lexists(final) or (final.is_dir() and not final.is_symlink()):
        return None
    for name in _free_names(final, "bak"):
        try:
            os.link(final, name, follow_symlinks=False)
        except FileExistsError:
            continue
        except OSError:  # a file system without hard links: a copy does
            shutil.copy2(final, name, follow_symlinks=False)
        return name
    raise AssertionError("unreachable")  # pragma: no cover


def _unlink(path: Path | None) -> None:
    if path is not None:
        with contextlib.suppress(OSError):
            os.unlink(path)


def _restore(done: list[tuple[Path, Path | None]]) -> list[tuple[Path, Path | None]]:
    """Undo *done* (``(final, backup)`` pairs, newest last); returns the pairs that failed."""
    stuck = []
    for final, backup in reversed(done):
        try:
            if backup is None:
                os.unlink(final)  # it did not exist before
            else:
                os.replace(backup, final)
        except OSError:
            stuck.append((final, backup))
    return stuck


def _replace_all(moves: list[tuple[Path, Path]], removals: list[Path]) -> None:
    """Rename every ``(temporary, final)`` of *moves* into place and delete *removals*: all or none.

    Each file replaced or deleted is first linked to a backup beside it; when a
    rename fails part-way, the files already renamed are put back, so every
    final path ends as it was or as new, and each is old or new at every moment.
    """
    steps = [(final, tmp) for tmp, final in moves] + [(final, None) for final in removals]
    done: list[tuple[Path, Path | None]] = []
    final = Path()
    try:
        for final, tmp in steps:
            backup = _backup(final)
            if tmp is None and backup is None:
                continue  # nothing to delete
            try:
                if tmp is None:
                    os.unlink(final)
                else:
                    os.replace(tmp, final)
            except BaseException:
                _unlink(backup)
                raise
            done.append((final, backup))
    except BaseException as exc:
        stuck = _restore(done)
        if not isinstance(exc, Exception):
            raise  # an interrupt, after putting everything back
        error = _fail(final, exc)
        if stuck:
            kept = "; ".join(f"{f} is in {b}" if b else f"{f} is new" for f, b in stuck)
            error = OutputError(f"{error}; but not every file could be put back: {kept}")
        raise error from None
    for _, backup in done:
        _unlink(backup)


def _sync_directories(directories: set[Path]) -> None:
    """Make the renames in *directories* durable, where the file system allows it."""
    for directory in directories:
        with contextlib.suppress(OSError):
            fd = os.open(directory, os.O_RDONLY)
            try:
                os.fsync(fd)
            finally:
                os.close(fd)


@contextlib.contextmanager
def _signals_deferred() -> Iterator[None]:
    """Hold back :data:`_DEFERRED_SIGNALS` in the block; they are raised again after it.

    Python runs signal handlers in the main thread only, so the handlers are
    replaced there by one that records the signal (blocking it with
    ``pthread_sigmask`` would not do: another thread would receive it).
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    previous = {}
    for signum in _DEFERRED_SIGNALS:
        if signal.getsignal(signum) is not None:  # None: a handler Python did not install
            previous[signum] = signal.signal(signum, lambda got, frame: pending.append(got))
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        for signum in pending:
            signal.raise_signal(signum)  # now, to the handler it would have had


class AtomicOutputs:
    """A group of output files written to temporaries and renamed into place together.

    Use as a context manager: :meth:`write` (bytes or text), :meth:`path` or
    :meth:`writing` (a temporary path, for writers that want a file name, e.g.
    matplotlib) and :meth:`directory` (a staging directory for a whole tree of
    files) stage the files; :meth:`remove` names files the group deletes.  Leaving
    the block normally checks every staged file, then renames them all into place:
    if one rename fails, those already done are undone, so the group commits
    entirely or not at all (interrupts wait until it has).  An exception removes
    the temporaries, and the directories the group created, and leaves every
    previous output untouched.

    A new file gets the permissions of any new file (``0o666`` less the umask); a
    file that replaces another keeps the permissions of the one it replaces.  A
    device, pipe or socket is never replaced (``/dev/full`` stays a device): writing
    to one is an :class:`~apo_sym.errors.OutputError`.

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
    >>> (d / "c.txt").mkdir()  # a directory where the group wants a file
    >>> with AtomicOutputs() as out:  # doctest: +ELLIPSIS
    ...     _ = out.write(d / "a.txt", "changed")
    ...     _ = out.write(d / "c.txt", "three")
    Traceback (most recent call last):
    ...
    apo_sym.errors.OutputError: cannot write .../c.txt: Is a directory (nothing was replaced...)
    >>> (d / "a.txt").read_text()
    'one'
    """

    def __init__(self, verify: Callable[[Path, Path], None] | None = check_output_file) -> None:
        self._verify = verify
        self._staged: dict[Path, Path] = {}  # final path -> temporary file
        self._directories: dict[Path, Path] = {}  # final directory -> staging directory
        self._removals: list[Path] = []
        self._created: list[Path] = []  # directories made for the group, outermost first
        self._committed = False

    def __enter__(self) -> AtomicOutputs:
        return self

    def path(self, path: str | Path) -> Path:
        """A temporary path (same directory and suffix) to write the final *path* to."""
        final = Path(path)
        if final in self._staged:
            return self._staged[final]
        try:
            _check_replaceable(final)
            self._make_directory(final.parent)
            tmp = _temporary(final)
        except OSError as exc:
            raise _fail(final, exc) from None
        self._staged[final] = tmp
        return tmp

    @contextlib.contextmanager
    def writing(self, path: str | Path) -> Iterator[Path]:
        """:meth:`path` for the block; an :class:`OSError` in it (a full disk) names *path*."""
        tmp = self.path(path)
        with naming_errors(path):
            yield tmp

    def write(self, path: str | Path, content: str | bytes) -> Path:
        """Stage *content* for *path* (text is written as UTF-8); returns the final path."""
        final = Path(path)
        data = content.encode("utf-8") if isinstance(content, str) else content
        with self.writing(final) as tmp:
            with open(tmp, "wb") as handle:
                handle.write(data)
            if tmp.stat().st_size != len(data):
                raise OSError(0, f"wrote {tmp.stat().st_size} of {len(data)} bytes")
        return final

    def directory(self, path: str | Path) -> Path:
        """A staging directory for the directory *path* (created if missing).

        Every file written under it is renamed to the same relative place under
        *path* with the rest of the group; a run can write, re-read and verify its
        files there first.
        """
        final = Path(path)
        if final not in self._directories:
            try:
                self._make_directory(final)
                self._directories[final] = Path(tempfile.mkdtemp(prefix=".staging-", dir=final))
            except OSError as exc:
                raise _fail(final, exc) from None
        return self._directories[final]

    def remove(self, path: str | Path) -> None:
        """Delete the file *path*, if it exists, when the group commits."""
        self._removals.append(Path(path))

    def _make_directory(self, directory: Path) -> None:
        """Make *directory* and its missing parents, remembered to remove if the group fails."""
        missing = list(
            itertools.takewhile(lambda d: not d.exists(), (directory, *directory.parents))
        )
        directory.mkdir(parents=True, exist_ok=True)
        self._created.extend(reversed(missing))

    def _moves(self) -> list[tuple[Path, Path]]:
        moves = [(tmp, final) for final, tmp in self._staged.items()]
        temporaries = set(self._staged.values())  # a staged file may be in a staging directory
        for final, stage in self._directories.items():
            for src in sorted(stage.rglob("*")):
                if src not in temporaries and (src.is_symlink() or not src.is_dir()):
                    moves.append((src, final / src.relative_to(stage)))
        return moves

    def _check(self, tmp: Path, final: Path) -> None:
        """Check the staged *tmp*, give it its permissions and make its content durable."""
        _check_replaceable(final)  # a staged directory's files are named only now
        if tmp.stat().st_size == 0:
            raise OutputError("the written file is empty")
        with open(tmp, "rb") as handle:
            os.fsync(handle.fileno())  # where a full disk may show only now
        if self._verify is not None:
            self._verify(final, tmp)
        mode = _kept_mode(final)
        if mode is not None:
            os.chmod(tmp, mode)

    def commit(self) -> list[Path]:
        """Check every staged file, then rename all into place; returns the final paths.

        Once committed, the group commits nothing more (leaving the block is then a no-op).
        """
        if self._committed:
            return []
        moves = self._moves()
        for tmp, final in moves:
            try:
                self._make_directory(final.parent)
                self._check(tmp, final)
            except (ApoSymError, OSError, ValueError) as exc:
                raise _fail(final, exc) from None
        with _signals_deferred():
            _replace_all(moves, self._removals)
            self._committed = True
        _sync_directories({final.parent for _, final in moves})
        self._staged.clear()
        self._removals.clear()
        return [final for _, final in moves]

    def discard(self) -> None:
        """Remove every temporary and staging directory (and, before a commit, made directories)."""
        for tmp in self._staged.values():
            _unlink(tmp)
        for stage in self._directories.values():
            shutil.rmtree(stage, ignore_errors=True)
        if not self._committed:
            for directory in reversed(self._created):
                with contextlib.suppress(OSError):
                    directory.rmdir()  # only if empty: never what someone else put there
        self._staged.clear()
        self._directories.clear()
        self._created.clear()

    def _outside(self, text: str) -> str:
        """*text* with each staging directory named as the directory it stands for."""
        for final, stage in self._directories.items():
            text = text.replace(str(stage), str(final))
        return text

    def _for_the_user(self, exc: BaseException) -> BaseException:
        """*exc*, naming the final paths where it names staged ones (``out/REPORT.md``,
        not ``out/.staging-…/REPORT.md``)."""
        if isinstance(exc, OSError) and exc.filename is not None:
            named = self._outside(str(exc.filename))
            return _fail(Path(named), exc) if named != str(exc.filename) else exc
        if isinstance(exc, ApoSymError) and self._outside(str(exc)) != str(exc):
            return type(exc)(self._outside(str(exc)))
        return exc

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            try:
                self.commit()
            except (OSError, ApoSymError) as failed:
                raise self._for_the_user(failed) from None
            finally:
                self.discard()
            return
        shown = self._for_the_user(exc)
        self.discard()
        if shown is not exc:
            raise shown from None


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
    """A temporary path to write; renamed to *path* when the block ends without error.

    An :class:`OSError` in the block (a full disk) is an
    :class:`~apo_sym.errors.OutputError` naming *path*.
    """
    with AtomicOutputs(verify) as out, out.writing(path) as tmp:
        yield tmp


@contextlib.contextmanager
def staged_directory(out_dir: str | Path, remove: tuple[str, ...] = ()) -> Iterator[Path]:
    """A staging directory for a run that writes into *out_dir* (:meth:`AtomicOutputs.directory`).

    The block writes (and may re-read and verify) its files in the yielded
    directory, a hidden subdirectory of *out_dir*.  When the block ends without
    error, every file is renamed to the same relative path in *out_dir* and the
    names in *remove* are deleted from *out_dir* (outputs the run deliberately did
    not produce), all or none; on error nothing in *out_dir* changes, and an
    *out_dir* the run created is removed again.

    >>> import tempfile, pathlib
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "certs"
    >>> with staged_directory(out) as d:
    ...     _ = (d / "a.json").write_text("{}")
    >>> [p.name for p in out.iterdir()]
    ['a.json']
    """
    out = Path(out_dir)
    with AtomicOutputs() as group:
        stage = group.directory(out)
        for name in remove:
            group.remove(out / name)
        yield stage


def write_json(path: str | Path, data: Any) -> Path:
    """Write *data* deterministically (sorted keys, one-space indent, final newline),
    atomically: the format of every certificate."""
    return atomic_write(path, json.dumps(data, sort_keys=True, indent=1) + "\n")
