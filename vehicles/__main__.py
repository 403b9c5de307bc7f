"""``python -m vehicles``: the same command line as ``main.py`` and the ``vehicles`` command."""

import sys

from vehicles.run.entry import command_line

if __name__ == "__main__":
    sys.exit(command_line())
