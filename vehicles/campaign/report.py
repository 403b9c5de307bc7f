"""``python main.py campaign``: every campaign level's par, from running its reference solution.

The display is rich's: a progress bar while the reference solutions run (on a terminal), then
a table of each level with the idea it teaches (its description), its par and whether its
reference solution still meets the goal.
"""

from __future__ import annotations

from pathlib import Path

from rich.console import Console
from rich.progress import Progress
from rich.table import Table

from vehicles.campaign.entries import load_campaign, par
from vehicles.resources import CAMPAIGN_FILE
from vehicles.run.summary import Summary

EXIT_ALL_MET, EXIT_SOME_NOT_MET = 0, 1
PIPED_WIDTH = 160  # characters per line when the output is not a terminal


def report_campaign(path: str | Path | None = None, console: Console | None = None) -> int:
    """Run every reference solution of the campaign, print the table, and return the exit
    status: 0 when every one meets its level's goal, else 1.

    Raises:
        InputError: the campaign file, or a level or solution it names, is bad.
    """
    if console is None:
        console = Console()
        if not console.is_terminal:
            console.width = PIPED_WIDTH
    entries = load_campaign(path or CAMPAIGN_FILE)
    scores: list[Summary] = []
    with Progress(console=console, transient=True, disable=not console.is_terminal) as bar:
        task = bar.add_task("reference solutions", total=len(entries))
        for entry in entries:
            bar.update(task, description=entry.key)
            scores.append(par(entry))
            bar.advance(task)
    table = Table(
        title="Campaign: each level's par (time, parts, collisions) from its reference solution"
    )
    table.add_column("#", no_wrap=True)
    table.add_column("level", no_wrap=True)
    table.add_column("title")
    table.add_column("idea", ratio=1)  # the one column that wraps
    for heading in ("time (s)", "parts", "collisions", "result"):
        table.add_column(heading, no_wrap=True)
    for i, (entry, score) in enumerate(zip(entries, scores, strict=True), start=1):
        verdict = "meets the goal" if score.met else f"NOT MET: {score.reason}"
        table.add_row(
            str(i),
            Path(entry.key).stem,
            entry.level.name,
            entry.level.description,
            f"{score.decision_time:.2f}",
            str(score.parts),
            str(score.collisions),
            verdict,
        )
    console.print(table)
    met = sum(s.met for s in scores)
    console.print(f"{met} of {len(scores)} reference solutions meet their goal")
    return EXIT_ALL_MET if met == len(scores) else EXIT_SOME_NOT_MET
