"""Fuzzing the entry points: hypothesis strategies of hostile input and the property each must keep.

The property is the same everywhere: an entry point returns a well-formed answer
or raises one :class:`~apo_sym.errors.ApoSymError`; the command line exits 0
(printing nothing on stderr) or 2 (printing exactly one ``apo-sym CMD: error:``
line, and nothing on stdout before it).  Any other exception, or a second line,
is a failure.  The command line also leaves its input unchanged, leaves no
temporary file, changes nothing at all when it fails, and writes every output
complete (with the permissions of any new file) when it succeeds:
:func:`check_file_case` runs it on the broken files of ``broken_files``,
:func:`check_output_case` at the output places of ``broken_outputs``,
:func:`check_options` with hostile option values.

Used by ``tests/test_fuzz.py`` (bounded, part of the suite) and by
``benchmarks/fuzz.py`` (a long run that counts the inputs tried and lists every
failure instead of stopping at the first).
"""

from __future__ import annotations

import contextlib
import copy
import hashlib
import io
import itertools
import json
import os
import re
import resource
import shutil
import signal
import stat
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from decimal import Decimal
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from hypothesis import strategies as st

from apo_sym.errors import ApoSymError

# --- numbers and containers ------------------------------------------------------------

small_exact = st.one_of(
    st.integers(-6, 6), st.fractions(min_value=-6, max_value=6, max_denominator=12)
)
extreme_floats = st.sampled_from(
    [0.0, -0.0, 1e-320, 5e-324, 1e-200, 1e-155, 1e154, 1e200, 1e308, -1e308, 1.7976931348623157e308]
)
huge_ints = st.sampled_from([10**20, 10**400, -(10**400), 2**1100, 10**4000])
decimals = st.builds(
    lambda m, e: Decimal(f"{m}E{e}"),
    st.integers(-99, 99),
    st.one_of(st.integers(-30, 30), st.sampled_from([-99999999, 99999999, 4301, -4301])),
)
special_decimals = st.sampled_from([Decimal("NaN"), Decimal("Infinity"), Decimal("-0")])
numpy_numbers = st.builds(
    lambda x, k: [np.float64, np.float32, np.int64, np.float16][k](x),
    st.integers(-6, 6),
    st.integers(0, 3),
)
junk = st.one_of(
    st.none(), st.booleans(), st.text(max_size=4), st.binary(max_size=3), st.just(object())
)
numbers = st.one_of(
    small_exact,
    st.floats(-10, 10),
    st.floats(allow_nan=True, allow_infinity=True),
    extreme_floats,
    huge_ints,
    decimals,
    special_decimals,
    numpy_numbers,
)
mostly_small = st.one_of(small_exact, small_exact, st.floats(-10, 10), numbers)
coordinate = st.one_of(mostly_small, mostly_small, mostly_small, numbers, numbers, junk)


def _pairs(items: st.SearchStrategy) -> st.SearchStrategy:
    return st.one_of(
        st.tuples(items, items),
        st.tuples(items, items),
        st.tuples(items, items),
        st.tuples(items, items),
        st.lists(items, max_size=3),
        st.builds(lambda a, b: iter([a, b]), items, items),
        st.builds(itertools.count),
        st.frozensets(st.integers(-3, 3), max_size=2),
        st.dictionaries(st.integers(0, 1), st.integers(-3, 3), max_size=2),
        junk,
    )


pair = _pairs(coordinate)
exact_pair = st.tuples(small_exact, small_exact)
exact_normal = exact_pair.filter(lambda v: v != (0, 0))
exact_contact = st.tuples(exact_pair, exact_normal)
contact = st.one_of(exact_contact, exact_contact, st.tuples(pair, pair), st.lists(pair, max_size=3))
contact_lists = st.lists(contact, max_size=5)


def _masked(values: list[Any]) -> Any:
    data = np.asarray([[[1, 0], [0, 1]]] * max(1, len(values)), dtype=float)
    mask = np.zeros(data.shape, dtype=bool)
    for k, hide in enumerate(values):
        mask[k % len(mask)] = hide
    return np.ma.masked_array(data, mask=mask)


contacts = st.one_of(
    contact_lists,
    contact_lists,
    st.lists(exact_contact, max_size=6),
    st.builds(tuple, contact_lists),
    st.builds(iter, contact_lists),
    st.builds(lambda c: itertools.repeat(c), exact_contact),
    st.frozensets(exact_contact, max_size=3),
    st.dictionaries(st.integers(0, 3), exact_contact, max_size=3),
    st.builds(_masked, st.lists(st.booleans(), max_size=4)),
    st.builds(lambda c: np.asarray(c, dtype=float), st.lists(exact_contact, max_size=4)),
    junk,
)

# --- batches --------------------------------------------------------------------------


def _batch(draw: Callable, shape_junk: bool) -> tuple[Any, Any]:
    k = draw(st.integers(0, 3))
    m = draw(st.integers(0, 5))
    values = st.one_of(
        st.integers(-4, 4).map(float),
        st.floats(allow_nan=True, allow_infinity=True),
        extreme_floats,
    )
    flat = draw(st.lists(values, min_size=k * m * 4, max_size=k * m * 4))
    data = np.asarray(flat, dtype=float).reshape(k, m, 2, 2)
    points, normals = data[:, :, 0, :], data[:, :, 1, :]
    if shape_junk:
        which = draw(st.integers(0, 3))
        if which == 0:
            normals = normals[:, :-1] if m else normals
        elif which == 1:
            points = points.reshape(-1)
        elif which == 2:
            points = points.tolist()
    return points, normals


@st.composite
def batches(draw: Callable) -> tuple[Any, Any]:
    """``(points, normals)`` of shape (k, m, 2) with NaN/inf/extremes, sometimes misshapen."""
    return _batch(draw, draw(st.booleans()))


# --- files ------------------------------------------------------------------------------

json_values = st.recursive(
    st.one_of(
        st.none(),
        st.booleans(),
        st.integers(-(10**6), 10**6),
        st.floats(allow_nan=False),
        st.text(max_size=6),
    ),
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner, max_size=4)
    ),
    max_leaves=20,
)
_CSV_FIELDS = [
    "0", "1", "-1", "3/5", "0.5", "1e-3", "1e400", "-1e400", "nan", "inf", "1_0", "", " ",
    "1/0", "abc", "1" * 400, "1" * 5000, "0x10", "١", "1e999999999", "+2", "--1", "1.", ".5",
]  # fmt: skip
csv_field = st.one_of(st.sampled_from(_CSV_FIELDS), st.text(max_size=4))


@st.composite
def classify_files(draw: Callable) -> tuple[str, str]:
    """``(suffix, text)`` of a configuration file, from plausible to hostile."""
    kind = draw(st.integers(0, 4))
    if kind == 0:  # CSV
        header = draw(st.sampled_from(["config,px,py,nx,ny", "\ufeffconfig,px,py,nx,ny", "x,y"]))
        rows = draw(
            st.lists(st.lists(csv_field, min_size=draw(st.integers(3, 6)), max_size=6), max_size=5)
        )
        lines = [header] + [",".join([draw(st.sampled_from("abc")), *r[1:]]) for r in rows]
        return ".csv", "\n".join(lines) + "\n"
    if kind == 1:  # JSON, arbitrary structure
        return ".json", json.dumps(draw(json_values))
    if kind == 2:  # JSON, configurations with hostile numbers
        number = st.one_of(
            st.integers(-5, 5),
            st.sampled_from([10**400, -(10**30)]),
            st.floats(allow_nan=False, allow_infinity=False),
            st.sampled_from(["3/5", "0.25", "1e3", "x", "1/0", "1_0"]),
        )
        configs = st.lists(
            st.lists(st.lists(st.lists(number, min_size=2, max_size=2), min_size=2, max_size=2)),
            max_size=3,
        )
        return ".json", json.dumps({"configurations": draw(configs)})
    if kind == 3:  # raw JSON-ish text: deep nesting, huge numbers, constants
        piece = st.sampled_from(
            ["[", "]", "{", "}", ",", ":", '"a"', "1", "1e400", "NaN", "Infinity", "1" * 5000]
        )
        text = "".join(draw(st.lists(piece, max_size=30)))
        if draw(st.booleans()):
            text = "[" * draw(st.integers(50, 3000)) + text
        return ".json", text
    return draw(st.sampled_from([".json", ".csv", ".txt"])), draw(st.text(max_size=40))


def _minimal_scene() -> dict[str, Any]:
    from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE

    return json.loads(json.dumps(EXAMPLE_MINIMAL_SCENE))


def _paths(data: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(data, dict):
        for k, v in data.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            out += _paths(v, (*prefix, i))
    return out


scene_values = st.one_of(
    st.integers(-20, 20),
    st.floats(-20, 20),
    st.sampled_from([1e400, -1e308, 1e11, 1e-300, 10**400, 10**12, 0, 0.5, -0.5]),
    st.sampled_from(["", "x", "block", "base", None, True, [], {}, [0, 0], [[0, 0]]]),
    st.lists(st.lists(st.integers(-3, 12), min_size=2, max_size=2), min_size=3, max_size=5),
)


@st.composite
def scene_documents(draw: Callable) -> Any:
    """The minimal scene with a few values replaced or deleted (a plausible bad scene)."""
    data = _minimal_scene()
    for _ in range(draw(st.integers(0, 3))):
        paths = _paths(data)[1:]
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        if draw(st.integers(0, 4)) == 0:
            del parent[path[-1]]
        else:
            parent[path[-1]] = copy.deepcopy(draw(scene_values))  # never share a drawn list
    return data


@st.composite
def scene_texts(draw: Callable) -> tuple[str, str]:
    """``(fmt, text)`` of a scene file: a mutated scene, hostile YAML, or arbitrary text."""
    kind = draw(st.integers(0, 3))
    if kind == 0:
        return "json", json.dumps(draw(scene_documents()))
    if kind == 1:
        return "yaml", yaml.safe_dump(draw(scene_documents()))
    if kind == 2:
        piece = st.sampled_from(
            ["[", "]", "{", "}", "&a ", "*a", "- ", ": ", "\n", "x", "1", "!!python/tuple ",
             "1" * 5000, "&b [*a, *a, *a, *a]", "? ", "---\n", "!!binary ", "<<: *a\n"]
        )  # fmt: skip
        return "yaml", "".join(draw(st.lists(piece, max_size=30)))
    return draw(st.sampled_from(["yaml", "json"])), draw(st.text(max_size=60))


# --- geometry ---------------------------------------------------------------------------

geo_number = st.one_of(
    st.integers(-8, 8),
    st.fractions(min_value=-8, max_value=8, max_denominator=8),
    st.floats(-8, 8),
    st.sampled_from([1e11, -1e300, 10**400, 1e-300, float("nan"), 10**6 + 1]),
)
polygon = st.lists(st.tuples(geo_number, geo_number), min_size=2, max_size=6)
rectangle = st.builds(
    lambda x, y, w, h: [(x, y), (x + w, y), (x + w, y + h), (x, y + h)],
    st.integers(-4, 4),
    st.integers(-4, 4),
    st.integers(1, 4),
    st.integers(1, 4),
)
motions = st.one_of(
    st.tuples(st.just("T"), st.tuples(geo_number, geo_number)),
    st.tuples(st.just("R"), st.tuples(geo_number, geo_number), geo_number),
)


@st.composite
def executions(draw: Callable) -> tuple[list, list[list], tuple]:
    """``(object polygon, environment polygons, motion)``: often valid, sometimes hostile."""
    obj = draw(st.one_of(rectangle, rectangle, polygon))
    env = draw(st.lists(st.one_of(rectangle, polygon), max_size=2))
    return obj, env, draw(motions)


# --- the properties ---------------------------------------------------------------------

#: A case taking more CPU time than this (seconds: user + system, of this process and
#: of the child processes it waited for) is reported by the long run.  CPU time, not
#: wall-clock time: a loaded machine makes a case late, not slow.
SLOW_SECONDS = 2.0
#: The same limit (CPU seconds) for the commands that do real work in the long run
#: (figures drawn, proofs run: ``OutputCommand.heavy`` of ``broken_outputs``).
HEAVY_SECONDS = 300.0
#: Hang guard (wall-clock seconds): the long run interrupts a case after this long and
#: reports it as a hang with the CPU time it used.  Generous, as the machine may be loaded.
HANG_SECONDS = 60.0
#: Hang guard (wall-clock seconds) of the heavy commands.
HEAVY_HANG_SECONDS = 900.0


class Hang(BaseException):
    """Raised by the long run's alarm in a case that takes longer than its hang guard."""


class BudgetSpent(BaseException):
    """Raised before a case of the long run when its target's time budget is spent."""


def cpu_seconds() -> float:
    """CPU seconds used so far by this process (every thread) and its waited-for children."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


@dataclass
class Clock:
    """Wall-clock and CPU seconds of a block (:func:`clocked`)."""

    wall: float = 0.0
    cpu: float = 0.0

    def __str__(self) -> str:
        return f"{self.cpu:.1f} s CPU, {self.wall:.1f} s wall-clock"


@contextlib.contextmanager
def clocked() -> Any:
    """Measure the block: yields a :class:`Clock` filled in when the block ends."""
    clock = Clock()
    wall, cpu = time.perf_counter(), cpu_seconds()
    try:
        yield clock
    finally:
        clock.wall, clock.cpu = time.perf_counter() - wall, cpu_seconds() - cpu


def check_speed(target: str, case: Any, clock: Clock, limit: float = SLOW_SECONDS) -> None:
    """In the long run, a failure if the case used more than *limit* CPU seconds."""
    if TALLY.collect and clock.cpu > limit:
        TALLY.fail(target, case, f"slow: {clock} (limit {limit} s CPU)")


@contextlib.contextmanager
def hang_alarm(seconds: float | None = None) -> Any:
    """In the long run (``TALLY.collect``), interrupt the block after *seconds* of
    wall-clock time (default ``HANG_SECONDS``)."""
    if not TALLY.collect:
        yield
        return
    seconds = HANG_SECONDS if seconds is None else seconds
    cpu = cpu_seconds()

    def ring(signum: int, frame: Any) -> None:
        used = cpu_seconds() - cpu
        raise Hang(f"no answer after {seconds:g} s wall-clock ({used:.1f} s CPU)")

    previous = signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@dataclass
class Tally:
    """Inputs tried and failures found, per target (the long run's report)."""

    tried: dict[str, int] = field(default_factory=dict)
    outcomes: dict[str, dict[str, int]] = field(default_factory=dict)
    failures: list[tuple[str, str, str]] = field(default_factory=list)
    collect: bool = False  # True: record failures instead of raising
    journal: Path | None = None  # the long run writes each case here before running it
    deadline: float | None = None  # time.monotonic() when the long run's budget is spent

    def start(self, target: str, case: Any) -> None:
        if self.deadline is not None and time.monotonic() > self.deadline:
            raise BudgetSpent(target)
        if self.journal is not None:
            self.journal.write_text(f"{target}\n{_short(case)}\n", encoding="utf-8")

    def record(self, target: str, outcome: str) -> None:
        self.tried[target] = self.tried.get(target, 0) + 1
        per = self.outcomes.setdefault(target, {})
        per[outcome] = per.get(outcome, 0) + 1

    def fail(self, target: str, case: Any, problem: str) -> None:
        text = _short(case)
        if not self.collect:
            raise AssertionError(f"{target}: {problem}\n  input: {text}")
        self.failures.append((target, problem, text))


TALLY = Tally()


def _short(value: Any, limit: int = 400) -> str:
    try:
        text = repr(value)
    except Exception as exc:  # an int too long to print, for one
        text = f"<unprintable {type(value).__name__}: {exc}>"
    return text if len(text) <= limit else text[: limit - 20] + f"... ({len(text)} chars)"


def guarded(target: str, case: Any, call: Callable[[], Any]) -> Any:
    """Run *call*: a result or an ApoSymError pass; anything else, or slowness, is a failure."""
    TALLY.start(target, case)
    result = None
    with clocked() as clock:
        try:
            with hang_alarm():
                result = call()
            outcome = "ok"
        except ApoSymError:
            outcome = "error"
        except (Exception, Hang) as exc:
            outcome = f"{type(exc).__name__}: {_short(str(exc), 200)}"
    if outcome not in ("ok", "error"):
        TALLY.record(target, "FAILED")
        TALLY.fail(target, case, outcome)
        return None
    TALLY.record(target, outcome)
    check_speed(target, case, clock)
    return result


def check_classify(case: Any) -> None:
    from apo_sym import State, classify

    names = {s.value for s in State}
    result = guarded("classify", case, lambda: classify(case))
    if result is not None and result.name not in names:
        TALLY.fail("classify", case, f"unknown state {result.name!r}")


def check_exact_order(case: list) -> None:
    """Exact configurations: the state does not depend on the order of the contacts."""
    from apo_sym import classify

    a = guarded("classify order", case, lambda: classify(case).name)
    b = guarded("classify order", case, lambda: classify(case[::-1]).name)
    if a != b:
        TALLY.fail("classify order", case, f"{a} forwards, {b} backwards")


def check_classify_batch(case: tuple[Any, Any]) -> None:
    from apo_sym import State, classify_batch

    names = {s.value for s in State}
    out = guarded("classify_batch", case, lambda: classify_batch(*case))
    if out is not None and not set(np.asarray(out).ravel().tolist()) <= names:
        TALLY.fail("classify_batch", case, f"unknown states in {out!r}")


def run_cli(argv: list[str], hang: float | None = None) -> tuple[Any, str, str]:
    """``main(argv)`` in this process: (status or exception, stdout, stderr)."""
    from apo_sym.cli.main import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            with hang_alarm(hang):
                status: Any = main(argv)
        except SystemExit as exc:
            status = exc.code
        except (Exception, Hang) as exc:
            status = exc
    if status == 128 + signal.SIGTERM:  # the run itself was told to stop: main caught it
        raise SystemExit(status)
    return status, out.getvalue(), err.getvalue()


#: Commands that print as they go, so an error may follow output on stdout (documented):
#: ``plan`` prints what was done before the failure, ``prove`` a line per step.
PRINTS_AS_IT_GOES = frozenset({"plan", "prove"})
#: Commands whose error is one line per problem found (each ``apo-sym CMD: ...``).
LISTS_EVERY_PROBLEM = frozenset({"validate"})
#: Printed by an object whose unpickling the readers must never allow.
UNPICKLED = "UNPICKLED"


def check_cli(
    target: str, argv: list[str], case: Any, *, streamed: bool = False, heavy: bool = False
) -> tuple[Any, str, str]:
    """Run ``apo-sym argv`` and check the one-line-error property; returns what it printed.

    Exit status 0 with nothing on stderr, or 2 with exactly one line ``apo-sym
    CMD: error: ...`` and (unless the command prints as it goes, or *streamed*
    output is printed chunk by chunk) nothing on stdout.  Never a traceback.  A
    *heavy* command (real work) has the limits ``HEAVY_SECONDS`` and
    ``HEAVY_HANG_SECONDS``.
    """
    command = argv[0] if argv else ""
    TALLY.start(target, case)
    with clocked() as clock:
        status, out, err = run_cli(argv, HEAVY_HANG_SECONDS if heavy else None)
    if isinstance(status, BaseException):
        TALLY.record(target, "FAILED")
        TALLY.fail(target, case, f"{type(status).__name__} escaped: {_short(str(status), 200)}")
        return status, out, err
    TALLY.record(target, {0: "ok", 2: "error"}.get(status, f"status {status}"))
    for problem in _result_problems(command, status, out, err, streamed):
        TALLY.fail(target, case, problem)
    check_speed(target, case, clock, HEAVY_SECONDS if heavy else SLOW_SECONDS)
    return status, out, err


def _result_problems(command: str, status: Any, out: str, err: str, streamed: bool) -> list[str]:
    lines = err.splitlines()
    problems = []
    if "Traceback" in err or UNPICKLED in out:
        problems.append(f"traceback or unpickled data: {_short(err + out, 300)}")
    if any(not line.isprintable() for line in lines):
        problems.append(f"a raw control character on stderr: {_short(err, 300)}")
    if status == 0 and err:
        problems.append(f"success with stderr: {_short(err, 200)}")
    elif status == 2 and command in LISTS_EVERY_PROBLEM:
        if not lines or not all(line.startswith(f"apo-sym {command}: ") for line in lines):
            problems.append(f"error lines not all apo-sym {command}: {_short(err, 300)}")
    elif status == 2 and (
        len(lines) != 1 or not lines[0].startswith(f"apo-sym {command}: error: ")
    ):
        problems.append(f"error not one line: {_short(err, 300)}")
    elif status == 2 and out and command not in PRINTS_AS_IT_GOES and not streamed:
        problems.append(f"stdout before the error: {_short(out, 200)}")
    elif status not in (0, 2):
        problems.append(f"exit status {status!r}")
    return problems


def _in_file(suffix: str, text: str) -> Path:
    directory = Path(tempfile.mkdtemp(prefix="apo-sym-fuzz-"))
    path = directory / f"input{suffix}"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    return path


def check_classify_cli(case: tuple[str, str]) -> None:
    suffix, text = case
    try:
        path = _in_file(suffix, text)
    except UnicodeEncodeError:
        return
    try:
        check_cli("apo-sym classify", ["classify", str(path)], case)
    finally:
        path.unlink()
        path.parent.rmdir()


def check_plan_cli(case: tuple[str, str]) -> None:
    fmt, text = case
    try:
        path = _in_file(".json" if fmt == "json" else ".yaml", text)
    except UnicodeEncodeError:
        return
    try:
        check_cli("apo-sym plan", ["plan", str(path)], case)
    finally:
        path.unlink()
        path.parent.rmdir()


def check_scene_text(case: tuple[str, str]) -> None:
    from apo_sym.apo.scenefile import parse_scene_text

    fmt, text = case
    guarded("scene file", case, lambda: parse_scene_text(text, fmt, "fuzz"))


def check_scene_data(case: Any) -> None:
    from apo_sym.apo.scenefile import scene_from_data

    guarded("scene data", case, lambda: scene_from_data(case, "fuzz"))


def check_execute(case: tuple[list, list[list], tuple]) -> None:
    from apo_sym.geometry import Part, Rotation, Scene, Translation, execute

    obj, env, motion = case

    def run() -> Any:
        scene = Scene(Part("object", obj), tuple(Part(f"e{i}", p) for i, p in enumerate(env)))
        m = Translation(motion[1]) if motion[0] == "T" else Rotation(motion[1], motion[2])
        return execute(scene, m)

    result = guarded("execute", case, run)
    if result is not None and not (result.sweep_penetration >= 0):
        TALLY.fail("execute", case, f"sweep penetration {result.sweep_penetration!r}")


# --- the command line on broken files, and its outputs -----------------------------------

#: A temporary file or staging directory the atomic writers leave only by a bug.
_LEFTOVER = re.compile(r"^(\..*\.(tmp|bak)(\.\w+)?|\.staging-.*)$")


def snapshot(root: Path) -> dict[str, tuple]:
    """Everything under *root*: relative path -> (kind, content digest or link, mode)."""
    found: dict[str, tuple] = {}
    for directory, dirs, files in os.walk(root):
        for name in dirs + files:
            path = Path(directory) / name
            rel = str(path.relative_to(root))
            info = path.lstat()
            if stat.S_ISLNK(info.st_mode):
                found[rel] = ("link", os.readlink(path))
            elif stat.S_ISDIR(info.st_mode):
                found[rel] = ("dir", stat.S_IMODE(info.st_mode))
            else:
                digest = hashlib.sha256(path.read_bytes()).hexdigest()
                found[rel] = ("file", digest, stat.S_IMODE(info.st_mode))
    return found


def leftovers(root: Path) -> list[str]:
    """Temporary files and staging directories left anywhere under *root*."""
    return sorted(rel for rel in snapshot(root) if _LEFTOVER.match(Path(rel).name))


def _difference(before: dict, after: dict) -> str:
    changed = sorted(k for k in before.keys() | after.keys() if before.get(k) != after.get(k))
    return ", ".join(changed[:6]) + (" ..." if len(changed) > 6 else "")


def _argv(template: Sequence[str], **paths: Path | str) -> list[str]:
    out = []
    for arg in template:
        for key, path in paths.items():
            arg = arg.replace("{" + key + "}", str(path))
        out.append(arg)
    return out


@contextlib.contextmanager
def blank_figures() -> Any:
    """Figures 20-23 drawn as blank one-inch figures while the block runs.

    For cases about reading inputs and writing outputs, not about drawing (the
    figure tests compare the real ones byte for byte): ``apo-sym figures`` then
    takes a fraction of a second instead of seconds.
    """
    from unittest import mock

    from matplotlib.figure import Figure

    import apo_sym.viz.figures as figures

    def blank(*args: Any) -> Figure:
        return Figure(figsize=(1, 1))

    names = ("figure20", "figure21", "figure22", "figure23")
    with contextlib.ExitStack() as stack:
        for name in names:
            stack.enter_context(mock.patch.object(figures, name, blank))
        yield


def warm_up() -> None:
    """Run every seed's command lines once, unrecorded: the first run of a command pays
    its imports and caches (seconds), which the long run would report as slow."""
    from .broken_files import seeds

    root = Path(tempfile.mkdtemp(prefix="apo-sym-fuzz-"))
    try:
        for seed in seeds():
            path = root / f"input{seed.suffix}"
            path.write_bytes(seed.data)
            for command in seed.commands:
                with blank_figures() if command[0] == "figures" else contextlib.nullcontext():
                    run_cli(_argv(command, **{"in": path, "out": root / "out"}))
    finally:
        shutil.rmtree(root, ignore_errors=True)


def check_file_case(case: Any) -> None:
    """Run the command of a broken-file case: one error line, input unchanged, nothing left.

    A failed run leaves its directory (the input, and the output directory it was
    given) exactly as before.
    """
    command = case.command[0]
    target = f"apo-sym {command} files"
    root = Path(tempfile.mkdtemp(prefix="apo-sym-fuzz-"))
    try:
        path = root / f"input{case.suffix}"
        path.write_bytes(case.data)
        before = snapshot(root)
        argv = _argv(case.command, **{"in": path, "out": root / "out"})
        streamed = command == "classify" and case.suffix in (".npy", ".parquet")
        with blank_figures() if command == "figures" else contextlib.nullcontext():
            status, _, _ = check_cli(target, argv, case, streamed=streamed)
        if path.read_bytes() != case.data:
            TALLY.fail(target, case, "the input file changed")
        after = snapshot(root)
        if status != 0 and after != before:
            TALLY.fail(target, case, f"a failed run changed {_difference(before, after)}")
        if leftovers(root):
            TALLY.fail(target, case, f"left behind: {leftovers(root)}")
    finally:
        shutil.rmtree(root, ignore_errors=True)


def current_umask() -> int:
    """The process's umask (set and restored at once: read it nowhere else)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def check_output_case(case: tuple[Any, str]) -> None:
    """Run an output command at a location: complete outputs, or one error line and no change.

    Blank figures stand in for the drawings in the suite (``figures --out``); the
    long run draws them.
    """
    from .broken_files import _npy, configurations_array, seeds
    from .broken_outputs import BYSTANDER, OLD, locations, place

    command, location = case
    target = f"apo-sym {command.name}"
    root = Path(tempfile.mkdtemp(prefix="apo-sym-fuzz-"))
    try:
        inputs = {"npy": root / "input.npy", "scene": root / "scene.yaml"}
        inputs["npy"].write_bytes(_npy(configurations_array()))
        inputs["scene"].write_bytes(next(s.data for s in seeds() if s.suffix == ".yaml"))
        out = place(root, command, location, inputs)
        before = snapshot(root)
        argv = _argv(command.argv, loc=out, **inputs)
        blank = command.name == "figures --out" and not TALLY.collect
        with blank_figures() if blank else contextlib.nullcontext():
            status, _, err = check_cli(target, argv, case, heavy=command.heavy)
        after = snapshot(root)
        must_succeed = locations(command)[location]
        if must_succeed and status != 0:
            TALLY.fail(target, case, f"failed where it must succeed: {_short(err, 300)}")
        elif not must_succeed and status == 0:
            TALLY.fail(target, case, "succeeded where it must fail")
        if status == 0:
            for problem in _output_problems(command, Path(out), location, OLD, BYSTANDER):
                TALLY.fail(target, case, problem)
        elif after != before:
            TALLY.fail(target, case, f"a failed run changed {_difference(before, after)}")
        if leftovers(root):
            TALLY.fail(target, case, f"left behind: {leftovers(root)}")
    finally:
        shutil.rmtree(root, ignore_errors=True)


def _output_problems(command: Any, out: Path, location: str, old: bytes, bystander: str):
    """What is wrong with the outputs of a successful run at *out*."""
    new_mode = 0o666 & ~current_umask()
    if command.kind == "file":
        files = {out: 0o444 if "read-only" in location else new_mode}
    else:
        files = {out / name: new_mode for name in command.names}
        if location.startswith("replacing"):
            if (out / bystander).read_bytes() != old:
                yield f"{bystander} beside the outputs changed"
    for path, mode in files.items():
        if path.is_symlink() or not path.is_file():
            yield f"{path.name}: not written"
        elif path.read_bytes() == old:
            yield f"{path.name}: still the old file"
        elif stat.S_IMODE(path.stat().st_mode) != mode:
            yield f"{path.name}: mode {stat.S_IMODE(path.stat().st_mode):o}, expected {mode:o}"


@st.composite
def damaged_files(draw: Callable) -> Any:
    """A small valid input file, damaged: truncated, bytes replaced or inserted."""
    from .broken_files import REPLACEMENTS, Case, seeds

    seed = draw(st.sampled_from(seeds()))
    data = seed.data
    kind = draw(st.integers(0, 2))
    if kind == 0:
        n = draw(st.integers(0, len(data)))
        what, data = f"truncated to {n} bytes", data[:n]
    elif kind == 1:
        edits = draw(
            st.lists(
                st.tuples(st.integers(0, len(data) - 1), st.sampled_from(REPLACEMENTS)),
                min_size=1,
                max_size=3,
            )
        )
        for i, r in edits:
            data = data[:i] + r + data[i + 1 :]
        what = f"bytes replaced {edits}"
    else:
        i = draw(st.integers(0, len(data)))
        junk = draw(st.binary(min_size=1, max_size=8))
        what, data = f"{junk!r} inserted at {i}", data[:i] + junk + data[i:]
    command = draw(st.sampled_from(seed.commands))
    return Case(f"{seed.name}{seed.suffix}: {what}", seed.suffix, data, command)


#: Hostile values of the options (argparse types, then the library's checks).
_NUMBERS = ("0", "-1", "1", "2", "nan", "inf", "-inf", "1e400", "1" + "0" * 30, "x", "", " ")
_OPTIONS: dict[str, dict[str, tuple[str, ...]]] = {
    "classify": {
        "--tol": ("0", "-1", "nan", "inf", "1e400", "0.999999", "1e-300", "x", ""),
        "--chunk": _NUMBERS,
        "--workers": ("0", "-1", "1", "3", "100000", "x"),
        "--format": ("json", "csv", "npy", "parquet", "yaml", ""),
        "--out": ("{out}/s.npy", "{out}", ""),
        "--json": (),
    },
    "modes": {
        "--planes": ("0", "-1", "1", "2", "3", "1000000", "x"),
        "--format": ("apo", "modus", "contact_modes", "matlab", "x"),
        "--friction": (),
        "--json": (),
    },
    "plan": {
        "--dialect": ("robotworld", "x", ""),
        "-o": ("{out}/p.txt", "{out}", ""),
        "--no-check": (),
        "--json": (),
        "--schema": (),
        "--example": (),
    },
    "validate": {},
    "states": {"--x": ()},
    "transitions": {"--samples": ("-1", "x", ""), "--seed": _NUMBERS, "--out": ("{out}", "")},
    "figures": {
        "--states": ("{missing}", "{json}", "{directory}", "{devnull}", ""),
        "--transitions": ("{missing}", "{json}", "{devnull}"),
        "--out": ("{out}", ""),
        "--modes": (),
        "--spatial": (),
    },
    "prove": {"--workers": ("0", "-1", "x", ""), "--out": ("",), "--quick": (), "--spatial": ()},
}
#: The input file each command may be given (placeholders of :func:`check_options`).
_POSITIONAL = {
    "classify": (
        "{json}",
        "{csv}",
        "{npy}",
        "{parquet}",
        "{missing}",
        "{directory}",
        "{devnull}",
        "",
    ),
    "modes": ("{json}", "{csv}", "{npz}", "{spatial}", "{npy}", "{missing}", "{devnull}"),
    "plan": ("{scene}", "{missing}", "{json}", "{devnull}"),
    "validate": ("{scene}", "{missing}", "{json}", "{directory}", "{devnull}", ""),
}


@st.composite
def command_lines(draw: Callable) -> list[str]:
    """A sub-command with a hostile choice of inputs and option values.

    Commands that take seconds on success (figures, prove, transitions) get only
    options that make them fail early here; their successful runs are the output
    cases.
    """
    command = draw(st.sampled_from(sorted(_OPTIONS)))
    argv = [command]
    if command in _POSITIONAL:
        argv.append(draw(st.sampled_from(_POSITIONAL[command])))
    options = _OPTIONS[command]
    chosen = (
        draw(st.lists(st.sampled_from(sorted(options)), unique=True, max_size=4)) if options else []
    )
    for option in chosen:
        values = options[option]
        argv += [option, draw(st.sampled_from(values))] if values else [option]
    if command in ("figures", "prove", "transitions") and not _fails_early(argv):
        argv.append("--bogus")  # argparse refuses it: one line, at once
    return argv


def _fails_early(argv: list[str]) -> bool:
    pairs = dict(zip(argv, [*argv[1:], None], strict=True))
    command = argv[0]
    if command == "figures":
        if "--modes" in argv:  # reads no file: refused with --spatial, --states, --transitions
            return any(o in argv for o in ("--spatial", "--states", "--transitions"))
        if "--spatial" in argv and "--transitions" in argv:  # reads the one beside --states
            return True
        return pairs.get("--states") not in (None, "{json}")
    if command == "prove":
        return pairs.get("--workers") is not None or pairs.get("--out") == ""
    return (
        pairs.get("--samples") is not None
        or pairs.get("--out") == ""
        or (pairs.get("--seed") in ("x", "", " "))
    )


def check_options(argv: list[str]) -> None:
    """Run a command line of :func:`command_lines`: one error line or a clean success,
    its inputs unchanged, and on failure nothing changed at all."""
    from .broken_files import seeds

    target = "apo-sym options"
    root = Path(tempfile.mkdtemp(prefix="apo-sym-fuzz-"))
    try:
        files = {"missing": root / "missing.json", "directory": root, "devnull": Path(os.devnull)}
        for seed in seeds():
            key = "spatial" if seed.name == "spatial" else seed.suffix.lstrip(".")
            key = "scene" if seed.name == "scene" and seed.suffix == ".yaml" else key
            if seed.name in ("configurations", "spatial", "matrices", "scene"):
                path = root / f"{seed.name}{seed.suffix}"
                path.write_bytes(seed.data)
                files.setdefault(key, path)
        files["out"] = root / "out"
        before = snapshot(root)
        line = _argv(argv, **files)
        status, _, _ = check_cli(target, line, argv, streamed=argv[0] == "classify")
        after = snapshot(root)
        inputs = {k: v for k, v in before.items() if not k.startswith("out")}
        if any(after.get(k) != v for k, v in inputs.items()):
            TALLY.fail(target, argv, f"an input changed: {_difference(inputs, after)}")
        if status != 0 and after != before:
            TALLY.fail(target, argv, f"a failed run changed {_difference(before, after)}")
        if leftovers(root):
            TALLY.fail(target, argv, f"left behind: {leftovers(root)}")
    finally:
        shutil.rmtree(root, ignore_errors=True)


_FRESH_RUNS: dict[str, float] = {}


def fresh_run_cpu(command: Any, argv: list[str], loc: Path) -> float:
    """CPU seconds of *argv* (a command line in a new interpreter) run once, unrecorded,
    with its output *loc* moved to the disk of ``tempfile``: what a full-disk case pays
    before the disk matters (the interpreter's start and the imports), which the
    in-process cases paid in :func:`warm_up`.  Measured once per command in the run."""
    import subprocess

    from .paths import ROOT

    if command.name not in _FRESH_RUNS:
        roomy = Path(tempfile.mkdtemp(prefix="apo-sym-fuzz-"))
        line = [a.replace(str(loc), str(roomy / "out")) for a in argv]
        try:
            with clocked() as clock:
                subprocess.run(
                    line,
                    capture_output=True,
                    env={**os.environ, "PYTHONPATH": str(ROOT)},
                    timeout=HANG_SECONDS,
                    check=False,
                )
        except subprocess.TimeoutExpired:
            pass
        finally:
            shutil.rmtree(roomy, ignore_errors=True)
        _FRESH_RUNS[command.name] = clock.cpu
    return _FRESH_RUNS[command.name]


#: Sizes of the tmpfs a full-disk case writes to: from nothing fitting to most fitting.
FULL_DISK_SIZES = ("16k", "64k", "256k", "1m")


def full_disk_cases(heavy: bool) -> list[tuple[Any, str]]:
    """Every output command (the heavy ones if *heavy*) with every full-disk size."""
    from .broken_outputs import COMMANDS

    chosen = [c for c in COMMANDS if not c.reuses and (heavy or not c.heavy)]
    return [(command, size) for command in chosen for size in FULL_DISK_SIZES]


def check_full_disk_case(case: tuple[Any, str]) -> None:
    """Run an output command onto a small tmpfs of its own (a user namespace, no root).

    A real full disk, not a simulated one: a success leaves every output on it; a
    failure is one error line, exit status 2, and leaves the disk empty.  Where no
    user namespace can mount a tmpfs, the case is counted as skipped.
    """
    import shlex
    import subprocess
    import sys

    from .broken_files import _npy, configurations_array, seeds
    from .paths import ROOT

    command, size = case
    target = f"full disk: {command.name}"
    root = Path(tempfile.mkdtemp(prefix="apo-sym-fuzz-"))
    try:
        inputs = {"npy": root / "input.npy", "scene": root / "scene.yaml"}
        inputs["npy"].write_bytes(_npy(np.tile(configurations_array(), (3000, 1, 1))))
        inputs["scene"].write_bytes(next(s.data for s in seeds() if s.suffix == ".yaml"))
        disk = root / "disk"
        disk.mkdir()
        argv = [sys.executable, "-m", "apo_sym", *_argv(command.argv, loc=disk / "out", **inputs)]
        script = (
            f"mount -t tmpfs -o size={size} tmpfs {disk} || exit 99; {shlex.join(argv)} "
            f">/dev/null; echo status=$?; cd {disk} && find . -mindepth 1 | sort"
        )
        TALLY.start(target, case)
        try:
            with clocked() as clock:  # the children's CPU time once they are waited for
                done = subprocess.run(
                    ["unshare", "--user", "--map-root-user", "--mount", "sh", "-c", script],
                    capture_output=True,
                    text=True,
                    env={**os.environ, "PYTHONPATH": str(ROOT)},
                    timeout=HEAVY_HANG_SECONDS if command.heavy else HANG_SECONDS,
                    check=False,
                )
        except subprocess.TimeoutExpired:
            TALLY.record(target, "FAILED")
            TALLY.fail(target, case, f"no answer after {clock} (the hang guard)")
            return
        if done.returncode != 0 or not done.stdout.startswith("status="):
            TALLY.record(target, "skipped (no tmpfs in a user namespace)")
            return
        limit = (
            HEAVY_SECONDS
            if command.heavy
            else SLOW_SECONDS + fresh_run_cpu(command, argv, disk / "out")
        )
        check_speed(target, case, clock, limit)
        status_line, *listing = done.stdout.split("\n")
        status = int(status_line.removeprefix("status="))
        files = {Path(line).name for line in listing if line.strip()}
        TALLY.record(target, {0: "ok", 2: "error"}.get(status, f"status {status}"))
        for problem in _result_problems(command.argv[0], status, "", done.stderr, True):
            TALLY.fail(target, case, problem)
        expected = set(command.names) if command.kind == "directory" else {"out"}
        if status == 0 and not expected <= files:
            TALLY.fail(target, case, f"missing outputs: {sorted(expected - files)}")
        if status != 0 and files:
            TALLY.fail(target, case, f"a failed run left on the disk: {sorted(files)[:6]}")
        if any(_LEFTOVER.match(name) for name in files):
            TALLY.fail(target, case, f"left behind: {sorted(files)[:6]}")
    finally:
        shutil.rmtree(root, ignore_errors=True)


#: Target name -> (strategy, check): what both the suite and the long run exercise.
TARGETS: dict[str, tuple[st.SearchStrategy, Callable[[Any], None]]] = {
    "classify": (contacts, check_classify),
    "classify order": (st.lists(exact_contact, min_size=1, max_size=6), check_exact_order),
    "classify_batch": (batches(), check_classify_batch),
    "apo-sym classify": (classify_files(), check_classify_cli),
    "apo-sym plan": (st.one_of(scene_texts(), scene_texts()), check_plan_cli),
    "scene file": (scene_texts(), check_scene_text),
    "scene data": (st.one_of(scene_documents(), json_values), check_scene_data),
    "execute": (executions(), check_execute),
    "apo-sym files": (damaged_files(), check_file_case),
    "apo-sym options": (command_lines(), check_options),
}
