"""What if: a replay's future from one step, without and with commands the player did not give.

Both futures start at motion step ``at`` of the replay, each from a re-run of its own
(:meth:`Playback.run_at`: the nearest kept copy of the world, run forward to ``at``), so both
are the recorded run exactly up to ``at``, even during a contact. Both go on for ``seconds`` of
simulated time by the run service's rule (stopping at the step the goal is decided), with the
replay's own later commands at their steps: without the change that is the recorded run itself
(beyond the recording's end it runs on). The change's steps are *relative*: step 0 is given at
``at`` (after the replay's own commands of that step), step ``k`` at ``at + k``, so one command
file asks the same question at any step.

They diverge at the first motion step where some moving object's position differs between the
two, bit for bit (:func:`vehicles.explain.ghost.part`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from vehicles.commands.script import ScriptRefusedError, Timed
from vehicles.explain.ghost import Ghost, future, merged, part, steps_ahead
from vehicles.replay.format import Replay
from vehicles.replay.playback import DivergenceError, Playback


@dataclass(frozen=True)
class WhatIf:
    """The two futures of a replay from ``at`` (see the module docstring)."""

    at: int
    ghost: Ghost

    def lines(self) -> list[str]:
        """Both outcomes, then ``diverged at step N`` or ``no divergence``."""
        first = self.ghost.first
        return [
            f"without: {self.ghost.without.summary.line()}",
            f"with: {self.ghost.with_change.summary.line()}",
            "no divergence" if first is None else f"diverged at step {first}",
        ]


def what_if(
    replay: Replay,
    at: int,
    change: Sequence[Timed],
    seconds: float,
    playback: Playback | None = None,
) -> WhatIf:
    """The replay's futures from step ``at`` without and with ``change``.

    Args:
        replay: the recorded run.
        at: the motion step both futures start from, 0 to the replay's end.
        change: commands at steps relative to ``at`` (0: at ``at``).
        seconds: simulated seconds each future runs at most.
        playback: the replay's playback, if one is at hand (its kept copies are reused).

    Raises:
        ValueError: ``at`` is outside the replay.
        DivergenceError: the re-run cannot follow the recording (a recorded command is
            refused).
        ChangeRefusedError: a command of the change is refused.
    """
    if not 0 <= at <= replay.end_step:
        raise ValueError(f"expected a step from 0 to {replay.end_step}, got {at}")
    playback = playback or Playback(replay)
    futures = []
    for extra in ((), [(at + step, command) for step, command in change]):
        run = playback.run_at(at)
        script = merged(run.script.pending, extra)
        try:
            futures.append(future(run.world, steps_ahead(run.world, seconds), script))
        except ScriptRefusedError as exc:
            ours = [k for k, timed in enumerate(extra) if timed is script[exc.index]]
            if not ours:
                reason = f"a recorded command is refused: {exc.reason}"
                raise DivergenceError(exc.step, reason) from None
            raise ChangeRefusedError(ours[0], exc.step - at, exc.reason) from None
    return WhatIf(at, part(*futures))


class ChangeRefusedError(Exception):
    """A command of a what-if's change is refused.

    Attributes:
        index: its place in the change.
        step: its step, relative to the start of the futures.
        reason: why, for the player.
    """

    def __init__(self, index: int, step: int, reason: str) -> None:
        self.index = index
        self.step = step
        self.reason = reason
        super().__init__(f"command {index} at step {step}: {reason}")
