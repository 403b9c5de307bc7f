"""Where the project's shipped files live: the level and asset folders beside the package."""

from __future__ import annotations

from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parent.parent
LEVELS_DIR = PROJECT_ROOT / "levels"
ASSETS_DIR = PROJECT_ROOT / "assets"


def shipped_levels() -> list[Path]:
    """Every level file in ``levels/``, sorted by name."""
    return sorted(LEVELS_DIR.glob("*.toml"))
