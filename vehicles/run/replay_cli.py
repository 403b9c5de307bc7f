"""The command line's replay commands: ``replay FILE`` (the window, ``--verify``, ``--trace``,
``--explain STEP --object NAME``) and ``export FILE OUT``.

Exit status of ``replay FILE --verify``: 0 every state hash matches, 1 the re-run diverges
(the first step that does is named), 2 the file cannot be read. ``--explain`` prints one
vehicle's motion step (:mod:`vehicles.explain.why`; JSON with ``--json``) and exits 0, or 2 on
a step outside the replay, an object it does not have, or a replay it cannot follow.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from contextlib import AbstractContextManager, nullcontext
from typing import TYPE_CHECKING

from vehicles.errors import InputError, Problem

if TYPE_CHECKING:
    from vehicles.replay.format import Replay

EXIT_OK, EXIT_DIVERGED, EXIT_BAD_INPUT = 0, 1, 2
CAMERAS_HELP = "fit (the whole world) or follow:NAME (centred on a vehicle)"


def add_trace_every(parser: argparse.ArgumentParser, number: Callable) -> None:
    """Add ``--trace-every K`` (record every K-th step in the trace) to ``parser``.

    Args:
        parser: the ``run`` or ``replay`` subcommand's parser.
        number: the parser's type for a whole number above 0.
    """
    parser.add_argument(
        "--trace-every",
        type=number,
        default=1,
        metavar="K",
        help="record every K-th step in the trace (default 1)",
    )


def add_replay_commands(commands: argparse._SubParsersAction, number: Callable) -> None:
    """Add ``replay`` and ``export`` to the command line's subcommands.

    Args:
        commands: the subparsers of the main parser.
        number: the parser's type for a whole number above 0.
    """
    replay = commands.add_parser("replay", help="play a replay in the window, verify or trace it")
    replay.add_argument("file", help="a replay file (.replay.json.gz or .json)")
    replay.add_argument(
        "--verify",
        action="store_true",
        help="re-run it headless; exit 0 when every state hash matches, 1 when it diverges",
    )
    replay.add_argument("--trace", metavar="OUT", help="write the run's JSON trace (headless)")
    add_trace_every(replay, number)
    replay.add_argument(
        "--explain",
        type=int,
        metavar="STEP",
        help="print why --object did what it did in motion step STEP (headless)",
    )
    replay.add_argument("--object", metavar="NAME", help="the vehicle --explain is about")
    replay.add_argument("--json", action="store_true", help="--explain prints JSON")
    replay.add_argument("--quiet", action="store_true", help="no progress bar")
    export = commands.add_parser("export", help="render a replay to a GIF, MP4 or WebM file")
    export.add_argument("file", help="a replay file")
    export.add_argument("out", help="the animation to write: .gif, .mp4 or .webm")
    export.add_argument(
        "--size", default="640x480", metavar="WxH", help="frame size in pixels (640x480)"
    )
    export.add_argument("--fps", type=number, default=20, help="frames per second (20)")
    export.add_argument("--start", type=int, default=0, metavar="STEP", help="first motion step")
    export.add_argument("--stop", type=int, metavar="STEP", help="last motion step (the end)")
    export.add_argument("--camera", default="fit", help=CAMERAS_HELP)
    export.add_argument("--speed", type=float, default=1.0, help="simulated seconds per second")
    export.add_argument("--no-trails", action="store_true", help="leave the trails out")
    export.add_argument("--no-lines", action="store_true", help="leave the intensity lines out")
    export.add_argument("--quiet", action="store_true", help="no progress bar")
    keys = commands.add_parser(
        "keyframes", help="store an object of a replay as keyframes: a moving obstacle in a level"
    )
    keys.add_argument("file", help="a replay file")
    keys.add_argument("object", help="the vehicle or prop of the replay to follow")
    keys.add_argument("--into", required=True, metavar="LEVEL", help="the level to add it to")
    keys.add_argument("--out", required=True, metavar="OUT", help="the level file to write")
    keys.add_argument("--name", help="the new prop's name (default: OBJECT_keyframes)")
    keys.add_argument(
        "--every", type=float, default=0.25, metavar="S", help="seconds between keyframes"
    )
    keys.add_argument("--start", type=int, default=0, metavar="STEP", help="first motion step")
    keys.add_argument("--stop", type=int, metavar="STEP", help="last motion step (the end)")


def run_replay(args: argparse.Namespace) -> int:
    """``replay FILE``: verify, trace, or open the window."""
    from vehicles.replay.format import load_replay

    replay = load_replay(args.file)
    if args.explain is not None or args.object is not None:
        return _explain(args, replay)
    if not (args.verify or args.trace):
        from vehicles.frontend.app import play_replay

        return play_replay(args.file)
    from vehicles.replay.verify import verify
    from vehicles.run.summary import summarise
    from vehicles.run.trace import TraceRecorder
    from vehicles.world.world import World

    if args.trace:
        _check_writable(args.trace, "trace")
    traces: list[TraceRecorder] = []

    def watch(world: World) -> Callable[[World], None]:
        traces.append(TraceRecorder(world, args.file, args.trace_every, out=args.trace))
        return traces[0].observe

    try:
        with _progress(replay.end_step, args.quiet) as advance:
            verdict = verify(replay, advance, watch if args.trace else None)
    except BaseException:
        for trace in traces:  # the trace of a run cut short is not kept
            trace.abort()
        raise
    if traces:
        recorder = traces[0]
        recorder.finish(summarise(recorder.world).as_dict())
    print(verdict.line(args.file), file=sys.stdout if verdict.ok else sys.stderr)
    return EXIT_OK if verdict.ok else EXIT_DIVERGED


def _explain(args: argparse.Namespace, replay: Replay) -> int:
    """``replay FILE --explain STEP --object NAME [--json]``."""
    import json

    from vehicles.explain.at_step import why_at
    from vehicles.replay.playback import DivergenceError, Playback

    if args.explain is None or args.object is None:
        missing = "--object NAME" if args.object is None else "--explain STEP"
        raise InputError(args.file, [Problem((missing.split()[0],), f"needs {missing} too")])
    if not 0 <= args.explain <= replay.end_step:
        raise InputError(
            args.file, [Problem(("--explain",), f"expected a step from 0 to {replay.end_step}")]
        )
    try:
        why = why_at(Playback(replay), args.explain, args.object)
    except KeyError:
        named = [v.name for v in replay.level.vehicles] + [p.name for p in replay.level.props]
        raise InputError(
            args.file,
            [
                Problem(
                    ("--object",),
                    f"no vehicle or motorised prop {args.object!r} at step {args.explain};"
                    f" the level has {', '.join(named) or 'none'}",
                )
            ],
        ) from None
    except DivergenceError as exc:
        raise InputError(args.file, [Problem(("commands",), f"cannot follow it: {exc}")]) from None
    if args.json:
        print(json.dumps(why.as_data(), indent=1))
    else:
        print("\n".join(why.lines()))
    return EXIT_OK


def run_export(args: argparse.Namespace) -> int:
    """``export FILE OUT``: render the replay off-screen to an animation."""
    from vehicles.replay.format import load_replay

    replay = load_replay(args.file)
    _check_writable(args.out, "animation")
    from vehicles.frontend.export import ExportOptions, export

    options = ExportOptions.from_args(args, replay)
    with _progress(options.frame_count(replay), args.quiet, "frames") as advance:
        frames = export(replay, args.out, options, advance)
    print(f"{args.out}: {frames} frames at {options.fps} per second")
    return EXIT_OK


def run_keyframes(args: argparse.Namespace) -> int:
    """``keyframes FILE OBJECT --into LEVEL --out OUT``: a recorded object as a keyframed prop."""
    import math

    from vehicles.level.io import level_from_data, load_level, save_level
    from vehicles.replay.format import load_replay
    from vehicles.replay.keyframes import record_keyframes, with_keyframed_prop

    replay = load_replay(args.file)
    level = load_level(args.into)
    if not (math.isfinite(args.every) and args.every > 0):
        raise InputError("keyframes", [Problem(("--every",), "expected seconds above 0")])
    if not 0 <= args.start <= replay.end_step:
        raise InputError(
            "keyframes", [Problem(("--start",), f"expected a step from 0 to {replay.end_step}")]
        )
    try:
        frames = record_keyframes(replay, args.object, args.every, args.start, args.stop)
    except KeyError:
        moving = [v.name for v in replay.level.vehicles] + [p.name for p in replay.level.props]
        raise InputError(
            args.file,
            [Problem(("object",), f"no moving object {args.object!r}; one of {', '.join(moving)}")],
        ) from None
    new = args.name or f"{args.object}_keyframes"
    out = with_keyframed_prop(level, replay.level, args.object, frames, new)
    data = out.model_dump(mode="json", by_alias=True, exclude_none=True)
    level_from_data(data, args.out, pairs=False)  # refuse before writing anything
    try:
        save_level(out, args.out)
    except OSError as exc:
        raise InputError(args.out, [Problem((), f"cannot write it: {exc.strerror}")]) from None
    print(f"{args.out}: {new} follows {len(frames)} keyframes of {args.object}")
    return EXIT_OK


def _check_writable(path: str, what: str) -> None:
    """Refuse an output that is not a regular file or a new one, before any work."""
    from vehicles.atomic import check_writable

    try:
        check_writable(path)
    except OSError as exc:
        raise InputError(
            path or what, [Problem((), f"cannot write the {what}: {exc.strerror}")]
        ) from None


def _progress(
    total: int, quiet: bool, unit: str = "steps"
) -> AbstractContextManager[Callable[[int], None] | None]:
    """A rich progress bar on stderr (none when quiet or not a terminal)."""
    if quiet or not sys.stderr.isatty() or total <= 0:
        return nullcontext(None)
    return _RichProgress(total, unit)


class _RichProgress(AbstractContextManager):
    def __init__(self, total: int, unit: str) -> None:
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeRemainingColumn

        self.progress = Progress(
            "[progress.description]{task.description}",
            BarColumn(),
            MofNCompleteColumn(),
            TimeRemainingColumn(),
            console=Console(stderr=True),
            transient=True,
        )
        self.task = self.progress.add_task(unit, total=total)

    def __enter__(self) -> Callable[[int], None]:
        self.progress.start()
        return lambda done: self.progress.update(self.task, completed=done)

    def __exit__(self, *exc: object) -> None:
        self.progress.stop()
