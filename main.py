"""Vehicles: ``python main.py run LEVEL`` runs a level headless; ``check`` validates levels."""

import sys

from vehicles.run.cli import main

if __name__ == "__main__":
    sys.exit(main())
