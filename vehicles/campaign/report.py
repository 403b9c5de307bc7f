"""``python main.py campaign``: every campaign level's par, from running its known solutions, and
its audit rate.

The display is rich's: a progress bar while the solutions and the audits run (on a terminal),
then a table of each level with the idea it teaches (its description), its par (the best
known per measure, :func:`vehicles.campaign.entries.par`, with the files the time and the parts
come from when they are not the reference's), whether its reference solution and every known
one still meet the goal, and a quick audit
(:func:`vehicles.audit.solver.audit_level`, :data:`AUDIT_TRIES` tries seeded
:data:`AUDIT_SEED` unless told, so the table repeats): the percentage of all tries and of the
blind ones (random wirings, node combinations, the starting network changed) that met the
goal, how many ablations of the reference still meet it, and how many of its moved starts and
other seeds do.
"""

from __future__ import annotations

from concurrent.futures import Executor
from contextlib import nullcontext
from pathlib import Path
from typing import TYPE_CHECKING

from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from vehicles.campaign.entries import Entry, best_of, load_campaign, scores
from vehicles.resources import CAMPAIGN_FILE
from vehicles.run.summary import Summary

if TYPE_CHECKING:
    from vehicles.audit.report import AuditReport

EXIT_ALL_MET, EXIT_SOME_NOT_MET = 0, 1
PIPED_WIDTH = 200  # characters per line when the output is not a terminal
TITLE_WIDTH, IDEA_WIDTH = 14, 24  # characters the two text columns keep at least
AUDIT_TRIES = 200  # tries of each level's quick audit
AUDIT_SEED = 0  # its seed
MEETS = "meets the goal"


def report_campaign(
    path: str | Path | None = None,
    console: Console | None = None,
    audit_tries: int = AUDIT_TRIES,
    seed: int = AUDIT_SEED,
    workers: int | None = None,
) -> int:
    """Run every reference solution of the campaign and audit every level, print the table,
    and return the exit status: 0 when every reference meets its level's goal, else 1.

    Args:
        path: the campaign file (default the shipped one).
        console: where to print.
        audit_tries: tries of each level's audit (0: no audit).
        seed: the audits' seed.
        workers: processes for the audits (default every core; 1 runs them here).

    Raises:
        InputError: the campaign file, or a level or solution it names, is bad.
    """
    from vehicles.study.pool import PoolBackend, default_workers

    if console is None:
        console = Console()
        if not console.is_terminal:
            console.width = PIPED_WIDTH
    entries = load_campaign(path or CAMPAIGN_FILE)
    pars: list[Summary] = []
    sources: list[str] = []
    verdicts: list[str] = []
    audits: list[AuditReport | None] = []
    workers = workers or default_workers()
    pool = PoolBackend(workers) if audit_tries and workers > 1 else nullcontext(None)
    with (
        Progress(console=console, transient=True, disable=not console.is_terminal) as bar,
        pool as executor,
    ):
        task = bar.add_task("reference solutions", total=len(entries))
        for entry in entries:
            bar.update(task, description=entry.key)
            runs = scores(entry)
            best = best_of([score for _, score in runs])
            pars.append(best)
            sources.append(_sources(entry, runs, best))
            verdicts.append(_verdict(entry, runs))
            audits.append(_audit(entry, audit_tries, seed, executor, workers))
            bar.advance(task)
    table = Table(
        title="Campaign: each level's par (time, parts, collisions), the best known solutions"
    )
    table.add_column("#", no_wrap=True)
    table.add_column("level", no_wrap=True)
    table.add_column("title", min_width=TITLE_WIDTH)
    table.add_column("idea", ratio=1, min_width=IDEA_WIDTH)  # the one column that wraps
    for heading in ("time (s)", "parts", "collisions", "par from", "result"):
        table.add_column(heading, no_wrap=True)
    if audit_tries:
        for heading in ("audit", "blind", "ablations met", "robust"):
            table.add_column(heading, no_wrap=True)
    rows = zip(entries, pars, sources, verdicts, audits, strict=True)
    for i, (entry, score, source, verdict, audit) in enumerate(rows, start=1):
        cells = [
            str(i),
            Path(entry.key).stem,
            entry.level.name,
            entry.level.description,
            f"{score.decision_time:.2f}",
            str(score.parts),
            str(score.collisions),
            source,
            verdict,
        ]
        if audit is not None:
            met, robust_runs = audit.robust
            cells += [
                f"{audit.rate:.1f}%",
                f"{audit.blind.rate:.1f}%",
                f"{audit.ablations_solved}/{len(audit.ablations)}",
                f"{met}/{robust_runs}",
            ]
        table.add_row(*cells)
    console.print(table)
    met = sum(v == MEETS for v in verdicts)
    console.print(f"{met} of {len(verdicts)} reference solutions meet their goal")
    if audit_tries:
        console.print(
            f"audit: {audit_tries} tries per level, seed {seed} (python main.py audit LEVEL"
            f" --tries {audit_tries} --seed {seed} gives one level's in full)"
        )
    return EXIT_ALL_MET if met == len(verdicts) else EXIT_SOME_NOT_MET


def _verdict(entry: Entry, runs: list[tuple[Path, Summary]]) -> str:
    """``meets the goal`` when the reference and every known solution do, else the first that
    does not, with why."""
    for path, score in runs:
        if not score.met:
            which = "" if path == entry.solution_path else f"{path.stem}: "
            return f"NOT MET: {which}{score.reason}"
    return MEETS


def _sources(entry: Entry, runs: list[tuple[Path, Summary]], best: Summary) -> str:
    """Which solutions par's time and parts come from: ``reference``, or the known files'
    stems less the level's own (``time fastest, parts fewest`` for
    ``10-narrow-gap-fastest.toml`` and ``10-narrow-gap-fewest.toml``)."""
    met = [(path, score) for path, score in runs if score.met]
    if not met:
        return "-"
    time_from = next(p for p, s in met if s.decision_time == best.decision_time)
    parts_from = next(p for p, s in met if s.parts == best.parts)
    names = [
        "reference"
        if p == entry.solution_path
        else p.stem.removeprefix(f"{entry.level_path.stem}-")
        for p in (time_from, parts_from)
    ]
    if names[0] == names[1]:
        return names[0]
    return f"time {names[0]}, parts {names[1]}"


def _audit(
    entry: Entry, tries: int, seed: int, executor: Executor | None, workers: int
) -> AuditReport | None:
    if not tries:
        return None
    from vehicles.audit.solver import audit_level

    return audit_level(
        entry.level,
        Path(entry.key).stem,
        tries=tries,
        seed=seed,
        reference=entry.solution,
        teaches=entry.teaches,
        executor=executor,
        workers=workers,
    )
