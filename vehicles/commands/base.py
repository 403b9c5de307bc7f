"""What every command shares: the refusal, the base class and the plain-data form.

A command is a frozen dataclass that names its targets (objects, blueprints, sensors, nodes) by
name, so it can be stored as data and applied again to another run. ``apply(world)`` checks it
against the world as it is now, changes the world in place, and returns the commands that undo
it (computed from the world before the change). A command that cannot be applied raises
:class:`CommandError` with a reason for the player and leaves the world unchanged.

The data form is a dict a file can hold: ``{"command": NAME, field: value, ...}``; the fields
are validated with pydantic on the way in, so an unknown command, a missing or extra field or a
value of the wrong type is an :class:`~vehicles.errors.InputError` naming the path.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache
from typing import TYPE_CHECKING, Any, ClassVar, cast

from pydantic import ConfigDict, TypeAdapter, ValidationError

from vehicles.errors import InputError, PathPart, Problem
from vehicles.network.registry import problems_from_validation

if TYPE_CHECKING:
    from vehicles.world.world import World

COMMAND_KEY = "command"  # the key of a command's name in its data form
STRICT = ConfigDict(extra="forbid")


class CommandError(Exception):
    """A command that cannot be applied; ``reason`` says why, for the player."""

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


class Command:
    """Base of commands. Subclasses are frozen dataclasses registered under ``name``."""

    name: ClassVar[str] = ""
    registry: ClassVar[dict[str, type[Command]]] = {}
    __pydantic_config__ = STRICT

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if cls.name:
            Command.registry[cls.name] = cls

    def apply(self, world: World) -> list[Command]:
        """Change the world; returns the commands that undo the change, in order."""
        raise NotImplementedError

    def describe(self) -> str:
        """A short line for the player (the undo button's tooltip, a replay's marker)."""
        return self.name


@cache
def _adapter(cls: Any) -> TypeAdapter[Any]:
    return TypeAdapter(cls)


def command_to_data(command: Command) -> dict[str, Any]:
    """The plain-data form of a command (JSON- and TOML-safe values)."""
    fields = _adapter(cast(Any, type(command))).dump_python(command, mode="json", exclude_none=True)
    return {COMMAND_KEY: command.name, **fields}


def command_from_data(
    data: Mapping[str, Any], source: str = "<commands>", path: tuple[PathPart, ...] = ()
) -> Command:
    """A command from its data form.

    Raises:
        InputError: an unknown command or fields that do not fit it, naming the path.
    """
    if not isinstance(data, Mapping):
        raise InputError(source, [Problem(path, "expected a table with a 'command' key")])
    fields = dict(data)
    name = fields.pop(COMMAND_KEY, None)
    cls = Command.registry.get(name) if isinstance(name, str) else None
    if cls is None:
        known = ", ".join(sorted(Command.registry))
        raise InputError(
            source, [Problem((*path, COMMAND_KEY), f"unknown command {name!r}; one of: {known}")]
        )
    try:
        return _adapter(cast(Any, cls)).validate_python(fields)
    except ValidationError as exc:
        raise InputError(source, problems_from_validation(exc, path)) from None


def reasons(problems: list[Problem]) -> str:
    """Problems as one line for the player."""
    return "; ".join(p.render("").lstrip(": ") for p in problems)
