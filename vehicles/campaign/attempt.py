"""Playing a puzzle headless with a network: one attempt, run to its goal's decision.

The network is applied by the one rule of :mod:`vehicles.level.solution` and the run is the
run service's (:class:`~vehicles.run.service.Run`), so an attempt is the same run as
``python main.py run LEVEL --solution FILE`` and as the window's.
"""

from __future__ import annotations

from typing import TextIO

from vehicles.level.schema import LevelSpec
from vehicles.level.solution import apply_solution
from vehicles.network.model import Network
from vehicles.run.service import Run
from vehicles.run.summary import Summary


def attempt(level: LevelSpec, network: Network, progress: TextIO | None = None) -> Summary:
    """Run the level headless with ``network`` until its goal is decided or time runs out.

    Raises:
        ValueError: the level has no goal.
    """
    if level.goal is None:
        raise ValueError("the level has no goal")
    return Run.of_level(apply_solution(level, network)).finish(progress=progress)
