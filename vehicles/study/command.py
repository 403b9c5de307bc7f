"""``python main.py sweep``: the command line of a study.

Everything is checked before the first run: the level, the solution, every ``--vary`` path and
every combination of values (through the level schema), the results file (and, with
``--resume``, that its columns are this sweep's), the plot's extra and the backend. Then the
runs go to the backend; each finished row is written at once; the summary table, the plot and
the last line follow::

    sweep: runs=80 met=30 workers=2 wall_s=61.20 speedup=1.93

``runs`` and ``met`` count the runs made by this command (not those kept by ``--resume``),
``workers`` the processes that ran them: ``--workers`` (default every core), but never more
than the runs, nor, on this machine, than its cores (a note says when it is fewer than asked:
more processes than cores only take turns); ``wall_s`` is the wall-clock seconds from starting
the workers to the last result, and ``speedup`` the processor seconds the runs took, summed,
over ``wall_s``: how many runs went on at once, on average (at most the cores; wall-clock
seconds of runs that wait for a core would count the waiting).

Exit status: 0 every run done, 1 some run failed with an error (its row says why), 2 bad input,
130 interrupted (Ctrl+C; the finished rows are kept).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from vehicles.study.execute import Backend

EXIT_OK, EXIT_RUN_ERRORS, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
BACKENDS = ("pool", "dask")


def add_sweep_arguments(
    parser: argparse.ArgumentParser,
    positive: Callable[[str], int],
    non_negative: Callable[[str], int],
    steps: Callable[[str], int],
) -> None:
    """The sweep's options, on its sub-command parser.

    Args:
        parser: the ``sweep`` sub-command's parser.
        positive: parses a whole number above 0 (the command line's own checker).
        non_negative: parses a whole number of 0 or more.
        steps: parses a number of motion steps, within a run's limit.
    """
    from vehicles.study.paths import PathError, parse_vary

    def vary(text: str) -> object:
        try:
            return parse_vary(text)
        except PathError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    def seed_list(text: str) -> list[int]:
        return [non_negative(part.strip()) for part in text.split(",")]

    parser.add_argument("level", help="a level file (TOML)")
    parser.add_argument(
        "--vary",
        type=vary,
        action="append",
        required=True,
        metavar="PATH=V1;V2;...",
        help="what to vary (world.FIELD, BLUEPRINT.NODE.PARAM, BLUEPRINT.PART.FIELD) and its"
        " TOML values; repeat to vary several (every combination runs)",
    )
    seeds = parser.add_mutually_exclusive_group()
    seeds.add_argument("--seeds", type=positive, metavar="N", help="run seeds 0 to N-1")
    seeds.add_argument("--seed-list", type=seed_list, metavar="S1,S2,...", help="run these seeds")
    parser.add_argument(
        "--steps", type=steps, help="motion steps (default: the goal's time limit, else 3000)"
    )
    parser.add_argument("--solution", metavar="FILE", help="a network file to apply first")
    parser.add_argument("--out", required=True, metavar="RESULTS.csv", help="the results file")
    parser.add_argument(
        "--resume", action="store_true", help="keep the rows already in --out; run the rest"
    )
    parser.add_argument("--plot", metavar="OUT.png", help="plot the measures (the plot extra)")
    add_backend_arguments(parser, positive)


def add_backend_arguments(parser: argparse.ArgumentParser, positive: Callable[[str], int]) -> None:
    """``--workers``, ``--backend``, ``--scheduler`` and ``--quiet``: where many runs go and
    whether a bar shows (the sweep's and the audit's)."""
    parser.add_argument(
        "--workers", type=positive, metavar="K", help="processes (default: every core)"
    )
    parser.add_argument("--backend", choices=BACKENDS, default="pool", help="where runs go")
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="with --backend dask: the scheduler (default: a local cluster of --workers)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def sweep(args: argparse.Namespace) -> int:
    """Run the sweep the arguments describe (see the module docstring)."""
    from vehicles.atomic import check_writable
    from vehicles.errors import InputError, Problem
    from vehicles.level.io import load_level
    from vehicles.level.solution import apply_solution, load_solution
    from vehicles.limits import MAX_RUNS
    from vehicles.study.execute import run_tasks
    from vehicles.study.measures import RunResult
    from vehicles.study.plan import make_plan
    from vehicles.study.plot import plot_summaries, require_matplotlib
    from vehicles.study.pool import default_workers
    from vehicles.study.results import ResultsFile, read_results
    from vehicles.study.stats import summarise
    from vehicles.study.summary import print_summary

    level = load_level(args.level)
    if args.solution:
        level = apply_solution(level, load_solution(level, args.solution))
    seeds: list[int] | None = None  # each combination's world.seed
    if args.seed_list is not None:
        seeds = list(dict.fromkeys(args.seed_list))
    elif args.seeds is not None:
        if args.seeds > MAX_RUNS:
            message = f"{args.seeds:,} seeds; a sweep makes at most {MAX_RUNS:,} runs"
            raise InputError("--seeds", [Problem((), message)])
        seeds = list(range(args.seeds))
    plan = make_plan(level, args.level, args.vary, seeds, args.steps)
    if args.plot:
        require_matplotlib(args.plot)
    if args.scheduler and args.backend != "dask":
        raise InputError("--scheduler", [Problem((), "goes with --backend dask")])
    local = args.backend == "pool" or args.scheduler is None
    cores = default_workers() if local else None
    backend = make_backend(args.backend, args.scheduler, args.workers or cores or 1)
    out = Path(args.out)
    if not out.parent.is_dir():
        raise InputError(args.out, [Problem((), "cannot write it: no such folder")])
    try:
        check_writable(out)  # before reading it back: a pipe or a device is never opened
    except OSError as exc:
        raise InputError(args.out, [Problem((), f"cannot write it: {exc.strerror}")]) from None
    results = ResultsFile(out, plan, read_results(out, plan.paths) if args.resume else [])
    try:
        results.save()
    except OSError as exc:
        raise InputError(args.out, [Problem((), f"cannot write it: {exc.strerror}")]) from None
    todo = results.todo
    if args.resume:
        print(
            f"resume: {len(plan.tasks) - len(todo)} of {len(plan.tasks)} runs already in"
            f" {args.out}; running {len(todo)}",
            file=sys.stderr,
        )
    backend.workers = worker_count(args.workers, len(todo), cores)
    progress = _progress(len(todo), args.quiet)
    cpu: list[float] = []

    def on_result(result: RunResult) -> None:
        results.add(result)
        if progress is not None:
            progress.advance()

    start = time.perf_counter()
    interrupted = False
    try:
        if progress is not None:
            progress.start()
        run_tasks(todo, backend, on_result, cpu.append)
    except KeyboardInterrupt:
        interrupted = True
    finally:
        if progress is not None:
            progress.stop()
    wall = time.perf_counter() - start
    results.save()  # again: Ctrl+C may have cut the last write short
    made = results.made
    summaries = summarise(results.rows.values(), plan.combinations)
    print_summary(plan.paths, summaries, sys.stdout)
    if args.plot and summaries:
        plot_summaries(plan.paths, summaries, args.plot)
    if interrupted:
        print(
            f"sweep: interrupted; {len(results.rows)} finished rows kept in {args.out}"
            " (--resume runs the rest)",
            file=sys.stderr,
        )
    for r in made:
        if r.error:
            print(f"{args.out}: seed {r.seed}, {', '.join(r.values)}: {r.error}", file=sys.stderr)
    speedup = sum(cpu) / wall if wall > 0 and made else 0.0
    print(
        f"sweep: runs={len(made)} met={sum(r.met for r in made)} workers={backend.workers}"
        f" wall_s={wall:.2f} speedup={speedup:.2f}",
        flush=True,
    )
    if interrupted:
        return EXIT_INTERRUPTED
    return EXIT_RUN_ERRORS if any(r.error for r in made) else EXIT_OK


def worker_count(asked: int | None, runs: int, cores: int | None) -> int:
    """The processes to start: as ``asked`` (default: the cores), at most one per run and at
    most ``cores`` (None: a remote cluster's workers, not this machine's cores). A note on
    stderr says when that is fewer than asked."""
    wanted = asked or cores or 1
    workers = max(1, min(wanted, runs, cores or wanted))
    if asked is not None and workers < asked:
        limits = [f"{runs} run{'' if runs == 1 else 's'}"]
        if cores is not None:
            limits.append(f"{cores} core{'' if cores == 1 else 's'}")
        print(
            f"sweep: --workers {asked}: starting {workers} ({' and '.join(limits)})",
            file=sys.stderr,
        )
    return workers


def make_backend(name: str, scheduler: str | None, workers: int) -> Backend:
    """The backend named on the command line (``pool`` or ``dask``), not yet opened; the
    sweep's and the audit's.

    Raises:
        InputError: ``dask`` without its extra installed.
    """
    if name == "dask":
        from vehicles.study.cluster import DaskBackend

        return DaskBackend(scheduler, workers)
    from vehicles.study.pool import PoolBackend

    return PoolBackend(workers)


class _Bar:
    """A rich progress bar of finished runs, on stderr."""

    def __init__(self, total: int) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self.progress = Progress(
            TextColumn("sweep: runs"),
            MofNCompleteColumn(),
            BarColumn(),
            TimeElapsedColumn(),
            TextColumn("left"),
            TimeRemainingColumn(),
            console=Console(stderr=True),
            transient=True,
        )
        self.task = self.progress.add_task("sweep", total=total)

    def start(self) -> None:
        self.progress.start()

    def advance(self) -> None:
        self.progress.advance(self.task)

    def stop(self) -> None:
        self.progress.stop()


def _progress(total: int, quiet: bool) -> _Bar | None:
    if quiet or not sys.stderr.isatty() or total == 0:
        return None
    return _Bar(total)
