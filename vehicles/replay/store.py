"""Where the game keeps replays: ``replays/`` in the user's data folder, one file per run.

The window's run records every world it shows (:class:`~vehicles.run.service.Run` keeps a
:class:`~vehicles.replay.recorder.Recorder` for each: a Reset or Restore starts a new one), and
:class:`Recordings` keeps each in a file of its own, named after the level and the moment the
recording began, written again whole (atomically) every time it is kept: at the level's end,
on demand and on leaving.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING

from vehicles.autosave import data_folder
from vehicles.replay.format import save_replay

if TYPE_CHECKING:
    from vehicles.replay.recorder import Recorder
    from vehicles.run.service import Run

REPLAY_SUFFIX = ".replay.json.gz"
FOLDER_NAME = "replays"
LISTED = 200  # newest replays the title screen lists at most


def replay_folder() -> Path:
    """``replays`` in the user's data folder (``$VEHICLES_DATA_DIR`` overrides it)."""
    return data_folder(FOLDER_NAME)


def saved_replays(folder: Path | None = None) -> list[Path]:
    """The replays kept, newest first: regular files named as replays (a link, a pipe or a
    folder of that name is left out; so is a file gone while the folder is read)."""
    folder = folder or replay_folder()
    found: list[tuple[float, Path]] = []
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return []
    for entry in entries:
        try:
            if entry.name.endswith(REPLAY_SUFFIX) and entry.is_file(follow_symlinks=False):
                found.append((entry.stat(follow_symlinks=False).st_mtime, Path(entry.path)))
        except OSError:
            continue
    found.sort(key=lambda item: item[0], reverse=True)
    return [path for _, path in found[:LISTED]]


class Recordings:
    """The files a window keeps its run's recordings in: one per world the run showed.

    Args:
        run: the window's run (recorded).
        folder: where to keep them (default :func:`replay_folder`).
    """

    def __init__(self, run: Run, folder: Path | None = None) -> None:
        self.run = run
        self.folder = folder or replay_folder()
        self._ended: list[Recorder] = []  # recordings kept at their level's end

    def path(self, recorder: Recorder) -> Path:
        """The file a recording is kept in: the level's name, when it began and its number."""
        source = self.run.source
        stem = Path(source).stem if source else "run"
        number = next(i for i, r in enumerate(self.run.recorders) if r is recorder) + 1
        return self.folder / f"{stem}-{recorder.began:%Y%m%d-%H%M%S}-{number}{REPLAY_SUFFIX}"

    def keep(self, recorder: Recorder | None = None) -> Path | None:
        """Write the replay of a recording (default: the world showing now); returns the file,
        or None when nothing happened in it.

        Raises:
            OSError: the file cannot be written.
        """
        recorder = recorder or self.run.recorder
        if recorder is None or not recorder.eventful:
            return None
        path = self.path(recorder)
        path.parent.mkdir(parents=True, exist_ok=True)
        save_replay(self.run.replay(recorder), path)
        return path

    def keep_at_end(self) -> Path | None:
        """Keep the replay of the world showing now the first time its goal is seen met or
        failed; None otherwise (no goal, still running, or kept at its end already)."""
        recorder = self.run.recorder
        if recorder is None or not self.run.world.decided or recorder in self._ended:
            return None
        self._ended.append(recorder)
        return self.keep(recorder)

    def keep_all(self) -> list[Path]:
        """Write every recording that has anything in it (on leaving)."""
        kept = [self.keep(r) for r in self.run.recorders]
        return [p for p in kept if p is not None]
