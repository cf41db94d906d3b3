"""``apo-sym transitions``."""

from __future__ import annotations

import json

from apo_sym.cli.main import main


def test_transitions_command_prints_and_exports(capsys, tmp_path):
    assert main(["transitions", "--samples", "0", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[1].startswith("T1     S -> A")
    assert "all valid" in out
    records = json.loads((tmp_path / "transitions.json").read_text())
    assert records[0]["macro"] == "T1"
    assert (tmp_path / "transitions.graphml").exists()
    assert (tmp_path / "transitions.dot").read_text().startswith("digraph transitions {")


def test_transitions_command_rejects_bad_samples(capsys):
    assert main(["transitions", "--samples", "-1"]) == 2
    assert "samples must be a non-negative int" in capsys.readouterr().err
