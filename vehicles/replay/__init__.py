"""Replays: every run recorded as its start level, seed and commands, with state hashes as
proof; played back, verified, traced and exported.

- :mod:`vehicles.replay.format`: the versioned file (JSON, gzip allowed) and its validation.
- :mod:`vehicles.replay.recorder`: the hashes a run gathers and the replay it makes.
- :mod:`vehicles.replay.playback`: the recorded run re-simulated, seekable (pure, no pygame).
- :mod:`vehicles.replay.verify`: the proof that a re-run repeats the recording bit for bit.
- :mod:`vehicles.replay.store`: where the game keeps replays (the user's data folder).
"""

from vehicles.replay.format import Replay, load_replay, save_replay
from vehicles.replay.playback import DivergenceError, Playback
from vehicles.replay.recorder import Recorder
from vehicles.replay.verify import Verdict, verify

__all__ = [
    "DivergenceError",
    "Playback",
    "Recorder",
    "Replay",
    "Verdict",
    "load_replay",
    "save_replay",
    "verify",
]
