"""``python main.py audit LEVEL``: the command line of an audit.

Everything is checked before the first run: the level (it must have a goal), the reference
(``--reference FILE``, or the campaign's for a campaign level) against the level's rules, the
output folder and the backend. Then the tries go to every core (``--workers``; ``--backend
dask`` sends them to the sweep's Dask cluster, :mod:`vehicles.study.cluster`), a progress bar
shows them on a terminal, and the report follows (:mod:`vehicles.audit.report`), its last line::

    audit: level=06-arbitrate tries=1000 solved=... rate=...% ablations_solved=... ...

With ``--out DIR`` the fewest-parts and the fastest solutions found are written there as
network files (``fewest-parts.toml``, ``fastest.toml``), which ``python main.py run LEVEL
--solution FILE`` runs the same way.

Exit status: 0 the audit ran, 2 bad input, 130 interrupted (Ctrl+C).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from concurrent.futures import Executor

    from vehicles.audit.report import AuditReport
    from vehicles.campaign.entries import TeachesSpec
    from vehicles.level.schema import LevelSpec
    from vehicles.network.model import Network

from vehicles.audit.defaults import DEFAULT_SEED, DEFAULT_TRIES
from vehicles.study.command import add_backend_arguments

EXIT_OK, EXIT_BAD_INPUT, EXIT_INTERRUPTED = 0, 2, 130

BEST_FILES = {"fewest parts": "fewest-parts.toml", "fastest": "fastest.toml"}


def add_audit_arguments(
    parser: argparse.ArgumentParser,
    positive: Callable[[str], int],
    non_negative: Callable[[str], int],
) -> None:
    """The audit's options, on its sub-command parser.

    Args:
        parser: the ``audit`` sub-command's parser.
        positive: parses a whole number above 0 (the command line's own checker).
        non_negative: parses a whole number of 0 or more.
    """
    parser.add_argument("level", help="a level file (TOML) with a goal")
    parser.add_argument(
        "--tries", type=positive, default=DEFAULT_TRIES, metavar="N", help="networks to try"
    )
    parser.add_argument(
        "--seed", type=non_negative, default=DEFAULT_SEED, metavar="S", help="the search's seed"
    )
    parser.add_argument("--out", metavar="DIR", help="write the best solutions found here")
    parser.add_argument(
        "--reference",
        metavar="FILE",
        help="a reference solution (default: the campaign's, for a campaign level)",
    )
    add_backend_arguments(parser, positive)


def audit(args: argparse.Namespace) -> int:
    """Run the audit the arguments describe (see the module docstring)."""
    from rich.console import Console

    from vehicles.audit.report import print_report
    from vehicles.audit.solver import audit_level
    from vehicles.errors import InputError, Problem
    from vehicles.level.io import load_level
    from vehicles.level.solution import solution_blueprint
    from vehicles.run.progressbar import prepare_on_terminal, progress_bar, stderr_if_tty
    from vehicles.study.command import make_backend
    from vehicles.study.pool import default_workers

    level = load_level(args.level)
    if level.goal is None:
        raise InputError(args.level, [Problem((), "the level has no goal: nothing to audit")])
    solution_blueprint(level, args.level)  # a level that wires no one blueprint says so here
    reference, teaches = _reference(args.level, args.reference, level)
    if args.scheduler and args.backend != "dask":
        raise InputError("--scheduler", [Problem((), "goes with --backend dask")])
    out = _out_folder(args.out)
    workers = args.workers or default_workers()
    stream = None if args.quiet else stderr_if_tty()
    prepare_on_terminal(stream)
    console = Console()
    if not console.is_terminal:
        console.width = 160
    done = [0]

    def run(executor: Executor | None, advance: Callable[[int], None]) -> AuditReport:
        def progress(finished: int, total: int) -> None:
            advance(finished - done[0])
            done[0] = finished

        return audit_level(
            level,
            Path(args.level).stem,
            tries=args.tries,
            seed=args.seed,
            reference=reference,
            teaches=teaches,
            executor=executor,
            workers=workers,
            progress=progress,
        )

    try:
        with progress_bar(args.tries, "audit: tries", stream, min_total=1) as advance:
            if workers == 1 and args.backend == "pool":  # here: no processes to start
                report = run(None, advance)
            else:
                with make_backend(args.backend, args.scheduler, workers) as executor:
                    report = run(executor, advance)
    except KeyboardInterrupt:
        print("audit: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    written = _write_best(report, out) if out is not None else []
    print_report(report, console, written)
    return EXIT_OK


def _reference(
    level_path: str, reference_path: str | None, level: LevelSpec
) -> tuple[Network | None, TeachesSpec | None]:
    """The reference and what the level teaches: ``--reference`` (checked against the
    level's rules) with the campaign's teaching when the level is a campaign level, else the
    campaign entry's own reference, else none."""
    from vehicles.campaign.entries import index_of_level, load_campaign
    from vehicles.level.solution import load_solution
    from vehicles.resources import CAMPAIGN_FILE

    index = index_of_level(CAMPAIGN_FILE, level_path)
    entry = load_campaign(CAMPAIGN_FILE)[index] if index is not None else None
    teaches = entry.teaches if entry is not None else None
    if reference_path is not None:
        return load_solution(level, reference_path), teaches
    return (entry.solution if entry is not None else None), teaches


def _out_folder(out: str | None) -> Path | None:
    from vehicles.errors import InputError, Problem

    if out is None:
        return None
    folder = Path(out)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(out, [Problem((), f"cannot make the folder: {exc.strerror}")]) from None
    return folder


def _write_best(report: AuditReport, out: Path) -> list[str]:
    """Write the best solutions found; returns the files written."""
    from vehicles.errors import InputError, Problem
    from vehicles.network.files import save_network

    written = []
    for label, best in (("fewest parts", report.fewest_parts), ("fastest", report.fastest)):
        if best is None or best.network is None:
            continue
        path = out / BEST_FILES[label]
        try:
            save_network(best.network, path)
        except OSError as exc:
            raise InputError(str(path), [Problem((), f"cannot write: {exc.strerror}")]) from None
        written.append(str(path))
    return written
