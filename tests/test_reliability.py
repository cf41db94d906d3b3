"""Every bad input of the reliability report: the right answer or one clear ApoSymError.

Library calls raise an :class:`~apo_sym.errors.ApoSymError` (never OverflowError,
RecursionError, MemoryError, decimal.InvalidOperation, ZeroDivisionError or a hang);
the command line prints one line on stderr and exits with status 2.  Outputs are
atomic: a failed write leaves the previous file in place.
"""

from __future__ import annotations

import itertools
import json
import os
import re
import signal
import subprocess
import sys
import time
from decimal import Decimal
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import yaml

from apo_sym import classify
from apo_sym._io import (
    AtomicOutputs,
    atomic_write,
    check_output_file,
    check_structure,
    read_text_limited,
    staged_directory,
)
from apo_sym.apo.scenefile import parse_scene_text
from apo_sym.cli.main import main
from apo_sym.core import classify_file
from apo_sym.core.contact import CONTACT_ITERATOR_LIMIT, Contact, as_contacts
from apo_sym.errors import (
    ApoSymError,
    InputFileError,
    InvalidContactError,
    InvalidGeometryError,
    InvalidInputError,
    OutputError,
    SceneFileError,
)
from apo_sym.exact import DECIMAL_EXPONENT_LIMIT, as_rational, parse_rational
from apo_sym.geometry import COORDINATE_LIMIT, Part, Rotation, Scene, Translation, execute
from apo_sym.robot.program import moves

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "three_part_assembly.yaml"


def one_error_line(capsys, command: str) -> str:
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"apo-sym {command}: error: "), err
    assert "Traceback" not in err
    return lines[0]


# --- contacts: huge exact numbers meeting floats, Decimal exponents, endless input -----


def test_a_huge_exact_number_in_a_float_contact_is_a_clear_error():
    with pytest.raises(InvalidContactError, match="too large for a float"):
        classify([((10**400, 0.5), (0, 1))])
    with pytest.raises(InvalidContactError, match=r"contact normal y .* too large"):
        Contact((0.0, 0), (1, Fraction(10**400, 3)))
    # all exact: the exact path takes it
    assert classify([((10**400, 1), (0, 1))]).name == "A"
    # a huge numerator over a huge denominator is an ordinary float
    assert Contact((Fraction(10**400, 10**399), 0.5), (0, 1)).point == (10.0, 0.5)


def test_a_huge_exact_contact_in_a_float_configuration_is_a_clear_error():
    """Found by the fuzz harness: an exact contact beside a float one overflowed in NumPy."""
    with pytest.raises(InvalidContactError, match=r"contact 0: .* too large for a float"):
        classify([((10**400, 0), (0, 1)), ((0.5, 0), (0, 1))])
    assert classify([((1, 0), (0, 1)), ((0.5, 0), (0, 1))]).name == "A1"


def test_decimal_exponents_are_bounded_not_expanded():
    with pytest.raises(InvalidContactError, match=r"exponent .* out of range"):
        classify([((Decimal("1E-99999999"), 0), (0, 1))])
    with pytest.raises(InvalidInputError, match=str(DECIMAL_EXPONENT_LIMIT)):
        as_rational(Decimal(f"1E+{DECIMAL_EXPONENT_LIMIT + 1}"))
    assert as_rational(Decimal(f"1E-{DECIMAL_EXPONENT_LIMIT}")) == Fraction(
        1, 10**DECIMAL_EXPONENT_LIMIT
    )
    assert as_rational(Decimal("0E-99999999")) == 0


def test_endless_iterables_stop():
    with pytest.raises(InvalidContactError, match="more than 2"):
        classify([(itertools.count(), (0, 1))])
    with pytest.raises(InvalidContactError, match="more than 2 items"):
        classify([iter([(0, 0), (0, 1), (1, 1), (2, 2)])])
    with pytest.raises(InvalidContactError, match="CONTACT_ITERATOR_LIMIT"):
        classify(itertools.repeat(((0, 0), (0, 1))))
    # a finite generator is still fine
    assert classify(((0, 0), (0, 1)) for _ in range(2)).name == "A"
    assert CONTACT_ITERATOR_LIMIT >= 1000


@pytest.mark.parametrize(
    "bad",
    [
        {((0, 0), (0, 1))},
        [{(0, 0), (0, 1)}],
        [({0, 1}, (0, 1))],
        [((0, 0), frozenset({0, 1}))],
        [{"point": (0, 0), "normal": (0, 1)}],
        {0: ((0, 0), (0, 1))},
    ],
)
def test_unordered_containers_are_refused(bad):
    with pytest.raises(InvalidContactError, match=r"order|Contact or"):
        classify(bad)


def test_masked_arrays_honour_the_mask():
    data = [[[0, 0], [0, 1]], [[1, 0], [0, 1]], [[0, 0], [1, 0]]]
    whole = np.ma.masked_array(data, mask=np.zeros((3, 2, 2), bool))
    assert classify(whole).name == classify(data).name
    hidden = np.ma.masked_array(data, mask=[[[0, 0], [0, 0]], [[1, 1], [1, 1]], [[1, 1], [1, 1]]])
    assert as_contacts(hidden) == as_contacts(data[:1])
    partly = np.ma.masked_array(data, mask=[[[0, 1], [0, 0]], [[0, 0], [0, 0]], [[0, 0], [0, 0]]])
    with pytest.raises(InvalidContactError, match="contact 0: partly masked"):
        classify(partly)


def test_classify_batch_honours_masked_arrays():
    """A masked contact is absent (as NaN padding); a partly masked one is refused."""
    from apo_sym import classify_batch

    points = np.ma.masked_array([[[0.0, 0], [5, 0]]], mask=[[[0, 0], [1, 1]]])
    normals = np.ma.masked_array([[[0.0, 1], [0, 1]]], mask=[[[0, 0], [1, 1]]])
    assert classify_batch(points, normals).tolist() == ["A"]
    assert classify_batch(points.data, normals.data).tolist() == ["A1"]  # the mask mattered
    half = np.ma.masked_array(normals.data, mask=[[[0, 0], [0, 1]]])
    with pytest.raises(InvalidContactError, match="contact 1"):
        classify_batch(points.data, half)


def test_rational_strings_refuse_digit_separators_and_huge_texts():
    with pytest.raises(InvalidInputError, match="not an exact rational"):
        parse_rational("1_0")
    with pytest.raises(InvalidInputError, match="limited to"):
        parse_rational("1" * 5000)


# --- geometry, simulator, robot program --------------------------------------------------

TABLE = Part("table", [(-5, -1), (5, -1), (5, 0), (-5, 0)])
BLOCK = Part("block", [(0, 0), (1, 0), (1, 1), (0, 1)])


@pytest.mark.parametrize(
    "vertices",
    [
        [(10**400, 0.5), (1, 0), (1, 1)],
        [(1e300, 0.0), (1e300 + 1e290, 0.0), (1e300, 1e290)],
        [(COORDINATE_LIMIT + 1, 0), (0, 0), (0, 1)],
    ],
)
def test_parts_refuse_coordinates_out_of_range(vertices):
    with pytest.raises(InvalidGeometryError, match="COORDINATE_LIMIT"):
        Part("x", vertices)


def test_parts_refuse_endless_or_unordered_vertices():
    with pytest.raises(InvalidGeometryError, match="VERTEX_LIMIT"):
        Part("x", itertools.count())
    with pytest.raises(InvalidGeometryError, match="sequence"):
        Part("x", {(0, 0), (1, 0), (0, 1)})


@pytest.mark.parametrize(
    "motion",
    [
        Rotation((10**11, 0), Fraction(-1, 10**13)),
        Rotation((1e11, 0.0), -1e-13),
        Rotation((10**300, 0), Fraction(1, 10**300)),
        Rotation.by_angle((1e11, 0.0), 1e-3),
        Translation((0, 1e-300)),
    ],
)
def test_execute_far_centres_and_tiny_motions(motion):
    """A far rotation centre (radius 1e11 or 1e300) is sampled or refused clearly."""
    try:
        result = execute(Scene(BLOCK, (TABLE,)), motion)
    except ApoSymError as exc:
        assert "sweep samples" in str(exc) or "out of range" in str(exc)
    else:
        assert result.sweep_penetration >= 0


def test_motions_beyond_float_range_are_refused():
    """Found by the fuzz harness: a centre of 10**400 overflowed in the float sweep."""
    with pytest.raises(InvalidInputError, match="too large for the float sweep"):
        Rotation((0, 10**400), 0)
    with pytest.raises(InvalidInputError, match="too large for the float sweep"):
        Translation((Fraction(10**400, 3), 0))


def test_robot_program_rounds_any_finite_float():
    command = moves(1, -1e308, 0.125, 1e300)
    assert command.args[0] == Decimal("-1E+308") and command.args[0].as_tuple().exponent == -2
    assert command.args[1] == Decimal("0.12")
    with pytest.raises(InvalidInputError, match="finite"):
        moves(1, float("inf"), 0, 0)


# --- scene files --------------------------------------------------------------------------


def _scene_json(**replace) -> str:
    text = json.dumps(yaml.safe_load(EXAMPLE.read_text()))
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new, 1)
    return text


@pytest.mark.parametrize(
    ("number", "problem"),
    [
        ("1e999999999", "out of range"),
        ("1e400", "out of range"),
        ("-1e308", "out of range"),
        ("1e-999999999", "decimal places"),
        ("1" * 400, "out of range"),
        ("1" * 5000, "more than 4300 digits"),
    ],
)
def test_scene_numbers_are_bounded_before_conversion(number, problem):
    text = _scene_json(**{'"theta": 0': f'"theta": {number}'})
    with pytest.raises(SceneFileError, match=problem):
        parse_scene_text(text, "json", "s.json")


@pytest.mark.parametrize(
    ("text", "fmt", "problem"),
    [
        ("[" * 3000, "json", "nested too deeply"),
        ("[" * 5000, "yaml", "nested deeper than 100"),
        ("[" * 150 + "]" * 150, "json", "nested deeper than 100"),
        ("x: " + "1" * 5000, "yaml", "more than 4300 digits"),
        ("x: " + "1" * 400, "yaml", "required property"),  # a big integer is just a number
    ],
)
def test_scene_structure_limits(text, fmt, problem):
    with pytest.raises(SceneFileError, match=problem):
        parse_scene_text(text, fmt, "s")


def billion_laughs(levels: int = 9) -> str:
    text = "a0: &a0 [" + ",".join(['"lol"'] * 9) + "]\n"
    for k in range(1, levels):
        text += f"a{k}: &a{k} [" + ",".join([f"*a{k - 1}"] * 9) + "]\n"
    return text


@pytest.mark.parametrize("text", ["? ? ", "? [1]: 2", "? {a: 1}: 2"])
def test_yaml_complex_keys_are_refused(text):
    """Found by the fuzz harness: a mapping as a key raised TypeError (unhashable)."""
    with pytest.raises(SceneFileError, match="mapping key must be a scalar"):
        parse_scene_text(text, "yaml", "k.yaml")


def test_billion_laughs_is_refused_fast():
    text = billion_laughs()
    assert len(text) < 700
    with pytest.raises(SceneFileError, match="aliases counted"):
        parse_scene_text(text, "yaml", "laughs.yaml")


def test_check_structure_counts_shared_values_at_every_use():
    shared = list(range(1000))
    check_structure([shared] * 100, "ok")  # 100,101 values
    with pytest.raises(InputFileError, match="more than 100000"):
        check_structure([shared] * 100, "x", values_limit=100_000)


def test_size_limited_read(tmp_path):
    with pytest.raises(InputFileError, match="larger than 100 bytes"):
        read_text_limited("/dev/zero", 100)
    bom = tmp_path / "bom.txt"
    bom.write_bytes(b"\xef\xbb\xbfconfig")
    assert read_text_limited(bom, 100) == "config"
    bad = tmp_path / "bad.txt"
    bad.write_bytes(b"\xff\xfe")
    with pytest.raises(InputFileError, match="not UTF-8"):
        read_text_limited(bad, 100)


# --- the command line: one line, status 2 ------------------------------------------------


BAD_CONFIGURATION_FILES = pytest.mark.parametrize(
    ("name", "text", "problem"),
    [
        ("deep.json", "[" * 3000, "nested too deeply"),
        ("big.json", '[[[["' + "1" * 400 + '", 0.5], [0, 1]]]]', "too large for a float"),
        ("big2.json", "[[[[" + "1" * 400 + ", 0.5], [0, 1]]]]", "too large for a float"),
        ("huge.json", "[[[[" + "1" * 5000 + ", 0], [0, 1]]]]", "more than 4300 digits"),
        ("inf.json", "[[[[1e400, 0], [0, 1]]]]", "finite"),
        ("big.csv", "config,px,py,nx,ny\na," + "1" * 400 + ",0.5,0,1\n", "too large for a float"),
        ("sep.csv", "config,px,py,nx,ny\na,1_0,0,0,1\n", "digit separators"),
        ("mixed.json", "[[[[" + "1" * 400 + ", 0], [0, 1]], [[0.5, 0], [0, 1]]]]", "too large"),
    ],
)


@BAD_CONFIGURATION_FILES
def test_classify_cli_bad_files(tmp_path, capsys, name, text, problem):
    path = tmp_path / name
    path.write_text(text)
    assert main(["classify", str(path)]) == 2
    assert problem in one_error_line(capsys, "classify")


@BAD_CONFIGURATION_FILES
def test_classify_file_bad_files(tmp_path, name, text, problem):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(InputFileError, match=re.escape(problem)):
        classify_file(path)


def test_classify_cli_accepts_a_bom(tmp_path, capsys):
    path = tmp_path / "bom.csv"
    path.write_bytes(b"\xef\xbb\xbfconfig,px,py,nx,ny\na,0,0,0,1\n")
    assert main(["classify", str(path)]) == 0
    assert capsys.readouterr().out.split() == ["a", "A", "exact"]


def test_classify_cli_refuses_dev_zero(capsys):
    assert main(["classify", "--format", "json", "/dev/zero"]) == 2
    assert "larger than" in one_error_line(capsys, "classify")


@pytest.mark.parametrize(
    ("name", "text", "problem"),
    [
        ("deep.yaml", "[" * 5000, "nested deeper than 100"),
        ("int.yaml", "x: " + "1" * 5000, "more than 4300 digits"),
        ("laughs.yaml", billion_laughs(), "aliases counted"),
        ("e.json", _scene_json(**{'"theta": 0': '"theta": 1e999999999'}), "out of range"),
        ("f.json", _scene_json(**{'"theta": 0': '"theta": 1e400'}), "out of range"),
        ("g.json", _scene_json(**{'"x": 6.004': '"x": -1e308'}), "out of range"),
        ("h.json", _scene_json(**{'"x": 6.004': '"x": 1e11'}), "COORDINATE_LIMIT"),
    ],
)
def test_plan_cli_bad_files(tmp_path, capsys, name, text, problem):
    path = tmp_path / name
    path.write_text(text)
    assert main(["plan", str(path)]) == 2
    assert problem in one_error_line(capsys, "plan")


def test_plan_cli_refuses_dev_zero(capsys):
    assert main(["plan", "/dev/zero"]) == 2
    assert "larger than" in one_error_line(capsys, "plan")


@pytest.mark.parametrize(
    "argv",
    [
        ["classify", "--tol", "abc", "x.csv"],
        ["classify"],
        ["bogus"],
        [],
        ["figures"],
    ],
)
def test_argparse_errors_are_one_line(capsys, argv):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and "error:" in err and "usage" not in err


def test_cli_process_prints_nothing_spurious(tmp_path):
    """In a fresh process: success leaves stderr empty; an error is one line, no traceback."""
    good = tmp_path / "c.csv"
    good.write_text("config,px,py,nx,ny\nm,0.0,0,0,1\nm,1e200,0,0,1\nm,1e-200,1,0,-1\n")
    env = {**os.environ, "PYTHONWARNINGS": "default"}
    run = [sys.executable, "-m", "apo_sym", "classify", str(good)]
    ok = subprocess.run(run, capture_output=True, text=True, env=env, check=False)
    assert ok.returncode == 0 and ok.stderr == "", ok.stderr
    bad = tmp_path / "deep.yaml"
    bad.write_text("[" * 5000)
    run = [sys.executable, "-m", "apo_sym", "plan", str(bad)]
    failed = subprocess.run(run, capture_output=True, text=True, env=env, check=False)
    assert failed.returncode == 2
    assert len(failed.stderr.splitlines()) == 1 and "Traceback" not in failed.stderr


# --- atomic outputs ------------------------------------------------------------------------


def test_atomic_write_keeps_the_old_file_on_failure(tmp_path):
    path = tmp_path / "theorem_b.json"
    atomic_write(path, '{"old": 1}\n')
    with pytest.raises(OutputError, match=r"theorem_b.json: the written JSON is malformed"):
        atomic_write(path, '{"truncat')
    assert path.read_text() == '{"old": 1}\n'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["theorem_b.json"]


def test_atomic_outputs_name_the_file_when_the_disk_is_full(tmp_path, monkeypatch):
    target = tmp_path / "fig20.png"
    target.write_bytes(b"old")

    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OutputError, match=r"cannot write .*fig20.png: No space left on device"):
        with AtomicOutputs() as out:
            out.write(target, b"\x89PNG")
    assert target.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig20.png"]


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs named pipes")
def test_a_device_or_pipe_is_never_replaced_by_a_file(tmp_path, capsys):
    """A rename onto a pipe (or, with a writable /dev, onto /dev/full) would replace it."""
    pipe = tmp_path / "states.npy"
    os.mkfifo(pipe)
    link = tmp_path / "link.json"
    link.symlink_to(pipe)
    for target in (pipe, link):
        with pytest.raises(OutputError, match=r"not a regular file \(a device, pipe or socket"):
            atomic_write(target, '{"a": 1}')
    with pytest.raises(OutputError, match=r"states.npy: not a regular file"):
        with staged_directory(tmp_path) as d:  # a staged file named only at the commit
            (d / "states.npy").write_text("x")
    source = tmp_path / "c.npy"
    np.save(source, np.tile([0.0, 0, 0, 0, 0, 1], (2, 1, 1)))
    assert main(["classify", str(source), "--out", str(pipe)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not a regular file" in err
    assert pipe.is_fifo() and link.is_symlink()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.npy", "link.json", "states.npy"]


def test_an_empty_or_truncated_png_is_not_renamed(tmp_path):
    target = tmp_path / "fig.png"
    target.write_bytes(b"old")
    with pytest.raises(OutputError, match="empty"):
        with AtomicOutputs() as out:
            out.path(target)  # nothing written
    with pytest.raises(OutputError, match="incomplete"):
        atomic_write(target, b"\x89PNG\r\n\x1a\nhalf")
    assert target.read_bytes() == b"old"
    svg = tmp_path / "fig.svg"
    svg.write_text("<svg><g></svg>")
    with pytest.raises(OutputError, match="malformed"):
        check_output_file(svg, svg)


def test_staged_directory_commits_only_on_success(tmp_path):
    out = tmp_path / "certs"
    with staged_directory(out) as d:
        (d / "a.json").write_text("1")
        (d / "b.json").write_text("2")
    with pytest.raises(RuntimeError):
        with staged_directory(out) as d:
            (d / "a.json").write_text("changed")
            raise RuntimeError("verification failed")
    assert (out / "a.json").read_text() == "1"
    with staged_directory(out, remove=("b.json",)) as d:
        (d / "a.json").write_text("3")
    assert sorted(p.name for p in out.iterdir()) == ["a.json"]
    fresh = tmp_path / "fresh"
    with pytest.raises(RuntimeError):
        with staged_directory(fresh):
            raise RuntimeError("failed")
    assert not fresh.exists()


def test_figures_does_not_create_out_for_a_missing_states_file(tmp_path, capsys):
    out = tmp_path / "figs"
    assert main(["figures", "--out", str(out), "--states", str(tmp_path / "none.json")]) == 2
    one_error_line(capsys, "figures")
    assert not out.exists()


def test_prove_failure_leaves_previous_outputs(tmp_path, capsys, monkeypatch):
    import apo_sym.cli.prove as prove

    out = tmp_path / "proofs"
    out.mkdir()
    (out / "theorem_a.json").write_text("previous\n")

    def broken(ctx):
        from apo_sym.errors import VerificationError

        raise VerificationError("theorem_b.json: a claim failed")

    steps = [prove.Step("theorem A", prove._theorem_a), prove.Step("verify", broken)]
    monkeypatch.setattr(prove, "STEPS", steps)
    assert main(["prove", "--out", str(out), "--quick"]) == 2
    assert "a claim failed" in one_error_line(capsys, "prove")
    assert (out / "theorem_a.json").read_text() == "previous\n"
    assert sorted(p.name for p in out.iterdir()) == ["theorem_a.json"]


@pytest.mark.parametrize("noise", [{"position": 1e13}, {"angle": 1e13}])
def test_observation_noise_out_of_range_is_one_scene_file_error(noise):
    """Every field's problem is a SceneFileError, the noise model's included."""
    import copy

    from apo_sym.apo.scenefile import EXAMPLE_MINIMAL_SCENE, scene_from_data

    data = copy.deepcopy(EXAMPLE_MINIMAL_SCENE)
    data["observation_noise"] = noise
    with pytest.raises(SceneFileError, match=r"observation_noise.* out of range"):
        scene_from_data(data)


# --- round 3: the command line on broken files of every format -----------------------


def _parquet(path, **columns):
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    base = {"config": ["a"], "px": [0.0], "py": [0.0], "nx": [0.0], "ny": [1.0]}
    pq.write_table(pa.table({**base, **columns}), path)
    return path


def _broken_files(tmp_path):
    """The files of the reliability report's tracebacks, and their commands."""
    (tmp_path / "empty.npy").write_bytes(b"")
    (tmp_path / "empty.npz").write_bytes(b"")
    np.savez(tmp_path / "good.npz", A=np.array([[0.0, -1, 0], [0, -1, -1]]))
    data = (tmp_path / "good.npz").read_bytes()
    (tmp_path / "truncated.npz").write_bytes(data[: len(data) // 2])
    _parquet(tmp_path / "strings.parquet", px=["x"])
    _parquet(tmp_path / "lists.parquet", px=[[1.0]])
    data = _parquet(tmp_path / "good.parquet").read_bytes()
    (tmp_path / "corrupt.parquet").write_bytes(b"PAR1" + b"x" * 100 + b"PAR1")
    (tmp_path / "truncated.parquet").write_bytes(data[:-10])
    (tmp_path / "deep.json").write_text("[" * 5000 + "]" * 5000)
    return [
        (["classify", "empty.npy"], "an empty file, not a .npy array"),
        (["modes", "empty.npz"], "the file is empty"),
        (["modes", "truncated.npz"], "not a readable .npz file (File is not a zip file)"),
        (["classify", "strings.parquet"], "column px holds string, not numbers"),
        (["classify", "lists.parquet"], "column px holds list<element: double>, not numbers"),
        (["classify", "corrupt.parquet"], "not a readable Parquet file"),
        (["classify", "truncated.parquet"], "not a readable Parquet file"),
        (["modes", "deep.json"], "nested too deeply"),
    ]


def test_every_reported_reader_traceback_is_one_error_line(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for argv, problem in _broken_files(tmp_path):
        assert main(argv) == 2, argv
        line = one_error_line(capsys, argv[0])
        assert f"{argv[1]}: " in line and problem in line, line


def test_a_damaged_parquet_page_is_one_error_line(tmp_path, capsys):
    """Damage past the footer check is found while the rows are read: one line too."""
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    path = tmp_path / "c.parquet"
    values = [float(v) for v in range(2000)]
    table = pa.table({"config": [f"c{v // 3}" for v in range(2000)], "px": values,
                      "py": values, "nx": values, "ny": [1.0] * 2000})  # fmt: skip
    pq.write_table(table, path, compression="snappy")
    data = bytearray(path.read_bytes())
    for i in range(200, 1200, 7):  # inside the first column chunk's pages
        data[i] ^= 0x5A
    path.write_bytes(bytes(data))
    status = main(["classify", str(path)])
    err = capsys.readouterr().err
    if status == 2:  # pyarrow's message had line breaks and raw bytes of the file
        assert len(err.splitlines()) == 1 and err[:-1].isprintable(), err
    else:
        assert status == 0 and err == ""


def test_a_pickled_npy_is_refused_and_never_unpickled(tmp_path, capsys):
    marker = tmp_path / "unpickled"

    class Payload:
        def __reduce__(self):
            return (marker.write_text, ("ran",))

    np.save(tmp_path / "p.npy", np.array([[[Payload()] * 4]], dtype=object), allow_pickle=True)
    np.savez(tmp_path / "p.npz", A=np.array([[Payload()] * 3], dtype=object))
    assert main(["classify", str(tmp_path / "p.npy")]) == 2
    assert "holds Python objects (a pickle); refused, never unpickled" in one_error_line(
        capsys, "classify"
    )
    assert main(["modes", str(tmp_path / "p.npz")]) == 2
    assert "never unpickled" in one_error_line(capsys, "modes")
    assert not marker.exists()


def test_generated_files_are_read_with_the_input_limits(tmp_path, capsys):
    (tmp_path / "bad.json").write_bytes(b"\xff\xfe[")
    (tmp_path / "deep.json").write_text("[" * 100_000)
    states = ROOT / "proofs" / "states.json"
    for name, problem in (("bad.json", "not UTF-8"), ("deep.json", "nested too deeply")):
        bad = str(tmp_path / name)
        for argv in (
            ["figures", "--out", str(tmp_path / "o"), "--states", bad],
            [
                "figures",
                "--out",
                str(tmp_path / "o"),
                "--states",
                str(states),
                "--transitions",
                bad,
            ],
            ["figures", "--spatial", "--out", str(tmp_path / "o"), "--states", bad],
        ):
            assert main(argv) == 2
            assert problem in one_error_line(capsys, "figures")
    assert not (tmp_path / "o").exists()


def test_validate_reads_through_the_bounded_reader(tmp_path, capsys):
    (tmp_path / "bin.yaml").write_bytes(b"\xff\xfe")
    assert main(["validate", str(tmp_path / "bin.yaml")]) == 2
    assert "not UTF-8" in one_error_line(capsys, "validate")
    assert main(["validate", "/dev/zero"]) == 2
    assert "larger than" in one_error_line(capsys, "validate")


def test_error_messages_with_line_breaks_are_printed_on_one_line(tmp_path, capsys):
    path = tmp_path / "two\nlines.csv"
    path.write_text("x,y\n")
    assert main(["classify", str(path)]) == 2
    assert "two lines.csv" in one_error_line(capsys, "classify")


# --- round 3: a group of outputs commits all or none ----------------------------------


def test_a_failed_rename_puts_back_the_files_renamed_before_it(tmp_path, monkeypatch):
    (tmp_path / "a.txt").write_text("old a")
    real = os.replace
    calls = []

    def fail_second(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(28, "No space left on device")
        return real(src, dst)

    monkeypatch.setattr(os, "replace", fail_second)
    with pytest.raises(OutputError, match=r"cannot write .*b\.txt: No space left on device"):
        with AtomicOutputs() as out:
            out.write(tmp_path / "a.txt", "new a")
            out.write(tmp_path / "b.txt", "new b")
            out.write(tmp_path / "sub" / "c.txt", "new c")
    assert (tmp_path / "a.txt").read_text() == "old a"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]  # no b, c, sub, temporaries


def test_a_failed_group_says_which_file_it_could_not_put_back(tmp_path, monkeypatch):
    (tmp_path / "a.txt").write_text("old a")
    real = os.replace

    def fail(src, dst):
        if Path(dst).name == "b.txt" or Path(src).name.endswith(".bak.txt"):
            raise OSError(5, "Input/output error")
        return real(src, dst)

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(
        OutputError, match=r"not every file could be put back: .*a\.txt is in .*bak"
    ):
        with AtomicOutputs() as out:
            out.write(tmp_path / "a.txt", "new a")
            out.write(tmp_path / "b.txt", "new b")


def test_staged_directory_removals_are_undone_with_the_group(tmp_path):
    out = tmp_path / "certs"
    out.mkdir()
    (out / "corroboration.json").write_text("{}")
    (out / "REPORT.md").mkdir()  # the run's REPORT.md cannot be renamed over it
    with pytest.raises(OutputError, match=r"REPORT\.md"):
        with staged_directory(out, remove=("corroboration.json",)) as d:
            (d / "a.json").write_text("{}")
            (d / "REPORT.md").write_text("report")
    assert (out / "corroboration.json").read_text() == "{}"
    assert sorted(p.name for p in out.iterdir()) == ["REPORT.md", "corroboration.json"]


def test_interrupts_wait_until_a_group_is_committed():
    from apo_sym._io.outputs import _signals_deferred

    received = []
    previous = signal.signal(signal.SIGHUP, lambda signum, frame: received.append(signum))
    try:
        with _signals_deferred():
            os.kill(os.getpid(), signal.SIGHUP)
            time.sleep(0.05)
            assert received == []  # held back while the renames run
        time.sleep(0.05)
        assert received == [signal.SIGHUP]
    finally:
        signal.signal(signal.SIGHUP, previous)


@pytest.mark.parametrize("mask", [0o022, 0o077])
def test_atomic_files_respect_the_umask(tmp_path, mask):
    previous = os.umask(mask)
    try:
        atomic_write(tmp_path / "new.json", "{}")
        with staged_directory(tmp_path / "run") as d:
            (d / "cert.json").write_text("{}")
        (tmp_path / "plain").write_text("x")
    finally:
        os.umask(previous)
    expected = 0o666 & ~mask
    for path in (tmp_path / "new.json", tmp_path / "run" / "cert.json", tmp_path / "plain"):
        assert path.stat().st_mode & 0o777 == expected, path


def test_errors_name_the_final_path_not_the_staging_directory(tmp_path):
    out = tmp_path / "certs"
    with pytest.raises(OutputError) as failed:
        with AtomicOutputs() as group:
            stage = group.directory(out)
            raise OSError(28, "No space left on device", str(stage / "REPORT.md"))
    assert str(failed.value).startswith(f"cannot write {out / 'REPORT.md'}: No space left")
    assert ".staging-" not in str(failed.value)
    with pytest.raises(InputFileError) as failed:
        with AtomicOutputs() as group:
            raise InputFileError(f"{group.directory(out) / 'a.json'}: bad")
    assert str(failed.value) == f"{out / 'a.json'}: bad"
    assert not out.exists()


@pytest.mark.parametrize("path", [None, 3, "", ["c.json"]])
def test_file_readers_refuse_a_path_that_is_not_one(path):
    from apo_sym.modes import file_modes
    from apo_sym.spatial import classify_spatial_chunks, classify_spatial_file

    readers = [classify_file, classify_spatial_file, classify_spatial_chunks]
    for read in [*readers, lambda p: list(file_modes(p))]:
        with pytest.raises(InvalidInputError, match=r"path (must be a str or os.Path|is empty)"):
            read(path)
