"""The 3-D planning pages cannot go stale: every ``$ apo-sym plan <example>`` console
sample in docs/tutorial3d.rst and docs/planning3d.rst is a run's output (its lines in
order, ``...`` standing for lines or the rest of a line left out), and the tutorial's
table lists every spatial example."""

from __future__ import annotations

import re

import pytest

from apo_sym.cli.main import main

from ..support.paths import ROOT

PAGES = ("tutorial3d.rst", "planning3d.rst")
_COMMAND = re.compile(r"^   \$ apo-sym plan (examples/spatial/\S+\.yaml)$")


def _samples():
    """``(page, example, lines)`` of every console sample that runs a plan alone."""
    out = []
    for page in PAGES:
        lines = (ROOT / "docs" / page).read_text(encoding="utf-8").splitlines()
        for i, line in enumerate(lines):
            m = _COMMAND.match(line)
            if m is None:
                continue
            sample = []
            for text in lines[i + 1 :]:
                if not text.startswith("   "):
                    break
                sample.append(text[3:])
            out.append((page, m.group(1), sample))
    return out


def _pattern(line: str) -> re.Pattern:
    parts = [re.escape(" ".join(p.split())) for p in line.split("...")]
    return re.compile("^" + ".*".join(parts) + "$")


def test_the_pages_have_plan_samples():
    assert {(page, example) for page, example, _ in _samples()} >= {
        ("tutorial3d.rst", "examples/spatial/tip_over_edge_3d.yaml"),
        ("planning3d.rst", "examples/spatial/peg_in_hole_3d.yaml"),
    }


@pytest.mark.parametrize(("page", "example", "sample"), _samples(), ids=lambda v: str(v)[:40])
def test_a_plan_sample_is_the_live_output(page, example, sample, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    assert main(["plan", example]) == 0
    live = [" ".join(line.split()) for line in capsys.readouterr().out.splitlines()]
    at = 0
    for line in (s for s in sample if s.strip() != "..."):
        pattern = _pattern(line)
        found = next((k for k in range(at, len(live)) if pattern.match(live[k])), None)
        assert found is not None, f"{page}: {line!r} is not in the output of {example} (in order)"
        at = found + 1


def test_the_tutorial_table_lists_every_spatial_example():
    page = (ROOT / "docs" / "tutorial3d.rst").read_text(encoding="utf-8")
    for path in sorted((ROOT / "examples" / "spatial").glob("*.yaml")):
        assert f"``{path.name}``" in page, f"{path.name} is missing from the tutorial's table"
