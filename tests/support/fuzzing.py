"""Fuzzing the entry points: hypothesis strategies of hostile input and the property each must keep.

The property is the same everywhere: an entry point returns a well-formed answer
or raises one :class:`~apo_sym.errors.ApoSymError`; the command line exits 0
(printing nothing on stderr) or 2 (printing exactly one ``apo-sym CMD: error:``
line).  Any other exception, or a second line, is a failure.

Used by ``tests/test_fuzz.py`` (bounded, part of the suite) and by
``benchmarks/fuzz.py`` (a long run that counts the inputs tried and lists every
failure instead of stopping at the first).
"""

from __future__ import annotations

import contextlib
import copy
import io
import itertools
import json
import tempfile
import time
from collections.abc import Callable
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

#: A case slower than this (seconds) is reported by the long run.
SLOW_SECONDS = 2.0
#: The long run interrupts a case after this many seconds and reports it as a hang.
HANG_SECONDS = 20.0


class Hang(BaseException):
    """Raised by the long run's alarm in a case that takes longer than HANG_SECONDS."""


@contextlib.contextmanager
def hang_alarm() -> Any:
    """In the long run (``TALLY.collect``), interrupt the block after HANG_SECONDS."""
    if not TALLY.collect:
        yield
        return
    import signal

    def ring(signum: int, frame: Any) -> None:
        raise Hang(f"no answer after {HANG_SECONDS} s")

    previous = signal.signal(signal.SIGALRM, ring)
    signal.setitimer(signal.ITIMER_REAL, HANG_SECONDS)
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

    def start(self, target: str, case: Any) -> None:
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
    start = time.perf_counter()
    result = None
    try:
        with hang_alarm():
            result = call()
        outcome = "ok"
    except ApoSymError:
        outcome = "error"
    except (Exception, Hang) as exc:
        TALLY.record(target, "FAILED")
        TALLY.fail(target, case, f"{type(exc).__name__}: {_short(str(exc), 200)}")
        return None
    took = time.perf_counter() - start
    TALLY.record(target, outcome)
    if TALLY.collect and took > SLOW_SECONDS:
        TALLY.fail(target, case, f"slow: {took:.1f} s")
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


def run_cli(argv: list[str]) -> tuple[Any, str, str]:
    """``main(argv)`` in this process: (status or exception, stdout, stderr)."""
    from apo_sym.cli.main import main

    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            with hang_alarm():
                status: Any = main(argv)
        except SystemExit as exc:
            status = exc.code
        except (Exception, Hang) as exc:
            status = exc
    return status, out.getvalue(), err.getvalue()


def check_cli(target: str, argv: list[str], case: Any) -> None:
    command = argv[0]
    TALLY.start(target, case)
    start = time.perf_counter()
    status, _, err = run_cli(argv)
    took = time.perf_counter() - start
    if isinstance(status, BaseException):
        TALLY.record(target, "FAILED")
        TALLY.fail(target, case, f"{type(status).__name__} escaped: {_short(str(status), 200)}")
        return
    TALLY.record(target, {0: "ok", 2: "error"}.get(status, f"status {status}"))
    lines = err.splitlines()
    if status == 0 and err:
        TALLY.fail(target, case, f"success with stderr: {_short(err, 200)}")
    elif status == 2 and (
        len(lines) != 1 or not lines[0].startswith(f"apo-sym {command}: error: ")
    ):
        TALLY.fail(target, case, f"error not one line: {_short(err, 300)}")
    elif status not in (0, 2):
        TALLY.fail(target, case, f"exit status {status!r}")
    if TALLY.collect and took > SLOW_SECONDS:
        TALLY.fail(target, case, f"slow: {took:.1f} s")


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
}
