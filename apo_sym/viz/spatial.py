"""The spatial Table 1 (markdown, CSV, LaTeX) and the figure of every state's witness scene.

Both are drawn from ``spatial_states.json`` written by ``apo-sym prove --spatial``; the
certificate is re-verified (``apo_sym.spatial.proofs.verify_states``) before drawing, and
the files are renamed into place together once all are written and checked.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import cdd
import cdd.gmp
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from apo_sym._io import AtomicOutputs
from apo_sym.spatial.proofs import load_spatial_states
from apo_sym.viz.output import RC_DETERMINISTIC, StagedOutputs, save_figure

__all__ = [
    "DEFAULT_SPATIAL_STATES",
    "spatial_figure",
    "spatial_table_csv",
    "spatial_table_markdown",
    "spatial_table_tex",
    "write_spatial",
]

#: The committed spatial state certificate.
DEFAULT_SPATIAL_STATES = Path("proofs") / "spatial" / "spatial_states.json"
#: Resolution of the scene figure (a grid of 95 small drawings).
_SCENE_DPI = 90

_COLUMNS = ("state", "R", "L", "P", "Lambda", "faces of A*", "faces of A* ∩ T", "min contacts")


def _rows(data: dict[str, Any]) -> list[dict[str, str]]:
    from apo_sym.spatial.report import spatial_table_rows

    return spatial_table_rows(data)


def spatial_table_markdown(data: dict[str, Any]) -> str:
    """The spatial Table 1 as a markdown table."""
    rows = _rows(data)
    out = ["| " + " | ".join(_COLUMNS) + " | description |", "|" + "---|" * (len(_COLUMNS) + 1)]
    for r in rows:
        out.append("| " + " | ".join(r[c] for c in _COLUMNS) + f" | {r['description']} |")
    return "\n".join(out) + "\n"


def spatial_table_csv(data: dict[str, Any]) -> str:
    """The spatial Table 1 as CSV."""
    import csv
    import io

    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([*_COLUMNS, "description"])
    for r in _rows(data):
        writer.writerow([*(r[c] for c in _COLUMNS), r["description"]])
    return buf.getvalue()


def spatial_table_tex(data: dict[str, Any]) -> str:
    """The spatial Table 1 as a LaTeX longtable body."""
    lines = [
        r"\begin{longtable}{lrrrrllr}",
        r"state & $R$ & $L$ & $P$ & $\Lambda$ & faces of $A^*$ & faces of $A^*\cap T$ & min \\",
        r"\hline",
    ]
    for r in _rows(data):
        name = r["state"][0] + (f"$_{{{r['state'][1:]}}}$" if len(r["state"]) > 1 else "")
        faces = r["faces of A*"].replace("{", r"\{").replace("}", r"\}")
        tfaces = r["faces of A* ∩ T"].replace("{", r"\{").replace("}", r"\}")
        lines.append(
            f"{name} & {r['R']} & {r['L']} & {r['P']} & {r['Lambda']} & {faces} & {tfaces} "
            f"& {r['min contacts']} \\\\"
        )
    lines.append(r"\end{longtable}")
    return "\n".join(lines) + "\n"


def _faces(vertices: Sequence[Sequence[int]]) -> list[list[tuple[float, float, float]]]:
    """The facets of the convex hull of integer *vertices*, each as an ordered polygon."""
    mat = cdd.gmp.matrix_from_array([[1, *v] for v in vertices], rep_type=cdd.RepType.GENERATOR)
    ineqs = cdd.gmp.copy_inequalities(cdd.gmp.polyhedron_from_matrix(mat)).array
    polys = []
    for b, *a in ineqs:
        on = [v for v in vertices if b + sum(x * y for x, y in zip(a, v, strict=True)) == 0]
        if len(on) < 3:
            continue
        pts = [tuple(float(x) for x in v) for v in on]
        c = [sum(p[k] for p in pts) / len(pts) for k in range(3)]
        n = [float(x) for x in a]
        u = [pts[0][k] - c[k] for k in range(3)]
        w = [n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2], n[0] * u[1] - n[1] * u[0]]

        def angle(p: tuple[float, float, float], u=u, w=w, c=c) -> float:
            d = [p[k] - c[k] for k in range(3)]
            return math.atan2(
                sum(d[k] * w[k] for k in range(3)), sum(d[k] * u[k] for k in range(3))
            )

        polys.append(sorted(pts, key=angle))
    return polys


def _draw_scene(ax: Any, entry: dict[str, Any]) -> None:
    scene = entry["scene"]
    ax.add_collection3d(
        Poly3DCollection(
            _faces(scene["object_vertices"]),
            facecolor="#9ecae1",
            edgecolor="#3182bd",
            linewidths=0.3,
            alpha=0.35,
        )
    )
    for body in scene["environment"]:
        ax.add_collection3d(
            Poly3DCollection(
                _faces(body), facecolor="#fdae6b", edgecolor="#e6550d", linewidths=0.3, alpha=0.8
            )
        )
    pts = [v for v in scene["object_vertices"]] + [v for b in scene["environment"] for v in b]
    lo = [min(p[k] for p in pts) for k in range(3)]
    hi = [max(p[k] for p in pts) for k in range(3)]
    span = max(h - low for h, low in zip(hi, lo, strict=True)) or 1
    for p, n in scene["contacts"]:
        norm = math.sqrt(sum(x * x for x in n)) or 1.0
        ax.quiver(*p, *(0.25 * span * x / norm for x in n), color="#a50f15", linewidth=0.6)
        ax.scatter(*p, color="#a50f15", s=3)
    for k, setter in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):
        mid = (lo[k] + hi[k]) / 2
        setter(mid - span / 2, mid + span / 2)
    ax.set_box_aspect((1, 1, 1))
    ax.set_axis_off()
    ax.view_init(elev=22, azim=-58)
    ax.set_title(f"{entry['name']}  ({entry['witness_contacts']} contacts)", fontsize=6, pad=-2)


def spatial_figure(data: dict[str, Any], columns: int = 10) -> Figure:
    """A grid of 3-D drawings, one per state: object (blue), environment (orange), normals."""
    states = data["states"]
    rows = math.ceil(len(states) / columns)
    fig = plt.figure(figsize=(columns * 1.6, rows * 1.7))
    for i, entry in enumerate(states):
        ax = fig.add_subplot(rows, columns, i + 1, projection="3d")
        _draw_scene(ax, entry)
    fig.suptitle(
        "Spatial contact states: a witness scene for each (object blue, environment orange, "
        "contact normals red)",
        fontsize=9,
    )
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.955, wspace=0, hspace=0.05)
    return fig


def write_spatial(
    out: Path | str,
    states: Path | str = DEFAULT_SPATIAL_STATES,
    outputs: StagedOutputs | None = None,
) -> list[Path]:
    """Write the spatial Table 1 (md, csv, tex) and the scene figure (png) into *out*.

    The certificate is read and verified before anything is written; the four files
    are renamed into *out* only when all are complete (with *outputs*, when that group
    commits, together with its other files).
    """
    out = Path(out)
    data = load_spatial_states(states)
    group: contextlib.AbstractContextManager[StagedOutputs] = (
        contextlib.nullcontext(outputs) if outputs is not None else AtomicOutputs()
    )
    with matplotlib.rc_context(RC_DETERMINISTIC), group as staged:
        written = [
            staged.write(out / name, text)
            for name, text in (
                ("table1.md", spatial_table_markdown(data)),
                ("table1.csv", spatial_table_csv(data)),
                ("table1.tex", spatial_table_tex(data)),
            )
        ]
        fig = spatial_figure(data)
        written += save_figure(fig, out / "states", ("png",), dpi=_SCENE_DPI, outputs=staged)
        plt.close(fig)
    return written
