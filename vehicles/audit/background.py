"""An audit on a thread of its own, so that a window keeps drawing while it runs (the puzzle
maker's short audit before it saves), and what it found in a few words for the maker.

The audit is :func:`~vehicles.audit.solver.audit_level` in this process (its runs release the
interpreter's lock in their compiled kernels, so the window stays responsive). Its progress
and its report are read from the window's thread; each is one attribute, set whole.
"""

from __future__ import annotations

import threading

from vehicles.audit.report import AuditReport
from vehicles.audit.solver import audit_level
from vehicles.level.schema import LevelSpec

MAKER_TRIES = 60  # networks a puzzle maker's audit tries before saving
MAKER_SEED = 0
OFTEN_PERCENT = 10.0  # a puzzle that more random networks than this solve is too loose


class BackgroundAudit:
    """An audit of ``level`` started now on a thread of its own.

    Args:
        level: the level (with a goal and rules).
        name: how the report names it.
        tries: networks to try.
        seed: the search's seed.
    """

    def __init__(
        self, level: LevelSpec, name: str, tries: int = MAKER_TRIES, seed: int = MAKER_SEED
    ) -> None:
        self.tries = tries
        self.progress = (0, tries)  # tries done, of how many
        self.report: AuditReport | None = None
        self.error = ""  # why the audit could not run, if it could not
        self._thread = threading.Thread(
            target=self._run, args=(level, name, tries, seed), daemon=True
        )
        self._thread.start()

    @property
    def done(self) -> bool:
        return not self._thread.is_alive()

    def wait(self, seconds: float | None = None) -> bool:
        """Wait for the audit to end (at most ``seconds``); whether it has."""
        self._thread.join(seconds)
        return self.done

    def _run(self, level: LevelSpec, name: str, tries: int, seed: int) -> None:
        try:
            self.report = audit_level(level, name, tries=tries, seed=seed, progress=self._told)
        except Exception as exc:  # the maker says why; nothing is lost
            self.error = f"{type(exc).__name__}: {exc}"

    def _told(self, done: int, total: int) -> None:
        self.progress = (done, total)


def maker_verdict(report: AuditReport) -> tuple[str, bool]:
    """What a puzzle maker is told of its puzzle's audit, and whether it is a warning: how
    many random networks solve it and the best one found."""
    blind = report.blind
    said = (
        f"{blind.tries} random networks within its rules tried: {blind.solved} solve it"
        f" ({blind.rate:.0f}%)"
    )
    best = report.fewest_parts
    if best is not None and best.network is not None:
        kinds = sorted({n.type for n in best.network.nodes})
        nodes = ", ".join(kinds) if kinds else "no nodes"
        said += (
            f"; the simplest: {best.outcome.parts} parts ({nodes}),"
            f" {best.outcome.time:.1f} s to the goal"
        )
    often = blind.rate > OFTEN_PERCENT
    if often:
        said += (
            ". Random wiring solves this puzzle often: fewer node types, a smaller budget or"
            " bounds on wires would make its idea needed"
        )
    return said + ".", often
