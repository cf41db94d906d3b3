"""apo-sym prove: the certificates, their verification, the report, the proof scripts."""

from __future__ import annotations

import json
import runpy
import shutil
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

from apo_sym import STATE_TABLE, State, VerificationError, classify
from apo_sym.cli import prove
from apo_sym.cli.main import main
from apo_sym.exact import parse_rational, rational_str
from apo_sym.proofs.certificates import (
    CERTIFICATE_FILES,
    read_json,
    verify_certificates,
    verify_corroboration,
)
from apo_sym.proofs.report import render_report

from ..support.paths import ROOT

PROOFS = ROOT / "proofs"


@pytest.fixture(scope="module")
def quick_dir(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("prove") / "certs"
    assert main(["prove", "--out", str(out), "--quick"]) == 0
    return out


@pytest.fixture
def tampered(quick_dir, tmp_path) -> Path:
    out = tmp_path / "certs"
    shutil.copytree(quick_dir, out)
    return out


def _edit(path: Path, change) -> None:
    data = json.loads(path.read_text(encoding="utf-8"))
    change(data)
    path.write_text(json.dumps(data), encoding="utf-8")


def test_quick_run_writes_every_certificate_and_the_report(quick_dir, capsys):
    names = sorted(p.name for p in quick_dir.iterdir())
    assert names == sorted([*CERTIFICATE_FILES, "REPORT.md", "TRANSITIONS.md", "transitions.json"])
    assert "Not run (quick mode)" in (quick_dir / "REPORT.md").read_text(encoding="utf-8")


def test_summary_names_each_step(tmp_path, capsys):
    assert main(["prove", "--out", str(tmp_path), "--quick"]) == 0
    out = capsys.readouterr().out
    assert "34 candidates, 12 impossible, 22 realisable, 4 at infinity, 18 contact states" in out
    assert out.strip().splitlines()[-1] == f"all certificates in {tmp_path} verified"


def test_states_json_format(quick_dir):
    states = read_json(quick_dir / "states.json")
    assert [e["name"] for e in states] == [s.value for s in State]
    for state, e in zip(State, states, strict=True):
        info = STATE_TABLE[state]
        assert set(e) == {
            "name",
            "rank",
            "astar_face_dims",
            "t_face_dims",
            "min_contacts",
            "witness",
        }
        assert (e["rank"], e["astar_face_dims"], e["t_face_dims"]) == (
            info.rank,
            list(info.astar_face_dims),
            list(info.t_face_dims),
        )
        assert isinstance(e["min_contacts"], int) and len(e["witness"]) == e["min_contacts"]
        for contact in e["witness"]:
            assert len(contact) == 4
            assert all(rational_str(parse_rational(x)) == x for x in contact)
        contacts = [
            ((Fraction(a), Fraction(b)), (Fraction(c), Fraction(d))) for a, b, c, d in e["witness"]
        ]
        assert classify(contacts).state is state


@pytest.mark.parametrize("name", CERTIFICATE_FILES)
def test_checked_in_certificates_equal_a_regeneration(quick_dir, name):
    """Quick and full runs write identical theorem certificates; the full run adds the census."""
    assert (PROOFS / name).read_bytes() == (quick_dir / name).read_bytes()


@pytest.mark.parametrize("name", ["transitions.json", "TRANSITIONS.md"])
def test_checked_in_transitions_equal_a_regeneration(quick_dir, name):
    assert (PROOFS / name).read_bytes() == (quick_dir / name).read_bytes()


def test_transitions_json_format(quick_dir):
    edges = read_json(quick_dir / "transitions.json")
    assert edges and {e["motion"] for e in edges} == {"T", "R"}
    for e in edges:
        assert {"source", "target", "motion", "macro", "witness"} <= set(e)
        assert State(e["source"]) is not State.F and State(e["target"]) is not State.F
        contacts = [
            ((parse_rational(a), parse_rational(b)), (parse_rational(c), parse_rational(d)))
            for a, b, c, d in e["witness"]
        ]
        assert classify(contacts).name == e["target"]  # the assembly edge's end state


def test_checked_in_report_is_rendered_from_the_checked_in_certificates():
    report = render_report(
        read_json(PROOFS / "theorem_a.json"),
        read_json(PROOFS / "theorem_b.json"),
        read_json(PROOFS / "theorem_c.json"),
        read_json(PROOFS / "corroboration.json"),
    )
    assert (PROOFS / "REPORT.md").read_text(encoding="utf-8") == report


def test_checked_in_census_is_consistent_with_the_theorems():
    cert = read_json(PROOFS / "corroboration.json")
    verify_corroboration(cert)
    assert cert["max_rows"] == prove.CENSUS_MAX_ROWS


def test_full_run_writes_and_verifies_the_census(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(prove, "CENSUS_MAX_ROWS", 2)
    # z3 on the proof objects is covered by the standalone-checker test; here the census
    assert main(["prove", "--out", str(tmp_path), "--no-smt"]) == 0
    out = capsys.readouterr()
    assert "not run in z3" in out.out
    cert = read_json(tmp_path / "corroboration.json")
    assert cert["max_rows"] == 2 and cert["fewest_contacts"]["B"] == 2
    assert "census: " in out.err  # progress on stderr
    assert "exhaustive census" in (tmp_path / "REPORT.md").read_text(encoding="utf-8")
    # a later quick run must not leave the stale census behind
    assert main(["prove", "--out", str(tmp_path), "--quick"]) == 0
    assert not (tmp_path / "corroboration.json").exists()


def test_census_verification_rejects_a_state_below_its_bound(tmp_path, monkeypatch):
    cert = read_json(PROOFS / "corroboration.json")
    cert["fewest_contacts"]["F"] = 3
    with pytest.raises(VerificationError, match="F seen with 3 rows, bound 4"):
        verify_corroboration(cert)
    cert = read_json(PROOFS / "corroboration.json")
    cert["row_sets_per_invariant"][3]["all_rows"] += 1  # [1, 0, 1, 1] is ruled out by lemma c
    cert["configurations"] += 1
    with pytest.raises(VerificationError, match="impossible candidate was realised"):
        verify_corroboration(cert)


def test_extra_step_runs_in_order(tmp_path, monkeypatch):
    seen = []

    def extra(ctx: prove.ProveContext) -> str:
        seen.append(sorted(p.name for p in ctx.out_dir.iterdir()))
        return "extra done"

    steps = [*prove.STEPS[:-3], prove.Step("extra", extra), *prove.STEPS[-3:]]
    monkeypatch.setattr(prove, "STEPS", steps)
    assert main(["prove", "--out", str(tmp_path), "--quick"]) == 0
    assert seen == [sorted([*CERTIFICATE_FILES, "TRANSITIONS.md", "transitions.json"])]


def test_verification_rejects_a_wrong_witness(tampered):
    # E's witness replaced by three equal contacts, which is state A
    _edit(tampered / "states.json", lambda d: d[3].update(witness=[["0", "0", "0", "1"]] * 3))
    with pytest.raises(VerificationError, match="state E: witness faces"):
        verify_certificates(tampered)


def test_verification_rejects_wrong_min_contacts(tampered):
    _edit(tampered / "states.json", lambda d: d[10].update(min_contacts=3))
    with pytest.raises(VerificationError, match="state F: min_contacts"):
        verify_certificates(tampered)


def test_verification_rejects_an_inexact_witness(tampered):
    _edit(
        tampered / "theorem_c.json", lambda d: d["states"][2]["witness"][0].__setitem__(0, "0.5e1")
    )
    with pytest.raises(VerificationError, match="not a list of exact rational strings"):
        verify_certificates(tampered)


def test_verification_rejects_a_wrong_lemma(tampered):
    _edit(tampered / "theorem_b.json", lambda d: d["candidates"][3].update(lemmas=["b"]))
    with pytest.raises(VerificationError, match=r"candidate \[1, 0, 1, 1\]: lemma labels"):
        verify_certificates(tampered)


def test_verification_rejects_an_unsupported_exclusion(tampered):
    def drop_infinity(data):
        entry = data["candidates"][1]  # [1, 0, 0, 0]: A* = {ω ≥ 0}
        entry["status"] = "contact state"

    _edit(tampered / "theorem_b.json", drop_infinity)
    with pytest.raises(VerificationError, match="exclusion status"):
        verify_certificates(tampered)


def test_verification_rejects_a_wrong_type_witness(tampered):
    _edit(tampered / "theorem_a.json", lambda d: d["types"]["2"][1].update(witness_rows=[]))
    with pytest.raises(VerificationError, match=r"R\^2 type A: witness has another type"):
        verify_certificates(tampered)


def test_verification_rejects_missing_and_malformed_files(tampered):
    (tampered / "theorem_c.json").write_text("{not json", encoding="utf-8")
    with pytest.raises(VerificationError, match=r"theorem_c\.json is not valid JSON"):
        verify_certificates(tampered)
    (tampered / "theorem_a.json").unlink()
    with pytest.raises(VerificationError, match=r"theorem_a\.json is missing"):
        verify_certificates(tampered)


def test_verification_rejects_a_malformed_structure(tampered):
    _edit(tampered / "theorem_a.json", lambda d: d.pop("types"))
    with pytest.raises(VerificationError, match=r"theorem_a\.json: malformed certificate"):
        verify_certificates(tampered)


def test_failed_check_exits_non_zero(tmp_path, monkeypatch, capsys):
    from apo_sym.proofs import certificates

    real = certificates.states_certificate

    def broken(witnesses):
        data = real(witnesses)
        data[0]["min_contacts"] = 1
        return data

    monkeypatch.setattr(certificates, "states_certificate", broken)
    assert main(["prove", "--out", str(tmp_path), "--quick"]) == 2
    assert "apo-sym prove: error: states.json, state S: min_contacts" in capsys.readouterr().err


def test_out_that_is_a_file_exits_non_zero(tmp_path, capsys):
    target = tmp_path / "file"
    target.write_text("x", encoding="utf-8")
    assert main(["prove", "--out", str(target), "--quick"]) == 2
    assert "apo-sym prove: error:" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("script", "files"),
    [
        ("theorem_a_cone_types.py", ["theorem_a.json"]),
        ("theorem_b_states.py", ["theorem_b.json"]),
        ("theorem_c_min_contacts.py", ["theorem_c.json", "states.json"]),
    ],
)
def test_proof_scripts_regenerate_their_certificates(tmp_path, capsys, script, files):
    script_main = runpy.run_path(str(PROOFS / script))["main"]
    assert script_main(["--out", str(tmp_path)]) == 0
    assert "verified" in capsys.readouterr().out
    for name in files:
        assert (tmp_path / name).read_bytes() == (PROOFS / name).read_bytes()


def test_proof_script_runs_as_a_program(tmp_path):
    run = subprocess.run(
        [sys.executable, str(PROOFS / "theorem_a_cone_types.py"), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=True,
    )
    assert "R^2: 6 cone types: S A C B D E" in run.stdout


def test_certificates_refuse_a_search_that_found_no_witness():
    from apo_sym.proofs.certificates import states_certificate, theorem_b_certificate
    from apo_sym.proofs.enumeration import pair_witnesses

    by_inv, by_state = pair_witnesses()
    del by_state[State.F]
    with pytest.raises(VerificationError, match="found no configuration for F"):
        states_certificate(by_state)
    first = next(iter(by_inv))
    del by_inv[first]
    with pytest.raises(VerificationError, match=r"no configuration for candidate \[0, 0, 0, 0\]"):
        theorem_b_certificate(by_inv, pair_witnesses()[1])
