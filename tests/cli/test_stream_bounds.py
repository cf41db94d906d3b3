"""Streamed files take any positive --chunk: a huge one is bounded, not an OverflowError."""

from __future__ import annotations

import pytest

from apo_sym.cli.main import main

pa = pytest.importorskip("pyarrow")
pq = pytest.importorskip("pyarrow.parquet")


@pytest.mark.parametrize("spatial", [False, True])
def test_a_huge_chunk_streams_a_parquet_file(tmp_path, capsys, spatial):
    columns = {"config": [0, 0, 1], "px": [0.0, 1.0, 0.0], "py": [0.0, 0.0, 0.0]}
    columns |= {"pz": [0.0] * 3} if spatial else {}
    columns |= {"nx": [0.0] * 3, "ny": [0.0 if spatial else 1.0] * 3}
    columns |= {"nz": [1.0] * 3} if spatial else {}
    path = tmp_path / "c.parquet"
    pq.write_table(pa.table(columns), path)
    assert main(["classify", str(path), "--chunk", str(10**30), "--tol", "0"]) == 0
    lines = capsys.readouterr().out.split("\n")
    assert lines[0].split("\t")[:2] == ["0", "A1"] and lines[1].split("\t")[:2] == ["1", "A"]
