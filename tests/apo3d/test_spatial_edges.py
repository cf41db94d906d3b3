"""The spatial graph certificate as the planner reads it: edges in the assembly
direction, the outcomes skipped by M4 turned round from the disassembly direction,
and a file that is not a certificate refused."""

from __future__ import annotations

import json

import pytest

from apo_sym.apo3d import (
    SPATIAL_GRAPH_FILE,
    spatial_edges,
    spatial_skipped,
    spatial_skipped_outcome,
)
from apo_sym.errors import InputFileError


def _write(tmp_path, data, name="graph.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return path


def test_skipped_outcomes_are_read_in_the_assembly_direction(tmp_path):
    path = _write(tmp_path, {"transitions": [], "skipped": [
        {"from": "B3", "to": "S", "motion": "T", "kind": "detach", "witness_scene": "B3"},
        {"from": "C2", "to": "A", "motion": "R", "kind": "screw", "witness_scene": "C2"},
    ]})  # fmt: skip
    skipped = spatial_skipped(path)
    assert [(o.source, o.target, o.motion) for o in skipped] == [("S", "B3", "T"), ("A", "C2", "R")]
    assert spatial_skipped_outcome(skipped, "S", "B3", "T").kind == "detach"
    assert spatial_skipped_outcome(skipped, "B3", "S", "T") is None  # the certificate's way
    assert spatial_skipped_outcome(skipped, "S", "B3", "R") is None
    assert spatial_edges(path) == ()


def test_the_committed_certificate_skips_outcomes_that_are_not_edges():
    data = json.loads(SPATIAL_GRAPH_FILE.read_text())
    skipped, edges = spatial_skipped(), spatial_edges()
    assert len(skipped) == len(data["skipped"])
    for raw, o in zip(data["skipped"], skipped, strict=True):
        assert (o.source, o.target) == (raw["to"], raw["from"])
        # the disassembly motion starts on a scene of that state (its witness or "B3/n1")
        assert raw["witness_scene"].partition("/")[0] == raw["from"]
    # an edge witnessed the same way runs from its witness_after state to its scene's
    assert all(t["witness_scene"].partition("/")[0] == t["target"] for t in data["transitions"])
    assert {(e.source, e.target, e.motion) for e in edges}


def test_a_certificate_without_its_skipped_list_is_refused(tmp_path):
    path = _write(tmp_path, {"transitions": []}, "no-skipped.json")
    with pytest.raises(InputFileError, match="not a spatial transition certificate"):
        spatial_skipped(path)


def test_a_rewritten_certificate_is_read_again(tmp_path):
    edge = {"source": "S", "target": "A", "motion": "T", "macro": "T1", "kind": "detach"}
    path = _write(tmp_path, {"transitions": [], "skipped": []}, "changing.json")
    assert spatial_edges(path) == ()
    path.write_text(json.dumps({"transitions": [{**edge, "kept": [0]}], "skipped": []}))
    assert [(e.source, e.target, e.macro) for e in spatial_edges(path)] == [("S", "A", "T1")]
