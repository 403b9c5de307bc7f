"""The campaign file: the puzzle levels in order, each with its reference solution and what
it teaches.

Format ``vehicles-campaign`` version 1 (``levels/campaign.toml``)::

    format = "vehicles-campaign"
    version = 1
    [[levels]]
    level = "campaign/09-narrow-gap.toml"      # relative to the campaign file
    solution = "solutions/09-narrow-gap.toml"  # a network file for the level's wired blueprint
    teaches = { nodes = ["avoid"], params = ["avoid.range"] }

Every level must have a goal with a time limit, so a run of it always ends.

``teaches`` (optional; default nothing) names what the level is about, for the audit
(``python main.py audit``) to take out of the reference solution and see whether the level
still can be solved without it: ``nodes``, node types (each must be a known type of which the
reference has a node), and ``params``, node parameters written ``TYPE.PARAM`` (each must be a
parameter of that type which some node of the reference sets). A name that breaks these is an
error naming its path (``levels[5].teaches.params[0]``).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal, TextIO

from pydantic import AfterValidator, Field, ValidationError, field_validator

from vehicles.campaign.attempt import attempt
from vehicles.errors import InputError, PathPart, Problem
from vehicles.level.io import load_level
from vehicles.level.schema import LevelSpec
from vehicles.level.solution import load_solution
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import problems_from_validation
from vehicles.reading import load_toml
from vehicles.run.summary import Summary
from vehicles.schema_types import NAME_PATTERN, Name, Spec, Version1

CAMPAIGN_FORMAT = "vehicles-campaign"
PARAM_PATH_PATTERN = re.compile(NAME_PATTERN[:-1] + r"\." + NAME_PATTERN[1:])


def _param_path(path: str) -> str:
    if not PARAM_PATH_PATTERN.match(path):
        raise ValueError(f"expected TYPE.PARAM, such as avoid.range; got {path!r}")
    return path


#: A node type's parameter, ``TYPE.PARAM`` (``avoid.range``).
ParamPath = Annotated[str, AfterValidator(_param_path)]


class TeachesSpec(Spec):
    """What a level teaches: node types, and node parameters written ``TYPE.PARAM``."""

    nodes: tuple[Name, ...] = ()
    params: tuple[ParamPath, ...] = ()


NOTHING_TAUGHT = TeachesSpec()


class EntrySpec(Spec):
    level: str = Field(min_length=1)
    solution: str = Field(min_length=1)
    teaches: TeachesSpec = NOTHING_TAUGHT


class CampaignSpec(Spec):
    format: Literal["vehicles-campaign"]
    version: Version1
    levels: tuple[EntrySpec, ...]

    @field_validator("levels")
    @classmethod
    def _some(cls, levels: tuple[EntrySpec, ...]) -> tuple[EntrySpec, ...]:
        if not levels:
            raise ValueError("expected at least one [[levels]] entry")
        return levels


@dataclass(frozen=True)
class Entry:
    """One campaign level, loaded: ``key`` is its level file as the campaign names it (the key
    of its progress); the paths are resolved against the campaign file's folder."""

    key: str
    level_path: Path
    solution_path: Path
    level: LevelSpec
    solution: Network
    teaches: TeachesSpec = NOTHING_TAUGHT


def is_campaign(path: str | Path) -> bool:
    """Whether a file says it is a campaign (``format = "vehicles-campaign"``); False for a
    file that cannot be read, which the level reader then reports."""
    try:
        data = load_toml(path)
    except InputError:
        return False
    return data.get("format") == CAMPAIGN_FORMAT


def load_campaign(path: str | Path) -> list[Entry]:
    """Read a campaign file and every level and reference solution it names.

    Raises:
        InputError: for the campaign file (its path inside, e.g. ``levels[2].level``), or for a
            level or solution file that is itself bad (naming that file).
    """
    source = str(path)
    data = load_toml(path)  # the guarded reader: special files, sizes, nesting, limits
    try:
        spec = CampaignSpec.model_validate(data)
    except ValidationError as exc:
        raise InputError(source, problems_from_validation(exc)) from None
    folder = Path(path).parent
    entries, problems = [], []
    for i, item in enumerate(spec.levels):
        level_path, solution_path = folder / item.level, folder / item.solution
        for key, file in (("level", level_path), ("solution", solution_path)):
            if not file.is_file():
                written = getattr(item, key)
                problems.append(
                    Problem(
                        ("levels", i, key),
                        f"no such file {written!r} (paths are relative to the campaign file)",
                    )
                )
        if problems:
            continue
        level = load_level(level_path)
        if level.goal is None or level.goal.time_limit is None:
            problems.append(
                Problem(
                    ("levels", i, "level"),
                    f"{os.path.normpath(level_path)} has no goal with a time limit",
                )
            )
            continue
        solution = load_solution(level, solution_path)
        taught = teaching_problems(item.teaches, solution, ("levels", i, "teaches"))
        if taught:
            problems += taught
            continue
        entries.append(Entry(item.level, level_path, solution_path, level, solution, item.teaches))
    if problems:
        raise InputError(source, problems)
    return entries


def teaching_problems(
    teaches: TeachesSpec, reference: Network, path: tuple[PathPart, ...]
) -> list[Problem]:
    """What a ``teaches`` table names that the audit could not take out of the reference: an
    unknown node type or one the reference has no node of, a parameter its type does not have
    or no node of the reference sets."""
    problems = []
    types = {n.type for n in reference.nodes}
    known = ", ".join(sorted(NODE_TYPES))
    for k, name in enumerate(teaches.nodes):
        where = (*path, "nodes", k)
        if name not in NODE_TYPES:
            problems.append(Problem(where, f"unknown node type {name!r}; known: {known}"))
        elif name not in types:
            problems.append(Problem(where, f"the reference solution has no {name} node"))
    for k, written in enumerate(teaches.params):
        where = (*path, "params", k)
        type_name, _, param = written.partition(".")
        if type_name not in NODE_TYPES:
            problems.append(Problem(where, f"unknown node type {type_name!r}; known: {known}"))
        elif param not in NODE_TYPES[type_name].Params.model_fields:
            listed = ", ".join(NODE_TYPES[type_name].Params.model_fields)
            problems.append(
                Problem(where, f"a {type_name} node has no parameter {param!r}; it has {listed}")
            )
        elif not any(n.type == type_name and param in n.params for n in reference.nodes):
            problems.append(
                Problem(where, f"no {type_name} node of the reference solution sets {param}")
            )
    return problems


def index_of_level(campaign: str | Path, level: str | Path) -> int | None:
    """Where a level file stands in a campaign (0 is the first), or None when the campaign
    does not name it or cannot be read; only the campaign file is read, not its levels.

    Args:
        campaign: the campaign file.
        level: the level file, by any path to it (compared once resolved).
    """
    try:
        spec = CampaignSpec.model_validate(load_toml(campaign))
    except (InputError, ValidationError):
        return None
    folder, wanted = Path(campaign).parent, Path(level).resolve()
    return next(
        (i for i, e in enumerate(spec.levels) if (folder / e.level).resolve() == wanted), None
    )


def par(entry: Entry, progress: TextIO | None = None) -> Summary:
    """A level's par: the score of its reference solution, run now (never typed in)."""
    return attempt(entry.level, entry.solution, progress)
