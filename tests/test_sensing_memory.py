"""Sensing memory is bounded: sensors are read in passes of at most PAIRS_PER_PASS candidate
pairs, and the readings are the same however many passes it takes."""

import numpy as np

from tests.conftest import make_world, vehicle
from vehicles.sensing import bank

EYES = [
    {"name": "eye", "kind": "quality", "range": [0, 2000], "filter": {"colour": "#e8c040"}},
    {"name": "near", "kind": "proximity", "range": [0, 2000], "mode": "average"},
    {"name": "far", "kind": "distance", "range": [0, 300], "angle": 40},
]


def crowd():
    rng = np.random.default_rng(3)
    blueprint = {"shape": {"circle": 8}, "colour": "#e8c040", "sensors": EYES}
    return make_world(
        obstacles=[{"name": "rock", "shape": {"box": [40, 60]}, "position": [500, 500]}],
        blueprints={"b": blueprint},
        vehicles=[
            vehicle(f"v{i}", "b", rng.uniform(50, 950, 2), float(rng.uniform(-180, 180)))
            for i in range(40)
        ],
    )


def test_readings_do_not_depend_on_how_many_pairs_a_pass_may_hold(monkeypatch):
    whole = crowd()
    whole.step(5)
    # every sensor sees every vehicle here: 40 x 3 sensors x ~45 shapes in one pass by default
    monkeypatch.setattr(bank, "PAIRS_PER_PASS", 7)
    passes = crowd()
    calls = []
    reduce_parts = passes.sensors._reduce_parts
    monkeypatch.setattr(
        passes.sensors, "_reduce_parts", lambda *a: (calls.append(1), reduce_parts(*a))
    )
    passes.step(5)
    assert len(calls) > 5 * 100  # it really read in many small passes
    np.testing.assert_array_equal(passes.sensors.values, whole.sensors.values)
    np.testing.assert_array_equal(passes.sensors.directions, whole.sensors.directions)
    assert passes.state_hash() == whole.state_hash()
