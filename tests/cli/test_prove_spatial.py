"""`apo-sym prove --spatial` and `apo-sym figures --spatial`."""

from __future__ import annotations

import json
import shutil

import pytest

from apo_sym.errors import VerificationError
from apo_sym.spatial import (
    SPATIAL_STATES,
)

from ..support.spatial_cases import COMMITTED, ROOT


def test_cli_prove_spatial_quick(tmp_path):
    from apo_sym.cli.main import main

    for f in ("spatial_lemmas.json", "spatial_partition.json", "spatial_states.json"):
        shutil.copy(COMMITTED / f, tmp_path / f)
    assert main(["prove", "--spatial", "--quick", "--out", str(tmp_path)]) == 0
    for f in ("spatial_lemmas.json", "spatial_partition.json", "spatial_states.json"):
        assert (tmp_path / f).read_text() == (COMMITTED / f).read_text()
    assert (tmp_path / "REPORT.md").read_text() == (COMMITTED / "REPORT.md").read_text()


@pytest.mark.slow
def test_cli_figures_spatial_regenerates_the_committed_tables(tmp_path):
    from apo_sym.cli.main import main

    assert main(["figures", "--spatial", "--out", str(tmp_path)]) == 0
    for f in ("table1.md", "table1.csv", "table1.tex"):
        assert (tmp_path / f).read_text() == (ROOT / "figures" / "spatial" / f).read_text()
    assert (tmp_path / "states.png").stat().st_size > 10_000
    rows = (tmp_path / "table1.csv").read_text().splitlines()
    assert len(rows) == 1 + len(SPATIAL_STATES)


def test_spatial_table_from_a_tampered_certificate_is_refused(tmp_path):
    from apo_sym.spatial import load_spatial_states

    data = json.loads((COMMITTED / "spatial_states.json").read_text())
    data["states"][3]["signature"]["L"] = 0
    path = tmp_path / "s.json"
    path.write_text(json.dumps(data))
    with pytest.raises(VerificationError):
        load_spatial_states(path)
