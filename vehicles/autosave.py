"""Autosave: the player's work on each level, kept after every edit in the user's data folder.

Each level has one autosave file, the edited world as a level (so it is checked like any level
when offered back). It is written atomically (a temporary file, then a rename), so a game closed
or killed mid-write leaves the previous autosave whole (and the next save cleans up what the
killed write left, see :mod:`vehicles.atomic`). An autosave that cannot be read, for whatever
reason, is moved aside (``.corrupt`` added to its name, then ``.corrupt-2`` and so on, so an
earlier one is never overwritten) and reported, never loaded, and the level opens as shipped.
An autosave the player declined to restore is moved aside as ``.declined`` and not offered
again; the next edit starts a new autosave.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import platformdirs

from vehicles.atomic import write_atomic
from vehicles.errors import InputError
from vehicles.level.io import level_to_toml, load_level
from vehicles.level.schema import LevelSpec

APP_NAME = "vehicles"
CORRUPT_SUFFIX = ".corrupt"
DECLINED_SUFFIX = ".declined"
MAX_ASIDE = 1000  # numbered copies set aside per autosave, at most (then the oldest is reused)


DATA_DIR_VARIABLE = "VEHICLES_DATA_DIR"  # overrides the user's data folder (tests use it)


def data_folder(part: str = "") -> Path:
    """The user's data folder for the game (``$VEHICLES_DATA_DIR``, else platformdirs'), or a
    folder in it: "autosave", "levels" (levels the player saves), "networks"."""
    base = os.environ.get(DATA_DIR_VARIABLE) or platformdirs.user_data_dir(APP_NAME)
    return Path(base) / part if part else Path(base)


def in_folder(folder: Path, text: str) -> Path:
    """A path the player typed: as typed when absolute (``~`` is the home folder), else in
    ``folder``."""
    path = Path(text.strip()).expanduser()
    return path if path.is_absolute() else folder / path


class Autosaves:
    """Autosave files in one folder: given, or ``$VEHICLES_DATA_DIR/autosave``, or the user's
    data folder (platformdirs)."""

    def __init__(self, folder: str | Path | None = None) -> None:
        self.folder = Path(folder) if folder is not None else data_folder("autosave")

    def path_for(self, level_source: str) -> Path:
        """The autosave of a level file (named after it, with a digest of its full path)."""
        source = Path(level_source).resolve() if level_source else Path("untitled")
        digest = hashlib.sha256(str(source).encode()).hexdigest()[:10]
        return self.folder / f"{source.stem}-{digest}.toml"

    def save(self, level_source: str, level: LevelSpec) -> Path:
        path = self.path_for(level_source)
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, level_to_toml(level))
        return path

    def find(self, level_source: str) -> tuple[LevelSpec | None, str]:
        """The autosaved level, if there is one that reads, and a message for the player."""
        path = self.path_for(level_source)
        if not path.exists():
            return None, ""
        try:
            return load_level(
                path, pairs=False
            ), f"Your last edits of this level were kept in {path}"
        except InputError as exc:
            reason = exc.first_line
        try:
            aside = set_aside(path, CORRUPT_SUFFIX)
        except OSError as exc:
            return None, f"An autosave could not be read nor set aside ({exc.strerror}): {reason}"
        return None, f"An autosave could not be read and was set aside as {aside.name}: {reason}"

    def decline(self, level_source: str) -> None:
        """The player chose not to restore: keep the file aside and never offer it again."""
        path = self.path_for(level_source)
        if path.exists():
            set_aside(path, DECLINED_SUFFIX, replace=True)

    def discard(self, level_source: str) -> None:
        self.path_for(level_source).unlink(missing_ok=True)


def set_aside(path: Path, suffix: str, replace: bool = False) -> Path:
    """Rename ``path`` to ``path + suffix`` (or, unless ``replace``, the first of ``-2``,
    ``-3``, ... not yet taken) and return the new path."""
    aside = path.with_name(path.name + suffix)
    for number in range(2, MAX_ASIDE + 1):
        if replace or not aside.exists():
            break
        aside = path.with_name(f"{path.name}{suffix}-{number}")
    path.replace(aside)
    return aside
