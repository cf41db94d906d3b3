"""``apo-sym transitions``."""

from __future__ import annotations

import json
import re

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


def test_spatial_transitions_command_prints_and_exports(capsys, tmp_path):
    from ..support.spatial_cases import COMMITTED

    cert = COMMITTED / "spatial_transitions.json"
    states = COMMITTED / "spatial_states.json"
    args = ["transitions", "--spatial", "--certificate", str(cert), "--states", str(states)]
    assert main([*args, "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[1].startswith("T1     S -> A")
    assert "spatial edges" in out and "executed; certificate verified" in out
    assert json.loads((tmp_path / "spatial_transitions.json").read_text()) == json.loads(
        cert.read_text()
    )
    dot = (tmp_path / "spatial_transitions.dot").read_text()
    assert dot.startswith("digraph spatial_transitions {") and "cluster_K" in dot


def test_spatial_transitions_command_refuses_a_tampered_certificate(capsys, tmp_path):
    from ..support.spatial_cases import COMMITTED

    data = json.loads((COMMITTED / "spatial_transitions.json").read_text())
    data["transitions"][0]["source"] = "B"
    bad = tmp_path / "t.json"
    bad.write_text(json.dumps(data))
    states = str(COMMITTED / "spatial_states.json")
    assert main(["transitions", "--spatial", "--certificate", str(bad), "--states", states]) == 2
    err = capsys.readouterr().err
    assert "the contacts after the motion are not state B" in err and err.count("\n") == 1


def test_spatial_transitions_command_reports_a_malformed_certificate_in_one_line(capsys, tmp_path):
    from ..support.spatial_cases import COMMITTED

    bad = tmp_path / "t.json"
    bad.write_text('{"transitions": 3}')
    states = str(COMMITTED / "spatial_states.json")
    assert main(["transitions", "--spatial", "--certificate", str(bad), "--states", states]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "'transitions' is not a list of JSON objects" in err
    assert "TypeError" not in err


def test_planar_transitions_refuse_a_certificate(capsys):
    """--certificate and --states are the spatial graph's: without --spatial, one line."""
    for option in ("--certificate", "--states"):
        assert main(["transitions", option, "proofs/spatial/spatial_transitions.json"]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"{option} is read only with --spatial" in err


def test_spatial_transitions_fail_before_the_work(capsys, tmp_path):
    """An unwritable --out, or the planar certificates, fail at once: one line, no table."""
    from ..support.paths import ROOT
    from ..support.spatial_cases import COMMITTED

    blocker = tmp_path / "file"
    blocker.write_text("x")
    spatial = ["--certificate", str(COMMITTED / "spatial_transitions.json")]
    planar_states = ["--states", str(ROOT / "proofs" / "states.json")]
    for extra, message in [
        ([*spatial, "--out", str(blocker / "out")], "cannot write .*: Not a directory"),
        ([*spatial, *planar_states], r"states.json is not a spatial state certificate \(TypeErr"),
    ]:
        assert main(["transitions", "--spatial", *extra]) == 2
        captured = capsys.readouterr()
        assert captured.out == "" and captured.err.count("\n") == 1
        assert re.search(message, captured.err), captured.err
