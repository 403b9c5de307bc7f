"""The audit of one level: the one function every caller uses (the command line, ``campaign``,
the puzzle maker).

:func:`audit_level` tries ``tries`` networks within the level's rules (:mod:`.search`), then,
when there is a reference solution, runs it, its ablations (:mod:`.ablations`) and its moved
starts and other seeds (:mod:`.robustness`), and returns an
:class:`~vehicles.audit.report.AuditReport`. The same level, seed and tries give the same
report (but for its wall-clock time) whatever the executor and its workers.

What a level teaches comes from its campaign entry; for any other level with a reference it
is inferred (:func:`inferred_teaches`): every node type the reference adds to the starting
network, and every parameter it sets away from its default on a node the player may change.
"""

from __future__ import annotations

import time
import uuid
from collections.abc import Mapping
from concurrent.futures import Executor

from vehicles.audit.ablations import ablations
from vehicles.audit.defaults import DEFAULT_SEED, DEFAULT_TRIES
from vehicles.audit.params import defaults
from vehicles.audit.report import AuditReport
from vehicles.audit.robustness import moved_starts, other_seeds
from vehicles.audit.runs import Outcome
from vehicles.audit.search import Progress, run_named, search
from vehicles.audit.space import SearchSpace
from vehicles.audit.worker import Job
from vehicles.campaign.entries import TeachesSpec
from vehicles.level.constraints import rules_of
from vehicles.level.schema import LevelSpec
from vehicles.level.solution import apply_solution, starting_network
from vehicles.network.model import Network
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeType

REFERENCE = "reference"  # the label of the reference's own run


def audit_level(
    level: LevelSpec,
    name: str,
    *,
    tries: int = DEFAULT_TRIES,
    seed: int = DEFAULT_SEED,
    reference: Network | None = None,
    teaches: TeachesSpec | None = None,
    executor: Executor | None = None,
    workers: int = 1,
    progress: Progress | None = None,
    registry: Mapping[str, NodeType] = NODE_TYPES,
) -> AuditReport:
    """Audit a level (the module docstring).

    Args:
        level: the level (with a goal; its rules decide what may be tried).
        name: how the report names it.
        tries: networks to try.
        seed: the search's seed (candidates, moved starts and other seeds follow from it).
        reference: the reference solution (checked against the level's rules already).
        teaches: what the level teaches (default: inferred from the reference).
        executor: where the runs go (None: this process).
        workers: the executor's workers.
        progress: told ``(done, total)`` as tries finish.
        registry: node types by name.

    Raises:
        ValueError: the level has no goal.
        InputError: the level names no single blueprint to wire.
    """
    if level.goal is None:
        raise ValueError("the level has no goal to audit")
    SearchSpace.of(level, reference, registry)  # checked here, before any worker sees it
    job = Job(uuid.uuid4().hex, level, reference, seed)
    start = time.perf_counter()
    found, refused = search(job, tries, executor, workers, progress)
    wall = time.perf_counter() - start
    if reference is None:
        return AuditReport(name, found, refused, wall, workers)
    applied = apply_solution(level, reference)
    taken_apart = ablations(level, reference, teaches or inferred_teaches(level, reference))
    runs: list[tuple[str, LevelSpec, int | None]] = [(REFERENCE, applied, None)]
    runs += [
        (a.label, apply_solution(level, a.network), None) for a in taken_apart if not a.refused
    ]
    moved = moved_starts(applied, seed)
    runs += [(label, start_level, None) for label, start_level in moved]
    seeds = other_seeds(applied, seed, registry)
    seeded = [(f"seed {k + 1} ({s})", s) for k, s in enumerate(seeds)]
    runs += [(label, applied, s) for label, s in seeded]
    outcomes: dict[str, Outcome] = run_named(runs, executor)
    robustness = [(label, outcomes[label]) for label, _ in moved]
    robustness += [(label, outcomes[label]) for label, _ in seeded]
    return AuditReport(
        name,
        found,
        refused,
        wall,
        workers,
        reference=outcomes[REFERENCE],
        ablations=[(a, None if a.refused else outcomes[a.label]) for a in taken_apart],
        robustness=robustness,
    )


def inferred_teaches(level: LevelSpec, reference: Network) -> TeachesSpec:
    """What a level without a campaign entry is taken to teach (the module docstring)."""
    start_ids = {n.id for n in starting_network(level).nodes}
    fixed = set(rules_of(level).fixed)
    nodes = sorted({n.type for n in reference.nodes if n.id not in start_ids})
    params = set()
    for node in reference.nodes:
        if node.id in fixed or node.type not in NODE_TYPES:
            continue
        default = defaults(NODE_TYPES[node.type])
        for key, value in node.params.items():
            if key in default and not _same(value, default[key]):
                params.add(f"{node.type}.{key}")
    return TeachesSpec(nodes=tuple(nodes), params=tuple(sorted(params)))


def _same(value: object, default: object) -> bool:
    """A file's value (lists, ints) against a default (tuples, floats)."""
    if isinstance(value, list | tuple) and isinstance(default, list | tuple):
        return len(value) == len(default) and all(
            _same(a, b) for a, b in zip(value, default, strict=True)
        )
    return value == default
