import subprocess
import sys

from apo_sym.cli.main import main


def test_states_prints_the_eighteen_states(capsys):
    assert main(["states"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 19 and lines[1].split()[0] == "S" and lines[-1].split()[0] == "B1"


def test_module_entry_point_runs():
    out = subprocess.run(
        [sys.executable, "-m", "apo_sym", "states"], capture_output=True, text=True, check=True
    )
    assert "A1" in out.stdout


def test_unknown_command_exits_non_zero():
    out = subprocess.run([sys.executable, "-m", "apo_sym", "nope"], capture_output=True, text=True)
    assert out.returncode == 2 and "invalid choice" in out.stderr


def test_output_into_a_closed_pipe_is_not_an_error():
    proc = subprocess.Popen(
        [sys.executable, "-m", "apo_sym", "states"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    proc.stdout.close()  # nobody reads: the first write raises BrokenPipeError
    _, err = proc.communicate()
    assert proc.returncode == 0 and b"error" not in err and b"Traceback" not in err
