"""``python -m vehicles``: the same command line as ``main.py`` and the ``vehicles`` command."""

import sys

from vehicles.run.cli import main

if __name__ == "__main__":
    sys.exit(main())
