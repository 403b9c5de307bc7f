"""Commands of keyframe control (paper 3): an object's control mode, its keyframes, the
world's switch between behavioural and keyframe control, and the present time."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from pydantic import ValidationError

from vehicles.commands.base import Command, CommandError, reasons
from vehicles.commands.objects import object_of
from vehicles.level.checks import KEYFRAME_SLACK, shape_extent
from vehicles.level.schema import Controlled, ControlMode, KeyframeSpec
from vehicles.network.registry import problems_from_validation
from vehicles.schema_types import Flag, Name, Number

if TYPE_CHECKING:
    from vehicles.world.world import World


@dataclass(frozen=True)
class SetControl(Command):
    """Drive a moving object by its network (``behaviour``), not at all (``free``) or by its
    keyframes (``keyframes``). With no object, the world's switch: every object that has
    keyframes goes to ``mode`` (``keyframes`` or back to ``behaviour``)."""

    name = "control"
    mode: ControlMode
    object: Name | None = None

    def apply(self, world: World) -> list[Command]:
        if self.object is None:
            names = [o.name for o in world.moving if o.keyframes]
            if not names:
                raise CommandError("no object has keyframes to follow")
            if self.mode == "free":
                raise CommandError("the world switches between behaviour and keyframes")
        else:
            obj = object_of(world, self.object, moving=True)
            if self.mode == "keyframes" and not obj.keyframes:
                raise CommandError(f"{self.object} has no keyframes to follow")
            names = [self.object]
        undo: list[Command] = []
        for name in names:
            undo.append(SetControl(world.by_name[name].control, name))
            world.set_control(name, self.mode)
        return undo[::-1]

    def describe(self) -> str:
        return f"{self.object or 'world'} under {self.mode} control"


@dataclass(frozen=True)
class SetKeyframes(Command):
    """Give a moving object keyframes: poses (world units, degrees) at times (seconds) of the
    present time, in increasing time. An object following its keyframes keeps at least one."""

    name = "keyframes"
    object: Name
    keyframes: tuple[KeyframeSpec, ...]

    def apply(self, world: World) -> list[Command]:
        obj = object_of(world, self.object, moving=True)
        try:
            Controlled(keyframes=self.keyframes)
        except ValidationError as exc:
            raise CommandError(reasons(problems_from_validation(exc))) from None
        if obj.control == "keyframes" and not self.keyframes:
            raise CommandError(f"{self.object} follows its keyframes; switch it off them first")
        width, height = world.spec.size
        slack = KEYFRAME_SLACK
        for frame in self.keyframes:
            x0, y0, x1, y1 = shape_extent(obj.shape, frame.position, frame.heading)
            if x0 < -slack or y0 < -slack or x1 > width + slack or y1 > height + slack:
                raise CommandError(
                    f"the keyframe at {frame.time:g} s puts {self.object} outside the world"
                )
        undo = SetKeyframes(self.object, obj.keyframes)
        world.set_keyframes(self.object, self.keyframes)
        return [undo]

    def describe(self) -> str:
        return f"keyframes of {self.object}"


@dataclass(frozen=True)
class SetPresent(Command):
    """Set the present time (seconds) keyframes are read at: keyframed objects jump to their
    poses then. With ``relative``, ``time`` is the present time's lead over simulated time
    (the undo of a change: it puts the old lead back)."""

    name = "present"
    time: Number
    relative: Flag = False

    def apply(self, world: World) -> list[Command]:
        present = world.time + self.time if self.relative else self.time
        if not (math.isfinite(present) and present >= 0):
            raise CommandError("the present time is a number of seconds, 0 or more")
        undo = SetPresent(world.present_offset, relative=True)
        world.set_present(present)
        return [undo]

    def describe(self) -> str:
        return f"present time {self.time:g} s"
