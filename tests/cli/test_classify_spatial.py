"""``apo-sym classify`` on files of spatial configurations: JSON, CSV, .npy, Parquet.

Expected states are always ``spatial.classify``'s, configuration by configuration.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from apo_sym.cli.main import main
from apo_sym.core import file_dimension
from apo_sym.spatial import classify

from ..spatial.test_files import expected, sample
from ..support.paths import ROOT
from ..support.spatial_floats import measured, witnesses


def test_npy_streams_and_agrees_with_spatial_classify(tmp_path, capsys):
    data = sample(300, 4)
    np.save(tmp_path / "c.npy", data)
    assert file_dimension(tmp_path / "c.npy") == 3
    assert main(["classify", str(tmp_path / "c.npy"), "--chunk", "64"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == [f"{k}\t{s}\tnumeric" for k, s in enumerate(expected(data))]
    assert np.isnan(data).all(axis=2).any()  # absent contacts were among them


def test_measured_witnesses_in_a_file_keep_their_states(tmp_path, capsys):
    rng = np.random.default_rng(5)
    wits = witnesses()[::4]
    m = max(len(w) for w in wits)
    data = np.full((len(wits), m, 6), np.nan)
    for k, w in enumerate(wits):
        contacts, _ = measured(w, rng, scale=0.1)
        if contacts:  # the witness of S has none
            data[k, : len(w)] = [[*p, *n] for p, n in contacts]
    np.save(tmp_path / "w.npy", data)
    assert main(["classify", str(tmp_path / "w.npy")]) == 0
    names = [line.split("\t")[1] for line in capsys.readouterr().out.splitlines()]
    assert names == [classify(w).state.name for w in wits]


def test_npy_to_npy_output_is_complete_or_absent(tmp_path, capsys):
    data = sample(500, 3, seed=1)
    np.save(tmp_path / "c.npy", data)
    out = tmp_path / "states.npy"
    args = ["classify", str(tmp_path / "c.npy"), "--chunk", "100", "--out", str(out)]
    assert main(args) == 0
    got = np.load(out)
    assert got.tolist() == expected(data)
    assert capsys.readouterr().out == ""
    # three-letter names fit: the K11 of a fixed frame, from an exact witness
    k11 = next(w for w in witnesses() if classify(w).state.name == "K11")
    one = np.full((1, len(k11), 6), np.nan)
    one[0] = [[*p, *n] for p, n in k11]
    np.save(tmp_path / "k.npy", one)
    assert main(["classify", str(tmp_path / "k.npy"), "--out", str(tmp_path / "k-out.npy")]) == 0
    assert np.load(tmp_path / "k-out.npy").tolist() == ["K11"]
    # a failing run (a bad contact in a late chunk) leaves the previous output untouched
    data[450, 0] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # a zero normal
    np.save(tmp_path / "c.npy", data)
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "configuration 450, contact 0: the normal is zero" in err
    assert len(err.strip().splitlines()) == 1
    assert np.load(out).tolist() == got.tolist()
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "c.npy",
        "k-out.npy",
        "k.npy",
        "states.npy",
    ]


JSON_FILE = {
    "configurations": [
        {
            "label": "box",
            "contacts": [
                {"point": [0, 0, 0], "normal": [0, 0, 1]},
                {"point": [2, 0, 0], "normal": [0, 0, 1]},
                {"point": [0, 2, 0], "normal": [0, 0, 1]},
            ],
        },
        {
            "label": "measured box",
            "contacts": [
                [[0, 0, 0], [0, 0, 1]],
                [[2.0, 0, 0], [1e-9, 0, 1]],
                [[0, 2, 0], [0, 1e-9, 1]],
            ],
        },
        [[["1/3", 0, 0], [1, 0, 0]], [[0, 0, 0], [-1, 0, 0]]],
        {
            "label": "planar pair",
            "contacts": [[[0.0, 0, 0], [0, 1, 0]], [[3, 0, 0], [1e-12, 1, 0]]],
        },
    ]
}


def test_json_spatial_file_exact_and_float(tmp_path, capsys):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(JSON_FILE))
    assert main(["classify", str(path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    box = [((0, 0, 0), (0, 0, 1)), ((2, 0, 0), (0, 0, 1)), ((0, 2, 0), (0, 0, 1))]
    pair = [((0, 0, 0), (0, 1, 0)), ((3, 0, 0), (0, 1, 0))]
    want = [
        ("box", classify(box).state.name, "exact"),
        ("measured box", classify(box).state.name, "numeric"),
        ("2", classify([((1, 0, 0), (1, 0, 0)), ((0, 0, 0), (-1, 0, 0))]).state.name, "exact"),
        ("planar pair", classify(pair).state.name, "numeric"),
    ]
    assert lines == ["\t".join(w) for w in want]
    assert main(["classify", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["configurations"][0]["maintained"] == list(classify(box).maintained)
    assert [c["state"] for c in out["configurations"]] == [w[1] for w in want]


def test_parquet_spatial_file_streams_across_batches(tmp_path, capsys):
    pa = pytest.importorskip("pyarrow")
    pq = pytest.importorskip("pyarrow.parquet")
    data = sample(200, 3, seed=3)
    rows = [
        (f"c{k}", *data[k, j])
        for k in range(len(data))
        for j in range(3)
        if not np.isnan(data[k, j]).any()
    ]
    columns = list(zip(*rows, strict=True))
    header = ["config", "px", "py", "pz", "nx", "ny", "nz"]
    table = pa.table(dict(zip(header, columns, strict=True)))
    pq.write_table(table, tmp_path / "c.parquet", row_group_size=97)
    assert main(["classify", str(tmp_path / "c.parquet"), "--chunk", "32"]) == 0
    lines = capsys.readouterr().out.splitlines()
    present = [k for k in range(len(data)) if not np.isnan(data[k]).all()]
    names = expected(data)
    assert lines == [f"c{k}\t{names[k]}\tnumeric" for k in present]


@pytest.mark.parametrize(
    ("name", "content", "message"),
    [
        ("z.csv", "config,px,py,pz,nx,ny,nz\na,0,0,0,0,0,0\n", r"'a': contact 0: .*normal"),
        ("f.csv", "config,px,py,pz,nx,ny,nz\na,0,0,0,0,1\n", "line 2: expected 7 fields"),
        ("x.csv", "config,px,py,pz,nx,ny,nz\na,0,0,zero,0,0,1\n", "line 2, field pz: not a"),
        ("m.json", "[[[[0, 0, 0], [0, 0, 1]], [[0, 0], [0, 1]]]]", "a 2-D contact in a"),
        ("i.json", "[[[[0, 0, 0], [0, 0, Infinity]]]]", "Infinity"),
        ("h.json", "[[[[0.5, 0, 0], [0, 0, 1]], [[1e400, 0, 0], [0, 0, 1]]]]", "finite"),
    ],
)
def test_bad_spatial_files_give_one_clear_error(tmp_path, capsys, name, content, message):
    (tmp_path / name).write_text(content)
    assert main(["classify", str(tmp_path / name)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert re.search(message, err), err


def test_bad_spatial_npy_gives_one_clear_error(tmp_path, capsys):
    data = sample(10, 2, seed=4, absent=0.0)
    data[3, 1, 2] = np.nan  # NaN in only part of a contact
    np.save(tmp_path / "p.npy", data)
    assert main(["classify", str(tmp_path / "p.npy")]) == 2
    assert "configuration 3, contact 1: a coordinate is NaN" in capsys.readouterr().err
    np.save(tmp_path / "w.npy", np.zeros((3, 2, 5)))
    assert main(["classify", str(tmp_path / "w.npy")]) == 2
    assert "(N, m, 6)" in capsys.readouterr().err


def test_csv_spatial_file_one_line_per_configuration(tmp_path, capsys):
    path = tmp_path / "s.csv"
    path.write_text("config,px,py,pz,nx,ny,nz\nempty,,,,,,\na,0,0,0,0,0,1\na,0,0,1.0,0,0,-1\n")
    assert main(["classify", str(path)]) == 0
    pair = [((0, 0, 0), (0, 0, 1)), ((0, 0, 1.0), (0, 0, -1))]
    assert capsys.readouterr().out.splitlines() == [
        f"empty\t{classify([]).state.name}\texact",
        f"a\t{classify(pair).state.name}\tnumeric",
    ]


def test_the_example_file_gives_the_states_of_spatial_classify(capsys):
    path = ROOT / "examples" / "spatial_configurations.json"
    assert main(["classify", str(path)]) == 0
    lines = capsys.readouterr().out.splitlines()
    configs = json.loads(path.read_text(encoding="utf-8"))["configurations"]
    want = [classify([(c["point"], c["normal"]) for c in x["contacts"]]) for x in configs]
    assert lines == [
        f"{x['label']}\t{w.state.name}\t{'exact' if w.exact else 'numeric'}"
        for x, w in zip(configs, want, strict=True)
    ]
    # the cases: measured data read as the exact configuration it was meant to be
    names = dict(line.split("\t")[:2] for line in lines)
    assert names["box, measured normals"] == names["box on three corners"]
    assert names["witness-K2 in decimetres"] == names["witness-K2"]
