"""The README's examples run, and it opens with the two commands."""

import doctest
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_examples_run():
    result = doctest.testfile(
        str(README), module_relative=False, optionflags=doctest.ELLIPSIS, verbose=False
    )
    assert result.attempted > 0 and result.failed == 0


def test_readme_opens_with_the_main_job_and_the_test_command():
    lines = README.read_text(encoding="utf-8").splitlines()
    block = lines[lines.index("```bash") + 1 : lines.index("```")]
    assert [line.split()[0] for line in block] == ["scripts/main", "scripts/test"]
    assert "scripts/test" in (README.parent / ".ci" / "run").read_text(encoding="utf-8")


def test_readme_counts_of_the_spatial_graph_are_the_certificates():
    import json

    data = json.loads(
        (README.parent / "proofs" / "spatial" / "spatial_transitions.json").read_text("utf-8")
    )
    edges = data["transitions"]
    states = {e["source"] for e in edges} | {e["target"] for e in edges}
    translations = sum(e["motion"] == "T" for e in edges)
    text = " ".join(README.read_text(encoding="utf-8").split())
    assert f"{len(data['extra scenes'])} extra scenes" in text
    assert (
        f"{len(edges)} transitions ({translations} translations, {len(edges) - translations} "
        f"screws) between {len(states)} states"
    ) in text
