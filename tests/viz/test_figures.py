"""figures: Table 1 from classified witnesses, deterministic figures, and the CLI."""

import json
from pathlib import Path
from types import SimpleNamespace

import matplotlib
import pytest

from apo_sym import STATE_TABLE, Contact, State, VerificationError
from apo_sym.cli.main import build_parser, main
from apo_sym.errors import OutputError
from apo_sym.exact import rational_str
from apo_sym.proofs import load_states
from apo_sym.transitions import load_transitions
from apo_sym.viz.figures import (
    figure23,
    merged_graph,
    node_name,
    table1_csv,
    table1_markdown,
    table1_rows,
    table1_tex,
)
from apo_sym.viz.output import save_figure

from ..support.cases import WITNESSES
from ..support.paths import ROOT

matplotlib.use("Agg")


def certificate(witnesses=WITNESSES):
    """A states.json in the certificate's format, from the hand witnesses."""
    out = []
    for state, info in STATE_TABLE.items():
        w = [Contact(p, n).as_list() for p, n in witnesses[state.value]]
        out.append(
            {
                "name": state.value,
                "rank": info.rank,
                "astar_face_dims": list(info.astar_face_dims),
                "t_face_dims": list(info.t_face_dims),
                "min_contacts": len(w),
                "witness": [[rational_str(v) for v in c] for c in w],
            }
        )
    return out


@pytest.fixture
def states_file(tmp_path):
    path = tmp_path / "states.json"
    path.write_text(json.dumps(certificate()))
    return path


#: A small graph in transitions.json's format (not the derived one): enough to exercise
#: merging, parallel T/R edges and levels.
EDGES = [
    ("S", "A", "T", "T1"),
    ("S", "A", "R", "R1"),
    ("A", "A1", "T", "T2"),
    ("A", "C", "T", "T3"),
    ("A", "C1", "T", "T4"),
    ("C", "C1", "T", "T5"),
    ("A", "E", "R", "R2"),
    ("S", "E2", "R", "R3"),
]


def transitions(edges=EDGES):
    def contacts(name):
        return [[rational_str(v) for v in Contact(p, n).as_list()] for p, n in WITNESSES[name]]

    return [
        {
            "source": u,
            "target": v,
            "motion": m,
            "macro": k,
            "witness": contacts(v),
            "witness_after": contacts(u),
        }
        for u, v, m, k in edges
    ]


@pytest.fixture
def transitions_file(tmp_path):
    path = tmp_path / "transitions.json"
    path.write_text(json.dumps(transitions()))
    return path


def test_table1_rows_are_computed_and_match_the_state_table(states_file):
    rows = table1_rows(load_states(states_file))
    assert [r[0] for r in rows] == [s.value for s in STATE_TABLE]
    for (_name, rank, d, faces, t_faces), info in zip(rows, STATE_TABLE.values(), strict=True):
        assert (rank, d) == (info.rank, 3 - info.rank)
        assert faces == ", ".join(map(str, info.astar_face_dims))
        assert t_faces == ", ".join(map(str, info.t_face_dims))
    assert rows[8] == ("A1", 2, 1, "1, 2, 3", "1, 2")


def test_table_formats(states_file):
    rows = table1_rows(load_states(states_file))
    md = table1_markdown(rows).splitlines()
    assert (
        len(md) == 20
        and md[0].startswith("| state | rank r |")
        and md[-1] == ("| B1 | 3 | 0 | 0, 1, 2, 3 | 0, 1, 2 |")
    )
    csv_lines = table1_csv(rows).splitlines()
    assert csv_lines[0] == "state,rank,d,astar_faces,t_faces"
    assert csv_lines[3] == 'A,1,2,"2, 3","1, 2"'
    tex = table1_tex(rows)
    assert (
        tex.startswith(r"\begin{tabular}{lcccc}") and r"A$_{1}$ & 2 & 1 & 1, 2, 3 & 1, 2 \\" in tex
    )


def test_figures_are_deterministic(states_file, transitions_file, tmp_path):
    # (Figures 20-21 are also compared byte for byte with the committed copies below.)
    graph, records = load_transitions(transitions_file), load_states(states_file)
    first = save_figure(figure23(graph, records), tmp_path / "a")
    second = save_figure(figure23(graph, records), tmp_path / "b")
    for p, q in zip(first, second, strict=True):
        assert p.read_bytes() == q.read_bytes(), p.name
    svg = first[1].read_text()
    assert "<dc:date>" not in svg and "apo-sym figures" in svg


def test_every_figure_file_is_written_by_save_figure():
    viz = ROOT / "apo_sym" / "viz"
    writers = sorted(p.name for p in viz.glob("*.py") if ".savefig(" in p.read_text())
    assert writers == ["output.py"]


def test_save_figure_checks_the_files_and_keeps_the_previous_ones(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    (tmp_path / "f.png").write_bytes(b"old")
    fig = Figure(figsize=(1, 1))
    first = save_figure(fig, tmp_path / "g", ("png",), dpi=20)
    assert [p.name for p in first] == ["g.png"] and first[0].stat().st_size > 0

    def truncated(self, fname, **kwargs):
        Path(fname).write_bytes(b"\x89PNG\r\n\x1a\nhalf")

    monkeypatch.setattr(Figure, "savefig", truncated)
    with pytest.raises(OutputError, match=r"f.png: the written PNG is incomplete"):
        save_figure(fig, tmp_path / "f")
    assert (tmp_path / "f.png").read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png", "g.png"]


def test_cli_options(states_file, transitions_file, tmp_path):
    args = build_parser().parse_args(
        ["figures", "--out", str(tmp_path), "--transitions", str(transitions_file)]
    )
    assert args.out == tmp_path and args.transitions == transitions_file
    assert args.states is None  # the default, proofs/states.json (spatial: its own), not given
    assert build_parser().parse_args(["figures", "--out", "x"]).transitions is None


def test_cli_reports_a_missing_certificate(tmp_path, capsys):
    missing = tmp_path / "nope.json"
    assert main(["figures", "--out", str(tmp_path), "--states", str(missing)]) == 2
    assert "apo-sym figures: error: No such file or directory" in capsys.readouterr().err


def write(tmp_path, data):
    path = tmp_path / "bad.json"
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


def test_certificate_errors(tmp_path):
    with pytest.raises(VerificationError, match="not valid JSON"):
        load_states(write(tmp_path, "{"))
    with pytest.raises(VerificationError, match="expected a list of state entries"):
        load_states(write(tmp_path, "3"))
    with pytest.raises(VerificationError, match="expected an object with keys"):
        load_states(write(tmp_path, [{"name": "S"}]))
    bad = certificate()
    bad[2]["witness"] = [["0", "0", "1"]]
    with pytest.raises(
        VerificationError, match=r"entry 2: a witness contact is \[px, py, nx, ny\]"
    ):
        load_states(write(tmp_path, bad))
    wrong = certificate({**WITNESSES, "A": WITNESSES["A1"]})
    with pytest.raises(VerificationError, match="the witness of A classifies as A1"):
        load_states(write(tmp_path, wrong))
    faces = certificate()
    faces[3]["t_face_dims"] = [0, 1]
    with pytest.raises(VerificationError, match="certificate says"):
        load_states(write(tmp_path, faces))
    minimum = certificate()
    minimum[1]["min_contacts"] = 1
    with pytest.raises(VerificationError, match="has 2 contacts, but its minimum is stated as 1"):
        load_states(write(tmp_path, minimum))
    with pytest.raises(VerificationError, match="must be the 18 of Table 1 in order"):
        load_states(write(tmp_path, certificate()[::-1]))


def test_transitions_load_and_merge_as_in_the_paper(transitions_file):
    graph = load_transitions(transitions_file)
    assert graph.number_of_edges() == len(EDGES)
    assert {d["motion"] for *_e, d in graph.edges(data=True)} == {"T", "R"}
    merged = merged_graph(graph)
    cc1, ee = (State.C, State.C1), (State.E, State.E2)
    assert set(merged.nodes) == {(State.S,), (State.A,), (State.A1,), cc1, ee}
    edges = {(u, v, d["motion"]): d["macro"] for u, v, d in merged.edges(data=True)}
    assert edges[((State.A,), cc1, "T")] == "T3/T4"  # joined; C->C1 is inside the node
    assert edges[((State.S,), (State.A,), "T")] == "T1"
    assert edges[((State.S,), (State.A,), "R")] == "R1"
    assert len(edges) == 6 and node_name(ee) == "(E, E2)"


def test_procedure_graph_labels_every_merged_edge(states_file, transitions_file):
    fig = figure23(load_transitions(transitions_file), load_states(states_file))
    texts = {t.get_text() for t in fig.axes[0].texts}
    assert {"T1", "R1", "T2", "T3/T4", "R2", "R3", "(C, C1)", "(E, E1, E2)", "2 contacts"} <= texts
    title = fig._suptitle.get_text()
    assert "17 states, 8 transitions (5 translation T, 3 rotation R), drawn on 13 nodes" in title
    assert len(fig.axes) == 1  # no macros attached: labels only, no key


def test_procedure_graph_key_lists_every_attached_macro(states_file, transitions_file):
    graph = load_transitions(transitions_file)
    for u, v, data in graph.edges(data=True):  # what macros.procedure_graph attaches
        data["procedure"] = SimpleNamespace(description=f"{u}-to-{v}, do {data['macro']}")
    fig = figure23(graph, load_states(states_file))
    key = {t.get_text() for t in fig.axes[1].texts}
    assert {"translation macros", "rotation macros", "S→A", "A→C1", "do T4", "do R3"} <= key
    assert {e[3] for e in EDGES} <= key


def test_transition_errors(tmp_path):
    with pytest.raises(VerificationError, match="expected a list of transition entries"):
        load_transitions(write(tmp_path, {"edges": []}))
    with pytest.raises(VerificationError, match="expected an object with keys"):
        load_transitions(write(tmp_path, [{"source": "S"}]))
    bad = transitions()
    bad[0]["motion"] = "X"
    with pytest.raises(VerificationError, match="motion must be 'T' or 'R'"):
        load_transitions(write(tmp_path, bad))
    bad = transitions()
    bad[0]["source"] = "Q"
    with pytest.raises(VerificationError, match="'Q' is not a valid State"):
        load_transitions(write(tmp_path, bad))
    bad = transitions()
    bad[0]["witness"] = transitions([("S", "B", "T", "T1")])[0]["witness"]
    with pytest.raises(VerificationError, match=r"the witness of S->A classifies as B, expected A"):
        load_transitions(write(tmp_path, bad))
    bad = transitions()
    del bad[1]["witness_after"]
    bad[0]["witness_after"] = bad[0]["witness"]
    with pytest.raises(
        VerificationError, match="witness_after of S->A classifies as A, expected S"
    ):
        load_transitions(write(tmp_path, bad))
    bad = transitions()
    bad[0]["witness_after"] = [["0", "0"]]
    with pytest.raises(VerificationError, match="a witness contact is"):
        load_transitions(write(tmp_path, bad))


# --- the committed outputs are current ---------------------------------------------------


def test_committed_tables_and_readme_are_current():
    rows = table1_rows(load_states(ROOT / "proofs" / "states.json"))
    committed = ROOT / "figures"
    assert (committed / "table1.md").read_text() == table1_markdown(rows)
    assert (committed / "table1.csv").read_text() == table1_csv(rows)
    assert (committed / "table1.tex").read_text() == table1_tex(rows)
    assert table1_markdown(rows) in (ROOT / "README.md").read_text()
    assert (
        "![Figure 20: the 18 contact states](figures/fig20.png)" in (ROOT / "README.md").read_text()
    )


def test_cli_regenerates_the_committed_outputs_byte_for_byte(tmp_path, capsys):
    """`apo-sym figures` (graph derived, not read) reproduces every committed file."""
    out = tmp_path / "out"
    assert (
        main(["figures", "--out", str(out), "--states", str(ROOT / "proofs" / "states.json")]) == 0
    )
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted(
        ["table1.md", "table1.csv", "table1.tex"]
        + [f"fig{n}.{ext}" for n in (20, 21, 22, 23) for ext in ("png", "svg")]
    )
    assert len(capsys.readouterr().out.splitlines()) == len(names)
    pinned = _rendering_is_pinned()
    for name in names:
        new, committed = out / name, ROOT / "figures" / name
        if pinned or name.startswith("table1"):
            assert new.read_bytes() == committed.read_bytes(), name
        else:
            _assert_same_figure(new, committed)


#: RMS difference (0-255 grey levels) a compatible matplotlib may make to a committed PNG.
RENDERING_RMS_TOLERANCE = 2.0


def _rendering_is_pinned() -> bool:
    """True when the installed matplotlib is the one pinned in constraints/test.txt.

    Under the pins (``scripts/setup test``) the figures must match byte for byte;
    with another matplotlib (and the freetype its wheel bundles) they are compared
    as images instead, so a compatible upgrade does not fail the suite while a
    changed figure still does.
    """
    pins = dict(
        line.split("==", 1)
        for line in (ROOT / "constraints" / "test.txt").read_text().splitlines()
        if "==" in line and not line.startswith("#")
    )
    return pins.get("matplotlib") == matplotlib.__version__


def _assert_same_figure(new: Path, committed: Path) -> None:
    import xml.etree.ElementTree as ET

    if new.suffix == ".png":
        from matplotlib.testing.compare import compare_images

        diff = compare_images(str(committed), str(new), tol=RENDERING_RMS_TOLERANCE)
        assert diff is None, f"{new.name} differs from the committed figure: {diff}"
    else:  # svg: same drawing size and the same number of drawn elements
        a, b = ET.parse(new).getroot(), ET.parse(committed).getroot()
        assert (a.get("width"), a.get("height")) == (b.get("width"), b.get("height")), new.name
        assert abs(len(list(a.iter())) - len(list(b.iter()))) <= 0.01 * len(list(b.iter()))


def test_the_rendering_fallback_detects_a_changed_figure(tmp_path):
    """The image comparison used without the pins tells a different figure apart."""
    from PIL import Image

    committed = ROOT / "figures" / "fig20.png"
    changed = tmp_path / "fig20.png"
    image = Image.open(committed).convert("RGB")
    width, height = image.size
    image.paste((255, 0, 0), (0, 0, width // 3, height // 3))
    image.save(changed)
    _assert_same_figure(committed, committed)
    with pytest.raises(AssertionError, match="differs"):
        _assert_same_figure(changed, committed)
