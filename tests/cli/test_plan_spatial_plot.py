"""``apo-sym plan SPATIAL.yaml --plot DIR``: the pictures of a 3-D plan, written only
when every stage passes."""

from __future__ import annotations

import matplotlib.image
import numpy as np
import yaml

import apo_sym.apo3d
from apo_sym.apo3d import EXAMPLE_SPATIAL_SCENE
from apo_sym.cli.main import main
from apo_sym.errors import VerificationError

from ..support.paths import ROOT


def _scene(tmp_path, **final):
    data = yaml.safe_load(yaml.safe_dump(EXAMPLE_SPATIAL_SCENE))
    data["observations"][0]["frames"][-1].update(final)
    path = tmp_path / "block.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_plot_writes_a_storyboard_and_a_motions_picture_per_part(capsys, tmp_path):
    out = tmp_path / "pictures"
    assert main(["plan", str(_scene(tmp_path)), "--plot", str(out)]) == 0
    assert "Execution check:" in capsys.readouterr().out
    names = sorted(p.name for p in out.iterdir())
    assert names == ["block-motions.png", "block-storyboard.png"]
    for name in names:
        image = matplotlib.image.imread(out / name)
        assert min(image.shape[:2]) > 300 and np.std(image[..., :3]) > 0.05


def test_a_plan_refused_by_recognition_writes_nothing(capsys, tmp_path):
    out = tmp_path / "pictures"
    assert main(["plan", str(_scene(tmp_path, offset=[0, 0, 1])), "--plot", str(out)]) == 2
    assert "touches nothing" in capsys.readouterr().err
    assert not out.exists() or not any(out.iterdir())


def test_a_plan_refused_by_the_check_writes_nothing(capsys, tmp_path, monkeypatch):
    def refuse(model, program):
        raise VerificationError("program command 3: refused for the test")

    monkeypatch.setattr(apo_sym.apo3d, "check_spatial_plan", refuse)
    out = tmp_path / "pictures"
    assert main(["plan", str(_scene(tmp_path)), "--plot", str(out), "-o", str(tmp_path / "p")]) == 2
    assert "refused for the test" in capsys.readouterr().err
    assert not out.exists() or not any(out.iterdir())
    assert not (tmp_path / "p").exists()


def test_a_tighter_max_penetration_refused_by_the_check_writes_nothing(capsys, tmp_path):
    data = yaml.safe_load((ROOT / "examples" / "spatial" / "tip_over_edge_3d.yaml").read_text())
    data["robot"] = {"max_penetration": 0.001}  # mm; the plan's rounding cuts deeper
    path = tmp_path / "tight.yaml"
    path.write_text(yaml.safe_dump(data))
    out = tmp_path / "pictures"
    assert main(["plan", str(path), "--plot", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "more than the allowed 0.001 mm (robot.max_penetration)" in err
    assert not out.exists() or not any(out.iterdir())
