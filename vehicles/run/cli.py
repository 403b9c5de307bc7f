"""The command line: the game (``python main.py``, ``play LEVEL``, ``sandbox``), and headless
``run LEVEL [--solution FILE]``, ``check LEVEL...``, ``campaign``, ``sweep LEVEL``
(:mod:`vehicles.study.command`) and ``audit LEVEL`` (:mod:`vehicles.audit.command`);
replays (``replay FILE``, ``export FILE OUT``) are in :mod:`vehicles.run.replay_cli`,
``whatif REPLAY`` in :mod:`vehicles.run.whatif_cli`.

Exit status: 0 goal met (or no goal, or every file valid, or every campaign level's reference
solution meets its goal), 1 goal not met, 2 bad input (a solution breaking a rule of the level
is bad input). Bad
input is reported as one line per problem on stderr, naming the file, the path inside it and
what was expected, never as a traceback. ``check`` with no file checks every shipped level. The
window commands need a display: without one (no ``DISPLAY`` or ``WAYLAND_DISPLAY`` on a Unix
desktop, and no ``SDL_VIDEODRIVER`` chosen) they say so in one line and exit 2, and a level
given on the command line that cannot be opened exits 2 once its error screen is closed.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import NoReturn

from vehicles.atomic import check_writable
from vehicles.audit.command import add_audit_arguments
from vehicles.errors import InputError, Problem, printable
from vehicles.level.constraints import count
from vehicles.level.io import load_level
from vehicles.limits import MAX_STEPS
from vehicles.resources import shipped_files
from vehicles.run.replay_cli import (
    add_replay_commands,
    add_trace_every,
    run_export,
    run_keyframes,
    run_replay,
)
from vehicles.run.whatif_cli import add_whatif_command
from vehicles.study.command import add_sweep_arguments

EXIT_OK, EXIT_NOT_MET, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # argparse exits 2 already; keep its usage
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def program_name(argv0: str) -> str:
    """How the player started the command line, for its usage lines: ``main.py``, ``vehicles``
    or ``python -m vehicles`` (whose ``sys.argv[0]`` is the package's ``__main__.py``)."""
    name = os.path.basename(argv0) or "vehicles"
    return "python -m vehicles" if name == "__main__.py" else name


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog=program_name(sys.argv[0]), description="Vehicles: behaviour-controlled machines."
    )
    commands = parser.add_subparsers(dest="command", parser_class=_Parser)
    run = commands.add_parser("run", help="run a level headless and print its outcome")
    run.add_argument("level", help="a level file (TOML)")
    run.add_argument(
        "--steps",
        type=_steps,
        help=f"motion steps, at most {MAX_STEPS:,} (default: the goal's time limit, else 3000)",
    )
    run.add_argument("--seed", type=_non_negative_int, help="override the level's seed")
    run.add_argument("--trace", metavar="FILE", help="write a JSON trace of the run")
    add_trace_every(run, _positive_int)
    run.add_argument(
        "--commands",
        metavar="FILE",
        help="apply the commands of a command file at their steps (see vehicles.commands.files)",
    )
    run.add_argument(
        "--record", metavar="OUT", help="write a replay of the run (see vehicles.replay.format)"
    )
    run.add_argument("--quiet", action="store_true", help="no progress bar")
    run.add_argument(
        "--solution",
        metavar="FILE",
        help="a network file for the level's wired blueprint, checked against its rules",
    )
    campaign = commands.add_parser(
        "campaign", help="run every campaign level's reference solution and print its par"
    )
    campaign.add_argument(
        "file", nargs="?", default=None, help="a campaign file (default levels/campaign.toml)"
    )
    campaign.add_argument(
        "--audit-tries",
        type=_non_negative_int,
        default=None,
        metavar="N",
        help="tries of each level's quick audit (default 200; 0: no audit)",
    )
    campaign.add_argument(
        "--seed", type=_non_negative_int, default=0, metavar="S", help="the audits' seed"
    )
    campaign.add_argument(
        "--workers", type=_positive_int, metavar="K", help="processes (default: every core)"
    )
    check = commands.add_parser("check", help="validate level (and campaign) files")
    check.add_argument(
        "levels", nargs="*", help="level or campaign files (TOML); default: every shipped level"
    )
    play = commands.add_parser("play", help="open a level in the game window")
    play.add_argument("level", help="a level file (TOML)")
    commands.add_parser("sandbox", help="open an empty world to build in")
    sweep = commands.add_parser("sweep", help="run a level over varied parameters and seeds")
    add_sweep_arguments(sweep, _positive_int, _non_negative_int, _steps)
    audit = commands.add_parser(
        "audit", help="search networks within a level's rules: how often do they solve it?"
    )
    add_audit_arguments(audit, _positive_int, _non_negative_int)
    add_replay_commands(commands, _positive_int)
    add_whatif_command(commands)
    return parser


def _positive_int(text: str) -> int:
    value = _whole_number(text, "above 0")
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number above 0, got {text!r}")
    return value


def _non_negative_int(text: str) -> int:
    value = _whole_number(text, "of 0 or more")
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a whole number of 0 or more, got {text!r}")
    return value


def _steps(text: str) -> int:
    """A number of motion steps: a whole number from 1 to :data:`MAX_STEPS`."""
    value = _whole_number(text, f"from 1 to {MAX_STEPS:,}")
    if not 1 <= value <= MAX_STEPS:
        raise argparse.ArgumentTypeError(
            f"expected a whole number from 1 to {MAX_STEPS:,} (a run's length), got {text!r}"
        )
    return value


def _whole_number(text: str, allowed: str) -> int:
    """``text`` as an integer; the message of a refusal says what is ``allowed``."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a whole number {allowed}, got {text!r}"
        ) from None


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "run":
            return _run(args)
        if args.command == "check":
            return _check(args.levels or [str(p) for p in shipped_files()])
        if args.command == "campaign":
            from vehicles.campaign.report import AUDIT_TRIES, report_campaign

            tries = AUDIT_TRIES if args.audit_tries is None else args.audit_tries
            return report_campaign(
                args.file, audit_tries=tries, seed=args.seed, workers=args.workers
            )
        if args.command == "sweep":
            from vehicles.study.command import sweep

            return sweep(args)
        if args.command == "audit":
            from vehicles.audit.command import audit

            return audit(args)
        if args.command == "replay":
            return run_replay(args)
        if args.command == "export":
            return run_export(args)
        if args.command == "keyframes":
            return run_keyframes(args)
        if args.command == "whatif":
            from vehicles.run.whatif_cli import run_whatif

            return run_whatif(args)
        missing = no_display(os.environ, sys.platform)
        if missing:
            print(f"{parser.prog}: {missing}", file=sys.stderr)
            return EXIT_BAD_INPUT
        from vehicles.frontend.app import play  # the window: only now is pygame imported

        if args.command == "play":
            return play(args.level)
        if args.command == "sandbox":
            return play(sandbox=True)
        return play()
    except InputError as exc:
        print(exc.render(), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:  # Ctrl+C: one line, whatever was running
        print(f"{parser.prog} {args.command or 'play'}: interrupted (Ctrl+C)", file=sys.stderr)
        return EXIT_INTERRUPTED


def no_display(environ: Mapping[str, str], platform: str) -> str:
    """Why the game window cannot open here, or ``""`` if it can (as far as we can tell).

    On Linux and the BSDs a window needs an X11 or Wayland display; without one SDL falls back
    to an offscreen driver and the game would run invisibly. Choosing a driver explicitly
    (``SDL_VIDEODRIVER``, as the tests do with ``dummy``) is respected.
    """
    if environ.get("SDL_VIDEODRIVER") or platform in ("win32", "cygwin", "darwin"):
        return ""
    if environ.get("DISPLAY") or environ.get("WAYLAND_DISPLAY"):
        return ""
    return (
        "no display to open the game window on (DISPLAY and WAYLAND_DISPLAY are not set);"
        " use 'run' or 'check' to work headless"
    )


def _run(args: argparse.Namespace) -> int:
    # What only some runs need (commands, replays, traces) is imported only for them: a plain
    # run starts faster (see benchmarks/startup.py).
    from vehicles.commands.script import Script, ScriptRefusedError
    from vehicles.commands.session import Session
    from vehicles.run.progressbar import prepare_on_terminal, stderr_if_tty
    from vehicles.run.service import Run

    if args.trace is not None:
        try:
            check_writable(args.trace)
        except OSError as exc:
            raise InputError(
                args.trace or "--trace", [Problem((), f"cannot write the trace: {exc.strerror}")]
            ) from None
    level = load_level(args.level)
    prepare_on_terminal(None if args.quiet else stderr_if_tty())  # the first run ever
    if args.solution is not None:
        from vehicles.level.solution import apply_solution, load_solution

        level = apply_solution(level, load_solution(level, args.solution))
    commands = []
    if args.commands:
        from vehicles.commands.files import load_commands

        commands = load_commands(args.commands)
    session = Session(level, seed=args.seed)
    trace = None
    if args.trace is not None:
        from vehicles.run.trace import TraceRecorder

        trace = TraceRecorder(session.world, args.level, args.trace_every, out=args.trace)
    try:
        run = Run(session, Script(commands), record=bool(args.record), source=args.level)
        if trace is not None:
            run.observers.append(trace.observe)
        summary = run.finish(args.steps, None if args.quiet else stderr_if_tty())
    except ScriptRefusedError as exc:
        where = ("commands", exc.index)
        raise InputError(
            args.commands, [Problem(where, f"at step {exc.step}: refused: {exc.reason}")]
        ) from None
    if args.record:
        from vehicles.replay.format import save_replay

        _write(args.record, "replay", lambda: save_replay(run.replay(), args.record))
    if trace is not None:
        trace.finish(summary.as_dict())
    print(summary.line())
    if args.commands:
        from vehicles.commands.files import late_commands

        script = run.script
        late = late_commands(script.commands, script.next, summary.steps, args.commands)
        if late is not None:
            print(late.render(), file=sys.stderr)
    if args.solution is not None:
        from vehicles.level.constraints import rules_of

        budget = rules_of(level).parts
        of = f" of a budget of {budget}" if budget is not None else ""
        print(f"{args.solution}: {count(summary.parts or 0, 'part')}{of}")
    return EXIT_OK if summary.goal in ("met", "none") else EXIT_NOT_MET


def _write(path: str, what: str, write: Callable[[], None]) -> None:
    """Write an output file; one that cannot be written is bad input (exit 2)."""
    try:
        write()
    except OSError as exc:
        raise InputError(path, [Problem((), f"cannot write the {what}: {exc.strerror}")]) from None


def _check(paths: Sequence[str]) -> int:
    """Check each file; a level's line gives its estimated work per step."""
    from vehicles.campaign.entries import is_campaign, load_campaign
    from vehicles.level.budget import estimate

    failed = False
    for path in paths:
        try:
            if is_campaign(path):
                load_campaign(path)
                note = ""
            else:
                note = f", {estimate(load_level(path)).summary()}"
        except InputError as exc:
            print(exc.render(), file=sys.stderr)
            failed = True
        else:
            print(f"{printable(path)}: ok{note}")
    return EXIT_BAD_INPUT if failed else EXIT_OK
