"""Spatial witness scenes: penetration checks, contact kinds, the witness search."""

from __future__ import annotations

import json

import pytest

from apo_sym.errors import VerificationError
from apo_sym.spatial import (
    spatial_state,
)
from apo_sym.spatial.witnesses import (
    SpatialScene,
    build_scene,
    verify_scene,
)

from ..support.spatial_cases import COMMITTED, STATES_JSON


def test_scene_checks_reject_penetration():
    scene = build_scene([((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (1, 0, 0))])
    verify_scene(scene)
    body = scene.environment[0]
    p = body[0]
    bad_body = (p, *((v[0], v[1], p[2] + 1) for v in body[1:]))
    bad = SpatialScene(scene.object_vertices, scene.contacts, (bad_body, *scene.environment[1:]))
    with pytest.raises(VerificationError):
        verify_scene(bad)


def test_scenes_have_all_three_contact_kinds_and_labels_are_checked():
    lines = [((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (1, 0, 0)), ((0, 1, 0), (0, -1, 0))]
    scene = build_scene(lines)
    assert scene.kinds == ("face-vertex", "vertex-face", "edge-edge")
    verify_scene(scene)
    relabelled = SpatialScene(
        scene.object_vertices, scene.contacts, scene.environment, ("face-vertex",) * 3
    )
    with pytest.raises(VerificationError):
        verify_scene(relabelled)
    kinds = {k for e in STATES_JSON["states"] for k in e["scene"]["kinds"]}
    assert kinds == {"face-vertex", "vertex-face", "edge-edge"}


@pytest.mark.slow
def test_the_witness_search_reproduces_the_committed_witnesses():
    from apo_sym.spatial.witnesses import search_infinity_witnesses, search_witnesses

    lines = {
        e["name"]: [(tuple(p), tuple(n)) for p, n in e["lines"]] for e in STATES_JSON["states"]
    }
    found = search_witnesses()
    assert {spatial_state(s).name: w for s, w in found.items()} == lines
    partition = json.loads((COMMITTED / "spatial_partition.json").read_text(encoding="utf-8"))
    rows = {
        tuple(c["signature"][k] for k in ("R", "L", "P", "Lambda")): [
            tuple(int(x) for x in r) for r in c["rows"]
        ]
        for c in partition["candidates"]
        if c["status"] == "contact at infinity"
    }
    assert {tuple(s): r for s, r in search_infinity_witnesses().items()} == rows
