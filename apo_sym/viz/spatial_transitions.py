"""The figure of the spatial transition graph, drawn from its certificate.

Ninety-odd states do not fit one flat drawing, so the figure has two panels: the
quotient by translation letter (the type of ``A* ∩ T``: a matrix of the numbers of
translation and screw edges from one letter to another), and the whole graph on a grid whose
columns are the levels of M4 (minimum number of contacts) and whose rows are the
letters.  Translation edges are blue and solid, screw edges red and dashed; every
edge runs in the assembly direction.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.figure import Figure
from matplotlib.patches import FancyArrowPatch, Rectangle

from apo_sym.spatial import spatial_state
from apo_sym.spatial.witnesses import min_contacts_lower_bound
from apo_sym.viz.output import RC_DETERMINISTIC, StagedOutputs, save_figure

__all__ = ["spatial_transitions_figure", "write_spatial_transitions_figure"]

#: Letters top to bottom: the planar letters, then the pointed translation cones.
_LETTERS = ("S", "A", "C", "B", "D", "E", "G", "H", "J", "K")
_COLOURS = {"T": "#1f5fa8", "R": "#b8332b"}


def _level(name: str) -> int:
    return min_contacts_lower_bound(spatial_state(name).signature)


def _positions(names: set[str]) -> dict[str, tuple[float, float]]:
    """Grid position: x = level (spread inside the cell), y = letter row."""
    cells: dict[tuple[str, int], list[str]] = {}
    for n in sorted(names, key=lambda s: (len(s), s)):
        cells.setdefault((n[0], _level(n)), []).append(n)
    pos = {}
    for (letter, level), members in cells.items():
        k = len(members)
        for i, n in enumerate(members):
            dx = (i - (k - 1) / 2) * min(0.8 / max(k, 1), 0.22)
            dy = 0.18 * ((i % 2) - 0.5) if k > 3 else 0.0
            pos[n] = (level + dx, -_LETTERS.index(letter) + dy)
    return pos


def _quotient(ax, cert: dict[str, Any]) -> None:
    """The quotient by letter as a matrix: edges from row letter to column letter."""
    counts: Counter = Counter()
    for t in cert["transitions"]:
        counts[(t["source"][0], t["target"][0], t["motion"])] += 1
    used = [x for x in _LETTERS if any(x in (a, b) for a, b, _ in counts)]
    k = len(used)
    for i, a in enumerate(used):
        for j, b in enumerate(used):
            n_t, n_r = counts[(a, b, "T")], counts[(a, b, "R")]
            if not (n_t or n_r):
                continue
            shade = min(1.0, (n_t + n_r) / 12)
            ax.add_patch(Rectangle((j - 0.5, -i - 0.5), 1, 1, color=(1, 1 - 0.5 * shade, 0.6)))
            if n_t:
                ax.text(
                    j,
                    -i + 0.17,
                    f"{n_t}T",
                    ha="center",
                    va="center",
                    fontsize=7,
                    color=_COLOURS["T"],
                )
            if n_r:
                ax.text(
                    j,
                    -i - 0.17,
                    f"{n_r}R",
                    ha="center",
                    va="center",
                    fontsize=7,
                    color=_COLOURS["R"],
                )
    ax.set_xticks(range(k), used)
    ax.set_yticks([-i for i in range(k)], used)
    ax.set_xlim(-0.5, k - 0.5)
    ax.set_ylim(-k + 0.5, 0.5)
    ax.set_xlabel("to (letter)")
    ax.set_ylabel("from (letter)")
    ax.set_aspect("equal")
    ax.set_title("edges between translation letters", fontsize=10)


def _grid(ax, cert: dict[str, Any]) -> None:
    edges = cert["transitions"]
    names = {t["source"] for t in edges} | {t["target"] for t in edges}
    pos = _positions(names)
    for t in edges:
        (x0, y0), (x1, y1) = pos[t["source"]], pos[t["target"]]
        ax.add_patch(
            FancyArrowPatch(
                (x0, y0),
                (x1, y1),
                arrowstyle="-|>",
                mutation_scale=6,
                lw=0.6,
                alpha=0.55,
                color=_COLOURS[t["motion"]],
                linestyle="-" if t["motion"] == "T" else "--",
                connectionstyle="arc3,rad=0.12",
                shrinkA=6,
                shrinkB=6,
            )
        )
    for n, (x, y) in pos.items():
        ax.text(
            x,
            y,
            n,
            ha="center",
            va="center",
            fontsize=6,
            bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "0.4", "lw": 0.5},
        )
    levels = sorted({_level(n) for n in names})
    ax.set_xticks(levels)
    ax.set_xlabel("minimum number of contacts (M4 level)")
    ax.set_yticks([-i for i in range(len(_LETTERS))], _LETTERS)
    ax.set_ylabel("translation letter (type of A* ∩ T)")
    ax.set_xlim(min(levels) - 0.6, max(levels) + 0.6)
    ax.set_ylim(-len(_LETTERS) + 0.5, 0.5)
    for side in ("top", "right"):
        ax.spines[side].set_visible(False)
    ax.plot([], [], color=_COLOURS["T"], label="translation (T)")
    ax.plot([], [], color=_COLOURS["R"], ls="--", label="screw (R)")
    ax.legend(loc="lower right", fontsize=8, frameon=False)
    n_t = sum(t["motion"] == "T" for t in edges)
    ax.set_title(
        f"{len(edges)} transitions ({n_t} T, {len(edges) - n_t} R) between {len(names)} states",
        fontsize=10,
    )


def spatial_transitions_figure(cert: dict[str, Any]) -> Figure:
    """The two-panel figure of a spatial transition certificate."""
    fig, (left, right) = plt.subplots(
        1, 2, figsize=(16, 9), gridspec_kw={"width_ratios": [1.15, 3]}
    )
    _quotient(left, cert)
    _grid(right, cert)
    state = "executed in the 3-D simulator" if cert["executed"] else "derived, not yet executed"
    fig.suptitle(f"Spatial transition graph (assembly direction; {state})", fontsize=12)
    fig.tight_layout()
    return fig


def write_spatial_transitions_figure(
    cert: dict[str, Any], stem: Path | str, outputs: StagedOutputs | None = None
) -> list[Path]:
    """Write the figure as ``stem.png`` and ``stem.svg`` (staged in *outputs*, when given,
    to be committed with the other files of that group)."""
    with matplotlib.rc_context(RC_DETERMINISTIC):
        fig = spatial_transitions_figure(cert)
        paths = save_figure(fig, stem, outputs=outputs)
        plt.close(fig)
    return paths
