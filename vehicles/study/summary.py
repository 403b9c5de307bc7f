"""The summary table on the terminal, drawn with rich: one row per combination."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TextIO

from rich.console import Console
from rich.table import Table

from vehicles.study.stats import MEASURES, Spread, Summary

TABLE_WIDTH = 160  # characters, when the output is not a terminal (a file, a pipe)


def _cell(spread: Spread | None) -> str:
    if spread is None:
        return "-"
    return f"{spread.mean:.4g} ± {spread.sd:.2g}"


def summary_table(paths: Sequence[str], summaries: Sequence[Summary]) -> Table:
    """Varied values, runs, success rate, then each measure as mean ± standard deviation."""
    table = Table(title="sweep summary (mean ± sd over seeds)")
    for path in paths:
        table.add_column(path)
    table.add_column("runs", justify="right")
    table.add_column("success", justify="right")
    for words in MEASURES.values():
        table.add_column(words, justify="right")
    table.add_column("errors", justify="right")
    for s in summaries:
        table.add_row(
            *s.values,
            str(s.runs),
            f"{100 * s.success_rate:.0f}%",
            *(_cell(s.measures[m]) for m in MEASURES),
            str(s.errors),
        )
    return table


def print_summary(paths: Sequence[str], summaries: Sequence[Summary], stream: TextIO) -> None:
    console = Console(file=stream, width=None if stream.isatty() else TABLE_WIDTH)
    console.print(summary_table(paths, summaries))
