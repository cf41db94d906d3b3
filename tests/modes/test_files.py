"""Mode files in the library: the format registry (apo_sym.modes.formats) and the input
files of the enumerator (apo_sym.modes.files)."""

import json

import numpy as np
import pytest

from apo_sym.cli.main import main
from apo_sym.errors import InputFileError, InvalidContactError, InvalidInputError
from apo_sym.modes import (
    FORMATS,
    MODE_FORMATS,
    ModeFormat,
    contact_modes,
    file_modes,
    is_matrix_file,
    load_npz,
    modes_from_npz,
    read_modes,
    stored_modes,
    to_matlab,
    write_modes,
)

from ..support.paths import ROOT
from .anchor_files import B_ROUND_OFF, CS_COUNTS, SS_COUNTS

BOX = [((0, 0), (0, 1)), ((1, 0), (0, 1))]
CUBE = [((0, 0, 0), (0, 0, 1)), ((1, 0, 0), (0, 0, 1)), ((0, 1, 0), (0, 0, 1))]


def keys(ms):
    return [m.key for m in ms]


# --- the registry -----------------------------------------------------------------------


def test_registry_is_the_formats():
    assert list(MODE_FORMATS) == list(FORMATS) == ["apo", "modus", "contact_modes", "matlab"]
    assert all(name == f.name and f.description for name, f in MODE_FORMATS.items())


@pytest.mark.parametrize("fmt", list(MODE_FORMATS))
def test_every_format_reads_back_what_it_writes(fmt):
    ms = contact_modes(BOX, friction=True)
    lines = write_modes(ms, fmt)
    assert len(lines) == len(ms)
    assert read_modes(lines, fmt, 2, 1) == keys(ms)


@pytest.mark.parametrize("fmt", ["apo", "modus", "contact_modes"])
def test_cs_and_spatial_modes_read_back(fmt):
    cs = contact_modes(BOX)
    assert read_modes(write_modes(cs, fmt), fmt, 2) == keys(cs)
    spatial = contact_modes(CUBE, planes=2)
    assert read_modes(write_modes(spatial, fmt), fmt, 3, 2) == keys(spatial)


def test_lines_are_the_converters_output():
    ms = contact_modes(BOX, friction=True)
    assert write_modes(ms, "matlab") == [" ".join(map(str, row)) for row in to_matlab(ms)]
    assert write_modes(ms)[0] == "0000\tdim=0\tstate=A1\t0,0,0"  # the zero twist


def test_registry_errors():
    ms = contact_modes(BOX)
    with pytest.raises(InvalidInputError, match=r"unknown mode format 'x' \(known: apo, modus"):
        write_modes(ms, "x")
    with pytest.raises(InvalidInputError, match="one tangent row per contact"):
        write_modes(ms, "matlab")
    with pytest.raises(InvalidInputError, match="matlab lines must hold integers"):
        read_modes(["1 x"], "matlab", 2, 1)
    with pytest.raises(InvalidInputError, match="modus string"):
        read_modes(["0+"], "modus", 2, 1)


LETTER_KEYS = {"s": ("-", ()), "f": ("0", (0,)), "r": ("0", (1,)), "l": ("0", (-1,))}


def read_letters(lines, n, k):
    return [
        ("".join(LETTER_KEYS[c][0] for c in s), tuple(LETTER_KEYS[c][1] for c in s)) for s in lines
    ]


LETTERS = ModeFormat("letters", lambda ms: ms.letters(), read_letters, "s/f/r/l per contact")


def test_a_new_format_is_one_entry(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(MODE_FORMATS, "letters", LETTERS)
    ms = contact_modes(BOX, friction=True)
    assert read_modes(write_modes(ms, "letters"), "letters", 2, 1) == keys(ms)
    path = tmp_path / "box.json"
    path.write_text(json.dumps([{"label": "box", "contacts": [list(map(list, c)) for c in BOX]}]))
    assert main(["modes", str(path), "--friction", "--format", "letters"]) == 0
    assert capsys.readouterr().out.splitlines()[1:] == ms.letters()
    with pytest.raises(SystemExit):
        main(["modes", "-h"])
    assert "--format {apo,modus,contact_modes,matlab,letters}" in capsys.readouterr().out


# --- input files ------------------------------------------------------------------------


def test_file_modes_of_planar_spatial_and_matrix_files(tmp_path):
    csv = tmp_path / "box.csv"
    csv.write_text("config,px,py,nx,ny\nbox,0,0,0,1\nbox,1,0,0,1\n")
    [f] = file_modes(csv, friction=True)
    expected = keys(contact_modes(BOX, friction=True))
    assert (f.label, f.kind, keys(f.modes)) == ("box", "planar", expected)
    cube = tmp_path / "cube.json"
    cube.write_text(json.dumps({"configurations": [[list(map(list, c)) for c in CUBE]]}))
    [f] = file_modes(cube, planes=2)
    assert (f.label, f.kind, keys(f.modes)) == ("0", "spatial", keys(contact_modes(CUBE, planes=2)))
    npz = tmp_path / "m.npz"
    np.savez(npz, A=np.array([[0, -1.0, 0], [0, -1, -1]]), b=np.zeros(2), T=np.eye(3)[[0, 0]])
    [f] = file_modes(npz, friction=True)
    assert (f.label, f.kind, keys(f.modes)) == ("m", "matrices", keys(modes_from_npz(npz)))
    assert is_matrix_file(npz) and not is_matrix_file(cube)


def test_file_modes_errors_name_the_file_and_configuration(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps([{"label": "flat", "contacts": [[[0, 0, 0], [0, 0, 0]]]}]))
    with pytest.raises(InvalidContactError, match=r"bad\.json: configuration flat: .*non-zero"):
        list(file_modes(bad))
    with pytest.raises(InputFileError, match=r"missing\.npz: not a readable \.npz file"):
        list(file_modes(tmp_path / "missing.npz"))


def test_a_deeply_nested_json_file_is_one_error_line(tmp_path, capsys):
    deep = tmp_path / "deep.json"
    deep.write_text("[" * 3000 + "]" * 3000)
    assert main(["modes", str(deep)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "nested too deeply" in err


def test_npz_input(tmp_path):
    path = tmp_path / "box.npz"
    np.savez(path, A=np.array([[0, -1.0, 0], [0, -1, -1]]), b=np.zeros((2, 1)), T=np.eye(3)[[0, 0]])
    ms = modes_from_npz(path)
    assert sorted(ms.letters()) == "ff fs ll ls rr rs sf sl sr ss".split()
    A, _b, T = load_npz(path)
    assert A.shape == (2, 3) and T.shape == (2, 3)
    bad = tmp_path / "bad.npz"
    np.savez(bad, A=np.ones((2, 3)), b=np.ones(3))
    with pytest.raises(InputFileError, match="one entry per row"):
        load_npz(bad)


# --- the anchors' files ------------------------------------------------------------------

ANCHORS = ROOT / "tests" / "data" / "anchors"


@pytest.mark.parametrize("case", list(CS_COUNTS))
def test_anchor_cs_files_load_and_give_the_reference_counts(case):
    path = ANCHORS / "cs_modes" / f"{case}.npz"
    stored = stored_modes(path)
    ms = modes_from_npz(path, friction=False)
    assert stored.kind == "cs" and len(stored.keys) == CS_COUNTS[case]
    assert set(keys(ms)) == set(stored.keys)
    assert len(ms) == CS_COUNTS[case]
    # b's round-off is snapped and recorded, like every other snapped entry
    b = [e for e in ms.snapped if e.matrix == "b"]
    assert len(b) == ms.n_contacts and all(e.value == B_ROUND_OFF and e.exact == 0 for e in b)


@pytest.mark.parametrize("case", list(SS_COUNTS))
def test_anchor_ss_files_load_and_give_the_reference_counts(case, capsys):
    path = ANCHORS / "ss_modes" / f"{case}.npz"
    stored = stored_modes(path)
    ms = modes_from_npz(path, include_zero=False, include_separating=False)
    assert (stored.kind, stored.k, ms.k) == ("ss", 2, 2)
    assert len(stored.keys) == SS_COUNTS[case] == len(ms)
    assert set(keys(ms)) == set(stored.keys)
    assert main(["modes", str(path), "--friction", "--format", "modus"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith(f"# {case}: {SS_COUNTS[case] + 2} modes")  # + zero, all-separating


def test_the_anchor_files_are_what_the_generator_writes(tmp_path):
    from .anchor_files import write_cs

    assert write_cs("box-1", tmp_path).read_bytes() == (ANCHORS / "cs_modes/box-1.npz").read_bytes()


def test_b_that_is_not_round_off_is_refused(tmp_path):
    path = tmp_path / "affine.npz"
    np.savez(path, A=np.array([[0, -1.0, 0], [0, -1, -1]]), b=np.array([[1e-17], [0.25]]))
    with pytest.raises(InputFileError, match=r"row 1 has b = 0\.25"):
        modes_from_npz(path)
    tiny = tmp_path / "tiny.npz"  # relative to a row of 1e-200, 1e-205 is no round-off
    np.savez(tiny, A=np.array([[0, -1e-200, 0]]), b=np.array([1e-205]))
    with pytest.raises(InputFileError, match="b must be 0"):
        modes_from_npz(tiny)
    np.savez(tiny, A=np.array([[0, -1e-200, 0]]), b=np.array([1e-217]))  # but 1e-217 is
    assert modes_from_npz(tiny).snapped[-1].matrix == "b"
    np.savez(tiny, A=np.array([[0, -1e-200, 0], [1e-200, -3e-200, 0]]), b=np.zeros(2))
    assert len(modes_from_npz(tiny)) == 4


@pytest.mark.parametrize(
    ("content", "match"),
    [
        (b"", "the file is empty"),
        (b"PK\x03\x04 truncated", "not a readable .npz file"),
        (b"\x93NUMPY junk", "not a readable .npz file"),
    ],
)
def test_broken_npz_files_are_one_error(tmp_path, capsys, content, match):
    path = tmp_path / "broken.npz"
    path.write_bytes(content)
    with pytest.raises(InputFileError, match=match):
        load_npz(path)
    assert main(["modes", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and match in err


def test_a_truncated_anchor_file_and_a_single_array_are_one_error(tmp_path):
    data = (ANCHORS / "cs_modes/box-1.npz").read_bytes()
    cut = tmp_path / "cut.npz"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(InputFileError, match="not a readable"):
        load_npz(cut)
    single = tmp_path / "single.npz"
    with open(single, "wb") as f:
        np.save(f, np.eye(3))
    with pytest.raises(InputFileError, match=r"single \.npy"):
        load_npz(single)
