"""``apo-sym classify FILE``: formats, exact and numeric paths, and malformed files."""

import json
import re

import pytest

from apo_sym.cli.main import main

JSON_FILE = """{"configurations": [
 {"label": "table", "contacts": [{"point": [0, 0], "normal": [0, 1]},
                                 {"point": ["3/5", 0], "normal": [0, 1]}]},
 {"label": "measured", "contacts": [[[0.0, 0.0], [0.0, 1.0]], [[3.0, 1e-12], [0, 1]]]},
 [],
 [[[0, 0], [1, 0]], [[0, 0], [0, 1]], [[0, 0], [-1, -1]]]
]}"""

CSV_FILE = """config,px,py,nx,ny
# a comment
a,0,0,0,1
a,3/5,0,0,1
b,0.0,0,0,1
empty,,,,
b,0.5,0,0,-1
"""


def run(tmp_path, name, text, *args):
    path = tmp_path / name
    path.write_text(text)
    return main(["classify", str(path), *args])


def test_json_file_one_line_per_configuration(tmp_path, capsys):
    assert run(tmp_path, "c.json", JSON_FILE) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == ["table\tA1\texact", "measured\tA1\tnumeric", "2\tS\texact", "3\tE\texact"]


def test_csv_file_with_json_output(tmp_path, capsys):
    assert run(tmp_path, "c.csv", CSV_FILE, "--json") == 0
    out = json.loads(capsys.readouterr().out)
    states = [(c["label"], c["state"], c["exact"]) for c in out["configurations"]]
    assert states == [("a", "A1", True), ("b", "C3", False), ("empty", "S", True)]
    assert out["configurations"][1]["maintained_by_translations"] == [0, 1]
    assert out["tolerance"] == 1e-9


def test_tolerance_option(tmp_path, capsys):
    text = "config,px,py,nx,ny\nt,0,0,0,1\nt,1.0,0,0.001,1\n"
    assert run(tmp_path, "t.csv", text) == 0
    assert capsys.readouterr().out.split() == ["t", "B", "numeric"]
    assert run(tmp_path, "t.csv", text, "--tol", "0.01") == 0
    assert capsys.readouterr().out.split() == ["t", "A1", "numeric"]


def test_format_option_overrides_the_extension(tmp_path, capsys):
    assert run(tmp_path, "c.txt", CSV_FILE, "--format", "csv") == 0
    assert len(capsys.readouterr().out.splitlines()) == 3


def test_example_file_classifies(capsys):
    assert main(["classify", "examples/configurations.json"]) == 0
    out = capsys.readouterr().out
    assert "witness-B1\tB1\texact" in out and "L-part-measured\tA1\tnumeric" in out


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("c.json", '{"configurations": [', r"c.json: line 1 column \d+"),
        ("c.json", '{"configs": []}', '"configurations"'),
        ("c.json", '"x"', "configurations must be a list"),
        ("c.json", '[{"contacts": [], "extra": 1}]', r"configurations\[0\]: expected keys"),
        ("c.json", "[[[[0, 0]]]]", r"contacts\[0\]: expected"),
        ("c.json", '[[{"point": [0, 0]}]]', r'expected keys "point" and "normal"'),
        ("c.json", "[[[[0, 0, 0], [0, 1]]]]", r"contacts\[0\]: expected 3-D .* 3 and 2 coord"),
        ("c.json", '[[[[0, "1/0"], [0, 1]]]]', r"\.point: coordinate is not an exact rational"),
        ("c.json", "[[[[0, true], [0, 1]]]]", r"\.point: expected a number, got true"),
        ("c.json", "[[[[0, NaN], [0, 1]]]]", "NaN is not a coordinate"),
        ("c.json", "[[[[0, 1e400], [0, 1]]]]", r"contacts\[0\]: .*must be finite"),
        ("c.json", "[[[[0, 0], [0, 0]]]]", r"contacts\[0\]: .*normal must be non-zero"),
        ("c.json", "[[[[0, 0], [0, {}]]]]", r"\.normal: expected a number, got dict"),
        ("c.json", "[5]", r"configurations\[0\]: contacts must be a list"),
        ("c.csv", "", "empty file"),
        ("c.csv", "a,b\n", "line 1: expected the header config,px,py,nx,ny"),
        ("c.csv", "config,px,py,nx,ny\na,0,0,0\n", "line 2: expected 5 fields"),
        ("c.csv", "config,px,py,nx,ny\na,0,x,0,1\n", "line 2, field py: not a number: 'x'"),
        ("c.csv", "config,px,py,nx,ny\na,0,,0,1\n", "line 2, field py: empty"),
        ("c.csv", "config,px,py,nx,ny\n,0,0,0,1\n", "line 2, field config: the label is empty"),
        ("c.csv", "config,px,py,nx,ny\na,0,0,0,0\n", "line 2: .*normal must be non-zero"),
        ("c.csv", "config,px,py,nx,ny\na,nan,0,0,1\n", "line 2: .*must be finite"),
        ("c.yaml", "x", r"cannot tell the format; use \.json, \.csv, \.npy, \.parquet or"),
    ],
)
def test_malformed_files_give_one_error_line(tmp_path, capsys, name, text, message):
    assert run(tmp_path, name, text) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("apo-sym classify: error: ")
    assert re.search(message, err), err


def test_binary_and_missing_files(tmp_path, capsys):
    path = tmp_path / "c.csv"
    path.write_bytes(b"\xff\xfe\x00")
    assert main(["classify", str(path)]) == 2
    assert "not UTF-8 text" in capsys.readouterr().err
    assert main(["classify", str(tmp_path / "none.json")]) == 2
    assert "No such file" in capsys.readouterr().err


def test_bad_tolerance_option(tmp_path, capsys):
    assert run(tmp_path, "c.csv", CSV_FILE, "--tol", "-1") == 2
    assert "tol must be finite and in [0, 1)" in capsys.readouterr().err


def test_a_label_with_a_line_break_stays_on_its_line(tmp_path, capsys):
    path = tmp_path / "c.json"
    path.write_text('[{"label": "a\\nb\\tc", "contacts": [[[0, 0], [0, 1]]]}]')
    assert main(["classify", str(path)]) == 0
    assert capsys.readouterr().out == "a\\nb\\tc\tA\texact\n"
