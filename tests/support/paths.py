"""Where the repository's files are, for tests at any depth of ``tests/``."""

from pathlib import Path

#: The repository root (``tests/``'s parent).
ROOT = Path(__file__).resolve().parents[2]
