"""Vehicles: ``python main.py`` opens the game; ``run LEVEL`` runs one headless (see --help)."""

import sys

from vehicles.run.entry import command_line

if __name__ == "__main__":
    sys.exit(command_line())
