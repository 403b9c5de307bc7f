"""Where the game keeps replays: ``replays/`` in the user's data folder, one file per run.

The window records every run it shows (:class:`Recordings`): each world (a Reset or Restore
starts a new one) has its own :class:`~vehicles.replay.recorder.Recorder`, and each is kept in
a file of its own, named after the level and the moment the run began, written again whole
(atomically) every time it is kept: at the level's end, on demand and on leaving.
"""

from __future__ import annotations

import os
from datetime import UTC, datetime
from pathlib import Path

from vehicles.autosave import data_folder
from vehicles.replay.format import save_replay
from vehicles.replay.recorder import Recorder, goal_outcome
from vehicles.world.world import World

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
    """The recorders of the runs a window shows, and the files they are kept in.

    Args:
        source: the level file (names the replays), or empty.
        folder: where to keep them (default :func:`replay_folder`).
    """

    def __init__(self, source: str = "", folder: Path | None = None) -> None:
        self.source = source
        self.folder = folder or replay_folder()
        self._runs: list[tuple[Recorder, Path]] = []
        self._ended: list[World] = []  # runs kept at their level's end
        self._repeats: list[World] = []  # runs that replay an earlier one (Watch again)

    def recorder(self, world: World, earlier: dict[int, str] | None = None) -> Recorder:
        """The recorder of a run (a new one the first time a world is seen)."""
        for recorder, _ in self._runs:
            if recorder.world is world:
                return recorder
        recorder = Recorder(world, source=self.source, earlier=earlier)
        stem = Path(self.source).stem if self.source else "run"
        moment = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
        path = self.folder / f"{stem}-{moment}-{len(self._runs) + 1}{REPLAY_SUFFIX}"
        self._runs.append((recorder, path))
        return recorder

    def repeat(self, world: World) -> None:
        """Mark a run as the same run as an earlier one, shown again: it is not kept unless
        the player changes something in it."""
        self._repeats.append(world)

    def keep(self, world: World) -> Path | None:
        """Write the replay of a run; returns the file, or None when nothing happened in it
        (or it repeats an earlier run unchanged).

        Raises:
            OSError: the file cannot be written.
        """
        recorder = self.recorder(world)
        if not recorder.eventful or (world in self._repeats and not world.journal):
            return None
        path = next(p for r, p in self._runs if r is recorder)
        path.parent.mkdir(parents=True, exist_ok=True)
        save_replay(recorder.replay(goal_outcome(world)), path)
        return path

    def keep_at_end(self, world: World) -> Path | None:
        """Keep a run's replay the first time its goal is seen met or failed; None otherwise
        (no goal, still running, or kept at its end already)."""
        status = world.goal_status
        if status is None or status.state == "running" or world in self._ended:
            return None
        self._ended.append(world)
        return self.keep(world)

    def keep_all(self) -> list[Path]:
        """Write every run's replay that has anything in it (on leaving)."""
        kept = [self.keep(r.world) for r, _ in self._runs]
        return [p for p in kept if p is not None]
