"""The `apo-sym modes` command and `apo-sym figures --modes`."""

from __future__ import annotations

import json

import numpy as np
import pytest

from apo_sym.apo3d import CUBE_OBJ
from apo_sym.cli.main import main
from apo_sym.modes import (
    contact_modes,
    to_matlab,
    write_modes,
)

from ..support.modes import (
    BOX,
    box_obj,
    cube_floor,
    cube_wall_x,
)
from ..support.paths import ROOT


def test_cli_planar_and_spatial(tmp_path, capsys):
    planar = tmp_path / "box.json"
    planar.write_text(
        json.dumps([{"label": "box", "contacts": [[[0, 0], [0, 1]], [[1, 0], [0, 1]]]}])
    )
    assert main(["modes", str(planar), "--friction", "--format", "matlab"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("# box: 10 modes")
    assert sorted(tuple(map(int, line.split())) for line in out[1:]) == sorted(
        tuple(r) for r in to_matlab(contact_modes(BOX, friction=True))
    )
    spatial = tmp_path / "cube.json"
    spatial.write_text(
        json.dumps(
            {"configurations": [{"contacts": [[list(p), list(n)] for p, n in cube_floor()]}]}
        )
    )
    assert main(["modes", str(spatial), "--planes", "2", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["configurations"][0]["modes"]) == 196
    csv = tmp_path / "box.csv"
    csv.write_text("config,px,py,nx,ny\nb,0,0,0,1\nb,1,0,0,1\n")
    assert main(["modes", str(csv), "--format", "modus"]) == 0
    assert capsys.readouterr().out.splitlines()[1:] == ["00", "0-", "-0", "--"]


def test_cli_npz_and_errors(tmp_path, capsys):
    path = tmp_path / "m.npz"
    np.savez(path, A=np.array([[0, -1, 0], [0, -1, -0.9999999999999889]]), b=np.zeros(2))
    assert main(["modes", str(path), "--format", "contact_modes"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[1:] == ["c c", "c s", "s c", "s s"]
    assert main(["modes", str(tmp_path / "missing.npz")]) == 2
    assert "error" in capsys.readouterr().err
    bad = tmp_path / "cube.json"
    bad.write_text(json.dumps([[[[0, 0, 0], [0, 0, 1]]]]))
    assert main(["modes", str(bad), "--planes", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "planes" in err


def test_cli_figures_modes_regenerates_the_committed_figures(tmp_path):
    """`apo-sym figures --modes` writes the figures committed under figures/."""

    from apo_sym.cli.main import main

    assert main(["figures", "--modes", "--out", str(tmp_path)]) == 0
    committed = ROOT / "figures"
    written = sorted(tmp_path.iterdir())
    assert written and all(p.read_bytes() == (committed / p.name).read_bytes() for p in written)
    assert main(["figures", "--modes", "--spatial", "--out", str(tmp_path)]) == 2


def test_cli_cs_and_count(tmp_path, capsys):
    planar = tmp_path / "box.json"
    planar.write_text(
        json.dumps([{"label": "box", "contacts": [[[0, 0], [0, 1]], [[1, 0], [0, 1]]]}])
    )
    assert main(["modes", str(planar), "--friction", "--cs", "00", "--format", "modus"]) == 0
    assert capsys.readouterr().out.splitlines()[1:] == ["0000", "00++", "00--"]
    assert main(["modes", str(planar), "--friction", "--count"]) == 0
    assert capsys.readouterr().out == "box\t10\n"
    assert main(["modes", str(planar), "--friction", "--count", "--json"]) == 0
    counted = json.loads(capsys.readouterr().out)
    assert counted == {"configurations": [{"label": "box", "count": 10}]}
    path = ROOT / "tests" / "data" / "anchors" / "ss_modes" / "box-1.npz"
    assert main(["modes", str(path), "--friction", "--count"]) == 0
    assert capsys.readouterr().out == "box-1\t196\n"
    assert main(["modes", str(planar), "--cs", "0+"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cs must be" in err


def test_cli_matlab_without_friction_is_one_line(tmp_path, capsys):
    planar = tmp_path / "box.json"
    planar.write_text(json.dumps([{"label": "b", "contacts": [[[0, 0], [0, 1]]]}]))
    assert main(["modes", str(planar), "--format", "matlab"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1


def test_cli_names_the_formats_it_reads(tmp_path, capsys):
    path = tmp_path / "c.parquet"
    path.write_bytes(b"PAR1")
    assert main(["modes", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "modes are read from .npz, .json, .csv" in err
    assert "--format" not in err  # the option of modes chooses the output format


def test_cli_tiny_floats_and_too_many_planes(tmp_path, capsys):
    tiny = tmp_path / "tiny.npz"  # an OverflowError in the witness check of round 2
    np.savez(
        tiny, A=np.array([[-1e-200, 0, 1e-200], [0, -1e-200, 1e-200], [1e-200, 1e-200, -3e-200]])
    )
    assert main(["modes", str(tiny)]) == 0
    from apo_sym.modes import enumerate_modes

    exact = len(enumerate_modes([[-1, 0, 1], [0, -1, 1], [1, 1, -3]]))  # the same proportions
    assert capsys.readouterr().out.startswith(f"# tiny: {exact} modes")
    cube = tmp_path / "cube.json"
    contacts = [{"point": [x, 0, 0], "normal": [0, 0, 1]} for x in (0, 1)]
    cube.write_text(json.dumps({"configurations": [{"label": "c", "contacts": contacts}]}))
    assert main(["modes", str(cube), "--planes", "1000000"]) == 2
    assert "at most PLANES_LIMIT = 32" in capsys.readouterr().err


def test_cli_modes_of_meshes(tmp_path, capsys):
    cube, slab, wall = (tmp_path / n for n in ("cube.obj", "slab.obj", "wall.obj"))
    cube.write_text(CUBE_OBJ)
    slab.write_text(box_obj((-2, -2, -1), (3, 3, 0)))
    wall.write_text(box_obj((-1, -2, 0), (0, 3, 3)))
    assert main(["modes", str(cube), "--on", str(slab), "--format", "modus"]) == 0
    out = capsys.readouterr().out.splitlines()
    listed = [line for line in out if line.startswith("# contact ")]
    assert len(listed) == 4 and all(line.endswith("normal (0, 0, 1) face-face") for line in listed)
    assert out[4].startswith("# cube.obj on slab.obj: 10 modes")
    points = [tuple(int(v) for v in line.split("(")[1].split(")")[0].split(",")) for line in listed]
    assert sorted(out[5:]) == sorted(
        write_modes(contact_modes([(p, (0, 0, 1)) for p in points]), "modus")
    )
    argv = ["modes", str(cube), "--on", str(slab), "--on", str(wall), "--planes", "2", "--json"]
    assert main(argv) == 0
    (config,) = json.loads(capsys.readouterr().out)["configurations"]
    got = [(tuple(map(int, d["point"])), tuple(map(int, d["normal"]))) for d in config["detected"]]
    assert sorted(got) == sorted(cube_floor() + cube_wall_x())
    assert {d["fixed"] for d in config["detected"]} == {"slab.obj", "wall.obj"}
    assert len(config["modes"]) == len(contact_modes(got, planes=2)) == 228


def test_cli_meshes_refused_with_one_line(tmp_path, capsys):
    cube, slab = tmp_path / "cube.obj", tmp_path / "slab.obj"
    cube.write_text(CUBE_OBJ)
    slab.write_text(box_obj((-2, -2, -1), (3, 3, 0)))
    (tmp_path / "open.obj").write_text(CUBE_OBJ.rsplit("f", 1)[0])
    (tmp_path / "far.obj").write_text(box_obj((5, 5, 5), (6, 6, 6)))
    (tmp_path / "deep.obj").write_text(box_obj((-2, -2, -1), (3, 3, 0.5)))
    cases = [
        ([str(tmp_path / "open.obj"), "--on", str(slab)], "not closed"),
        ([str(cube), "--on", str(tmp_path / "far.obj")], "does not touch"),
        ([str(cube), "--on", str(tmp_path / "deep.obj")], "overlap"),
        ([str(cube)], "--on FIXED"),
        ([str(tmp_path / "x.json"), "--on", str(slab)], "--on FIXED"),
    ]
    for argv, message in cases:
        assert main(["modes", *argv]) == 2
        captured = capsys.readouterr()
        assert captured.out == "" and captured.err.count("\n") == 1 and message in captured.err


@pytest.mark.parametrize(
    "argv",
    [
        ["--modes", "--states", "proofs/states.json"],
        ["--modes", "--transitions", "proofs/transitions.json"],
        ["--spatial", "--transitions", "proofs/transitions.json"],
    ],
)
def test_figures_refuses_an_input_option_its_figures_do_not_read(tmp_path, capsys, argv):
    assert main(["figures", *argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].endswith(" not read")
    assert not (tmp_path / "out").exists()
