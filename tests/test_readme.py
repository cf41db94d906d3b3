"""The README's examples run, and it opens with the two commands."""

import doctest
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_examples_run():
    result = doctest.testfile(
        str(README), module_relative=False, optionflags=doctest.ELLIPSIS, verbose=False
    )
    assert result.attempted > 0 and result.failed == 0


def test_readme_opens_with_the_main_job_and_the_test_command():
    lines = README.read_text(encoding="utf-8").splitlines()
    block = lines[lines.index("```bash") + 1 : lines.index("```")]
    assert [line.split()[0] for line in block] == ["scripts/main", "scripts/test"]
    assert "scripts/test" in (README.parent / ".ci" / "run").read_text(encoding="utf-8")
