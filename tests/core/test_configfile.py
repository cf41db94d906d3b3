"""Configuration files in the library: the readers (apo_sym.core.configfile) and
classify_file / classify_chunks (apo_sym.core.fileclassification)."""

import json
from fractions import Fraction

import numpy as np
import pytest

from apo_sym import classify_batch
from apo_sym.cli.main import main
from apo_sym.core import (
    CONFIGURATION_READERS,
    STREAM_READERS,
    Configuration,
    Contact,
    State,
    classify_chunks,
    classify_file,
    file_dimension,
    file_format,
    read_configurations,
    read_spatial_configurations,
    stream_configurations,
)
from apo_sym.errors import InputFileError, InvalidInputError

JSON_FILE = """{"configurations": [
 {"label": "table", "contacts": [{"point": [0, 0], "normal": [0, 1]},
                                 {"point": ["3/5", 0], "normal": [0, 1]}]},
 {"label": "measured", "contacts": [[[0.0, 0.0], [0.0, 1.0]], [[3.0, 1e-12], [0, 1]]]},
 [],
 [[[0, 0], [1, 0]], [[0, 0], [0, 1]], [[0, 0], [-1, -1]]]
]}"""

CSV_FILE = "config,px,py,nx,ny\na,0,0,0,1\na,3/5,0,0,1\nb,0.0,0,0,1\nempty,,,,\nb,0.5,0,0,-1\n"


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def sample(count, m, seed=0):
    rng = np.random.default_rng(seed)
    data = np.empty((count, m, 4))
    data[..., :2] = rng.integers(-3, 4, size=(count, m, 2)) / 2.0
    data[..., 2:] = rng.integers(-1, 2, size=(count, m, 2))
    data[(data[..., 2:] == 0).all(axis=2), 3] = 1.0
    data[rng.random(size=(count, m)) < 0.2] = np.nan
    return data


def write_parquet(path, data):
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    rows = [
        (f"c{k}", *data[k, j])
        for k in range(len(data))
        for j in range(data.shape[1])
        if not np.isnan(data[k, j]).any()
    ]
    columns = list(zip(*rows, strict=True))
    table = pa.table(dict(zip(["config", "px", "py", "nx", "ny"], columns, strict=True)))
    pq.write_table(table, path, row_group_size=97)


# --- reading ----------------------------------------------------------------------------


def test_read_json_keeps_exact_coordinates_exact(tmp_path):
    configs = read_configurations(write(tmp_path, "c.json", JSON_FILE))
    assert [c.label for c in configs] == ["table", "measured", "2", "3"]
    assert [c.exact for c in configs] == [True, False, True, True]
    assert configs[0].contacts[1] == Contact((Fraction(3, 5), 0), (0, 1))
    assert configs[1].where.endswith("c.json: configurations[1]")


def test_read_csv_groups_lines_by_label(tmp_path):
    configs = read_configurations(write(tmp_path, "c.csv", CSV_FILE))
    assert [(c.label, len(c.contacts), c.exact) for c in configs] == [
        ("a", 2, True),
        ("b", 2, False),
        ("empty", 0, True),
    ]
    assert isinstance(configs[0], Configuration)
    assert configs[1].where.endswith("c.csv: line 4")


def test_format_by_extension_or_named(tmp_path):
    assert file_format(tmp_path / "x.JSON") == "json"
    assert file_format(tmp_path / "x.txt", "csv") == "csv"
    assert len(read_configurations(write(tmp_path, "c.txt", CSV_FILE), "csv")) == 3
    with pytest.raises(
        InputFileError, match=r"cannot tell the format; use \.json, \.csv, \.npy, \.parquet or"
    ):
        read_configurations(write(tmp_path, "c.yaml", "x"))
    with pytest.raises(InputFileError, match=r"\.npy is a streamed format"):
        read_configurations(write(tmp_path, "c.npy", "x"))


def test_read_spatial_configurations(tmp_path):
    cube = [[[0, 0, 0], [0, 0, 1]], [[1, 0, "1/2"], [0, 0, 1]]]
    path = write(tmp_path, "s.json", json.dumps([{"label": "cube", "contacts": cube}]))
    assert read_spatial_configurations(path) == [
        ("cube", [((0, 0, 0), (0, 0, 1)), ((1, 0, Fraction(1, 2)), (0, 0, 1))])
    ]
    assert read_spatial_configurations(write(tmp_path, "p.json", JSON_FILE)) is None
    assert read_spatial_configurations(write(tmp_path, "bad.json", "[[")) is None
    with pytest.raises(InputFileError, match=r"contacts\[0\]: expected 3-D point and normal"):
        read_spatial_configurations(write(tmp_path, "w.json", "[[[[0, 0, 0], [0, 1, 0, 1]]]]"))
    mixed = "[[[[0, 0, 0], [0, 0, 1]]], [[[1, 0], [0, 1]]]]"
    with pytest.raises(
        InputFileError, match=r"\[1\]\.contacts\[0\]: a 2-D contact in a file of 3-D"
    ):
        read_spatial_configurations(write(tmp_path, "m.json", mixed))


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [  # 3-D files with a mistake: the error is the spatial reader's, about the mistake
        ("a.json", '[[[["1/0", 0, 0], [0, 0, 1]]]]', r"\.point: .*not an exact rational .*'1/0'"),
        ("b.json", "[[[[0, 0, 0], [0, 0, 1]], [[1, 0], [0, 1]]]]", "a 2-D contact in a file of"),
        ("c.csv", "config,px,py,pz,nz,ny,nx\n", r"header config,px,py,nx,ny \(or, spatial, con"),
    ],
)
def test_spatial_files_with_a_mistake_name_it(tmp_path, name, text, message):
    path = write(tmp_path, name, text)
    with pytest.raises(InputFileError, match=message):
        if file_dimension(path) == 3:
            read_spatial_configurations(path)
        else:
            read_configurations(path)


def test_read_spatial_csv(tmp_path):
    text = "# cmm\nconfig,px,py,pz,nx,ny,nz\nb,0,0,1/2,0,0,1\nnone,,,,,,\nb,0.5,0,0,0,0,-1\n"
    assert read_spatial_configurations(write(tmp_path, "s.csv", text)) == [
        ("b", [((0, 0, Fraction(1, 2)), (0, 0, 1)), ((0.5, 0, 0), (0, 0, -1))]),
        ("none", []),
    ]
    assert read_spatial_configurations(write(tmp_path, "p.csv", "config,px,py,nx,ny\n")) is None
    with pytest.raises(InputFileError, match="line 2, field nz: empty"):
        read_spatial_configurations(
            write(tmp_path, "e.csv", "config,px,py,pz,nx,ny,nz\nb,0,0,0,0,0,\n")
        )


def test_file_dimension_by_content(tmp_path):
    np.save(tmp_path / "s.npy", np.tile([0.0, 0, 0, 0, 0, 1], (2, 1, 1)))
    np.save(tmp_path / "p.npy", np.tile([0.0, 0, 0, 1], (2, 1, 1)))
    spatial_json = json.dumps([[[[0, 0, 0], [0, 0, 1]]]])
    assert file_dimension(tmp_path / "s.npy") == 3
    assert file_dimension(tmp_path / "p.npy") == 2
    assert file_dimension(write(tmp_path, "s.json", spatial_json)) == 3
    assert file_dimension(write(tmp_path, "x.txt", spatial_json), "json") == 3
    assert file_dimension(write(tmp_path, "p.json", JSON_FILE)) == 2
    assert file_dimension(write(tmp_path, "s.csv", "config,px,py,pz,nx,ny,nz\n")) == 3
    assert file_dimension(write(tmp_path, "bad.npy", "junk")) == 2  # its reader says why
    assert file_dimension(tmp_path / "missing.csv") == 2
    stream = stream_configurations(tmp_path / "s.npy")
    assert stream.dimension == 3
    assert [c.points.shape for c in stream] == [(2, 1, 3)]


def test_stream_configurations_chunks_and_total(tmp_path):
    data = sample(250, 3)
    np.save(tmp_path / "c.npy", data)
    stream = stream_configurations(tmp_path / "c.npy", chunk=100)
    assert stream.total == 250
    chunks = list(stream)
    assert [len(c.labels) for c in chunks] == [100, 100, 50]
    assert list(chunks[2].labels) == list(range(200, 250))
    assert np.array_equal(chunks[1].points, data[100:200, :, :2], equal_nan=True)
    with pytest.raises(InvalidInputError, match="chunk must be a positive number"):
        stream_configurations(tmp_path / "c.npy", chunk=0)
    with pytest.raises(InputFileError, match="'json' is not a streamed format"):
        stream_configurations(write(tmp_path, "c.json", JSON_FILE))


# --- classify_file on every format --------------------------------------------------------


def test_classify_file_json(tmp_path):
    result = classify_file(write(tmp_path, "c.json", JSON_FILE))
    assert [(c.label, c.name, c.exact) for c in result] == [
        ("table", "A1", True),
        ("measured", "A1", False),
        ("2", "S", True),
        ("3", "E", True),
    ]
    assert result[0].state is State.A1 and result[0].n_contacts == 2
    assert len(result) == 4 and result.tol == 1e-9


def test_classify_file_csv_is_the_cli_json(tmp_path, capsys):
    path = write(tmp_path, "c.csv", CSV_FILE)
    result = classify_file(path)
    assert [(c.label, c.name, c.exact) for c in result] == [
        ("a", "A1", True),
        ("b", "C3", False),
        ("empty", "S", True),
    ]
    assert result[1].maintained_by_translations == (0, 1)
    assert main(["classify", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == result.as_dict()


def test_classify_file_tolerance(tmp_path):
    path = write(tmp_path, "t.csv", "config,px,py,nx,ny\nt,0,0,0,1\nt,1.0,0,0.001,1\n")
    assert classify_file(path)[0].name == "B"
    assert classify_file(path, tol=0.01)[0].name == "A1"
    with pytest.raises(InvalidInputError, match=r"tol must be finite and in \[0, 1\)"):
        classify_file(path, tol=-1)


def test_classify_file_npy_agrees_with_classify_batch(tmp_path):
    data = sample(300, 4, seed=1)
    np.save(tmp_path / "c.npy", data)
    result = classify_file(tmp_path / "c.npy", chunk=64)
    expected = classify_batch(data[..., :2], data[..., 2:])
    assert [c.name for c in result] == list(expected)
    assert [c.label for c in result] == [str(k) for k in range(300)]
    assert not any(c.exact for c in result)
    present = (~np.isnan(data).all(axis=2)).sum(axis=1)
    assert [c.n_contacts for c in result] == present.tolist()


def test_classify_file_parquet(tmp_path):
    data = sample(200, 3, seed=2)
    write_parquet(tmp_path / "c.parquet", data)
    result = classify_file(tmp_path / "c.parquet", chunk=32)
    present = [k for k in range(len(data)) if not np.isnan(data[k]).all()]
    expected = classify_batch(data[..., :2], data[..., 2:])
    assert [(c.label, c.name) for c in result] == [(f"c{k}", expected[k]) for k in present]


def test_classify_chunks_streams_the_names(tmp_path):
    data = sample(500, 3, seed=3)
    np.save(tmp_path / "c.npy", data)
    stream = classify_chunks(tmp_path / "c.npy", chunk=128, workers=2)
    assert stream.total == 500
    chunks = list(stream)
    assert [len(c.names) for c in chunks] == [128, 128, 128, 116]
    names = np.concatenate([c.names for c in chunks])
    assert np.array_equal(names, classify_batch(data[..., :2], data[..., 2:]))


# --- the errors are the command line's ----------------------------------------------------


@pytest.mark.parametrize(
    ("name", "text"),
    [
        ("c.json", '{"configurations": ['),
        ("c.json", "[[[[0, true], [0, 1]]]]"),
        ("c.json", "[[[[0, 0], [0, 0]]]]"),
        ("c.json", "[[[[" + "1" * 400 + ", 0], [0, 1]], [[0.5, 0], [0, 1]]]]"),
        ("c.csv", "config,px,py,nx,ny\na,0,x,0,1\n"),
        ("c.yaml", "x"),
    ],
)
def test_library_errors_are_the_cli_error_lines(tmp_path, capsys, name, text):
    path = write(tmp_path, name, text)
    with pytest.raises(InputFileError) as info:
        classify_file(path)
    assert main(["classify", str(path)]) == 2
    assert capsys.readouterr().err == f"apo-sym classify: error: {info.value}\n"


def test_streamed_errors_are_the_cli_error_lines(tmp_path, capsys):
    np.save(tmp_path / "w.npy", np.zeros((3, 2, 3)))
    with pytest.raises(InputFileError) as info:
        classify_file(tmp_path / "w.npy")
    assert main(["classify", str(tmp_path / "w.npy")]) == 2
    assert capsys.readouterr().err == f"apo-sym classify: error: {info.value}\n"


# --- a new format is one entry -----------------------------------------------------------


def read_tsv(text, path):
    """A tab-separated variant of the CSV format: one registry entry."""
    return CONFIGURATION_READERS["csv"](text.replace("\t", ","), path)


def test_registry_names_are_the_cli_choices(capsys):
    assert list(CONFIGURATION_READERS) == ["json", "csv"]
    assert list(STREAM_READERS) == ["npy", "parquet"]
    with pytest.raises(SystemExit):
        main(["classify", "-h"])
    assert "--format {json,csv,npy,parquet}" in capsys.readouterr().out


def test_a_new_format_is_one_entry(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(CONFIGURATION_READERS, "tsv", read_tsv)
    path = write(tmp_path, "c.tsv", CSV_FILE.replace(",", "\t"))
    assert [c.name for c in classify_file(path)] == ["A1", "C3", "S"]
    assert main(["classify", str(path)]) == 0
    assert capsys.readouterr().out.splitlines()[1] == "b\tC3\tnumeric"
    assert main(["classify", str(write(tmp_path, "c.txt", "x")), "--format", "tsv"]) == 2
    assert "expected the header" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["classify", "-h"])
    assert "--format {json,csv,tsv,npy,parquet}" in capsys.readouterr().out
    known = r"use \.json, \.csv, \.tsv, \.npy, \.parquet or --format"
    with pytest.raises(InputFileError, match=known):
        read_configurations(write(tmp_path, "c.yaml", "x"))


def test_a_parquet_column_name_that_is_not_utf8_is_one_input_error(tmp_path):
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    table = pa.table({"config": ["a"], "px": [0.0], "py": [0.0], "nx": [0.0], "ny": [1.0]})
    pq.write_table(table, tmp_path / "ok.parquet")
    raw = (tmp_path / "ok.parquet").read_bytes()
    (tmp_path / "bad.parquet").write_bytes(raw.replace(b"px", b"\xffx"))
    with pytest.raises(InputFileError, match=r"bad\.parquet: not a readable Parquet file"):
        list(stream_configurations(tmp_path / "bad.parquet"))


@pytest.mark.parametrize("shape", ["(3, -2, 4)", "(-1,)"])
def test_an_npy_header_with_a_negative_dimension_is_one_input_error(tmp_path, shape):
    np.save(tmp_path / "c.npy", np.zeros((3, 2, 4)))
    raw = (tmp_path / "c.npy").read_bytes()
    (tmp_path / "bad.npy").write_bytes(raw.replace(b"(3, 2, 4)", shape.encode().ljust(9)))
    with pytest.raises(InputFileError, match="a negative dimension"):
        list(stream_configurations(tmp_path / "bad.npy"))
    assert main(["classify", str(tmp_path / "bad.npy")]) == 2
