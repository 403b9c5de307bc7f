"""The command line's ``whatif REPLAY --at STEP --commands FILE [--seconds S]``.

Runs the replay to motion step ``STEP``, then its next ``S`` seconds (5 by default) without and
with the commands of ``FILE`` (a command file, :mod:`vehicles.commands.files`, whose steps
count from ``STEP``: step 0 is given at ``STEP``; see :mod:`vehicles.explain.whatif`), and
prints both outcomes and ``diverged at step N`` (the first motion step, counted from the
start of the run, where some moving object's position differs) or ``no divergence``.

Exit status: 0, or 2 on bad input (a file that cannot be read, a step outside the replay, a
command refused, a replay that cannot be followed), one line naming the file and the path.
"""

from __future__ import annotations

import argparse
import math
import sys

from vehicles.errors import InputError, Problem

EXIT_OK = 0


def add_whatif_command(commands: argparse._SubParsersAction) -> None:
    """Add ``whatif`` to the command line's subcommands."""
    whatif = commands.add_parser(
        "whatif", help="a replay's future from a step, without and with some commands"
    )
    whatif.add_argument("replay", help="a replay file (.replay.json.gz or .json)")
    whatif.add_argument(
        "--at", type=int, required=True, metavar="STEP", help="the motion step to start from"
    )
    whatif.add_argument(
        "--commands",
        required=True,
        metavar="FILE",
        help="a command file; its steps count from --at (0: at --at)",
    )
    whatif.add_argument(
        "--seconds", type=float, default=5.0, metavar="S", help="simulated seconds (default 5)"
    )


def run_whatif(args: argparse.Namespace) -> int:
    """``whatif REPLAY --at STEP --commands FILE [--seconds S]``."""
    from vehicles.commands.files import load_commands
    from vehicles.explain.whatif import ChangeRefusedError, what_if
    from vehicles.replay.format import load_replay
    from vehicles.replay.playback import DivergenceError

    replay = load_replay(args.replay)
    change = load_commands(args.commands)
    if not 0 <= args.at <= replay.end_step:
        raise InputError(
            args.replay, [Problem(("--at",), f"expected a step from 0 to {replay.end_step}")]
        )
    if not (math.isfinite(args.seconds) and args.seconds > 0):
        raise InputError(args.replay, [Problem(("--seconds",), "expected seconds above 0")])
    try:
        outcome = what_if(replay, args.at, change, args.seconds)
    except ChangeRefusedError as exc:
        where = ("commands", exc.index)
        raise InputError(
            args.commands, [Problem(where, f"at step {exc.step}: refused: {exc.reason}")]
        ) from None
    except DivergenceError as exc:
        problem = Problem(("commands",), f"cannot follow it: {exc}")
        raise InputError(args.replay, [problem]) from None
    print("\n".join(outcome.lines()))
    made = outcome.ghost.with_change.made
    late = [step for step, _ in change if step > made]
    if late:
        print(
            f"{args.commands}: {len(late)} of its commands timed after the future's end"
            f" (step {made} from --at) not applied, from step {late[0]}",
            file=sys.stderr,
        )
    return EXIT_OK
