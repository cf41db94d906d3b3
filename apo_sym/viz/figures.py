"""Table 1 and Figures 20–23 of the paper, regenerated from computed data.

The inputs are the proofs' state certificate (``states.json``: each state's
minimum number of contacts and a witness configuration realising it) and the
transition graph derived by :func:`~apo_sym.transitions.graph.transition_graph` (or read
from the ``transitions.json`` that ``apo-sym prove`` writes).  Nothing is typed
in: every row of Table 1 is recomputed by classifying the state's witness, and
checked against both the certificate and :data:`~apo_sym.core.states.STATE_TABLE`; a mismatch is a
:class:`~apo_sym.errors.VerificationError`.

The files are written by :func:`~apo_sym.viz.output.save_figure`, byte-identical
from run to run, and renamed into place together once all are complete.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Sequence
from pathlib import Path

import matplotlib
import networkx as nx
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from apo_sym._io import AtomicOutputs
from apo_sym.core.freedom import freedom_of
from apo_sym.core.states import State
from apo_sym.proofs.records import StateRecord, load_states
from apo_sym.transitions.formats import load_transitions
from apo_sym.transitions.graph import contract_nodes, macro_order, merged_nodes, transition_graph
from apo_sym.transitions.macros import procedure_graph
from apo_sym.viz.output import RC_DETERMINISTIC, save_figure
from apo_sym.viz.plot import (
    CCW_COLOUR,
    CW_COLOUR,
    R_EDGE_COLOUR,
    T_EDGE_COLOUR,
    TRANSLATION_COLOUR,
    plot_centre_region,
    plot_contacts,
    plot_freedom,
    plot_graph,
    plot_translation_fan,
)

__all__ = [
    "DEFAULT_STATES",
    "MERGED_NODES",
    "figure20",
    "figure21",
    "figure22",
    "figure23",
    "merged_graph",
    "node_name",
    "table1_csv",
    "table1_markdown",
    "table1_rows",
    "table1_tex",
    "write_all",
]

#: Where ``apo-sym prove`` writes the state certificate, relative to the working directory.
DEFAULT_STATES = Path("proofs") / "states.json"
#: Width of the figures in inches: a printed page.
PAGE_WIDTH = 7.5
#: Hatch patterns of Figure 21, where both senses' regions are drawn over each other.
CCW_HATCH = "//////"
CW_HATCH = "\\\\\\\\\\\\"


# --- Table 1 ----------------------------------------------------------------------------

TABLE1_HEADER = ("state", "rank r", "d = 3 − r", "faces of A*", "faces of A* ∩ T")


def table1_rows(records: Iterable[StateRecord]) -> list[tuple[str, int, int, str, str]]:
    """Table 1's rows from the classified witnesses: name, rank, d, face-dimension lists."""
    rows = []
    for r in records:
        c = r.classification
        rows.append(
            (
                c.name,
                c.rank,
                3 - c.rank,
                ", ".join(map(str, c.astar_face_dims)),
                ", ".join(map(str, c.t_face_dims)),
            )
        )
    return rows


def table1_markdown(rows: Sequence[tuple]) -> str:
    """Table 1 as a Markdown table."""
    lines = [
        "| " + " | ".join(TABLE1_HEADER) + " |",
        "|" + "|".join([":---"] + [":---:"] * (len(TABLE1_HEADER) - 1)) + "|",
    ]
    lines += ["| " + " | ".join(str(v) for v in row) + " |" for row in rows]
    return "\n".join(lines) + "\n"


def table1_csv(rows: Sequence[tuple]) -> str:
    """Table 1 as CSV (face lists quoted)."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(["state", "rank", "d", "astar_faces", "t_faces"])
    writer.writerows(rows)
    return out.getvalue()


def table1_tex(rows: Sequence[tuple]) -> str:
    """Table 1 as a LaTeX ``tabular`` (no packages needed)."""
    head = r"State & Rank $r$ & $d = 3 - r$ & Faces of $A^*$ & Faces of $A^* \cap T$ \\"
    body = []
    for name, rank, d, faces, t_faces in rows:
        tex_name = name[0] + (f"$_{{{name[1:]}}}$" if len(name) > 1 else "")
        body.append(f"{tex_name} & {rank} & {d} & {faces} & {t_faces} \\\\")
    return "\n".join(
        [
            r"\begin{tabular}{lcccc}",
            r"\hline",
            head,
            r"\hline",
            *body,
            r"\hline",
            r"\end{tabular}",
            "",
        ]
    )


# --- Figures 20 and 21 ------------------------------------------------------------------


def _faces(dims: Sequence[int]) -> str:
    return "{" + ",".join(map(str, dims)) + "}"


def _caption(record: StateRecord) -> str:
    c = record.classification
    n = len(record.witness)
    return (
        f"r={c.rank} · A* {_faces(c.astar_face_dims)} · A*∩T {_faces(c.t_face_dims)} · "
        f"{n} contact{'s' if n != 1 else ''}"
    )


def _legend(fig: Figure, y: float, hatched: bool = False) -> None:
    def swatch(colour: str, hatch: str, label: str) -> Patch:
        if hatched:
            return Patch(facecolor="none", edgecolor=colour, hatch=hatch, lw=0, label=label)
        return Patch(facecolor=colour, alpha=0.6, label=label)

    handles = [
        swatch(CCW_COLOUR, CCW_HATCH, "CCW rotation centres"),
        swatch(CW_COLOUR, CW_HATCH, "CW rotation centres"),
        Patch(facecolor=TRANSLATION_COLOUR, alpha=0.6, label="feasible translations"),
        Line2D([], [], marker="+", color="black", ls="none", ms=7, label="default centre"),
        Line2D([], [], marker="o", color="black", ls="none", ms=3, label="contact, normal"),
    ]
    fig.legend(
        handles=handles,
        loc="lower center",
        ncol=5,
        fontsize=7,
        frameon=False,
        bbox_to_anchor=(0.5, y),
    )


def figure20(records: Sequence[StateRecord]) -> Figure:
    """Figure 20: the 18 states, each drawn from its witness with its name and freedom.

    Each state is three panels as in the paper's Figure 9(c): CCW rotation centres,
    CW rotation centres (over the witness contacts) and the fan of feasible
    translations on the Gaussian circle.
    """
    columns = 3
    rows = -(-len(records) // columns)
    fig = Figure(figsize=(PAGE_WIDTH, 1.2 * rows + 0.4))
    grid = fig.add_gridspec(
        rows, 3 * columns, left=0.01, right=0.99, top=0.97, bottom=0.07, wspace=0.12, hspace=0.55
    )
    for k, record in enumerate(records):
        r, c = divmod(k, columns)
        axes = [fig.add_subplot(grid[r, 3 * c + i]) for i in range(3)]
        plot_freedom(freedom_of(record.witness), axes, titles=False)
        axes[0].set_title(record.state.value, loc="left", fontsize=11, fontweight="bold", pad=2)
        axes[1].set_xlabel(_caption(record), fontsize=6, labelpad=2)
    _legend(fig, 0.0)
    return fig


def figure21(records: Sequence[StateRecord]) -> Figure:
    """Figure 21: the states sorted by their minimum number of contacts (0 to 4).

    One row per number of contacts, in Table 1's order within a row; each state is its
    minimal witness with both rotation-centre regions hatched over each other (CCW
    ``//``, CW ``\\\\``) and its translation fan beside it.
    """
    by_count: dict[int, list[StateRecord]] = {}
    for record in sorted(records, key=lambda r: r.min_contacts):
        by_count.setdefault(record.min_contacts, []).append(record)
    counts = sorted(by_count)
    width = max(len(v) for v in by_count.values())
    fig = Figure(figsize=(PAGE_WIDTH, 1.05 * len(counts) + 0.4))
    grid = fig.add_gridspec(
        len(counts),
        2 * width + 1,
        left=0.005,
        right=0.995,
        top=0.95,
        bottom=0.07,
        wspace=0.08,
        hspace=0.45,
        width_ratios=[0.9] + [1, 0.5] * width,
    )
    for row, count in enumerate(counts):
        label = fig.add_subplot(grid[row, 0])
        label.set_axis_off()
        label.text(
            0.5,
            0.5,
            f"{count}\ncontact{'s' if count != 1 else ''}",
            ha="center",
            va="center",
            fontsize=8,
            fontweight="bold",
        )
        for col, record in enumerate(by_count[count]):
            ax = fig.add_subplot(grid[row, 2 * col + 1])
            fan = fig.add_subplot(grid[row, 2 * col + 2])
            f = freedom_of(record.witness)
            plot_centre_region(f.ccw, ax, hatch=CCW_HATCH, mark_centre=False)
            plot_centre_region(f.cw, ax, hatch=CW_HATCH, mark_centre=False)
            plot_contacts(record.witness, ax, window=f.window)
            plot_translation_fan(f.translations, fan)
            fan.set_axis_off()
            ax.set_title(record.state.value, fontsize=9, fontweight="bold", pad=2)
    _legend(fig, 0.0, hatched=True)
    return fig


# --- Figures 22 and 23: the transition and procedure graphs -----------------------------

#: The nodes the paper's Figures 22-23 draw merged (same transition behaviour).
MERGED_NODES: tuple[tuple[State, ...], ...] = (
    (State.C, State.C1),
    (State.D, State.D1),
    (State.E, State.E1, State.E2),
)


def node_name(states: Sequence[State]) -> str:
    """The label of a (possibly merged) node: ``"A1"`` or ``"(E, E1, E2)"``."""
    names = [s.value for s in states]
    return names[0] if len(names) == 1 else "(" + ", ".join(names) + ")"


def merged_graph(
    graph: nx.MultiDiGraph, groups: Sequence[Sequence[State]] = MERGED_NODES
) -> nx.MultiDiGraph:
    """The graph with each group of states drawn as one node, as in the paper.

    :func:`~apo_sym.transitions.graph.contract_nodes` with the paper's groups by
    default: nodes are tuples of states, edges inside a group disappear, edges that
    become parallel with the same motion are drawn once, with their macro labels
    joined by ``/``.
    """
    return contract_nodes(graph, groups)


#: Bands of the graph figures, in inches: title, footer (footnote and legend), one
#: row of the macro key.
TITLE_BAND, FOOTER_BAND, KEY_ROW = 0.35, 0.65, 0.14
#: Left edges of the macro key's columns (translations, rotations), in axes fractions.
KEY_COLUMNS = (0.0, 0.56)


def _graph_figure(
    graph: nx.MultiDiGraph, records: Sequence[StateRecord], edge_label: str | None, title: str
) -> Figure:
    fewest = {r.state: r.min_contacts for r in records}
    full = nx.MultiDiGraph(graph)
    full.add_nodes_from(s for s in State if s is not State.F)  # F allows no motion
    merged = merged_graph(full)
    order = {s: i for i, s in enumerate(State)}
    nodes = sorted(merged.nodes, key=lambda n: (min(fewest[s] for s in n), order[n[0]]))
    levels = {n: min(fewest[s] for s in n) for n in nodes}
    names = {lv: f"{lv} contact{'s' if lv != 1 else ''}" for lv in sorted(set(levels.values()))}
    fig = Figure()
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    plot_graph(
        merged,
        levels,
        ax,
        edge_label=edge_label,
        node_labels={n: node_name(n) for n in nodes},
        level_names=names,
    )
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    graph_h = PAGE_WIDTH * (y1 - y0) / (x1 - x0)
    key = _macro_key(full) if edge_label == "macro" else None
    key_h = KEY_ROW * (max(len(c) for c in key) + 1) if key else 0.0
    height = TITLE_BAND + graph_h + key_h + FOOTER_BAND
    fig.set_size_inches(PAGE_WIDTH, height)
    ax.set_position((0.0, (FOOTER_BAND + key_h) / height, 1.0, graph_h / height))
    if key:
        _draw_macro_key(fig.add_axes((0.03, FOOTER_BAND / height, 0.94, key_h / height)), key)
    n_t = sum(1 for *_e, d in full.edges(data=True) if d["motion"] == "T")
    fig.suptitle(
        f"{title}: {full.number_of_nodes()} states, {full.number_of_edges()} transitions "
        f"({n_t} translation T, {full.number_of_edges() - n_t} rotation R), "
        f"drawn on {merged.number_of_nodes()} nodes",
        fontsize=9,
        y=1 - 0.17 / height,
    )
    same = [node_name(g) for g in merged_nodes(full)]
    fig.text(
        0.5,
        0.33 / height,
        "Merged as in the paper: "
        + ", ".join(node_name(g) for g in MERGED_NODES)
        + ".  Levels: minimum number of contacts.\nStates with identical derived edges: "
        + (", ".join(same) if same else "none")
        + ".",
        ha="center",
        fontsize=6.5,
        color="#444444",
    )
    handles = [
        Line2D([], [], color=T_EDGE_COLOUR, lw=1.5, label="translation (T)"),
        Line2D([], [], color=R_EDGE_COLOUR, lw=1.5, ls=(0, (4, 2)), label="rotation (R)"),
    ]
    fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=8, frameon=False)
    return fig


def _macro_key(graph: nx.MultiDiGraph) -> list[list[tuple[str, str, str]]] | None:
    """Columns (T, R) of ``(label, edge, action)`` from the edges' attached macros."""
    columns: dict[str, list[tuple[int, str, str, str]]] = {"T": [], "R": []}
    for u, v, data in graph.edges(data=True):
        macro = data.get("procedure")
        if macro is None:
            return None  # not a procedure graph: labels only
        action = macro.description.split(", ", 1)[-1]
        label = data["macro"]
        columns[data["motion"]].append((macro_order(label), label, f"{u}→{v}", action))
    return [[row[1:] for row in sorted(col)] for col in columns.values() if col]


def _draw_macro_key(ax: Axes, key: list[list[tuple[str, str, str]]]) -> None:
    ax.set_axis_off()
    rows = max(len(c) for c in key) + 1
    for col, entries in enumerate(key):
        x = KEY_COLUMNS[col]
        colour = T_EDGE_COLOUR if entries[0][0].startswith("T") else R_EDGE_COLOUR
        heading = "translation macros" if colour == T_EDGE_COLOUR else "rotation macros"
        ax.text(x, 1.0, heading, fontsize=6.5, fontweight="bold", color=colour, va="top")
        for i, (label, edge, action) in enumerate(entries, start=1):
            y = 1.0 - i / rows
            ax.text(x, y, label, fontsize=6, color=colour, va="top", fontweight="bold")
            ax.text(x + 0.04, y, edge, fontsize=6, va="top")
            ax.text(x + 0.1, y, action, fontsize=6, va="top", color="#333333")


def figure22(graph: nx.MultiDiGraph, records: Sequence[StateRecord]) -> Figure:
    """Figure 22: the transition graph (assembly direction), edges marked T or R.

    Nodes are levelled by their minimum number of contacts (from *records*); C/C1,
    D/D1 and E/E1/E2 are merged as in the paper.
    """
    return _graph_figure(graph, records, None, "Transition graph")


def figure23(graph: nx.MultiDiGraph, records: Sequence[StateRecord]) -> Figure:
    """Figure 23: the procedure graph, each edge labelled with its motion macro.

    For a procedure graph (edges carrying their macro as ``procedure``, see
    :func:`~apo_sym.transitions.macros.procedure_graph`) a key below the graph says what each
    macro does.
    """
    return _graph_figure(graph, records, "macro", "Procedure graph")


# --- writing ----------------------------------------------------------------------------


def write_all(
    out: Path | str,
    states: Path | str = DEFAULT_STATES,
    transitions: Path | str | None = None,
) -> list[Path]:
    """Write Table 1 (md, csv, tex) and Figures 20-23 into *out*; returns the paths written.

    The transition graph is derived with :func:`~apo_sym.transitions.graph.transition_graph`
    unless a ``transitions.json`` is given.

    The inputs are read and checked before anything is written; every output is
    staged in a temporary file and checked, and only when all are complete are they
    renamed into *out*.  A failed run leaves the previous outputs, and a missing
    *out*, as they were.
    """
    out = Path(out)
    with matplotlib.rc_context(RC_DETERMINISTIC):
        records = load_states(states)
        loaded = None if transitions is None else load_transitions(transitions)
        rows = table1_rows(records)
        written = []
        with AtomicOutputs() as outputs:
            for name, text in (
                ("table1.md", table1_markdown(rows)),
                ("table1.csv", table1_csv(rows)),
                ("table1.tex", table1_tex(rows)),
            ):
                written.append(outputs.write(out / name, text))
            written += save_figure(figure20(records), out / "fig20", outputs=outputs)
            written += save_figure(figure21(records), out / "fig21", outputs=outputs)
            graph = transition_graph() if loaded is None else loaded
            procedures = procedure_graph(graph) if loaded is None else graph
            written += save_figure(figure22(graph, records), out / "fig22", outputs=outputs)
            written += save_figure(figure23(procedures, records), out / "fig23", outputs=outputs)
    return written
