"""Replay figures: the file size of a 60 s run with 50 edits, and the scrub seek time.

Usage: ``python -m benchmarks.replay [--seconds 60] [--edits 50] [--minutes 5] [--seeks 40]``

1. Size: the path-finding level run for ``--seconds`` of simulated time with ``--edits`` live
   commands spread over it (a mix of whole-network rewires, node edits, sensor and effector
   changes, moves and colours, cycled in that order), recorded with a hash every simulated
   second; prints the replay's size gzipped (as the game keeps it) and as plain JSON.
2. Seek: the same level run for ``--minutes`` of simulated time with a few edits, then played
   back (:class:`~vehicles.replay.playback.Playback`): the index of world copies is built
   once (its time is printed), then ``--seeks`` seeks to random steps (seeded) are timed, in
   the order drawn (so backward and forward); prints their median and maximum.

Seek times are printed as wall-clock time and as this process's CPU time (the same on an idle
machine; on a shared one the wall-clock time includes waiting for a core).

The last line is ``size_kb=<gzipped> seek_median_s=<...> seek_max_s=<...>``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from vehicles.commands import (
    Command,
    EditNetwork,
    Move,
    Session,
    SetColour,
    SetEffector,
    SetNetwork,
    SetSensor,
)
from vehicles.level import load_level
from vehicles.network.edits import SetParams
from vehicles.replay import Playback, Recorder
from vehicles.replay.format import replay_to_bytes
from vehicles.resources import LEVELS_DIR

LEVEL = LEVELS_DIR / "paper-path-finding.toml"
KB = 1024
SEED = 2026  # for the seek targets


def edit(session: Session, k: int) -> Command:
    """The ``k``-th edit of the mix (see the module)."""
    world = session.world
    vehicle = ("seeker1", "seeker2", "seeker3")[k % 3]
    kind = k % 6
    if kind == 0:
        network = world.network_of(vehicle).with_params("love", forward_scale=0.5 + 0.01 * k)
        return SetNetwork(vehicle, network)
    if kind == 1:
        return EditNetwork(vehicle, SetParams("avoid", {"steepness": 1.0 + 0.05 * k}))
    if kind == 2:
        return SetSensor("seeker", "left_range", "range", [0, 100 + k])
    if kind == 3:
        return SetEffector("seeker", "left_motor", "gain", 40.0 + k)
    if kind == 4:
        (x, y), heading = world.pose(vehicle)
        return Move(vehicle, (min(max(x, 30.0), 970.0), min(max(y, 30.0), 770.0)), heading)
    return SetColour(vehicle, f"#e8c0{k % 100:02d}")


def recorded(seconds: float, edits: int):
    """A run of ``seconds`` simulated seconds with ``edits`` edits spread evenly."""
    session = Session(load_level(LEVEL))
    recorder = Recorder(session.world, source=str(LEVEL))
    steps = round(seconds / session.world.spec.time_step)
    at = {round((k + 0.5) * steps / edits): k for k in range(edits)} if edits else {}
    for step in range(steps):
        if step in at:
            session.do(edit(session, at[step]))
        session.world.step()
        recorder.after_step()
    return recorder.replay()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--edits", type=int, default=50)
    parser.add_argument("--minutes", type=float, default=5.0)
    parser.add_argument("--seeks", type=int, default=40)
    args = parser.parse_args()

    replay = recorded(args.seconds, args.edits)
    packed, plain = replay_to_bytes(replay, True), replay_to_bytes(replay, False)
    print(
        f"size: {args.seconds:g} s run, {len(replay.commands)} edits, {len(replay.hashes)}"
        f" hashes: {len(packed) / KB:.1f} KB gzipped, {len(plain) / KB:.1f} KB as plain JSON"
    )

    long = recorded(args.minutes * 60.0, 10)
    playback = Playback(long)
    start = time.perf_counter()
    playback.build_index()
    index = time.perf_counter() - start
    print(
        f"index: {long.end_step} steps, {len(playback.snapshots)} copies"
        f" (one every {playback.snapshot_every} steps) in {index:.1f} s"
    )
    targets = np.random.default_rng(SEED).integers(0, long.end_step + 1, args.seeks)
    times, cpu = [], []
    for step in targets.tolist():
        start, start_cpu = time.perf_counter(), time.process_time()
        playback.seek(step)
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
        assert playback.step == step
    median, worst = statistics.median(times), max(times)
    print(f"seek: {args.seeks} random seeks: median {median:.3f} s, max {worst:.3f} s")
    print(  # the machine may be shared: the process's own CPU time is the figure without that
        f"seek (CPU time of this process): median {statistics.median(cpu):.3f} s,"
        f" max {max(cpu):.3f} s"
    )
    print(f"size_kb={len(packed) / KB:.1f} seek_median_s={median:.3f} seek_max_s={worst:.3f}")


if __name__ == "__main__":
    main()
