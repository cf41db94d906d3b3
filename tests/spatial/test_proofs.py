"""Spatial certificates: verification, the standalone checker, tampering."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest

from apo_sym.errors import VerificationError
from apo_sym.spatial import (
    spatial_state,
)
from apo_sym.spatial.proofs import verify_spatial
from apo_sym.spatial.witnesses import (
    min_contacts_lower_bound,
)

from ..support.spatial_cases import COMMITTED, WITNESSES


@pytest.mark.parametrize("name", sorted(WITNESSES))
def test_witness_meets_the_lower_bound(name):
    assert len(WITNESSES[name]) == min_contacts_lower_bound(spatial_state(name).signature)


def test_committed_certificates_verify():
    summary = verify_spatial(COMMITTED)
    assert summary[-1] == "280 candidates: 150 impossible, 35 at infinity, 95 states"


def _checker(directory):
    return subprocess.run(
        [sys.executable, str(COMMITTED / "check_spatial.py"), str(directory)],
        capture_output=True,
        text=True,
        check=False,
    )


def test_standalone_checker_passes_and_catches_tampering(tmp_path):
    ok = _checker(COMMITTED)
    assert ok.returncode == 0, ok.stderr
    assert "95 contact states" in ok.stdout
    for f in ("spatial_lemmas.json", "spatial_partition.json", "spatial_states.json"):
        shutil.copy(COMMITTED / f, tmp_path / f)
    data = json.loads((tmp_path / "spatial_states.json").read_text())
    contact = data["states"][5]["scene"]["contacts"][0]
    contact[1] = [-x for x in contact[1]]  # the normal now points out of the object
    (tmp_path / "spatial_states.json").write_text(json.dumps(data))
    bad = _checker(tmp_path)
    assert bad.returncode == 1 and "FAILED" in bad.stderr
    with pytest.raises(VerificationError):
        verify_spatial(tmp_path)


@pytest.mark.parametrize("new_name", ["E1", "F"])  # the name of another state; a wrong letter
def test_standalone_checker_catches_a_name_that_means_two_states(tmp_path, new_name):
    for f in ("spatial_lemmas.json", "spatial_partition.json", "spatial_states.json"):
        shutil.copy(COMMITTED / f, tmp_path / f)
    states = json.loads((tmp_path / "spatial_states.json").read_text())
    partition = json.loads((tmp_path / "spatial_partition.json").read_text())
    entry = next(e for e in states["states"] if e["name"] == "E4")  # renamed consistently
    entry["name"] = new_name
    for e in partition["candidates"]:
        if e.get("state") == "E4":
            e["state"] = new_name
    (tmp_path / "spatial_states.json").write_text(json.dumps(states))
    (tmp_path / "spatial_partition.json").write_text(json.dumps(partition))
    bad = _checker(tmp_path)
    assert bad.returncode == 1 and "FAILED" in bad.stderr
    with pytest.raises(VerificationError):
        verify_spatial(tmp_path)
