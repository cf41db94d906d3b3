"""``python -m apo_sym`` runs the command line."""

import sys

from apo_sym.cli.main import main

if __name__ == "__main__":
    sys.exit(main())
