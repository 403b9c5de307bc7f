"""The fixed simulation step, decoupled from the frame rate.

Each frame the real seconds that passed, times the speed, are added to an accumulator; while it
holds a whole motion step, one step runs (at most :data:`MAX_CATCH_UP` per frame, so a slow
frame never snowballs). What is left over is the interpolation fraction for drawing. Paused,
nothing accumulates; a single step can be asked for at any time. The world only ever sees whole
steps of its own fixed time step, so speed and frame rate never change what it computes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

SPEEDS = (0.25, 0.5, 1.0, 2.0, 4.0, 8.0)  # multiples of real time on offer
MAX_CATCH_UP = 16  # motion steps run in one frame at most
MAX_FRAME_SECONDS = 0.25  # longer frames (a stall, a drag of the window) count as this


@dataclass
class SimulationClock:
    """How many motion steps to run each frame.

    Args:
        time_step: seconds of simulated time per motion step.
    """

    time_step: float
    speed_index: int = SPEEDS.index(1.0)
    paused: bool = True
    accumulator: float = 0.0
    _step_requests: int = field(default=0, repr=False)

    @property
    def speed(self) -> float:
        return SPEEDS[self.speed_index]

    def faster(self) -> None:
        self.speed_index = min(self.speed_index + 1, len(SPEEDS) - 1)

    def slower(self) -> None:
        self.speed_index = max(self.speed_index - 1, 0)

    def toggle(self) -> None:
        self.paused = not self.paused

    def step_once(self) -> None:
        """Pause, then run exactly one motion step at the next frame."""
        self.paused = True
        self.request_step()

    def request_step(self) -> None:
        """Run exactly one motion step at the next frame (used while paused)."""
        self._step_requests += 1

    @property
    def step_requested(self) -> bool:
        """Whether a single step waits for the next frame."""
        return self._step_requests > 0

    def advance(self, frame_seconds: float) -> int:
        """The motion steps to run for a frame that took ``frame_seconds`` of real time."""
        steps = self._step_requests
        self._step_requests = 0
        if not self.paused:
            self.accumulator += min(frame_seconds, MAX_FRAME_SECONDS) * self.speed
            whole = int(self.accumulator / self.time_step + 1e-9)
            steps += whole
            self.accumulator -= whole * self.time_step
        if steps > MAX_CATCH_UP:
            steps = MAX_CATCH_UP
            self.accumulator = 0.0
        self.accumulator = max(self.accumulator, 0.0)
        return steps

    @property
    def fraction(self) -> float:
        """How far past the last step the present moment is, 0 to 1, for interpolation."""
        return min(self.accumulator / self.time_step, 1.0) if not self.paused else 1.0
