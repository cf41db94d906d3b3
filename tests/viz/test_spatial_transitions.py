"""The spatial transition-graph figure, drawn from the committed certificate."""

from __future__ import annotations

import json

from apo_sym.viz.spatial_transitions import (
    spatial_transitions_figure,
    write_spatial_transitions_figure,
)

from ..support.spatial_cases import COMMITTED

CERT = json.loads((COMMITTED / "spatial_transitions.json").read_text(encoding="utf-8"))


def test_figure_has_the_letter_matrix_and_the_grid():
    import matplotlib.pyplot as plt

    fig = spatial_transitions_figure(CERT)
    left, right = fig.axes
    n = len(CERT["transitions"])
    assert right.get_title().startswith(f"{n} transitions")
    labels = {t.get_text() for t in right.texts}
    assert {t["source"] for t in CERT["transitions"]} <= labels
    cells = [t.get_text() for t in left.texts]
    total = sum(int(c[:-1]) for c in cells)
    assert total == n  # every edge is counted once in the letter matrix
    plt.close(fig)


def test_figure_is_written(tmp_path):
    paths = write_spatial_transitions_figure(CERT, tmp_path / "g")
    assert [p.suffix for p in paths] == [".png", ".svg"]
    assert paths[0].stat().st_size > 20_000
