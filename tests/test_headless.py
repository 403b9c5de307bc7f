"""The simulation knows nothing of the screen: no part of it imports pygame."""

import subprocess
import sys

import pytest

SIMULATION_MODULES = [
    "vehicles.world",
    "vehicles.sensing.bank",
    "vehicles.network.evaluator",
    "vehicles.level",
    "vehicles.run.cli",
    "vehicles.run.trace",
    "vehicles.study.execute",
    "vehicles.study.plan",
    "vehicles.study.summary",
]


@pytest.mark.slow
def test_simulation_imports_no_pygame():
    code = (
        "import sys\n"
        + "".join(f"import {m}\n" for m in SIMULATION_MODULES)
        + "from vehicles.level import load_level\n"
        + "from vehicles.world import World\n"
        + "w = World(load_level('levels/braitenberg-2b.toml')); w.step(5)\n"
        + "print('pygame' in sys.modules)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        check=True,
        cwd=str(__import__("pathlib").Path(__file__).resolve().parent.parent),
    )
    assert out.stdout.strip() == "False"
