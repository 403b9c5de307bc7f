"""Storing a recorded run as keyframes (paper 3: "behaviorally generated animation can be stored
as keyframes for replay"), and putting them into another level as a moving obstacle.

The replay is played back (:class:`~vehicles.replay.playback.Playback`) and an object's pose is
taken every ``every`` seconds of simulated time over the chosen steps; the keyframes' times
start at 0. :func:`with_keyframed_prop` adds a prop of the object's shape and colour to a level,
under keyframe control: it follows the recorded path, pushes what it meets and is seen by
sensors, but runs no network.
"""

from __future__ import annotations

from vehicles.level.edit import with_object
from vehicles.level.schema import KeyframeSpec, LevelSpec, PropSpec
from vehicles.replay.format import Replay
from vehicles.replay.playback import Playback

DEFAULT_EVERY = 0.25  # simulated seconds between stored keyframes


def record_keyframes(
    replay: Replay,
    name: str,
    every: float = DEFAULT_EVERY,
    start: int = 0,
    stop: int | None = None,
) -> tuple[KeyframeSpec, ...]:
    """An object's poses along a replay, as keyframes.

    Args:
        replay: the recorded run.
        name: the moving object to follow.
        every: simulated seconds between keyframes (the last step is always kept).
        start: first motion step.
        stop: last motion step (default: the end).

    Raises:
        KeyError: the object is not in the run at ``start``.
    """
    playback = Playback(replay)
    playback.seek(start)
    stop = replay.end_step if stop is None else min(stop, replay.end_step)
    t0 = playback.world.time
    frames: list[KeyframeSpec] = []

    def keep() -> None:
        (x, y), heading = playback.world.pose(name)
        time = round(playback.world.time - t0, 9)
        if not frames or time > frames[-1].time:
            frames.append(KeyframeSpec(time=time, position=(x, y), heading=heading))

    if name not in playback.world.by_name or not playback.world.by_name[name].moves:
        raise KeyError(name)
    keep()
    due = every
    while playback.step < stop and name in playback.world.by_name:
        playback.advance()
        if playback.world.time - t0 >= due - 1e-9 or playback.step == stop:
            keep()
            due += every
    return tuple(frames)


def with_keyframed_prop(
    level: LevelSpec, source: LevelSpec, name: str, keyframes: tuple[KeyframeSpec, ...], new: str
) -> LevelSpec:
    """``level`` with a prop called ``new`` shaped like ``name`` of ``source`` (a vehicle's
    blueprint body, or a prop), following ``keyframes``."""
    vehicle = next((v for v in source.vehicles if v.name == name), None)
    if vehicle is not None:
        body = source.blueprints[vehicle.blueprint]
        shape, mass, colour = body.shape, body.mass, vehicle.colour or body.colour
    else:
        prop = next(p for p in source.props if p.name == name)
        shape, mass, colour = prop.shape, prop.mass, prop.colour
    first = keyframes[0]
    ghost = PropSpec(
        name=new,
        position=first.position,
        heading=first.heading,
        shape=shape,
        mass=mass,
        colour=colour,
        control="keyframes",
        keyframes=keyframes,
    )
    return with_object(level, "prop", ghost)
