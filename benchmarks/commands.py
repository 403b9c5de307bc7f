"""How long each kind of command takes to apply to a running world of many vehicles.

Every command type is applied to the crowd scene of :mod:`benchmarks.scenes` (N seekers with
two eyes and a proximity sensor, love/avoid/arbitrate, 50 obstacles) after it has run a few
steps, through a :class:`~vehicles.commands.Session` exactly as the window applies it (with the
undo commands computed and the command journaled). Each is timed ``--repeats`` times (undone
between repeats, untimed) and the median is printed in milliseconds. The last line is
``slowest_ms=... command=NAME``.

    python -m benchmarks.commands --vehicles 1000
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable

from benchmarks.scenes import WORLD_SIZE, crowd_level
from vehicles.commands import (
    AddObject,
    AssignNetwork,
    Command,
    EditNetwork,
    Fork,
    Move,
    RemoveObject,
    Retime,
    Session,
    SetBehaviour,
    SetColour,
    SetEffector,
    SetNetwork,
    SetSensor,
)
from vehicles.commands.keyframes import SetControl, SetKeyframes, SetPresent
from vehicles.level.schema import KeyframeSpec
from vehicles.network.edits import SetParams
from vehicles.world.world import World

DEFAULT_VEHICLES = 1000
WARMUP_STEPS = 5
FREE_SPOT = (WORLD_SIZE - 30.0, 30.0)  # a corner the crowd generator leaves empty


def cases(world: World) -> dict[str, Callable[[], Command]]:
    """One command of every type, made fresh against the world as it is."""
    net = world.network_of("v1")
    slower = net.with_params("love", forward_scale=0.7)
    x, y = FREE_SPOT
    path = (
        KeyframeSpec(time=0.0, position=(x - 200, y + 200)),
        KeyframeSpec(time=5.0, position=(x - 400, y + 200), heading=90.0),
    )
    return {
        "add obstacle": lambda: AddObject(
            "obstacle", {"name": "new_rock", "position": [x, y], "shape": {"box": [10, 10]}}
        ),
        "add vehicle": lambda: AddObject(
            "vehicle", {"name": "new_v", "position": [x, y], "blueprint": "seeker"}
        ),
        "remove vehicle": lambda: RemoveObject("v7"),
        "move": lambda: Move("v3", (x, y), 45.0),
        "colour": lambda: SetColour("v4", "#ff8800"),
        "behaviour off": lambda: SetBehaviour("v5", False),
        "sensor field": lambda: SetSensor("seeker", "near", "angle", 70),
        "effector field": lambda: SetEffector("seeker", "left_motor", "gain", 30),
        "clock": lambda: Retime(ticks_per_step=2),
        "network (vehicle)": lambda: SetNetwork("v6", slower, "vehicle"),
        "network (blueprint)": lambda: SetNetwork("v6", slower, "blueprint"),
        "edit (vehicle)": lambda: EditNetwork("v8", SetParams("love", {"forward_scale": 0.6})),
        "edit (blueprint)": lambda: EditNetwork(
            "v8", SetParams("love", {"forward_scale": 0.6}), "blueprint"
        ),
        "fork": lambda: Fork("v9"),
        "share": lambda: AssignNetwork("seeker", net, ("v10",)),
        "keyframes": lambda: SetKeyframes("v11", path),
        "control (object)": lambda: SetControl("free", "v12"),
        "present time": lambda: SetPresent(1.0),
    }


def time_command(
    session: Session, make: Callable[[], Command], repeats: int
) -> tuple[float, float]:
    """Median milliseconds to apply a command, wall clock and this process's CPU time (which
    other processes on a busy machine disturb less); undone (untimed) after each repeat."""
    wall, cpu = [], []
    for _ in range(repeats):
        command = make()
        start, start_cpu = time.perf_counter(), time.process_time()
        session.do(command)
        wall.append((time.perf_counter() - start) * 1000.0)
        cpu.append((time.process_time() - start_cpu) * 1000.0)
        session.undo()
        session.world.step()
    return statistics.median(wall), statistics.median(cpu)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.commands",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--vehicles", type=int, default=DEFAULT_VEHICLES)
    parser.add_argument("--repeats", type=int, default=9, help="timed applications per command")
    args = parser.parse_args(argv)
    session = Session(crowd_level(max(args.vehicles, 11)))
    session.world.step(WARMUP_STEPS)
    print(
        f"{'command':<22} {'wall ms':>8} {'cpu ms':>8}"
        f"   (median of {args.repeats}, N={args.vehicles})"
    )
    results = {}
    for name, make in cases(session.world).items():
        wall, cpu = time_command(session, make, args.repeats)
        results[name] = wall
        print(f"{name:<22} {wall:>8.3f} {cpu:>8.3f}", flush=True)
    slowest = max(results, key=results.__getitem__)
    print(f"slowest_ms={results[slowest]:.3f} command={slowest.replace(' ', '_')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
