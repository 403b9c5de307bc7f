"""Why at any step of a replay: seek its playback and explain one motion step of a vehicle.

Step ``s`` is the step that took the run from ``s - 1`` to ``s`` (what the trace records at
``s``, :mod:`vehicles.run.trace`): the playback seeks to ``s - 1`` (from its nearest copy of the
world, :class:`~vehicles.replay.playback.Playback`), what the vehicle's sensors see there is
read, then the step is made by the playback's own run and explained as soon as it is made,
before the commands given at ``s``. Step 0 is the start, before any command and any step.
The playback is left at step ``s`` (the replay player shows the step it explains).
"""

from __future__ import annotations

from vehicles.commands.session import Session
from vehicles.explain.why import Why, explain, sensed
from vehicles.replay.playback import Playback
from vehicles.world.world import World


def why_at(playback: Playback, step: int, name: str) -> Why:
    """Vehicle (or motorised prop) ``name`` in motion step ``step`` of a replay.

    Args:
        playback: the replay's playback (its kept copies make the seek quick).
        step: 0 to the replay's end.
        name: the object to explain.

    Raises:
        ValueError: the step is outside the replay.
        KeyError: no object of that name with sensors or effectors at that step.
        DivergenceError: the re-run cannot follow the recording.
    """
    if not 0 <= step <= playback.end:
        raise ValueError(f"expected a step from 0 to {playback.end}, got {step}")
    if step == 0:
        start = Session(playback.replay.level, seed=playback.replay.seed).world
        playback.seek(0)
        return explain(start, name, sensed(start, name), _heading(start, name))
    playback.seek(step - 1)
    before = playback.world
    seen, heading = sensed(before, name), _heading(before, name)
    explained: list[Why] = []

    def observe(world: World) -> None:
        if world.step_count == step and not explained:
            explained.append(explain(world, name, seen, heading))

    run = playback.run
    run.observers.append(observe)
    try:
        playback.advance(1)
    finally:
        run.observers.remove(observe)
    return explained[0]


def _heading(world: World, name: str) -> float:
    """An object's heading now, radians."""
    return float(world.bodies.angle[world.by_name[name].body_index])
