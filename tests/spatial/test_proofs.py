"""Spatial certificates: verification, the standalone checker, tampering (both checkers fail)."""

from __future__ import annotations

import importlib.util
import json
import shutil
import subprocess
import sys
from collections.abc import Callable
from fractions import Fraction
from pathlib import Path

import pytest

from apo_sym.errors import VerificationError
from apo_sym.spatial import spatial_state
from apo_sym.spatial.lemmas import FACTS
from apo_sym.spatial.proofs import (
    SPATIAL_FILES,
    _scene_from_json,
    lemmas_certificate,
    verify_spatial,
)
from apo_sym.spatial.states import (
    CONTACT_LEMMAS,
    GENERAL_LEMMAS,
    candidate_signatures,
    contact_lemmas_violated,
    general_lemmas_violated,
)
from apo_sym.spatial.witnesses import min_contacts_lower_bound

from ..support.spatial_cases import COMMITTED, STATES_JSON, WITNESSES

CHECKER = COMMITTED / "check_spatial.py"
_spec = importlib.util.spec_from_file_location("check_spatial", CHECKER)
checker = importlib.util.module_from_spec(_spec)
sys.modules["check_spatial"] = checker
_spec.loader.exec_module(checker)


@pytest.mark.parametrize("name", sorted(WITNESSES))
def test_witness_meets_the_lower_bound(name):
    assert len(WITNESSES[name]) == min_contacts_lower_bound(spatial_state(name).signature)


def test_committed_certificates_verify():
    summary = verify_spatial(COMMITTED)
    assert summary[0] == "6 facts proved (negation unsat, hypotheses sat)"
    assert summary[-1] == "280 candidates: 150 impossible, 35 at infinity, 95 states"


def _run_checker(directory: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(CHECKER), str(directory), *extra],
        capture_output=True,
        text=True,
        check=False,
    )


def test_standalone_checker_passes_with_z3():
    ok = _run_checker(COMMITTED)
    assert ok.returncode == 0, ok.stderr
    assert ok.stdout.startswith("spatial certificates OK: 6 facts unsat, hypotheses sat;")
    assert "95 contact states" in ok.stdout and "minimum contacts proved for 95" in ok.stdout


def test_checker_imports_no_apo_sym_code():
    text = CHECKER.read_text(encoding="utf-8")
    assert "import apo_sym" not in text and "from apo_sym" not in text


def test_checker_holds_the_library_lemmas_and_facts():
    """Two transcriptions of one proof: the texts, scripts and inequalities agree."""
    assert checker.GENERAL_LEMMAS == GENERAL_LEMMAS
    assert checker.CONTACT_LEMMAS == CONTACT_LEMMAS
    assert [checker.expected_fact(f) for f in checker.FACTS] == lemmas_certificate()["facts"]
    assert [f["label"] for f in checker.FACTS] == list(FACTS)
    for sig in candidate_signatures():
        general = checker.violated(checker.GENERAL_LEMMAS, tuple(sig))
        assert general == list(general_lemmas_violated(sig))
        if not general:  # the library's extra closed-contacts clauses bind only here
            contact = checker.violated(checker.CONTACT_LEMMAS, tuple(sig))
            assert contact == list(contact_lemmas_violated(sig))


def test_checker_without_z3_refuses_to_run_the_facts(monkeypatch):
    monkeypatch.setitem(sys.modules, "z3", None)  # import z3 now fails
    with pytest.raises(checker.CheckError, match="--no-smt"):
        checker.z3_answer("(check-sat)\n")


def test_checker_refuses_a_vacuous_fact_of_its_own(monkeypatch, certs):
    """If the checker's own table held contradictory hypotheses, the sat check would fail."""
    facts = list(checker.FACTS)
    facts[2] = dict(facts[2], hypotheses=[*facts[2]["hypotheses"], "(= 0.0 1.0)"])
    monkeypatch.setattr(checker, "FACTS", facts)
    data = json.loads((certs / "spatial_lemmas.json").read_text(encoding="utf-8"))
    data["facts"][2] = checker.expected_fact(facts[2])  # the certificate agrees with it
    with pytest.raises(checker.CheckError, match="hypotheses are unsat"):
        checker.check_lemmas(data, run_smt=True)


# -- tampering -----------------------------------------------------------------------------


@pytest.fixture
def certs(tmp_path) -> Path:
    for name in SPATIAL_FILES:
        shutil.copy(COMMITTED / name, tmp_path / name)
    return tmp_path


def _edit(path: Path, change: Callable) -> None:
    data = json.loads(path.read_text(encoding="utf-8"))
    change(data)
    path.write_text(json.dumps(data), encoding="utf-8")


def _fact(d, label):
    return next(f for f in d["facts"] if f["label"] == label)


def _state(d, name):
    return next(e for e in d["states"] if e["name"] == name)


def _candidate(d, sig):
    keys = ("R", "L", "P", "Lambda")
    return next(e for e in d["candidates"] if tuple(e["signature"][k] for k in keys) == sig)


def _keep_one_fact(d):
    d["facts"] = d["facts"][:1]


VACUOUS = "(set-logic QF_NRA)\n(assert false)\n(check-sat)\n"


def _vacuous_scripts(d):
    for f in d["facts"]:
        f["smtlib"] = VACUOUS  # z3 says unsat, and proves nothing


def _one_vacuous_script(d):
    _fact(d, "moment plane")["smtlib"] = VACUOUS


def _vacuous_hypotheses(d):
    """A consistent rewrite: contradictory hypotheses, the script rebuilt to match."""
    f = _fact(d, "parallel vectors")
    f["hypotheses"].append("(= 0.0 1.0)")
    f["smtlib"] = f["smtlib"].replace(
        "(assert (not (and", "(assert (= 0.0 1.0))\n(assert (not (and"
    )


def _rewritten_lemmas(d):
    d["general"]["span"] = "P <= R <= P + 4: pi maps span K onto span N"
    d["contact"]["parallel lines"] = "P = 1 implies R <= 4: lines of one direction"


def _rewritten_contact_lemma(d):
    d["contact"]["closed contacts"] = d["contact"]["closed contacts"].replace("L <= 3", "L <= 2")


def _weakened_inequality(d):
    """c . n_1 > 0 becomes >= 0, in the hypotheses and in the script (which z3 finds sat)."""
    f = _fact(d, "pointed normals")
    f["hypotheses"][0] = f["hypotheses"][0].replace("(> ", "(>= ", 1)
    f["smtlib"] = f["smtlib"].replace("(assert (> ", "(assert (>= ", 1)


def _weakened_conclusion(d):
    f = _fact(d, "moment plane")
    f["conclusion"] = "true"
    f["smtlib"] = f["smtlib"].rsplit("(assert (not", 1)[0] + "(assert (not true))\n(check-sat)\n"


def _swapped_labels(d):
    a, b = _fact(d, "parallel moment"), _fact(d, "moment plane")
    a["label"], b["label"] = b["label"], a["label"]


def _swapped_facts(d):
    d["facts"][2], d["facts"][4] = d["facts"][4], d["facts"][2]


def _reworded_statement(d):
    _fact(d, "pointed normals")["statement"] = "Normals in a pointed cone: shown for two normals."


def _other_use(d):
    _fact(d, "pointed normals")["serves"] = "no normal"


def _swapped_witnesses(d):
    a, b = _state(d, "C3"), _state(d, "A1")  # scene and lines: a consistent witness each
    for key in ("scene", "lines"):
        a[key], b[key] = b[key], a[key]


def _swapped_scenes(d):
    a, b = _state(d, "C"), _state(d, "A1")
    a["scene"], b["scene"] = b["scene"], a["scene"]


def _swapped_lines(d):
    a, b = _state(d, "A1"), _state(d, "B")  # two contacts each
    a["lines"], b["lines"] = b["lines"], a["lines"]


def _wrong_lemma_labels(d):
    _candidate(d, (0, 0, 1, 0))["lemmas"] = ["span"]  # it violates span, subspace, lineality


def _at_infinity_called_a_state(d):
    e = _candidate(d, (4, 0, 1, 0))
    e.update(status="contact state", state="A2")
    del e["lemmas"], e["rows"]


def _wrong_counts(d):
    d["counts"]["contact state"] = 96


TAMPERINGS = {
    "four of the facts deleted": ("spatial_lemmas.json", _keep_one_fact),
    "every script vacuous": ("spatial_lemmas.json", _vacuous_scripts),
    "one script vacuous": ("spatial_lemmas.json", _one_vacuous_script),
    "contradictory hypotheses": ("spatial_lemmas.json", _vacuous_hypotheses),
    "lemma texts rewritten": ("spatial_lemmas.json", _rewritten_lemmas),
    "contact lemma strengthened": ("spatial_lemmas.json", _rewritten_contact_lemma),
    "a fact's inequality weakened": ("spatial_lemmas.json", _weakened_inequality),
    "a fact's conclusion weakened": ("spatial_lemmas.json", _weakened_conclusion),
    "two facts' labels swapped": ("spatial_lemmas.json", _swapped_labels),
    "two facts reordered": ("spatial_lemmas.json", _swapped_facts),
    "a statement reworded": ("spatial_lemmas.json", _reworded_statement),
    "a fact put to another use": ("spatial_lemmas.json", _other_use),
    "two states' witnesses swapped": ("spatial_states.json", _swapped_witnesses),
    "two states' witness scenes swapped": ("spatial_states.json", _swapped_scenes),
    "two states' witness lines swapped": ("spatial_states.json", _swapped_lines),
    "a candidate's lemma labels": ("spatial_partition.json", _wrong_lemma_labels),
    "a contact at infinity called a state": ("spatial_partition.json", _at_infinity_called_a_state),
    "the counts": ("spatial_partition.json", _wrong_counts),
}


@pytest.mark.parametrize("name", TAMPERINGS)
def test_tampering_fails_both_checkers(certs, name):
    path, change = TAMPERINGS[name]
    _edit(certs / path, change)
    with pytest.raises(checker.CheckError):
        checker.check_all(certs, run_smt=False)
    with pytest.raises(VerificationError):
        verify_spatial(certs)


@pytest.mark.parametrize("name", ["four of the facts deleted", "every script vacuous"])
def test_tampering_fails_the_standalone_checker_from_the_command_line(certs, name):
    path, change = TAMPERINGS[name]
    _edit(certs / path, change)
    bad = _run_checker(certs, "--no-smt")
    assert bad.returncode == 1 and bad.stderr.startswith("check_spatial: FAILED: ")


def test_the_weakened_fact_is_false(certs):
    """The tampering above is a real weakening: z3 finds a counterexample to it."""
    _edit(certs / "spatial_lemmas.json", _weakened_inequality)
    script = _fact(json.loads((certs / "spatial_lemmas.json").read_text()), "pointed normals")
    assert checker.z3_answer(script["smtlib"]) == "sat"


def test_tampered_scene_fails_both_checkers(certs):
    def flip(d):
        contact = d["states"][5]["scene"]["contacts"][0]
        contact[1] = [-x for x in contact[1]]  # the normal now points out of the object

    _edit(certs / "spatial_states.json", flip)
    bad = _run_checker(certs, "--no-smt")
    assert bad.returncode == 1 and "FAILED" in bad.stderr
    with pytest.raises(VerificationError):
        verify_spatial(certs)


@pytest.mark.parametrize("new_name", ["E1", "F"])  # the name of another state; a wrong letter
def test_standalone_checker_catches_a_name_that_means_two_states(certs, new_name):
    def rename(d):
        for e in d.get("states", []) + d.get("candidates", []):
            if e.get("name") == "E4":
                e["name"] = new_name
            if e.get("state") == "E4":
                e["state"] = new_name

    _edit(certs / "spatial_states.json", rename)
    _edit(certs / "spatial_partition.json", rename)
    with pytest.raises(checker.CheckError):
        checker.check_all(certs, run_smt=False)
    with pytest.raises(VerificationError):
        verify_spatial(certs)


def test_checker_reports_missing_and_malformed_files(certs):
    (certs / "spatial_states.json").write_text("[", encoding="utf-8")
    assert "not valid JSON" in _run_checker(certs, "--no-smt").stderr
    (certs / "spatial_states.json").unlink()
    assert "spatial_states.json is missing" in _run_checker(certs, "--no-smt").stderr


# -- the transition certificate --------------------------------------------------------


def _transitions():
    return json.loads((COMMITTED / "spatial_transitions.json").read_text(encoding="utf-8"))


def _first(d, **match):
    """The first transition shown on a certified witness (not an extra scene) matching."""
    return next(
        t
        for t in d["transitions"]
        if "/" not in t["witness_scene"] and all(t[k] == v for k, v in match.items())
    )


def _bump(values, k=0):
    values[k] = str(Fraction(values[k]) + 1)


TRANSITION_TAMPERINGS = {
    "a changed target": lambda d: _first(d, kind="detach").update(target="C"),
    "a changed source": lambda d: _first(d, kind="screw").update(source="B"),
    "a translation called a rotation": lambda d: _first(d, kind="run-off").update(motion="R"),
    "a changed twist": lambda d: _bump(_first(d, kind="screw")["twist"], 1),
    "a changed direction": lambda d: _bump(_first(d, kind="detach")["direction"], 2),
    "a changed Cayley parameter": lambda d: _first(d, kind="screw").update(cayley="1/2"),
    "a changed pitch": lambda d: _first(d, kind="screw").update(pitch="5"),
    "a run-off that does not run off": lambda d: _first(d, kind="run-off").update(
        displacement=[str(Fraction(x) / 64) for x in _first(d, kind="run-off")["displacement"]]
    ),
    "an after-contact moved": lambda d: _bump(
        next(t for t in d["transitions"] if t["witness_after"])["witness_after"][0]
    ),
    "a screw whose sweep is only sampled": lambda d: _first(d, kind="screw").update(
        sweep="sampled"
    ),
    "a feasible but different direction": lambda d: _other_feasible_direction(d),
    "a rescaled screw twist": lambda d: _other_feasible_screw(d),
}


def _other_feasible_direction(d):
    """T4 (S -> A1) detaches along (1, 0, 0); (0, 1, 0) also detaches both contacts, but is
    not M1's direction (the sum of the face's rays)."""
    t = next(t for t in d["transitions"] if t["macro"] == "T4")
    assert t["direction"] == ["1", "0", "0"] and t["kept"] == []
    t.update(
        direction=["0", "1", "0"], twist=["0", "1", "0", "0", "0", "0"],
        displacement=["0", t["displacement"][0], "0"],
    )  # fmt: skip


def _other_feasible_screw(d):
    """R1 (S -> A) turns about the x axis through (0, -1, 0); twice the twist is the same
    screw, feasible, but not scaled as M3 lists its candidates."""
    t = next(t for t in d["transitions"] if t["macro"] == "R1")
    t["twist"] = [str(2 * Fraction(x)) for x in t["twist"]]
    t["axis_direction"] = [str(2 * Fraction(x)) for x in t["axis_direction"]]
    t["cayley"] = str(Fraction(t["cayley"]) / 2)


def _tampered(name):
    data = _transitions()
    TRANSITION_TAMPERINGS[name](data)
    original = _transitions()["transitions"]
    changed = [t for t, u in zip(data["transitions"], original, strict=True) if t != u]
    assert len(changed) == 1
    return data, changed[0]


@pytest.mark.parametrize("name", TRANSITION_TAMPERINGS)
def test_tampered_transition_fails_the_standalone_checker(name):
    _, entry = _tampered(name)
    with pytest.raises(checker.CheckError):
        checker.check_transitions({"transitions": [entry]}, STATES_JSON, complete=False)


@pytest.mark.parametrize(
    "name",
    [
        "a changed target",
        "a changed source",
        "a translation called a rotation",
        "a feasible but different direction",
        "a rescaled screw twist",
    ],
)
def test_tampered_transition_fails_the_library_check(name):
    from apo_sym.transitions.spatial_certificate import verify_spatial_transitions

    _, entry = _tampered(name)
    scenes = {e["name"]: _scene_from_json(e["scene"]) for e in STATES_JSON["states"]}
    with pytest.raises(VerificationError):
        verify_spatial_transitions({"transitions": [entry]}, scenes, complete=False)


def test_untampered_transitions_pass_entry_by_entry_sample():
    data = _transitions()
    sample = data["transitions"][:: max(1, len(data["transitions"]) // 12)]
    entries = {"transitions": sample, "extra scenes": data["extra scenes"]}
    assert checker.check_transitions(entries, STATES_JSON, complete=False)[0] == len(sample)


def test_the_states_in_no_edge_are_checked():
    data = _transitions()
    assert checker.check_transitions(data, STATES_JSON)[0] == len(data["transitions"])
    data["states without edges"] = data["states without edges"][1:]
    with pytest.raises(checker.CheckError, match="no edge"):
        checker.check_transitions(data, STATES_JSON)


def test_tampered_transition_file_fails_from_the_command_line(certs):
    data, _ = _tampered("a changed target")
    (certs / "spatial_transitions.json").write_text(json.dumps(data), encoding="utf-8")
    bad = _run_checker(certs, "--no-smt")
    assert bad.returncode == 1 and "transition" in bad.stderr


# -- the certificate is the whole derivation -------------------------------------------


def _drop(d, edit_counts):
    """T8 (C -> D) removed; with *edit_counts*, its motions taken off the counts too."""
    gone = next(t for t in d["transitions"] if t["macro"] == "T8")
    assert (gone["source"], gone["target"], gone["kind"]) == ("C", "D", "detach")
    d["transitions"].remove(gone)
    if edit_counts:
        for k in ("derived", "executed", "sweep certified"):
            d["counts"]["detach"][k] -= gone["motions"]


def _drop_run_off(d):
    """The first run-off edge removed, its motions taken off the counts."""
    gone = next(t for t in d["transitions"] if t["kind"] == "run-off")
    d["transitions"].remove(gone)
    for k in ("derived", "executed", "sweep certified"):
        d["counts"]["run-off"][k] -= gone["motions"]


def _skipped_edge(d):
    """A screw edge also recorded as skipped (counts edited): at the highest level, M4
    makes it an edge, not a skipped outcome."""
    t = next(t for t in d["transitions"] if t["kind"] == "screw")
    d["skipped"].append({"from": t["target"], "to": t["source"], "motion": "R",
                         "kind": "screw", "witness_scene": t["witness_scene"]})  # fmt: skip
    for k in ("derived", "executed", "sweep certified", "skipped"):
        d["counts"]["screw"][k] += 1


COMPLETENESS_TAMPERINGS = {
    "a dropped edge": (lambda d: _drop(d, False), "detach D -> C .assembly edge C -> D"),
    "a dropped edge, counts edited": (lambda d: _drop(d, True), "detach D -> C .assembly edge"),
    "a dropped run-off": (lambda d: _drop_run_off(d), r"the run-off .* M2 derives"),
    "a count off the lists": (
        lambda d: d["counts"]["screw"].update(derived=d["counts"]["screw"]["derived"] + 1),
        "screw: 513 derived, the lists give 512",
    ),
    "a skipped outcome at the highest level": (_skipped_edge, r"is an edge \(M4\)"),
}


@pytest.mark.parametrize("name", COMPLETENESS_TAMPERINGS)
def test_an_incomplete_certificate_fails_both_checkers(name):
    from apo_sym.transitions.spatial_audit import audit_spatial_transitions

    data = _transitions()
    checker.check_completeness(data, STATES_JSON)
    change, message = COMPLETENESS_TAMPERINGS[name]
    change(data)
    with pytest.raises(checker.CheckError, match=message):
        checker.check_completeness(data, STATES_JSON)
    scenes = {e["name"]: _scene_from_json(e["scene"]) for e in STATES_JSON["states"]}
    scenes |= {e["name"]: _scene_from_json(e) for e in data["extra scenes"]}
    with pytest.raises(VerificationError, match=message):
        audit_spatial_transitions(data, scenes)


def test_a_dropped_edge_fails_the_standalone_checker_from_the_command_line(certs):
    data = _transitions()
    _drop(data, True)
    (certs / "spatial_transitions.json").write_text(json.dumps(data), encoding="utf-8")
    bad = _run_checker(certs, "--no-smt")
    assert bad.returncode == 1 and "assembly edge C -> D" in bad.stderr
