"""The shared evaluator gives what the plain per-vehicle, per-node loop gives."""

import numpy as np
import pytest

from benchmarks.reference import ReferenceEvaluator
from tests.conftest import LEVELS
from vehicles.level import load_level
from vehicles.network.evaluator import Evaluator
from vehicles.network.nodes import NODE_TYPES
from vehicles.world import World


@pytest.mark.parametrize("max_pulses", [1, 2, 8])
def test_the_shared_evaluator_matches_the_reference_loop(max_pulses):
    world = World(load_level(LEVELS / "paper-path-finding.toml"))
    readings = []
    for _ in range(60):
        world.step()
        readings.append((world.sensors.values.copy(), world.sensors.directions.copy()))
    controllers = world.evaluator.controllers
    shared = Evaluator(controllers, NODE_TYPES, max_pulses)
    reference = ReferenceEvaluator.for_controllers(controllers, NODE_TYPES, max_pulses)
    sensors = np.array([c.sensor_index for c in controllers])
    effectors = np.array([c.effector_index for c in controllers])
    out = np.zeros(world.effectors.count)
    moved = 0
    for values, directions in readings:
        shared.tick(values, directions, out, np.random.default_rng(0))
        expected = reference.tick(values[sensors].tolist(), directions[sensors].tolist())
        assert out[effectors] == pytest.approx(np.array(expected), abs=1e-9)
        moved += np.count_nonzero(out)
    assert moved > 0  # the comparison saw real signals
