"""Proof: re-run a replay headless and compare every stored state hash with the re-run's.

The re-run starts from the stored level and seed and applies the stored commands at their
steps (:func:`vehicles.replay.playback.replay_run`, the run service), so it shares nothing with
the run that was recorded but the file: a hash that matches proves the same state, bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from vehicles import __version__
from vehicles.commands.script import Script, ScriptRefusedError
from vehicles.commands.session import Session
from vehicles.replay.format import Replay
from vehicles.replay.playback import DivergenceError
from vehicles.run.service import Run
from vehicles.world.world import World

PROGRESS_CHUNK = 64  # motion steps between progress reports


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
    watch: Callable[[World], Callable[[World], None]] | None = None,
) -> Verdict:
    """Re-run ``replay`` and compare its hashes.

    Args:
        replay: the recorded run.
        progress: called with the step reached, every few steps.
        watch: given the re-run's world at step 0 (before its commands), returns an observer
            called after every step, before that step's commands (a trace's ``observe``).
    """
    checked = 0
    session = Session(replay.level, seed=replay.seed)
    observers = [watch(session.world)] if watch is not None else []

    def check(world: World) -> None:
        nonlocal checked
        expected = replay.hashes.get(world.step_count)
        if expected is not None:
            checked += 1
            if world.state_hash() != expected:
                raise _MismatchError(world.step_count)

    try:
        check(session.world)
        run = Run(
            session,
            Script(replay.commands),
            observers=[*observers, check],
            stop_at_decision=False,
            end=replay.end_step,
        )
        while not run.at_end:
            run.step(PROGRESS_CHUNK)
            if progress is not None:
                progress(run.world.step_count)
    except _MismatchError as exc:
        return Verdict(False, checked, exc.step, f"the state hash differs{_versions(replay)}")
    except ScriptRefusedError as exc:
        divergence = DivergenceError.of(exc)
        return Verdict(False, checked, divergence.step, divergence.reason)
    checked += 1
    if run.world.state_hash() != replay.end_hash:
        step = replay.end_step
        return Verdict(False, checked, step, f"the end state hash differs{_versions(replay)}")
    return Verdict(True, checked)


def _versions(replay: Replay) -> str:
    if replay.program == __version__:
        return ""
    return f" (recorded by version {replay.program}, this is {__version__})"
