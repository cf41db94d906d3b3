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

_FILES = (
    "spatial_lemmas.json",
    "spatial_partition.json",
    "spatial_states.json",
    "spatial_transitions.json",
    "TRANSITIONS.md",
)


def test_cli_prove_spatial_quick(tmp_path):
    """Quick mode reuses the witnesses and the verified transitions: all byte-identical."""
    from apo_sym.cli.main import main

    for f in _FILES:
        shutil.copy(COMMITTED / f, tmp_path / f)
    assert main(["prove", "--spatial", "--quick", "--out", str(tmp_path)]) == 0
    for f in _FILES:
        assert (tmp_path / f).read_text() == (COMMITTED / f).read_text()
    assert (tmp_path / "REPORT.md").read_text() == (COMMITTED / "REPORT.md").read_text()


def test_cli_prove_spatial_quick_rederives_a_tampered_transition_file(tmp_path, monkeypatch):
    """A transition certificate that does not verify is not reused."""
    from apo_sym.transitions import spatial_certificate

    for f in _FILES:
        shutil.copy(COMMITTED / f, tmp_path / f)
    data = json.loads((tmp_path / "spatial_transitions.json").read_text())
    data["transitions"][0]["target"] = "C"
    (tmp_path / "spatial_transitions.json").write_text(json.dumps(data))
    calls = []
    monkeypatch.setattr(
        spatial_certificate, "_executor", lambda: calls.append(1) or (lambda o: None)
    )
    monkeypatch.setattr(
        "apo_sym.transitions.spatial_graph.spatial_outcomes", lambda name, scene: []
    )
    monkeypatch.setattr(  # the audit of the (empty) graph derived again agrees with it
        "apo_sym.transitions.spatial_audit._translations", lambda name, scene: ()
    )
    spatial_certificate.run_spatial_transitions(tmp_path, quick=True)
    assert calls == [1]  # derived again, not reused


def test_cli_prove_spatial_quick_does_not_reuse_a_certificate_missing_an_edge(
    tmp_path, monkeypatch
):
    """A dropped edge (its counts edited to match) fails the audit: derived again."""
    from apo_sym.transitions import spatial_certificate

    for f in _FILES:
        shutil.copy(COMMITTED / f, tmp_path / f)
    data = json.loads((tmp_path / "spatial_transitions.json").read_text())
    gone = next(t for t in data["transitions"] if t["kind"] == "detach" and t["kept"])
    data["transitions"].remove(gone)
    for k in ("derived", "executed", "sweep certified"):
        data["counts"]["detach"][k] -= gone["motions"]
    (tmp_path / "spatial_transitions.json").write_text(json.dumps(data))

    def derive(*args, **kwargs):
        raise RuntimeError("derived again")

    monkeypatch.setattr(spatial_certificate, "_executor", derive)
    with pytest.raises(RuntimeError, match="derived again"):
        spatial_certificate.run_spatial_transitions(tmp_path, quick=True)


def test_cli_prove_spatial_quick_rewrites_a_stale_page(tmp_path):
    """The page a quick run leaves is the reused certificate's, not the one it found."""
    from apo_sym.transitions import spatial_certificate

    for f in _FILES:
        shutil.copy(COMMITTED / f, tmp_path / f)
    (tmp_path / "TRANSITIONS.md").write_text("| T8 | C → D | an edge the certificate lacks |\n")
    spatial_certificate.run_spatial_transitions(tmp_path, quick=True)
    assert (tmp_path / "TRANSITIONS.md").read_text() == (COMMITTED / "TRANSITIONS.md").read_text()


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


def test_cli_prove_spatial_quick_says_when_it_has_nothing_to_reuse(tmp_path, monkeypatch, capsys):
    """--quick on an empty --out derives everything: it says so before the long run."""
    from apo_sym.cli.main import main
    from apo_sym.spatial import proofs
    from apo_sym.transitions import spatial_certificate

    monkeypatch.setattr(proofs, "run_spatial_proofs", lambda *a, **k: iter(["states (stub)"]))
    monkeypatch.setattr(
        spatial_certificate, "run_spatial_transitions", lambda *a, **k: iter(["edges (stub)"])
    )
    assert main(["prove", "--spatial", "--quick", "--out", str(tmp_path / "empty")]) == 0
    err = capsys.readouterr().err
    assert "no spatial_states.json" in err and "in full" in err


@pytest.mark.parametrize(
    ("argv", "name"),
    [(["--spatial", "--quick"], "spatial_transitions.json"), (["--quick"], "REPORT.md")],
)
def test_prove_refuses_an_output_place_that_is_a_directory_before_any_work(
    tmp_path, capsys, argv, name
):
    from apo_sym.cli.main import main

    (tmp_path / name).mkdir()
    assert main(["prove", *argv, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"apo-sym prove: error: cannot write {tmp_path / name}: it is not a "
                   "regular file; nothing was run"]  # fmt: skip
    assert [p.name for p in tmp_path.iterdir()] == [name]
