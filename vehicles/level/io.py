"""Reading and writing level files (TOML; read through :mod:`vehicles.reading`, written with
tomli-w)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import ValidationError

from vehicles.atomic import write_atomic
from vehicles.errors import InputError
from vehicles.level.checks import check_level
from vehicles.level.edit import with_own_networks_as_forks
from vehicles.level.schema import LevelSpec
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType, problems_from_validation
from vehicles.reading import parse_toml, read_text


def load_level(
    path: str | Path, registry: Mapping[str, NodeType] = NODE_TYPES, pairs: bool = True
) -> LevelSpec:
    """Read, validate and cross-check a level file.

    Raises:
        InputError: naming the file, the path inside it and what was expected, for a file that
            cannot be read, is not TOML, breaks a limit of :mod:`vehicles.reading`, or breaks
            the schema or its cross-checks.
    """
    source = str(path)
    return parse_level(read_text(path), source, registry, pairs)


def parse_level(
    text: str,
    source: str = "<string>",
    registry: Mapping[str, NodeType] = NODE_TYPES,
    pairs: bool = True,
) -> LevelSpec:
    """Validate level text; ``source`` names it in errors."""
    return level_from_data(parse_toml(text, source), source, registry, pairs)


def level_from_data(
    data: Mapping[str, Any],
    source: str,
    registry: Mapping[str, NodeType] = NODE_TYPES,
    pairs: bool = True,
) -> LevelSpec:
    """Validate and cross-check a level's data; a vehicle's own network (older files) comes
    back as a fork named after it (:func:`~vehicles.level.edit.with_own_networks_as_forks`).

    Raises:
        InputError: naming ``source`` and the path of every problem.
    """
    try:
        level = LevelSpec.model_validate(dict(data))
    except ValidationError as exc:
        raise InputError(source, problems_from_validation(exc)) from None
    problems = check_level(level, registry, pairs)
    if problems:
        raise InputError(source, problems)
    return with_own_networks_as_forks(level)


def level_to_toml(level: LevelSpec) -> str:
    data = level.model_dump(mode="json", by_alias=True, exclude_none=True)
    return tomli_w.dumps(data)


def save_level(level: LevelSpec, path: str | Path) -> None:
    """Write a level in the same format it is read in, atomically."""
    write_atomic(path, level_to_toml(level))
