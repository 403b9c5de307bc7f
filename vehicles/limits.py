"""How much one run may ask for: its motion steps, its commands, its stored hashes and its work
per step. Files and arguments are held to these where they come in (the level checks, the
replay and command-file readers, the command line), so a run that starts always ends in bounded
time; ``levels/README.md`` ("Limits") documents them.
"""

from __future__ import annotations

MAX_STEPS = 1_000_000  # motion steps of one run at most (5.5 hours simulated at 0.02 s a step)
MAX_COMMANDS = 100_000  # commands in one command file or replay, at most
MAX_HASHES = 100_000  # state hashes stored in one replay, at most
MAX_RUNS = 100_000  # runs of one sweep (combinations times seeds), at most
#: Estimated work of one motion step, at most, in work units (:mod:`vehicles.level.budget`;
#: a step at the budget took 0.3 to 0.5 s on the development machine, ``benchmarks.budget``).
WORK_BUDGET = 20_000_000


def steps_problem(steps: int) -> str:
    """Why a run of ``steps`` motion steps is refused, or ``""`` when it is allowed."""
    if steps > MAX_STEPS:
        return f"{steps:,} motion steps; a run has at most {MAX_STEPS:,}"
    return ""
