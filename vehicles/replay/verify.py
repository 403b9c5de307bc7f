"""Proof: re-run a replay headless and compare every stored state hash with the re-run's.

The re-run starts from the stored level and seed and applies the stored commands at their
steps (:mod:`vehicles.replay.playback`), so it shares nothing with the run that was recorded
but the file: a hash that matches proves the same state, bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from vehicles import __version__
from vehicles.replay.format import Replay
from vehicles.replay.playback import Cursor, DivergenceError
from vehicles.world.world import World


@dataclass(frozen=True)
class Verdict:
    """What a re-run found.

    Attributes:
        ok: every hash matched and every command applied.
        checked: hashes compared.
        step: the first step that diverges (None when ``ok``).
        reason: what went wrong there, for the player.
    """

    ok: bool
    checked: int
    step: int | None = None
    reason: str = ""

    def line(self, source: str) -> str:
        if self.ok:
            return f"{source}: verified: {self.checked} state hashes match"
        return f"{source}: diverges at step {self.step}: {self.reason}"


class _MismatchError(Exception):
    def __init__(self, step: int) -> None:
        self.step = step


def verify(
    replay: Replay,
    progress: Callable[[int], None] | None = None,
    watch: Callable[[World], Callable[[], None]] | None = None,
) -> Verdict:
    """Re-run ``replay`` and compare its hashes.

    Args:
        replay: the recorded run.
        progress: called with the step reached after every step.
        watch: given the re-run's world at step 0, returns a hook called after every step,
            before that step's commands (a trace recorder's ``after_step``).
    """
    from vehicles.commands.session import Session

    checked = 0
    cursor = Cursor(replay, Session(replay.level, seed=replay.seed))
    after_step = watch(cursor.world) if watch is not None else None

    def check(world: World) -> None:
        nonlocal checked
        step = world.step_count
        if after_step is not None and step > 0:
            after_step()
        expected = replay.hashes.get(step)
        if expected is not None:
            checked += 1
            if world.state_hash() != expected:
                raise _MismatchError(step)

    try:
        check(cursor.world)
        cursor.settle()
        while cursor.world.step_count < replay.end_step:
            cursor.advance(check)
            if progress is not None:
                progress(cursor.world.step_count)
    except _MismatchError as exc:
        return Verdict(False, checked, exc.step, f"the state hash differs{_versions(replay)}")
    except DivergenceError as exc:
        return Verdict(False, checked, exc.step, exc.reason)
    checked += 1
    if cursor.world.state_hash() != replay.end_hash:
        step = replay.end_step
        return Verdict(False, checked, step, f"the end state hash differs{_versions(replay)}")
    return Verdict(True, checked)


def _versions(replay: Replay) -> str:
    if replay.program == __version__:
        return ""
    return f" (recorded by version {replay.program}, this is {__version__})"
