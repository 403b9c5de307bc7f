"""The audit's speed: tries per second on campaign levels, on a warmed-up process pool.

Usage: ``python -m benchmarks.audit [--levels 04-love,06-arbitrate] [--tries N] [--workers K]
[--tiny]``

It opens one process pool of ``--workers`` processes (default 2), warms it up with a few tries
(the workers' start and their first kernel loads are not what a long audit pays per try), then
audits each level with ``--tries`` tries (default 500, seed 0) exactly as ``python main.py audit
LEVEL --tries N`` does, and prints per level the tries per second, the mean motion steps per
try, how many tries stopped early because nothing changed any more, and the machine's load
averages before and after (other work on the machine's cores lowers the rate). Then the
workers' CPU time per try over all levels, which the machine's load changes far less (two
idle cores would run about ``2 / cpu_s_per_try`` tries a second). The last line is the
last level's audit line::

    audit: level=06-arbitrate tries=500 solved=... tries_per_s=...

``--tiny`` (for CI) audits one level with 20 tries.
"""

from __future__ import annotations

import argparse
import os
import time

from vehicles.audit.solver import audit_level
from vehicles.campaign.entries import load_campaign
from vehicles.resources import CAMPAIGN_FILE
from vehicles.study.pool import PoolBackend

DEFAULT_LEVELS = "04-love,06-arbitrate,10-narrow-gap,14-random"
DEFAULT_TRIES = 500
DEFAULT_WORKERS = 2
WARM_UP_TRIES = 8  # per worker, before the clock starts
TINY_LEVEL, TINY_TRIES = "04-love", 20


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"{one:.2f} {five:.2f} {fifteen:.2f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--levels", default=DEFAULT_LEVELS, help="campaign level stems")
    parser.add_argument("--tries", type=int, default=DEFAULT_TRIES)
    parser.add_argument("--workers", type=int, default=DEFAULT_WORKERS)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--tiny", action="store_true", help=f"{TINY_LEVEL}, {TINY_TRIES} tries")
    args = parser.parse_args()
    stems = [TINY_LEVEL] if args.tiny else args.levels.split(",")
    tries = TINY_TRIES if args.tiny else args.tries
    entries = {e.level_path.stem: e for e in load_campaign(CAMPAIGN_FILE)}
    chosen = [entries[stem] for stem in stems]
    lines, total, cpu = [], 0, 0.0
    with PoolBackend(args.workers) as executor:
        warm = chosen[0]
        audit_level(
            warm.level,
            "warm-up",
            tries=WARM_UP_TRIES * args.workers,
            executor=executor,
            workers=args.workers,
        )
        for entry in chosen:
            before = load()
            start = time.perf_counter()
            report = audit_level(
                entry.level,
                entry.level_path.stem,
                tries=tries,
                seed=args.seed,
                reference=entry.solution,
                teaches=entry.teaches,
                executor=executor,
                workers=args.workers,
            )
            whole = time.perf_counter() - start
            steps = sum(t.outcome.steps for t in report.tries) / max(1, len(report.tries))
            frozen = sum(t.outcome.frozen for t in report.tries)
            total += len(report.tries)
            cpu += sum(t.cpu_s for t in report.tries)
            print(
                f"{entry.level_path.stem}: {report.tries_per_s:.1f} tries/s on {args.workers}"
                f" workers ({len(report.tries)} tries in {report.wall_s:.1f} s; with ablations"
                f" and moved starts {whole:.1f} s), {steps:.0f} steps per try, {frozen} stopped"
                f" early (nothing changes); load before {before}, after {load()}",
                flush=True,
            )
            lines.append(report.line())
    per_try = cpu / max(1, total)
    print(
        f"workers' CPU: {per_try * 1000:.1f} ms per try over {total} tries (drawing and running"
        f" them), so about {args.workers / per_try if per_try else 0:.1f} tries/s on"
        f" {args.workers} idle cores"
    )
    for line in lines:
        print(line)


if __name__ == "__main__":
    main()
