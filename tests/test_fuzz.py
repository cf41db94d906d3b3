"""Bounded fuzzing of every entry point (``tests/support/fuzzing.py``, ``fuzz_surfaces.py``).

Each target must answer or raise one ApoSymError; the command line must exit 0
with an empty stderr or 2 with one error line, leave its input unchanged and leave
no partial output.  ``benchmarks/fuzz.py`` runs the same targets for longer, and
with ``--long`` every damaged file and every output location of every command.
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from .support.broken_files import hostile_cases
from .support.broken_outputs import COMMANDS, locations
from .support.fuzz_surfaces import ALL_TARGETS
from .support.fuzzing import check_file_case, check_output_case

#: Examples per target in the suite (the hypothesis profile may lower it).
EXAMPLES = {
    "apo-sym plan": 25,
    "apo-sym classify": 40,
    "execute": 40,
    "apo-sym files": 60,
    "apo-sym options": 40,
    "enumerate_modes": 30,
    "apo-sym classify stream": 30,
    "apo-sym modes": 30,
    "spatial.classify": 40,
    "spatial.classify_batch": 40,
    "mesh files": 30,
    "spatial scene data": 30,
}


@pytest.mark.parametrize("target", sorted(ALL_TARGETS))
def test_fuzz(target):
    strategy, check = ALL_TARGETS[target]
    limit = min(EXAMPLES.get(target, 60), settings().max_examples)
    run = settings(
        max_examples=limit,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
    )(given(strategy)(check))
    run()


HOSTILE = list(hostile_cases())


@pytest.mark.parametrize(
    "case", HOSTILE, ids=[f"{c.suffix} {c.label} | {' '.join(c.command[:2])}" for c in HOSTILE]
)
def test_hostile_files(case):
    """Every format-specific hostile file: headers, pickles, dtypes, zip bombs, columns."""
    check_file_case(case)


#: Output locations tried in the suite for the commands that take seconds.
SECONDS = ("new", "replacing every output", "an output name is a directory", "a regular file")
OUTPUT_CASES = [
    (command, location)
    for command in COMMANDS
    if not command.heavy or command.name == "figures --out"  # with blank figures
    for location in locations(command)
    if command.kind == "file" or command.name == "figures --out" or location in SECONDS
]


@pytest.mark.parametrize(
    "case", OUTPUT_CASES, ids=[f"{c.name} @ {where}" for c, where in OUTPUT_CASES]
)
def test_outputs(case):
    """Every output option at every kind of place: complete outputs, or nothing changed."""
    check_output_case(case)


# --- the properties can fail -----------------------------------------------------------


@pytest.mark.parametrize(
    ("status", "out", "err", "problem"),
    [
        (2, "", "Traceback (most recent call last):\n", "traceback"),
        (2, "", "apo-sym modes: error: a\napo-sym modes: error: b\n", "not one line"),
        (2, "# box: 10 modes\n", "apo-sym modes: error: no tangent row\n", "stdout before"),
        (0, "", "a warning\n", "success with stderr"),
        (1, "", "", "exit status 1"),
        (0, "UNPICKLED\n", "", "unpickled"),
        (2, "", "apo-sym modes: error: type \x0f\n", "control character"),
    ],
)
def test_the_one_line_property_fails_on_a_bad_result(status, out, err, problem):
    from .support.fuzzing import _result_problems

    assert any(problem in p for p in _result_problems("modes", status, out, err, False))
    assert _result_problems("modes", 2, "", "apo-sym modes: error: no tangent row\n", False) == []


def _broken_reader(effect):
    from apo_sym.errors import InputFileError

    def read(text, path):
        effect(path)
        raise InputFileError(f"{path}: refused")

    return read


@pytest.mark.parametrize(
    ("effect", "problem"),
    [
        (lambda path: path.write_text("changed"), "the input file changed"),
        (lambda path: (path.parent / ".x.csv.1234abcd.tmp.csv").write_text("x"), r"\.tmp\.csv"),
        (lambda path: (path.parent / "out").mkdir(), "a failed run changed out"),
    ],
)
def test_the_file_property_fails_on_a_reader_that_leaves_traces(monkeypatch, effect, problem):
    from apo_sym.core import configfile

    from .support.broken_files import Case

    monkeypatch.setitem(configfile.CONFIGURATION_READERS, "csv", _broken_reader(effect))
    case = Case("planted", ".csv", b"config,px,py,nx,ny\n", ("classify", "{in}"))
    with pytest.raises(AssertionError, match=problem):
        check_file_case(case)


# --- the properties of the new surfaces can fail ----------------------------------------


class _Fewer:
    """A mode set with its last mode missing (everything else as the real one's)."""

    def __init__(self, modes):
        self._real, self._modes = modes, list(modes)[:-1]

    def __len__(self):
        return len(self._modes)

    def __getitem__(self, index):
        return self._modes[index]

    def __iter__(self):
        return iter(self._modes)

    def __getattr__(self, name):
        return getattr(self._real, name)


def _dropping_one(enumerate_modes):
    def enumerate_fewer(*args, **kwargs):
        ms = enumerate_modes(*args, **kwargs)
        return _Fewer(ms) if len(ms) > 1 else ms

    return enumerate_fewer


def _mutating(classify):
    def classify_and_write(contacts, **kwargs):
        result = classify(contacts, **kwargs)
        if isinstance(contacts, list) and contacts:
            contacts[0] = contacts[-1]
        return result

    return classify_and_write


def test_the_mode_property_fails_on_a_missing_mode(monkeypatch):
    from apo_sym import modes

    from .support.fuzz_surfaces import check_enumerate_modes

    monkeypatch.setattr(modes, "enumerate_modes", _dropping_one(modes.enumerate_modes))
    case = ([[0, 1, 0], [0, 1, 1]], [], 0, [1] * 8, [0, 1, 2, 3])
    with pytest.raises(AssertionError, match="the brute force finds"):
        check_enumerate_modes(case)


def test_the_spatial_property_fails_on_a_changed_input(monkeypatch):
    from fractions import Fraction

    from apo_sym import spatial

    from .support.fuzz_surfaces import check_spatial

    monkeypatch.setattr(spatial, "classify", _mutating(spatial.classify))
    contacts = [((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (1, 0, 0))]
    with pytest.raises(AssertionError, match="argument 0 changed"):
        check_spatial((contacts, (1, 0, 0, 0), (0, 0, 0), Fraction(1), [0, 1, 2, 3, 4]))


def test_the_batch_property_fails_on_a_wrong_state(monkeypatch):
    import numpy as np

    import apo_sym

    from .support.fuzz_surfaces import check_planar_batch

    monkeypatch.setattr(apo_sym, "classify_batch", lambda P, N, **k: np.array(["S"] * len(P)))
    P = np.array([[[0.0, 0.0], [1.0, 0.0]]])
    N = np.array([[[0.0, 1.0], [0.0, 1.0]]])
    with pytest.raises(AssertionError, match="exactly"):
        check_planar_batch((P, N, "auto"))


def test_pose_from_float_refuses_a_rotation_that_is_no_matrix():
    from apo_sym.errors import ApoSymError
    from apo_sym.solids import SpatialPose

    with pytest.raises(ApoSymError):
        SpatialPose.from_float(None, (0, 0, 0))
    with pytest.raises(ApoSymError):
        SpatialPose.from_float([None, None, None], (0, 0, 0))


# --- the long run's clock: CPU time against the limits, wall-clock time as a hang guard ----


@pytest.fixture
def collecting(monkeypatch):
    """The tally of the long run (failures collected, not raised), fresh."""
    from .support import fuzzing

    tally = fuzzing.Tally(collect=True)
    monkeypatch.setattr(fuzzing, "TALLY", tally)
    return tally


def _spin(seconds):
    import time

    end = time.process_time() + seconds
    while time.process_time() < end:
        pass


def test_a_case_waiting_on_a_loaded_machine_is_not_slow(monkeypatch, collecting):
    import time

    from .support import fuzzing

    monkeypatch.setattr(fuzzing, "SLOW_SECONDS", 0.05)
    fuzzing.guarded("waits", "case", lambda: time.sleep(0.2))  # late, using no CPU
    assert collecting.failures == [] and collecting.tried == {"waits": 1}


def test_a_case_using_cpu_time_is_slow_and_both_clocks_are_reported(monkeypatch, collecting):
    from .support import fuzzing

    monkeypatch.setattr(fuzzing, "check_speed", _limit(fuzzing.check_speed, 0.05))
    fuzzing.guarded("spins", "case", lambda: _spin(0.2))
    [(target, problem, _)] = collecting.failures
    assert target == "spins" and "s CPU" in problem and "s wall-clock" in problem


def _limit(check_speed, limit):
    return lambda target, case, clock, _=None: check_speed(target, case, clock, limit)


def test_the_cpu_time_of_child_processes_counts(monkeypatch, collecting):
    import subprocess
    import sys

    from .support import fuzzing

    monkeypatch.setattr(fuzzing, "check_speed", _limit(fuzzing.check_speed, 0.05))
    spin = "import time\nend = time.process_time() + 0.3\nwhile time.process_time() < end: pass"
    fuzzing.guarded("child", "case", lambda: subprocess.run([sys.executable, "-c", spin]))
    [(_, problem, _)] = collecting.failures
    assert "slow" in problem


def test_the_hang_guard_reports_the_cpu_time_used(monkeypatch, collecting):
    import time

    from .support import fuzzing

    monkeypatch.setattr(fuzzing, "HANG_SECONDS", 0.1)
    fuzzing.guarded("hangs", "case", lambda: time.sleep(5))
    [(_, problem, _)] = collecting.failures
    assert "no answer after 0.1 s wall-clock" in problem and "s CPU" in problem


def test_a_spent_budget_stops_the_run_before_the_next_case(collecting):
    import time

    from .support import fuzzing

    fuzzing.guarded("budget", "first", lambda: None)
    collecting.deadline = time.monotonic() - 1
    with pytest.raises(fuzzing.BudgetSpent):
        fuzzing.guarded("budget", "second", lambda: None)
    assert collecting.tried == {"budget": 1}


def test_a_budgeted_corpus_is_cut_and_says_so():
    import json
    import subprocess
    import sys

    from .support.paths import ROOT

    argv = ["--quick", "--target", "corpus: hostile files", "--budget", "0"]
    done = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "fuzz.py"), *argv],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=300,
        check=False,
    )
    report = json.loads(done.stdout)
    entry = report["targets"]["corpus: hostile files"]
    assert report["cut_targets"] == ["corpus: hostile files"]
    assert entry["cut"].startswith("budget of 0 s spent after 0 inputs of the corpus's")
    assert entry["tried"] == 0 and entry["cpu_seconds"] >= 0 and "cut:" in done.stderr


def _scribble(value):
    """Change every list and mapping inside *value* in place (what a later replacement may do)."""
    if isinstance(value, list):
        for item in value:
            _scribble(item)
        value.append("changed")
    elif isinstance(value, dict):
        for item in list(value.values()):
            _scribble(item)
        value["changed"] = True


@settings(max_examples=300, deadline=None, database=None)
@given(st.data())
def test_the_spatial_scene_strategy_never_changes_its_constants(data):
    import copy

    from .support import fuzz_solids

    before = copy.deepcopy(fuzz_solids.SCENE_CONSTANTS)
    scene, _ = data.draw(fuzz_solids.scene_cases())
    _scribble(scene)
    assert fuzz_solids.SCENE_CONSTANTS == before


def test_a_dead_child_is_reported_by_its_signal_or_exception():
    import importlib.util

    from .support.paths import ROOT

    spec = importlib.util.spec_from_file_location("fuzz_run", ROOT / "benchmarks" / "fuzz.py")
    run = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(run)
    err = "Traceback (most recent call last):\n  ...\nhypothesis.errors.Flaky: Inconsistent\n"
    assert (
        run.death(1, err)
        == "the process ended with status 1: hypothesis.errors.Flaky: Inconsistent"
    )
    assert run.death(-11, "") == "the process was killed by SIGSEGV: nothing on stderr"


def test_figures_refuses_at_once_an_input_its_figures_do_not_read():
    from .support.fuzzing import _fails_early

    assert not _fails_early(["figures", "--modes", "--out", "{out}"])  # it draws
    assert _fails_early(["figures", "--modes", "--states", "{json}"])
    assert _fails_early(["figures", "--modes", "--transitions", "{json}"])
    assert _fails_early(["figures", "--modes", "--spatial", "--states", "{directory}"])
    assert _fails_early(["figures", "--spatial", "--transitions", "{json}"])
    assert _fails_early(["figures", "--states", "{directory}"])


def test_a_full_disk_case_is_allowed_the_cpu_time_of_a_fresh_interpreter(monkeypatch, tmp_path):
    import sys
    from types import SimpleNamespace

    from .support import fuzzing

    monkeypatch.setattr(fuzzing, "_FRESH_RUNS", {})
    spin = "import time\nend = time.process_time() + 0.3\nwhile time.process_time() < end: pass"
    command = SimpleNamespace(name="spin")
    argv = [sys.executable, "-c", spin, str(tmp_path / "disk" / "out")]
    assert fuzzing.fresh_run_cpu(command, argv, tmp_path / "disk" / "out") >= 0.25
    assert fuzzing.fresh_run_cpu(command, ["false"], tmp_path) == fuzzing._FRESH_RUNS["spin"]
