"""Where the project's shipped files live: the ``levels/`` and ``assets/`` folders.

In the repository (or an editable install) they sit beside the package. A wheel ships them as
data files (``pyproject.toml``, ``[tool.setuptools.data-files]``), which pip installs under the
environment's data folder as ``share/vehicles/levels`` and ``share/vehicles/assets``; the first
place that holds both (the theme as the mark: :data:`MARK`) wins.
"""

from __future__ import annotations

import site
import sys
import sysconfig
from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parent.parent
SHARE = Path("share") / "vehicles"  # under an install's data folder
MARK = Path("assets") / "theme.json"  # a file that only our shipped folders hold


def _candidates() -> list[Path]:
    bases = [sysconfig.get_path("data"), sys.prefix, sys.base_prefix, site.USER_BASE]
    return [PROJECT_ROOT] + [Path(base) / SHARE for base in bases if base]


def shipped_root() -> Path:
    """The folder holding ``levels/`` and ``assets/``: the repository's, else the install's."""
    for candidate in _candidates():
        if (candidate / "levels").is_dir() and (candidate / MARK).is_file():
            return candidate
    return PROJECT_ROOT


SHIPPED_ROOT = shipped_root()
LEVELS_DIR = SHIPPED_ROOT / "levels"
ASSETS_DIR = SHIPPED_ROOT / "assets"
CAMPAIGN_FILE = LEVELS_DIR / "campaign.toml"  # the campaign's levels in order (not a level)


def shipped_levels() -> list[Path]:
    """Every level file in ``levels/`` (the campaign's are in ``levels/campaign/``), by name."""
    return sorted(p for p in LEVELS_DIR.glob("*.toml") if p != CAMPAIGN_FILE)


def shipped_files() -> list[Path]:
    """Every file ``check`` looks at by default: the shipped levels, the campaign file and the
    campaign's levels."""
    return [*shipped_levels(), CAMPAIGN_FILE, *sorted((LEVELS_DIR / "campaign").glob("*.toml"))]
