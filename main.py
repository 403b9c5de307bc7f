"""Vehicles: ``python main.py`` opens the game; ``run LEVEL`` runs one headless (see --help)."""

import sys

from vehicles.run.cli import main

if __name__ == "__main__":
    sys.exit(main())
