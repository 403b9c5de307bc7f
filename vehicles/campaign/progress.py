"""The player's progress through the campaign, kept in the user's data folder.

Per level (keyed by its campaign entry's ``key``): the best result per measure among the
attempts that met the goal, with the solution that made it, the recent attempts (the last
:data:`MAX_ATTEMPTS`, for the result card's histogram) and how many there were in all. The
history is bounded so that the file never outgrows its reader: compact JSON
(``vehicles-progress`` version 1, validated by the models below), and should it still pass the
guarded reader's :data:`~vehicles.reading.MAX_FILE_BYTES` (a campaign of very many levels),
the oldest attempts are dropped, never a best. It is written atomically after every attempt,
so a game killed at any moment leaves the previous file or the new one whole. A file that
cannot be read is set aside (``.corrupt`` added to its name) and reported, and the player
starts afresh.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, ValidationError

from vehicles.atomic import write_atomic
from vehicles.autosave import CORRUPT_SUFFIX, data_folder
from vehicles.errors import InputError
from vehicles.network.model import Network
from vehicles.network.registry import problems_from_validation
from vehicles.reading import MAX_FILE_BYTES, load_json
from vehicles.run.summary import MEASURES, Measure, Summary
from vehicles.schema_types import Flag, NonNegativeNumber, Spec, Version1

PROGRESS_FILE = "progress.json"
MAX_ATTEMPTS = 50  # recent attempts kept per level
LevelState = Literal["locked", "open", "solved"]
Count = Annotated[int, Field(strict=True, ge=0)]


class AttemptRecord(Spec):
    """One attempt's figures: met or not, seconds, parts and collisions."""

    met: Flag
    time: NonNegativeNumber
    parts: Count
    collisions: Count

    @classmethod
    def of(cls, summary: Summary) -> AttemptRecord:
        return cls(
            met=summary.met,
            time=summary.decision_time,
            parts=summary.parts or 0,
            collisions=summary.collisions,
        )


class Best(Spec):
    """The best value of one measure and the solution that made it."""

    value: NonNegativeNumber
    solution: Network


class LevelProgress(Spec):
    """One level's bests, its recent attempts and how many attempts there were in all."""

    best: dict[Measure, Best] = Field(default_factory=dict)
    attempts: tuple[AttemptRecord, ...] = ()  # older files hold up to 200: trimmed when next kept
    tries: Count = 0

    @property
    def solved(self) -> bool:
        return bool(self.best)

    @property
    def attempted(self) -> int:
        """Attempts made in all (files written before ``tries`` was kept hold their recent
        attempts only)."""
        return max(self.tries, len(self.attempts))


class Progress(Spec):
    format: Literal["vehicles-progress"] = "vehicles-progress"
    version: Version1 = 1
    levels: dict[str, LevelProgress] = Field(default_factory=dict)

    def of(self, key: str) -> LevelProgress:
        return self.levels.get(key, LevelProgress())


def with_attempt(progress: Progress, key: str, score: Summary, solution: Network) -> Progress:
    """The progress after one more attempt at the level ``key`` (``progress`` is unchanged)."""
    level = progress.of(key)
    best = dict(level.best)
    if score.met:
        for measure in MEASURES:
            value = score.measure(measure)
            if measure not in best or value < best[measure].value:
                best[measure] = Best(value=value, solution=solution)
    attempts = (*level.attempts, AttemptRecord.of(score))[-MAX_ATTEMPTS:]
    updated = LevelProgress(best=best, attempts=attempts, tries=level.attempted + 1)
    return progress.model_copy(update={"levels": {**progress.levels, key: updated}})


def progress_text(progress: Progress) -> str:
    """The file's text: compact JSON within :data:`MAX_FILE_BYTES`, the oldest attempts of
    every level dropped (by halves) while it would not be."""
    keep = MAX_ATTEMPTS
    text = progress.model_dump_json()
    while len(text.encode("utf-8")) > MAX_FILE_BYTES and keep > 0:
        keep //= 2
        levels = {
            key: level.model_copy(update={"attempts": level.attempts[len(level.attempts) - keep :]})
            for key, level in progress.levels.items()
        }
        text = progress.model_copy(update={"levels": levels}).model_dump_json()
    return text


def level_states(keys: Sequence[str], progress: Progress) -> list[LevelState]:
    """Locked, open or solved for each level in campaign order: the first is open, and a
    level opens when the one before it is solved."""
    states: list[LevelState] = []
    for i, key in enumerate(keys):
        if progress.of(key).solved:
            states.append("solved")
        elif i == 0 or states[-1] == "solved":
            states.append("open")
        else:
            states.append("locked")
    return states


class ProgressStore:
    """The progress file: given, or ``progress.json`` in the user's data folder."""

    def __init__(self, path: str | Path | None = None) -> None:
        self.path = Path(path) if path is not None else data_folder() / PROGRESS_FILE

    def load(self) -> tuple[Progress, str]:
        """The stored progress (empty when there is none) and a message for the player (empty
        unless a file that could not be read was set aside)."""
        if not self.path.exists():
            return Progress(), ""
        try:
            return read_progress(self.path), ""
        except InputError as exc:
            aside = self.path.with_name(self.path.name + CORRUPT_SUFFIX)
            self.path.replace(aside)
            return Progress(), f"Progress could not be read and was set aside: {exc.first_line}"

    def save(self, progress: Progress) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(self.path, progress_text(progress))

    def record(self, key: str, score: Summary, solution: Network) -> Progress:
        """Add an attempt to the stored progress and write it; returns the new progress."""
        progress, _ = self.load()
        updated = with_attempt(progress, key, score, solution)
        self.save(updated)
        return updated


def read_progress(path: Path) -> Progress:
    """Read and validate a progress file.

    Raises:
        InputError: naming the file and the path inside it.
    """
    source = str(path)
    data = load_json(path)  # the guarded reader: special files, sizes, nesting, limits
    try:
        return Progress.model_validate(data)
    except ValidationError as exc:
        raise InputError(source, problems_from_validation(exc)) from None
