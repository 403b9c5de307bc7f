"""The sweep's speed-up: 40 runs of the path-finding level on a process pool.

Usage: ``python -m benchmarks.sweep [--workers K] [--seeds N] [--steps S]``

It runs ``python main.py sweep levels/paper-path-finding.toml`` over four avoid ranges (0 to
25, 40, 60 and 80) and ``--seeds`` seeds (default 10: 40 runs), writing the results to a
temporary folder, and prints the machine's load averages before and after (the speed-up is the
summed run time over the wall time, so other work on the machine lowers it), then the sweep's
last line::

    sweep: runs=40 met=40 workers=2 wall_s=... speedup=...
"""

from __future__ import annotations

import argparse
import contextlib
import io
import os
import tempfile
from pathlib import Path

from vehicles.run.cli import main as cli

LEVEL = Path(__file__).resolve().parent.parent / "levels" / "paper-path-finding.toml"
RANGES = "[0, 25];[0, 40];[0, 60];[0, 80]"  # world units: the avoid node's range
DEFAULT_SEEDS = 10
DEFAULT_WORKERS = 2


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"{one:.2f} {five:.2f} {fifteen:.2f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=DEFAULT_WORKERS)
    parser.add_argument("--seeds", type=int, default=DEFAULT_SEEDS)
    parser.add_argument("--steps", type=int, help="motion steps per run (default: to the goal)")
    args = parser.parse_args()
    steps = ["--steps", str(args.steps)] if args.steps else []
    print(f"load before (1, 5, 15 min): {load()}")
    with tempfile.TemporaryDirectory() as folder:
        table = io.StringIO()
        with contextlib.redirect_stdout(table):
            code = cli(
                [
                    "sweep",
                    str(LEVEL),
                    "--vary",
                    f"seeker.avoid.range={RANGES}",
                    "--seeds",
                    str(args.seeds),
                    "--workers",
                    str(args.workers),
                    "--out",
                    str(Path(folder) / "results.csv"),
                    "--quiet",
                    *steps,
                ]
            )
    print(f"load after (1, 5, 15 min): {load()}")
    print(table.getvalue().strip().splitlines()[-1])
    if code != 0:
        raise SystemExit(code)


if __name__ == "__main__":
    main()
