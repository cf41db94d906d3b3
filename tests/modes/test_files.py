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
    to_matlab,
    write_modes,
)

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
    np.savez(bad, A=np.ones((2, 3)), b=np.ones(2))
    with pytest.raises(InputFileError, match="b must be zeros"):
        load_npz(bad)
