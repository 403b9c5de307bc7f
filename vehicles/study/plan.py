"""The plan of a sweep: every combination of the varied values, once per seed, each validated.

Combinations run in the order of ``itertools.product`` over the ``--vary`` options as given
(the last varies fastest), each once per seed. Every combination is applied to the level's data
and validated through the level schema and its cross-checks before any run starts, so a value
the schema refuses is reported, with the path inside the level and the ``--vary`` that set it,
before a single run is spent.
"""

from __future__ import annotations

import copy
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from vehicles.errors import InputError, Problem
from vehicles.level.io import level_from_data, level_to_toml
from vehicles.level.schema import LevelSpec
from vehicles.limits import MAX_RUNS
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType
from vehicles.study.measures import Task
from vehicles.study.paths import PathError, Vary, assign, value_text


@dataclass(frozen=True)
class Plan:
    """The varied paths and the runs, in order."""

    paths: tuple[str, ...]
    tasks: tuple[Task, ...]

    @property
    def combinations(self) -> list[tuple[str, ...]]:
        """Each combination of values (as TOML text) once, in plan order."""
        return list(dict.fromkeys(t.values for t in self.tasks))


def make_plan(
    level: LevelSpec,
    source: str,
    varies: Sequence[Vary],
    seeds: Sequence[int] | None,
    steps: int | None = None,
    registry: Mapping[str, NodeType] = NODE_TYPES,
) -> Plan:
    """Apply and validate every combination and list its runs, one per seed.

    Args:
        level: the level (with any solution already applied).
        source: the level's file name, for errors.
        varies: what to vary, each path with its values.
        seeds: the world seeds each combination runs with; None: each combination's own
            ``world.seed`` (which a ``--vary world.seed`` sets).
        steps: motion steps per run (None: the goal's time limit, else the runner's default).
        registry: node types by name.

    Raises:
        InputError: a path names nothing in the level, a path is given twice, a combination
            breaks the level's schema or checks (the first line names the path and the
            reason), or there are more than :data:`MAX_RUNS` runs.
    """
    runs = math.prod(len(v.values) for v in varies) * (1 if seeds is None else len(seeds))
    if runs > MAX_RUNS:
        raise InputError(
            source, [Problem((), f"{runs:,} runs; a sweep makes at most {MAX_RUNS:,}")]
        )
    paths = [v.path for v in varies]
    twice = sorted({p for p in paths if paths.count(p) > 1})
    if twice:
        raise InputError(source, [Problem((), f"--vary {twice[0]}: given more than once")])
    base = level.model_dump(mode="json", by_alias=True, exclude_none=True)
    tasks: list[Task] = []
    for combination in itertools.product(*(v.values for v in varies)):
        data = copy.deepcopy(base)
        for vary, value in zip(varies, combination, strict=True):
            try:
                assign(data, vary.path, value, registry)
            except PathError as exc:
                raise InputError(source, [Problem((), f"--vary {exc}")]) from None
        setting = ", ".join(
            f"{v.path}={value_text(x)}" for v, x in zip(varies, combination, strict=True)
        )
        try:
            varied = level_from_data(data, source, registry)
        except InputError as exc:
            problems = [
                Problem(p.path, f"{p.message} (with --vary {setting})") for p in exc.problems
            ]
            raise InputError(source, problems) from None
        text = level_to_toml(varied)
        texts = tuple(value_text(x) for x in combination)
        for seed in [varied.world.seed] if seeds is None else seeds:
            tasks.append(Task(len(tasks), texts, seed, text, source, steps))
    return Plan(tuple(paths), tuple(tasks))
