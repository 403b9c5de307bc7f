"""Running one node type on hand-made signals, as the evaluator would."""

import numpy as np

from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeContext

# Two rear motors as in the Braitenberg levels: both push forward; the left one (at +y) turns
# the body right (negative torque), the right one turns it left.
REAR_MOTORS = np.array([[1.0, -7.0], [1.0, 7.0]])


class NodeUnderTest:
    def __init__(self, type_name, push=None, rng=None, **params):
        self.type = NODE_TYPES[type_name]
        self.params = self.type.parse(params)
        n_out = len(self.type.outputs(self.params))
        push = np.zeros((n_out, 2)) if push is None else np.asarray(push, dtype=float)
        self.prepared = self.type.prepare(self.params, NodeContext(push))
        self.state = None
        self.rng = rng or np.random.default_rng(0)
        self.count = None

    def tick(self, values, directions=None):
        """One network tick (begin, one pulse, end) for rows of vehicles; returns the outputs."""
        values = np.atleast_2d(np.asarray(values, dtype=float))
        if directions is None:
            directions = np.zeros((*values.shape, 2))
        directions = np.asarray(directions, dtype=float).reshape(*values.shape, 2)
        if self.state is None:
            self.state = self.type.initial_state(self.prepared, len(values))
        if self.state is not None:
            self.type.begin_tick(self.prepared, self.state, self.rng)
        out, _ = self.type.pulse(self.prepared, values, directions, self.state)
        if self.state is not None:
            self.type.end_tick(self.prepared, values, out, self.state)
        return out
