"""The campaign file: the puzzle levels in order, each with its reference solution and what
it teaches.

Format ``vehicles-campaign`` version 1 (``levels/campaign.toml``)::

    format = "vehicles-campaign"
    version = 1
    [[levels]]
    level = "campaign/10-narrow-gap.toml"      # relative to the campaign file
    solution = "solutions/10-narrow-gap.toml"  # a network file for the level's wired blueprint
    teaches = { nodes = ["avoid"], params = ["avoid.range"] }
    known = ["solutions/10-narrow-gap-fastest.toml"]   # other solutions known (optional)

Every level must have a goal with a time limit, so a run of it always ends.

``teaches`` (optional; default nothing) names what the level is about, for the audit
(``python main.py audit``) to take out of the reference solution and see whether the level
still can be solved without it: ``nodes``, node types (each must be a known type of which the
reference has a node), and ``params``, node parameters written ``TYPE.PARAM`` (each must be a
parameter of that type which some node of the reference sets). A name that breaks these is an
error naming its path (``levels[5].teaches.params[0]``).

``known`` (optional; default none) lists other solutions known to meet the goal, network files
like ``solution`` (relative to the campaign file, each checked against the level's rules as the
reference is): the fastest and the fewest-parts solutions an audit found
(``python main.py audit LEVEL --out DIR``) where they beat the reference. A level's **par** is
the best known per measure (:func:`par`): the shortest time to the goal, the fewest parts and
the fewest collisions of the reference and the known solutions that meet the goal, each
measured by running them now, never typed in; so par is what the best known solutions reach,
not what the reference happens to.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, replace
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
    known: tuple[Annotated[str, Field(min_length=1)], ...] = ()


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
    #: Other solutions known to meet the goal, with their files (``known`` in the campaign).
    known: tuple[tuple[Path, Network], ...] = ()

    def solutions(self) -> list[tuple[Path, Network]]:
        """The reference first, then every known solution, each with its file."""
        return [(self.solution_path, self.solution), *self.known]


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
    entries: list[Entry] = []
    problems: list[Problem] = []
    for i, item in enumerate(spec.levels):
        level_path, solution_path = folder / item.level, folder / item.solution
        files: list[tuple[tuple[PathPart, ...], str]] = [
            (("levels", i, "level"), item.level),
            (("levels", i, "solution"), item.solution),
        ]
        files += [(("levels", i, "known", k), known) for k, known in enumerate(item.known)]
        missing = [
            Problem(where, f"no such file {written!r} (paths are relative to the campaign file)")
            for where, written in files
            if not (folder / written).is_file()
        ]
        if missing or problems:
            problems += missing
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
        known = tuple((folder / file, load_solution(level, folder / file)) for file in item.known)
        entries.append(
            Entry(item.level, level_path, solution_path, level, solution, item.teaches, known)
        )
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


def scores(entry: Entry, progress: TextIO | None = None) -> list[tuple[Path, Summary]]:
    """The score of every solution the campaign knows for a level (the reference first, then
    its ``known`` ones), each run now, with its file."""
    return [(path, attempt(entry.level, network, progress)) for path, network in entry.solutions()]


def par(entry: Entry, progress: TextIO | None = None) -> Summary:
    """A level's par: the best known per measure (the module docstring), run now.

    The summary is the fastest solution's run (its steps, reason and decision time) with
    ``parts`` the fewest and ``collisions`` the fewest of every known solution that meets the
    goal; when none does (a broken campaign, which the tests catch), the reference's own run.
    """
    return best_of([score for _, score in scores(entry, progress)])


def best_of(runs: list[Summary]) -> Summary:
    """The best per measure of runs of one level (see :func:`par`): the first run when none
    met the goal."""
    met = [s for s in runs if s.met]
    if not met:
        return runs[0]
    fastest = min(met, key=lambda s: s.decision_time)  # the earliest listed among equals
    parts = [s.parts for s in met if s.parts is not None]
    return replace(
        fastest,
        parts=min(parts) if parts else fastest.parts,
        collisions=min(s.collisions for s in met),
    )
