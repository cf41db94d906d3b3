"""The success-rate benchmark (benchmarks/physics.py) in its quick mode."""

from __future__ import annotations

import importlib.util
import json
import sys

from ..support.paths import ROOT

_PATH = ROOT / "benchmarks" / "physics.py"
_spec = importlib.util.spec_from_file_location("physics_benchmark", _PATH)
benchmark = importlib.util.module_from_spec(_spec)
sys.modules["physics_benchmark"] = benchmark
_spec.loader.exec_module(benchmark)


def test_quick_mode_rates_one_scene_closed_and_open_loop(capsys):
    (row,) = benchmark.main(["--quick"])
    printed = json.loads(capsys.readouterr().out)
    assert printed["seeds"] == 2 and printed["rows"] == [row]
    assert row["scene"] == "peg_in_slot" and row["nominal"] == "passed"
    assert row["closed"]["runs"] == row["open"]["runs"] == 2
    assert row["closed"]["rate"] == 1.0 >= row["open"]["rate"]
    table = benchmark.rst([row], 2)
    assert "``peg_in_slot``" in table and "2/2" in table


def test_the_recorded_rates_on_the_docs_page_cover_every_example():
    recorded = json.loads((ROOT / "docs" / "data" / "benchmark-physics.json").read_text())
    names = {r["scene"] for r in recorded["rows"]}
    assert names == {p.stem for p in (ROOT / "examples").glob("*.yaml")}
    assert all(r["nominal"] == "passed" for r in recorded["rows"])
    table = (ROOT / "docs" / "data" / "benchmark-physics.inc").read_text()
    assert table == benchmark.rst(recorded["rows"], recorded["seeds"]) + "\n"
