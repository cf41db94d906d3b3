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
import subprocess
import sys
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
