"""Draw Figures 22 and 23 from the derived transition graph when the docs are built.

At ``builder-inited`` this writes ``docs/api/generated/fig22.png`` and
``fig23.png`` with :func:`apo_sym.figures.figure22` / ``figure23`` from
:func:`apo_sym.transition_graph` and the proof's ``proofs/states.json``, so the
pictures on the transitions page are always those of the code being documented.
"""

from __future__ import annotations

from pathlib import Path

#: Resolution of the drawings on the page (the committed figures use their own).
DPI = 110


def draw(app) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import apo_sym
    from apo_sym import figures

    root = Path(app.srcdir).parent
    records = figures.load_states(root / "proofs" / "states.json")
    graph = apo_sym.transition_graph()
    out = Path(app.srcdir) / "api" / "generated"
    out.mkdir(parents=True, exist_ok=True)
    for name, make in (("fig22", figures.figure22), ("fig23", figures.figure23)):
        make(graph, records).savefig(out / f"{name}.png", dpi=DPI)


def setup(app):
    app.connect("builder-inited", draw)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
