"""The outputs of every command: committed together or not at all, with the umask's
permissions, cleaned up on termination, never at an empty path, named on a full disk."""

from __future__ import annotations

import contextlib
import errno
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from matplotlib.figure import Figure

from apo_sym.cli.main import main

from ..support.broken_files import STATES, TRANSITIONS
from ..support.fuzzing import blank_figures, leftovers, snapshot
from ..support.paths import ROOT

SCENE = ROOT / "examples" / "two_parts.yaml"


def one_error_line(capsys, command: str) -> str:
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"apo-sym {command}: error: "), captured.err
    return lines[0]


@contextlib.contextmanager
def umask(mask: int):
    previous = os.umask(mask)
    try:
        yield
    finally:
        os.umask(previous)


def configurations(path, count=5):
    data = np.zeros((count, 1, 4))
    data[..., 3] = 1
    np.save(path, data)
    return path


# --- all or nothing --------------------------------------------------------------------


def test_figures_commits_all_its_files_or_none(tmp_path, capsys):
    """The issue's case: table1.csv is a directory, so nothing may be replaced."""
    out = tmp_path / "d"
    (out / "table1.csv").mkdir(parents=True)
    (out / "table1.md").write_text("OLD\n")
    before = snapshot(tmp_path)
    argv = ["figures", "--out", str(out), "--states", str(STATES)]
    with blank_figures():
        assert main([*argv, "--transitions", str(TRANSITIONS)]) == 2
    assert "table1.csv: Is a directory" in one_error_line(capsys, "figures")
    assert (out / "table1.md").read_text() == "OLD\n"
    assert snapshot(tmp_path) == before and not leftovers(tmp_path)
    (out / "table1.csv").rmdir()
    with blank_figures():
        assert main([*argv, "--transitions", str(TRANSITIONS)]) == 0
    assert (out / "table1.md").read_text().startswith("| state |")
    assert not leftovers(tmp_path)


def test_transitions_writes_its_three_files_together(tmp_path, capsys):
    out = tmp_path / "t"
    (out / "transitions.dot").mkdir(parents=True)
    (out / "transitions.json").write_text("OLD")
    assert main(["transitions", "--samples", "0", "--out", str(out)]) == 2
    assert "transitions.dot" in one_error_line(capsys, "transitions")
    assert capsys.readouterr().out == ""  # the table is printed only once all is written
    assert sorted(p.name for p in out.iterdir()) == ["transitions.dot", "transitions.json"]
    assert (out / "transitions.json").read_text() == "OLD"


def test_plan_writes_program_and_pictures_only_when_every_stage_passed(
    tmp_path, capsys, monkeypatch
):
    import apo_sym.apo.execution as execution
    import apo_sym.viz.plan as plan_figures
    from apo_sym.errors import VerificationError

    def pictures(model, directory, program=None):
        (directory / "storyboard.txt").write_text("drawn")
        return [directory / "storyboard.txt"]

    def failed_check(model, program):
        raise VerificationError("the simulated program penetrates the base")

    monkeypatch.setattr(plan_figures, "write_plan_figures", pictures)
    monkeypatch.setattr(execution, "check_plan", failed_check)
    program, plots = tmp_path / "program.txt", tmp_path / "plots"
    argv = ["plan", str(SCENE), "-o", str(program), "--plot", str(plots)]
    assert main(argv) == 2
    assert "penetrates" in capsys.readouterr().err
    assert sorted(tmp_path.iterdir()) == []  # neither output, nor the directory made for them
    monkeypatch.undo()
    monkeypatch.setattr(plan_figures, "write_plan_figures", pictures)
    assert main([*argv, "--no-check"]) == 0
    assert program.read_text().strip() and (plots / "storyboard.txt").read_text() == "drawn"
    assert not leftovers(tmp_path)


def test_prove_spatial_runs_in_a_staging_directory(tmp_path, capsys, monkeypatch):
    import apo_sym.spatial.proofs as spatial_proofs
    from apo_sym.errors import VerificationError

    seen = {}

    def failing(out_dir, quick, say=None, progress=None):
        seen["reused"] = (out_dir / "spatial_states.json").read_text()
        (out_dir / "spatial_lemmas.json").write_text("{}")
        raise VerificationError("spatial_partition.json: a claim failed")

    monkeypatch.setattr(spatial_proofs, "run_spatial_proofs", failing)
    (tmp_path / "spatial_states.json").write_text('{"old": 1}')
    before = snapshot(tmp_path)
    assert main(["prove", "--spatial", "--quick", "--out", str(tmp_path)]) == 2
    assert "a claim failed" in one_error_line(capsys, "prove")
    assert seen["reused"] == '{"old": 1}'  # --quick starts from a copy of the certificates
    assert snapshot(tmp_path) == before


# --- permissions -----------------------------------------------------------------------


@pytest.mark.parametrize("mask", [0o022, 0o077])
def test_outputs_get_the_permissions_of_any_new_file(tmp_path, capsys, mask):
    source = configurations(tmp_path / "c.npy")
    with umask(mask):
        (tmp_path / "plain.txt").write_text("x")  # how any other file is created
        assert main(["classify", str(source), "--out", str(tmp_path / "s.npy")]) == 0
        assert main(["plan", "--no-check", str(SCENE), "-o", str(tmp_path / "p.txt")]) == 0
    expected = (tmp_path / "plain.txt").stat().st_mode & 0o777
    assert expected == 0o666 & ~mask
    for name in ("s.npy", "p.txt"):
        assert (tmp_path / name).stat().st_mode & 0o777 == expected, name


def test_a_replaced_output_keeps_its_permissions(tmp_path, capsys):
    source = configurations(tmp_path / "c.npy")
    out = tmp_path / "s.npy"
    out.write_text("old")
    out.chmod(0o640)
    with umask(0o077):
        assert main(["classify", str(source), "--out", str(out)]) == 0
    assert out.stat().st_mode & 0o777 == 0o640 and len(np.load(out)) == 5


# --- termination -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("signum", "status"), [(signal.SIGTERM, 143), (signal.SIGINT, 130), (signal.SIGHUP, 129)]
)
def test_a_terminated_classify_leaves_no_temporary_file(tmp_path, signum, status):
    """SIGTERM used to kill the process on the spot, leaving its .tmp.npy behind."""
    data = np.zeros((50_000, 1, 4))
    data[..., 3] = 1
    np.save(tmp_path / "c.npy", data)
    out = tmp_path / "out"
    out.mkdir()
    (out / "s.npy").write_text("OLD")
    command = [sys.executable, "-m", "apo_sym", "classify", str(tmp_path / "c.npy")]
    command += ["--chunk", "1", "--out", str(out / "s.npy")]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.monotonic() + 60
    while not any(p.name.endswith(".tmp.npy") for p in out.iterdir()):
        assert process.poll() is None and time.monotonic() < deadline, "never started writing"
        time.sleep(0.02)
    process.send_signal(signum)
    _, err = process.communicate(timeout=60)
    assert process.returncode == status, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert [p.name for p in out.iterdir()] == ["s.npy"]
    assert (out / "s.npy").read_text() == "OLD"


# --- where outputs may go --------------------------------------------------------------


@pytest.mark.parametrize(
    "argv",
    [
        ["classify", "c.npy", "--out", ""],
        ["figures", "--out", ""],
        ["prove", "--quick", "--out", ""],
        ["transitions", "--out", " "],
        ["plan", "x.yaml", "-o", ""],
        ["plan", "x.yaml", "--plot", ""],
    ],
)
def test_an_empty_output_path_is_refused(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exit:
        main(argv)
    assert exit.value.code == 2
    assert "an empty path" in one_error_line(capsys, argv[0])
    assert list(tmp_path.iterdir()) == []


def test_classify_out_may_not_be_its_input(tmp_path, capsys):
    source = configurations(tmp_path / "c.npy")
    data = source.read_bytes()
    assert main(["classify", str(source), "--out", str(source)]) == 2
    assert "is the input file" in one_error_line(capsys, "classify")
    assert source.read_bytes() == data


@pytest.mark.parametrize("count", ["0", "-2", "100000", "two"])
def test_workers_are_bounded(count, capsys):
    with pytest.raises(SystemExit):
        main(["prove", "--quick", "--out", "p", "--workers", count])
    assert "--workers" in one_error_line(capsys, "prove")


def test_an_unknown_option_is_the_sub_commands_error(capsys):
    with pytest.raises(SystemExit):
        main(["states", "--colour"])
    assert "unrecognized arguments: --colour" in one_error_line(capsys, "states")


# --- a full disk -----------------------------------------------------------------------


def test_figures_on_a_full_disk_names_the_file(tmp_path, capsys, monkeypatch):
    def full(self, fname, **options):
        with open(fname, "wb") as handle:
            handle.write(b"\x89PNG half")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    out = tmp_path / "figs"
    out.mkdir()
    (out / "fig20.png").write_bytes(b"OLD")
    before = snapshot(tmp_path)
    monkeypatch.setattr(Figure, "savefig", full)
    with blank_figures():
        argv = ["figures", "--out", str(out), "--states", str(STATES)]
        assert main([*argv, "--transitions", str(TRANSITIONS)]) == 2
    line = one_error_line(capsys, "figures")
    assert f"cannot write {out / 'fig20.png'}: No space left on device" in line
    assert snapshot(tmp_path) == before and not leftovers(tmp_path)


def test_a_table_on_a_full_disk_names_the_file(tmp_path, capsys, monkeypatch):
    import builtins

    import apo_sym._io.outputs as io_module

    class FullDisk:
        def __init__(self, handle):
            self.handle = handle

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.handle.close()

        def write(self, data):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    def full_open(path, mode="r", *args, **kwargs):
        handle = builtins.open(path, mode, *args, **kwargs)
        return FullDisk(handle) if "w" in mode else handle

    monkeypatch.setattr(io_module, "open", full_open, raising=False)  # the tables' writes
    with blank_figures():
        argv = ["figures", "--out", str(tmp_path / "f"), "--states", str(STATES)]
        assert main([*argv, "--transitions", str(TRANSITIONS)]) == 2
    assert "table1.md: No space left on device" in one_error_line(capsys, "figures")
    assert list(tmp_path.iterdir()) == []  # not even the directory made for the outputs


def test_classify_out_on_a_really_full_disk(tmp_path):
    """On a 64 KiB tmpfs (a user namespace: no root needed where the kernel allows it).

    The output used to be memory-mapped: a full disk then killed the process with
    SIGBUS and left its temporary file.
    """
    if shutil.which("unshare") is None:
        pytest.skip("no unshare(1)")
    disk = tmp_path / "disk"
    disk.mkdir()
    data = np.zeros((20_000, 1, 4))
    data[..., 3] = 1
    np.save(tmp_path / "c.npy", data)
    classify = f"{sys.executable} -m apo_sym classify {tmp_path / 'c.npy'} --out {disk}/s.npy"
    mount = f"mount -t tmpfs -o size=64k tmpfs {disk} || exit 99"
    script = f"{mount}; {classify}; echo status=$?; ls -A {disk}"
    done = subprocess.run(
        ["unshare", "--user", "--map-root-user", "--mount", "sh", "-c", script],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        check=False,
    )
    if done.returncode != 0:
        pytest.skip(f"no user namespace with a tmpfs here: {done.stderr.strip()[:100]}")
    assert done.stdout.split() == ["status=2"]  # and nothing left on the disk
    assert len(done.stderr.splitlines()) == 1
    assert f"cannot write {disk}/s.npy: No space left on device" in done.stderr


# --- nothing printed before an error ---------------------------------------------------


def test_modes_prints_nothing_before_its_error(tmp_path, capsys):
    box = tmp_path / "box.csv"
    box.write_text("config,px,py,nx,ny\nb,0,0,0,1\nb,1,0,0,1\n")
    assert main(["modes", str(box), "--format", "matlab"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert len(captured.err.splitlines()) == 1 and "tangent row" in captured.err
