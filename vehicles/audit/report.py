"""What an audit found, and how it is printed: tables, the best solutions, the last line.

The last line, one line of ``key=value`` fields (wrapped here)::

    audit: level=NAME tries=N solved=K rate=R% ablations_solved=A robust=P/Q best_time=T
    best_parts=M tries_per_s=X blind_rate=B%

``NAME`` is the level file's stem (or the name given); ``tries`` counts the networks tried
(every one accepted by the level's rules) and ``solved`` those that met the goal, ``rate``
their percentage (one decimal); ``ablations_solved`` counts the ablations of the reference
that still meet the goal; ``robust`` how many of the reference's moved starts and other
seeds meet it, of how many were run (``0/0`` without a reference); ``best_time`` is the
fastest solution's time to the goal in seconds (two decimals) and ``best_parts`` the fewest
parts of a solution found (``-`` for both when none was); ``tries_per_s`` is the tries over
the search's wall-clock seconds (one decimal); ``blind_rate`` is the percentage of the blind
tries (the kinds that know nothing of the reference: random wirings, node combinations, the
starting network changed) that met the goal (one decimal; ``0.0%`` when there were none),
the figure a puzzle keeps low: how often a network drawn without the answer solves it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from rich.console import Console
from rich.table import Table

from vehicles.audit.ablations import Ablation
from vehicles.audit.candidates import BLIND_KINDS, KINDS
from vehicles.audit.runs import Outcome
from vehicles.audit.worker import Try

NONE = "-"  # a figure with nothing to show


@dataclass(frozen=True)
class KindTally:
    """Tries of one kind and how many met the goal."""

    tries: int
    solved: int

    @property
    def rate(self) -> float:
        """Percent."""
        return 100.0 * self.solved / self.tries if self.tries else 0.0


@dataclass(frozen=True)
class AuditReport:
    """An audit's findings.

    Attributes:
        name: the level, as the last line names it.
        tries: every try, by index.
        refused: indices whose every draw the rules refused (not tries).
        wall_s: wall-clock seconds of the search.
        workers: processes it ran on.
        reference: the reference's own run, when there is one.
        ablations: each ablation with its run (None when the rules refused it).
        robustness: each moved start or other seed of the reference, with its run.
    """

    name: str
    tries: Sequence[Try]
    refused: int
    wall_s: float
    workers: int
    reference: Outcome | None = None
    ablations: Sequence[tuple[Ablation, Outcome | None]] = ()
    robustness: Sequence[tuple[str, Outcome]] = field(default_factory=tuple)

    @property
    def solved(self) -> int:
        return sum(t.outcome.met for t in self.tries)

    @property
    def rate(self) -> float:
        """Percent of the tries that met the goal."""
        return 100.0 * self.solved / len(self.tries) if self.tries else 0.0

    def tally(self, kinds: Sequence[str]) -> KindTally:
        chosen = [t for t in self.tries if t.kind in kinds]
        return KindTally(len(chosen), sum(t.outcome.met for t in chosen))

    @property
    def blind(self) -> KindTally:
        """The tries that know nothing of the reference (random wirings, nodes, the start)."""
        return self.tally(BLIND_KINDS)

    @property
    def fewest_parts(self) -> Try | None:
        met = [t for t in self.tries if t.outcome.met]
        return min(met, key=lambda t: (t.outcome.parts, t.outcome.time, t.index), default=None)

    @property
    def fastest(self) -> Try | None:
        met = [t for t in self.tries if t.outcome.met]
        return min(met, key=lambda t: (t.outcome.time, t.outcome.parts, t.index), default=None)

    @property
    def ablations_solved(self) -> int:
        return sum(1 for _, o in self.ablations if o is not None and o.met)

    @property
    def robust(self) -> tuple[int, int]:
        """Moved starts and seeds that met the goal, of those run."""
        return sum(o.met for _, o in self.robustness), len(self.robustness)

    @property
    def tries_per_s(self) -> float:
        return len(self.tries) / self.wall_s if self.wall_s > 0 else 0.0

    def line(self) -> str:
        """The last line (module docstring)."""
        fastest, fewest = self.fastest, self.fewest_parts
        best_time = f"{fastest.outcome.time:.2f}" if fastest is not None else NONE
        best_parts = str(fewest.outcome.parts) if fewest is not None else NONE
        met, runs = self.robust
        return (
            f"audit: level={self.name} tries={len(self.tries)} solved={self.solved}"
            f" rate={self.rate:.1f}% ablations_solved={self.ablations_solved}"
            f" robust={met}/{runs} best_time={best_time} best_parts={best_parts}"
            f" tries_per_s={self.tries_per_s:.1f} blind_rate={self.blind.rate:.1f}%"
        )


def print_report(report: AuditReport, console: Console, written: Sequence[str] = ()) -> None:
    """The tables and the best solutions (``written``: where their files went), then the last
    line."""
    tries = Table(title=f"Audit of {report.name}: networks within the level's rules")
    for heading in ("kind", "tries", "met", "rate"):
        tries.add_column(heading, no_wrap=True)
    for kind in KINDS:
        tally = report.tally((kind,))
        if tally.tries:
            tries.add_row(kind, str(tally.tries), str(tally.solved), f"{tally.rate:.1f}%")
    blind = report.blind
    tries.add_row(
        "blind (all but mutation, retune)",
        str(blind.tries),
        str(blind.solved),
        f"{blind.rate:.1f}%",
    )
    tries.add_row("all", str(len(report.tries)), str(report.solved), f"{report.rate:.1f}%")
    console.print(tries)
    if report.refused:
        console.print(f"{report.refused} candidates had every draw refused by the rules")
    if report.reference is not None:
        ref = report.reference
        verdict = "meets the goal" if ref.met else f"does NOT meet the goal ({ref.reason})"
        console.print(f"reference: {verdict}: {ref.time:.2f} s, {ref.parts} parts")
    for label, best in (("fewest parts", report.fewest_parts), ("fastest", report.fastest)):
        if best is None:
            continue
        o = best.outcome
        console.print(
            f"{label}: {o.parts} parts, {o.time:.2f} s, {o.collisions} collisions"
            f" (try {best.index}, {best.kind})"
        )
    if report.solved == 0:
        console.print("no try met the goal")
    for path in written:
        console.print(f"written: {path}")
    if report.ablations:
        table = Table(title="Ablations of the reference: what the level teaches, taken away")
        for heading in ("ablation", "result", "time (s)"):
            table.add_column(heading)
        for ablation, outcome in report.ablations:
            if outcome is None:
                table.add_row(ablation.label, f"refused by the rules: {ablation.refused}", NONE)
            else:
                result = "MEETS THE GOAL" if outcome.met else f"not met ({outcome.reason})"
                table.add_row(ablation.label, result, f"{outcome.time:.2f}")
        console.print(table)
    if report.robustness:
        met, runs = report.robust
        missed = [label for label, o in report.robustness if not o.met]
        tail = f"; not met: {', '.join(missed)}" if missed else ""
        console.print(f"robustness: {met} of {runs} moved starts and seeds meet the goal{tail}")
    console.print(report.line(), soft_wrap=True, highlight=False)
