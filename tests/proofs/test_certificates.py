"""The proof objects, the standalone checker, and tampered certificates (both checkers fail).

The committed certificates in ``proofs/`` pass the built-in verifier and the
standalone ``proofs/check_certificates.py`` (which imports no apo_sym code); every
tampering below — a witness coordinate, a claimed face set, a lemma, a minimum, a
proof object — makes both fail.
"""

from __future__ import annotations

import importlib.util
import json
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from apo_sym import VerificationError
from apo_sym.core.decision import decide_rows
from apo_sym.errors import InvalidContactError
from apo_sym.proofs import lemmas
from apo_sym.proofs.certificates import verify_certificates

from ..support.paths import ROOT

PROOFS = ROOT / "proofs"
CHECKER = PROOFS / "check_certificates.py"
FILES = ("theorem_a.json", "theorem_b.json", "theorem_c.json", "states.json", "transitions.json")

# the checker as a module, to check transitions.json alone (the whole run takes seconds)
_spec = importlib.util.spec_from_file_location("check_certificates", CHECKER)
standalone = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(standalone)


def _checker(directory: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(CHECKER), str(directory), *extra],
        capture_output=True,
        text=True,
        check=False,
    )


@pytest.fixture
def certs(tmp_path) -> Path:
    for name in FILES:
        shutil.copy(PROOFS / name, tmp_path / name)
    return tmp_path


def _edit(path: Path, change: Callable) -> None:
    data = json.loads(path.read_text(encoding="utf-8"))
    change(data)
    path.write_text(json.dumps(data), encoding="utf-8")


def _candidate(data, invariants):
    return next(e for e in data["candidates"] if e["invariants"] == invariants)


def _state(entries, name):
    return next(e for e in entries if e["name"] == name)


def _set_b_lemma(d):
    d["statements"]["b"] = "(>= lN l)"  # wrong: C1 has lN = 1 < l = 2


def _drop_proof_object(d):
    d["proof_objects"]["c"].pop(5)


def _flip_digest(d):
    line = d["proof_objects"]["a"][0]
    d["proof_objects"]["a"][0] = line[:-1] + ("0" if line[-1] != "0" else "1")


def _wrong_witness_coordinate(d):
    _state(d, "B1")["witness"][2][1] = "-2"  # moves the third contact: B1 becomes E3


def _wrong_theorem_c_coordinate(d):
    _state(d["states"], "D1")["witness"][3][3] = "1"


def _wrong_contact_witness(d):
    _candidate(d, [3, 0, 2, 0])["contact_witness"][0][0] = "1"  # same state, another witness


def _wrong_face_set(d):
    _candidate(d, [2, 0, 2, 0])["astar_face_dims"] = [0, 1, 2]


def _wrong_state_faces(d):
    _state(d, "C3")["t_face_dims"] = [0, 1]


def _wrong_lemma_label(d):
    _candidate(d, [1, 0, 1, 1])["lemmas"] = ["b"]


def _wrong_minimum(d):
    _state(d["states"], "F")["lower_bound"] = 3


def _wrong_min_contacts(d):
    _state(d, "E3")["min_contacts"] = 4


def _no_exclusion(d):
    _candidate(d, [2, 1, 1, 0])["status"] = "contact state"


def _wrong_minc(d):
    d["statement"] = "(>= m r)"


TAMPERINGS = {
    "witness coordinate (states.json)": ("states.json", _wrong_witness_coordinate),
    "witness coordinate (theorem_c.json)": ("theorem_c.json", _wrong_theorem_c_coordinate),
    "contact witness (theorem_b.json)": ("theorem_b.json", _wrong_contact_witness),
    "claimed face set (theorem_b.json)": ("theorem_b.json", _wrong_face_set),
    "claimed face set (states.json)": ("states.json", _wrong_state_faces),
    "lemma statement": ("theorem_b.json", _set_b_lemma),
    "lemma label": ("theorem_b.json", _wrong_lemma_label),
    "exclusion at infinity": ("theorem_b.json", _no_exclusion),
    "missing proof object": ("theorem_b.json", _drop_proof_object),
    "proof object digest": ("theorem_b.json", _flip_digest),
    "minimum (theorem_c.json)": ("theorem_c.json", _wrong_minimum),
    "minimum (states.json)": ("states.json", _wrong_min_contacts),
    "Theorem C statement": ("theorem_c.json", _wrong_minc),
}


@pytest.mark.parametrize("name", TAMPERINGS)
def test_tampering_fails_both_checkers(certs, name):
    path, change = TAMPERINGS[name]
    _edit(certs / path, change)
    with pytest.raises(VerificationError):
        verify_certificates(certs, run_proofs=False)
    done = _checker(certs, "--no-smt")
    assert done.returncode == 1, done.stdout
    assert done.stderr.startswith("FAILED: ")


def test_checker_reports_missing_and_malformed_files(certs):
    (certs / "states.json").write_text("[", encoding="utf-8")
    assert "not valid JSON" in _checker(certs, "--no-smt").stderr
    (certs / "states.json").unlink()
    assert "states.json is missing" in _checker(certs, "--no-smt").stderr


def _edge(d, macro):
    return next(e for e in d if e["macro"] == macro)


def _set(label, **fields):
    """Set fields of the edge of macro ``label``."""
    return lambda d: _edge(d, label).update(fields)


def _move(label, **fields):
    """Set fields of that edge's finite motion."""
    return lambda d: _edge(d, label)["finite_motion"].update(fields)


def _after_normal(d):
    _edge(d, "R2")["witness_after"][0][2] = "-40"  # the tooth's normal turned the wrong way


def _swap_witnesses(d):
    e = _edge(d, "T5")
    e["witness"], e["witness_after"] = e["witness_after"], e["witness"]


TRANSITION_TAMPERINGS = {
    "target": (_set("T2", target="C3"), "the witness is state ['C'], not C3"),
    "source": (_set("R4", source="S"), "the witness_after is state ['A'], not S"),
    "witnesses swapped": (_swap_witnesses, "the witness is state ['A'], not B"),
    "motion": (_set("T2", motion="R", macro="R15"), "a rotation's twist has ω ≠ 0"),
    "motion letter": (_set("T2", motion="R"), "macro label T2"),
    "rotation as translation": (_set("R2", motion="T", macro="T17"), "twist is (vx, vy, 0)"),
    "twist out of A*": (_set("T1", twist=["0", "-1", "0"]), "not in A* of the witness"),
    "twist of a rotation": (_set("R3", twist=["1", "0", "1"]), "not in A* of the witness"),
    "translation length": (_move("T2", translation=["2", "0"]), "at (17/8, 0) after it"),
    "translation direction": (_move("T5", translation=["0", "1/8"]), "not along the twist"),
    "rotation centre": (_move("R5", centre=["0", "0"]), "is not the twist's"),
    "rotation sense": (_move("R2", half_tan="-1/20"), "not in the twist's sense"),
    "rotation angle": (_move("R2", half_tan="1/10"), "at (0, 2) after it"),
    "after-contact": (_after_normal, "at (0, 2) after it"),
    "kept contact dropped": (lambda d: _edge(d, "T8")["witness_after"].pop(), "not C"),
    "detach for run-off": (_set("T2", kind="detach"), "a tangent contact was not kept"),
    "run-off for detach": (_set("T1", kind="run-off"), "no run-off slide"),
    "repeated edge": (lambda d: d.append(dict(d[0])), "a repeated edge"),
}


@pytest.fixture(scope="module")
def state_faces():
    states = json.loads((PROOFS / "states.json").read_text(encoding="utf-8"))
    return {e["name"]: (e["astar_face_dims"], e["t_face_dims"]) for e in states}


def _transitions():
    return json.loads((PROOFS / "transitions.json").read_text(encoding="utf-8"))


def test_the_standalone_checker_passes_every_transition(state_faces):
    assert standalone.check_transitions(_transitions(), state_faces) == 30


@pytest.mark.parametrize("name", TRANSITION_TAMPERINGS)
def test_a_tampered_transition_fails_the_standalone_checker(state_faces, name):
    change, message = TRANSITION_TAMPERINGS[name]
    data = _transitions()
    change(data)
    with pytest.raises(standalone.Failure, match=re.escape(message)):
        standalone.check_transitions(data, state_faces)


def test_the_checker_run_fails_on_a_tampered_transition_and_a_missing_file(certs):
    _edit(certs / "transitions.json", _set("R2", target="C3"))
    done = _checker(certs, "--no-smt")
    assert done.returncode == 1 and "(R2): the witness is state ['C'], not C3" in done.stderr
    (certs / "transitions.json").unlink()
    assert "transitions.json is missing" in _checker(certs, "--no-smt").stderr


def test_checker_imports_no_apo_sym_code():
    text = CHECKER.read_text(encoding="utf-8")
    assert "import apo_sym" not in text and "from apo_sym" not in text


def test_checker_and_library_generate_the_same_proof_objects(certs):
    """The checker regenerates every query on its own; the certificate's digests match both."""
    done = _checker(certs, "--no-smt")
    assert done.returncode == 0, done.stderr
    data = json.loads((certs / "theorem_b.json").read_text(encoding="utf-8"))
    for label in ("cand", "a", "b", "c", "inf"):
        assert data["proof_objects"][label] == [q.line for q in lemmas.statement_queries(label)]


@pytest.mark.slow
def test_standalone_checker_passes_on_the_committed_certificates(tmp_path):
    """Every witness by cddlib and every proof object in z3 (the one full run in the suite)."""
    done = _checker(PROOFS, "--workers", "2", "--dump", str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().endswith("check")
    assert len(list(tmp_path.glob("*.smt2"))) == 1952


def test_a_wrong_lemma_is_refuted_by_a_satisfiable_query(monkeypatch):
    """With lemma (b) strengthened to lN >= l (false: state C1), some query is sat."""
    monkeypatch.setitem(lemmas.STATEMENTS, "b", "(>= lN l)")
    queries = [q for q in lemmas.statement_queries("b") if q.invariants == (2, 2, 1, 1)]
    assert len(queries) == 8
    assert any(lemmas.run_query(q.text) == "sat" for q in queries)  # stops at the first


def test_a_wrong_exclusion_is_refuted(monkeypatch):
    """Claiming that state A1 (r=2, l=0, rN=1, lN=0) needs a contact at infinity fails."""
    monkeypatch.setitem(lemmas.STATEMENTS, "inf", "(=> (and (= lN 0) (or (= l 0) (= l 1))) atinf)")
    queries = [q for q in lemmas.statement_queries("inf") if q.invariants == (2, 0, 1, 0)]
    assert "sat" in [lemmas.run_query(q.text) for q in queries if q.rows == 2]


def test_the_true_statements_are_refuted_nowhere_on_a_sample():
    """A quick sample of the proof objects (all of them run in the slow test above)."""
    for label in lemmas.STATEMENTS:
        queries = lemmas.statement_queries(label)
        for q in queries[:: max(1, len(queries) // 6)]:
            assert lemmas.run_query(q.text) == "unsat", (q.label, q.invariants, q.rows, q.form)


def test_row_bounds():
    assert lemmas.row_bound("a", (3, 3, 2, 0)) == 6
    assert lemmas.row_bound("c", (2, 0, 2, 2)) == 4
    assert lemmas.row_bound("cand", (3, 0, 0, 0)) == 3
    assert len(lemmas.candidates()) == 34
    with pytest.raises(VerificationError):
        lemmas.statement_queries("nope")


@pytest.mark.parametrize("row", [(0, 0, 1), (0, 0, -3), (0, 0, 0)])
def test_decide_rows_refuses_rows_that_are_not_contact_rows(row):
    with pytest.raises(InvalidContactError, match="zero normal part"):
        decide_rows([row])
    with pytest.raises(InvalidContactError, match="row 1"):
        decide_rows([(1, 0, 0), row])


def test_prove_refuses_a_bad_worker_count(tmp_path, capsys):
    from apo_sym.cli.main import main

    with pytest.raises(SystemExit) as exit:  # refused by the option's type, before any work
        main(["prove", "--out", str(tmp_path), "--workers", "0"])
    assert exit.value.code == 2
    err = capsys.readouterr().err
    assert "--workers: must be from 1 to 256, got 0" in err and err.count("\n") == 1


def test_census_does_not_depend_on_the_worker_count():
    from apo_sym.proofs.enumeration import census

    assert census(2) == census(2, workers=2)
