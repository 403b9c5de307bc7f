"""A network tick shares a large group's vehicles among the cores, and the results are the same
to the last bit whatever the number of threads, and whether a group is ticked in one piece or
in many: every vehicle's tick is computed alone, in the same arithmetic."""

import numba
import numpy as np
import pytest

from tests.test_kernels_agree import (
    EFFECTORS,
    probe_evaluator,
    random_network,
    readings,
)
from vehicles.cores import SHARED, CoreShare
from vehicles.network import kernels
from vehicles.network.evaluator import Evaluator
from vehicles.network.nodes import NODE_TYPES

VEHICLES = 3 * kernels.PARALLEL_FROM + 37  # several chunks, the last one short
TICKS = 4
MAX_PULSES = 8  # deep enough for the random acyclic networks to settle in order


def _evaluator(seed: int) -> Evaluator:
    return probe_evaluator(random_network(seed, feedback=False), VEHICLES, MAX_PULSES)


def _readings(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Sensor values and directions of every vehicle, flat, as the world's arrays are."""
    values, directions = readings(rng, VEHICLES)
    return values.reshape(-1), directions.reshape(-1, 2)


def _run(seed: int, threads: int) -> list[np.ndarray]:
    """Outputs, directions, inputs, states and effector inputs after a few ticks."""
    evaluator = _evaluator(seed)
    group = evaluator.groups[0]
    assert len(group.members) == VEHICLES and group.compiled.order is not None
    group.cores = CoreShare(0, always=SHARED)  # shared on every tick, whatever the load
    readings, draws = np.random.default_rng(seed + 100), np.random.default_rng(seed)
    out = np.zeros(VEHICLES * len(EFFECTORS))
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        for _ in range(TICKS):
            values, directions = _readings(readings)
            evaluator.tick(values, directions, out, draws)
    finally:
        numba.set_num_threads(before)
    return [group.outputs, group.directions, group.inputs, group.state, group.effector_inputs, out]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_tick_is_the_same_on_one_thread_and_on_all(seed):
    network = random_network(seed, feedback=False)
    assert {n.type for n in network.nodes} == set(NODE_TYPES)
    one = _run(seed, 1)
    every = _run(seed, numba.config.NUMBA_NUM_THREADS)
    assert all(np.array_equal(a, b) for a, b in zip(one, every, strict=True))
    assert np.count_nonzero(one[-1]) > 0  # real signals reached the effectors


@pytest.mark.parametrize("seed", [1, 2])
def test_a_large_group_gives_what_its_vehicles_give_in_small_groups(seed):
    """The whole group in one call shared among the cores against the same vehicles in
    slices (each one chunk, on this thread), fed the same readings and draws."""
    whole, sliced = _evaluator(seed), _evaluator(seed)
    net = whole.groups[0].compiled
    readings, draws = np.random.default_rng(seed + 100), np.random.default_rng(seed)
    out_whole = np.zeros(VEHICLES * len(EFFECTORS))
    out_sliced = np.zeros(VEHICLES * len(EFFECTORS))
    g, h = whole.groups[0], sliced.groups[0]
    slices = [(lo, min(lo + 100, VEHICLES)) for lo in range(0, VEHICLES, 100)]
    for _ in range(TICKS):
        values, directions = _readings(readings)
        drawn = draws.random((net.draw_count, VEHICLES))
        tables = (net.packed_ints, net.packed_floats, 1, MAX_PULSES, int(net.uses_directions))
        kernels.tick(
            *tables,
            1,  # shared among the cores
            values,
            directions,
            g.sensor_index,
            g.outputs,
            g.directions,
            g.inputs,
            g.state,
            drawn,
            g.effector_index,
            out_whole,
            g.effector_inputs,
        )
        for lo, hi in slices:
            rows = [h.outputs[lo:hi], h.directions[lo:hi], h.inputs[lo:hi], h.state[lo:hi]]
            effector_rows = h.effector_inputs[lo:hi]
            kernels.tick(
                *tables,
                0,  # one chunk on this thread
                values,
                directions,
                h.sensor_index[lo:hi],
                *rows,
                np.ascontiguousarray(drawn[:, lo:hi]),
                h.effector_index[lo:hi],
                out_sliced,
                effector_rows,
            )
    for name in ("outputs", "directions", "inputs", "state", "effector_inputs"):
        assert np.array_equal(getattr(g, name), getattr(h, name)), name
    assert np.array_equal(out_whole, out_sliced)
    assert np.count_nonzero(out_whole) > 0
