"""The network tick as one compiled kernel: every node of every vehicle of a group, in one call.

The evaluator (:mod:`vehicles.network.evaluator`) keeps the signals of a group as flat arrays
with the vehicle on axis 0 and hands them, with the compiled network's tables
(:class:`~vehicles.network.compiled.CompiledNetwork`), to :func:`tick`, which does for each
vehicle what the paper's section 3 says: set the sensor values, pulse the nodes until they
settle (or ``max_pulses``), sum each effector's wires. Node inputs, outputs and effector inputs
are clamped by the finite-state rule (:mod:`vehicles.network.signals`).

How a node's law is found: each node type in the registry (:mod:`vehicles.network.nodes`)
carries its own compiled law, ``NodeType.kernel``, for one vehicle. :func:`_chain` builds from
the registry a small dispatcher, ``DISPATCH(kind, ...)``, an if-chain over those laws that numba
compiles *into* the tick kernel, so a pulse costs a branch, not a call from Python; the tick is
cached on disk with it. Because numba's cache only watches the file a cached function lives in,
the tick is built by :func:`_tick_kernel` as a closure over a fingerprint of the source of every
node module (and of this one's helpers): numba keys its cache entries on the closure's values,
so adding or changing a node type compiles the tick again instead of loading a stale one.

Two ways to settle, as before:

- a network without cycles whose pulse limit is at least its longest chain: every node once,
  feeders first (``order``), which is exactly where synchronous pulses end up;
- otherwise synchronous pulses: every node reads the outputs of the previous pulse; the group
  stops when no output of any of its vehicles moved by more than ``SETTLED``.

Directions (body-frame unit vectors riding with the values) are gathered for every node input
when some node of the network reads them, as the magnitude-weighted sum of the wires' sources'
directions, normalised.

Sums run in slot order (the source slots of a wire, ascending), one multiply and one add per
wire, never fused: the same rounding as numpy's matrix product of the numpy evaluator this
replaced, for every input fed by one wire; an input summing several wires may differ from it in
the last bit (BLAS chooses its own order), never from run to run.
"""

from __future__ import annotations

import hashlib
import sys
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from vehicles.jit import inlined, kernel, uncached
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import BEGIN, END, PULSE, NodeType
from vehicles.network.signals import SIGNAL_LIMIT

SETTLED = 1e-9  # largest change of any node output that still counts as settled
ALL_PHASES = BEGIN | PULSE | END

# Columns of a compiled network's node table (one row per node).
KIND, IN0, NIN, OUT0, NOUT, ST0, NST, PAR0, NPAR, DRAW = range(10)
NODE_COLUMNS = 10


def _laws() -> list[Callable[..., None]]:
    """The distinct node laws of the registry, in registry order."""
    laws: list[Callable[..., None]] = []
    for node_type in NODE_TYPES.values():
        if node_type.kernel not in laws:
            laws.append(node_type.kernel)
    return laws


LAWS = _laws()


def kind_of(node_type: NodeType) -> int:
    """The index of a node type's law in :data:`LAWS` (the ``KIND`` column).

    Raises:
        ValueError: the type's law is not one of the registry's (kernels are compiled from
            :data:`vehicles.network.nodes.NODE_TYPES`; a type joins it by registration there).
    """
    for k, law in enumerate(LAWS):
        if law is node_type.kernel:
            return k
    raise ValueError(f"node type {node_type.name!r} is not registered in vehicles.network.nodes")


def _chain(laws: Sequence[Callable[..., None]]) -> Callable[..., None]:
    """``dispatch(kind, *args)``: ``laws[kind](*args)``, as one flat if-chain that numba inlines
    into the kernels calling it (written out as source, since numba compiles branches, not
    lookups in a table of functions)."""
    args = "p, values, directions, state, draw, out, out_directions, phase"
    lines = [f"def dispatch(kind, {args}):"]
    for k in range(len(laws)):
        lines.append(f"    {'if' if k == 0 else 'elif'} kind == {k}:")
        lines.append(f"        law{k}({args})")
    namespace: dict[str, Any] = {f"law{k}": law for k, law in enumerate(laws)}
    exec("\n".join(lines), namespace)
    return uncached(namespace["dispatch"])


DISPATCH = _chain(LAWS)


def _fingerprint() -> str:
    """SHA-256 of the source of every module the tick compiles in besides this one."""
    digest = hashlib.sha256()
    names = sorted({type(t).__module__ for t in NODE_TYPES.values()})
    names += ["vehicles.network.registry", "vehicles.network.signals", "vehicles.jit"]
    for name in names:
        path = getattr(sys.modules[name], "__file__", None)
        if path is not None:
            with open(path, "rb") as source:
                digest.update(source.read())
    return digest.hexdigest()


FINGERPRINT = _fingerprint()


@inlined
def bound(x: float) -> float:
    """One signal by the finite-state rule: NaN is 0, the rest clamped to SIGNAL_LIMIT."""
    if x != x:
        return 0.0
    if x > SIGNAL_LIMIT:
        return SIGNAL_LIMIT
    if x < -SIGNAL_LIMIT:
        return -SIGNAL_LIMIT
    return x


@inlined
def gather(
    outputs, directions, ptr, src, scale, offset, first, count, values, dirs, with_dirs, inputs
):
    """Node inputs ``first .. first + count`` of every vehicle ``v`` from its output slots (and
    their directions) into ``values[v, :count]`` and ``inputs[v, first:first + count]`` (and
    ``dirs[v]``): each the sum of its wires, ``scale * value``, plus its offset, clamped; with
    ``with_dirs`` also the direction arriving at it, the sources' directions weighted by
    ``|value * scale|`` and normalised (else 0). One call per node: the loop over vehicles is
    inside, so the arrays are bound once."""
    for v in range(outputs.shape[0]):
        for j in range(count):
            i = first + j
            total = 0.0
            dx = 0.0
            dy = 0.0
            for w in range(ptr[i], ptr[i + 1]):
                s = src[w]
                term = outputs[v, s] * scale[w]
                total = term if w == ptr[i] else total + term
                if with_dirs:
                    magnitude = abs(outputs[v, s]) * abs(scale[w])
                    if w == ptr[i]:
                        dx = magnitude * directions[v, s, 0]
                        dy = magnitude * directions[v, s, 1]
                    else:
                        dx += magnitude * directions[v, s, 0]
                        dy += magnitude * directions[v, s, 1]
            value = bound(total + offset[i])
            values[v, j] = value
            inputs[v, i] = value
            if with_dirs:
                norm = np.sqrt(dx * dx + dy * dy)
                inverse = 1.0 / norm if norm > 0 else 0.0
                dirs[v, j, 0] = dx * inverse
                dirs[v, j, 1] = dy * inverse
            else:
                dirs[v, j, 0] = 0.0
                dirs[v, j, 1] = 0.0


@inlined
def _widest(nodes, column):
    widest = 1
    for k in range(nodes.shape[0]):
        widest = max(widest, nodes[k, column])
    return widest


@inlined
def _params_of(nodes, k, params, p):
    for c in range(nodes[k, NPAR]):
        p[c] = params[nodes[k, PAR0] + c]


def _tick_kernel(fingerprint: str) -> Callable[..., int]:
    """The tick kernel, keyed in numba's cache by ``fingerprint`` (see the module docstring).

    Node laws work on scratch rows (``values``, ``dirs``, ``own_state``, ``out``, ``out_dirs``,
    ``p``) that are copied in and out, so the loops create no array views (each view would cost
    a reference count per node per vehicle)."""

    def tick(
        nodes,  # (N, NODE_COLUMNS) int64: the node table
        order,  # (N,) int64: node rows, feeders first (any order when not settling in order)
        in_ptr,  # (I + 1,) int64: wires into node input i are in_ptr[i] .. in_ptr[i + 1]
        in_src,  # (W,) int64: each wire's source output slot
        in_scale,  # (W,) float64: each wire's summed scale
        in_offset,  # (I,) float64: each node input's summed offset
        eff_ptr,  # (E + 1,) int64: the same for the effector inputs
        eff_src,
        eff_scale,
        eff_offset,
        params,  # (P,) float64: every node's packed parameters
        in_order,  # bool: settle in order (see the module docstring; returns 0 pulses)
        max_pulses,  # int: pulses per tick at most
        with_dirs,  # bool: some node reads directions
        sensor_values,  # (world sensors,) this tick's readings
        sensor_dirs,  # (world sensors, 2) their directions, body frame
        sensor_index,  # (V, S) int64: each vehicle's sensors in the world's arrays
        outputs,  # (V, O): output slots (sensors, then node outputs), kept between ticks
        directions,  # (V, O, 2)
        inputs,  # (V, I): node inputs of the last pulse
        state,  # (V, K): every node's state
        draws,  # (R, V): this tick's uniform draws, one row per drawing node
        effector_index,  # (V, E) int64: each vehicle's effectors in the world's arrays
        effector_inputs,  # (world effectors,): filled with each effector's summed input
        group_effector_inputs,  # (V, E): the same, per vehicle
    ) -> int:
        key = fingerprint  # noqa: F841  (the closure's value keys numba's cache)
        vehicles = outputs.shape[0]
        sensors = sensor_index.shape[1]
        count = nodes.shape[0]
        values = np.zeros((vehicles, _widest(nodes, NIN)))
        dirs = np.zeros((vehicles, _widest(nodes, NIN), 2))
        own_state = np.zeros((vehicles, _widest(nodes, NST)))
        drawn = np.zeros(vehicles)
        out = np.zeros((vehicles, _widest(nodes, NOUT)))
        out_dirs = np.zeros((vehicles, _widest(nodes, NOUT), 2))
        p = np.zeros(_widest(nodes, NPAR))
        for v in range(vehicles):
            for j in range(sensors):
                s = sensor_index[v, j]
                outputs[v, j] = bound(sensor_values[s])
                directions[v, j, 0] = sensor_dirs[s, 0]
                directions[v, j, 1] = sensor_dirs[s, 1]
        pulses = 0
        if count > 0 and in_order:
            for k in order:
                _params_of(nodes, k, params, p)
                first, n_in = nodes[k, IN0], nodes[k, NIN]
                o0, n_out = nodes[k, OUT0], nodes[k, NOUT]
                s0, width, row, kind = nodes[k, ST0], nodes[k, NST], nodes[k, DRAW], nodes[k, KIND]
                gather(
                    outputs,
                    directions,
                    in_ptr,
                    in_src,
                    in_scale,
                    in_offset,
                    first,
                    n_in,
                    values,
                    dirs,
                    with_dirs,
                    inputs,
                )
                for v in range(vehicles):
                    for c in range(width):
                        own_state[v, c] = state[v, s0 + c]
                    drawn[v] = draws[row, v] if row >= 0 else 0.0
                DISPATCH(kind, p, values, dirs, own_state, drawn, out, out_dirs, ALL_PHASES)
                for v in range(vehicles):
                    for c in range(width):
                        state[v, s0 + c] = own_state[v, c]
                    for o in range(n_out):
                        outputs[v, o0 + o] = bound(out[v, o])
                        if with_dirs:
                            directions[v, o0 + o, 0] = out_dirs[v, o, 0]
                            directions[v, o0 + o, 1] = out_dirs[v, o, 1]
        elif count > 0:
            pulses = _settle_synchronously(
                nodes,
                in_ptr,
                in_src,
                in_scale,
                in_offset,
                params,
                max_pulses,
                with_dirs,
                outputs,
                directions,
                inputs,
                state,
                draws,
                sensors,
                values,
                dirs,
                own_state,
                drawn,
                out,
                out_dirs,
                p,
            )
        for v in range(vehicles):
            for e in range(effector_index.shape[1]):
                total = 0.0
                for w in range(eff_ptr[e], eff_ptr[e + 1]):
                    term = outputs[v, eff_src[w]] * eff_scale[w]
                    total = term if w == eff_ptr[e] else total + term
                value = bound(total + eff_offset[e])
                group_effector_inputs[v, e] = value
                effector_inputs[effector_index[v, e]] = value
        return pulses

    return kernel(tick)


@inlined
def _settle_synchronously(
    nodes,
    in_ptr,
    in_src,
    in_scale,
    in_offset,
    params,
    max_pulses,
    with_dirs,
    outputs,
    directions,
    inputs,
    state,
    draws,
    sensors,
    values,
    dirs,
    own_state,
    drawn,
    out,
    out_dirs,
    p,
):
    """Synchronous pulses until no node output of any vehicle moves by more than SETTLED, at
    most ``max_pulses``: every node's BEGIN, then the pulses, then every node's END, as rounds
    of one loop (so the laws are compiled in once). Returns the number of pulses."""
    vehicles, slots = outputs.shape
    count = nodes.shape[0]
    new_outputs = outputs.copy()
    new_dirs = directions.copy()
    pulses = 0
    phase = BEGIN
    while True:
        for k in range(count):
            _params_of(nodes, k, params, p)
            first, n_in = nodes[k, IN0], nodes[k, NIN]
            o0, n_out = nodes[k, OUT0], nodes[k, NOUT]
            s0, width, row, kind = nodes[k, ST0], nodes[k, NST], nodes[k, DRAW], nodes[k, KIND]
            if phase == PULSE:
                gather(
                    outputs,
                    directions,
                    in_ptr,
                    in_src,
                    in_scale,
                    in_offset,
                    first,
                    n_in,
                    values,
                    dirs,
                    with_dirs,
                    inputs,
                )
            for v in range(vehicles):
                if phase == END:
                    for j in range(n_in):
                        values[v, j] = inputs[v, first + j]
                for c in range(width):
                    own_state[v, c] = state[v, s0 + c]
                drawn[v] = draws[row, v] if row >= 0 and phase == BEGIN else 0.0
            DISPATCH(kind, p, values, dirs, own_state, drawn, out, out_dirs, phase)
            for v in range(vehicles):
                for c in range(width):
                    state[v, s0 + c] = own_state[v, c]
                if phase == PULSE:
                    for o in range(n_out):
                        new_outputs[v, o0 + o] = out[v, o]
                        if with_dirs:
                            new_dirs[v, o0 + o, 0] = out_dirs[v, o, 0]
                            new_dirs[v, o0 + o, 1] = out_dirs[v, o, 1]
        if phase == END:
            return pulses
        if phase == BEGIN:
            phase = PULSE
            continue
        pulses += 1
        change = 0.0
        for v in range(vehicles):
            for o in range(sensors, slots):
                value = bound(new_outputs[v, o])
                change = max(change, abs(value - outputs[v, o]))
                outputs[v, o] = value
                if with_dirs:
                    directions[v, o, 0] = new_dirs[v, o, 0]
                    directions[v, o, 1] = new_dirs[v, o, 1]
        if change <= SETTLED or pulses >= max_pulses:
            phase = END


tick = _tick_kernel(FINGERPRINT)


@kernel
def _rows(kind, p, values, directions, state, draws, out, out_directions, phase):
    DISPATCH(kind, p, values, directions, state, draws, out, out_directions, phase)


def run_node(
    node_type: NodeType,
    prepared: Any,
    values: np.ndarray,
    directions: np.ndarray,
    state: np.ndarray | None,
    draws: np.ndarray | None,
    phase: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Run one node's law for ``V`` vehicles outside a network (what ``NodeType.pulse``,
    ``begin_tick`` and ``end_tick`` do).

    Args:
        node_type: the node type.
        prepared: what its ``prepare`` made.
        values: ``(V, n_inputs)`` input signals.
        directions: ``(V, n_inputs, 2)`` unit vectors, body frame.
        state: ``(V, k)`` the node's state, updated in place (None for a stateless type).
        draws: ``(V,)`` uniform draws in [0, 1) (None: zeros).
        phase: a sum of BEGIN, PULSE and END.

    Returns:
        Outputs ``(V, n_outputs)`` and their directions ``(V, n_outputs, 2)``.
    """
    count = len(values)
    n_out = node_type.output_count(prepared)
    out = np.zeros((count, n_out))
    out_dirs = np.zeros((count, n_out, 2))
    own_state = np.zeros((count, 0)) if state is None else np.ascontiguousarray(state)
    _rows(
        kind_of(node_type),
        np.ascontiguousarray(node_type.pack(prepared), dtype=np.float64),
        np.ascontiguousarray(values, dtype=np.float64),
        np.ascontiguousarray(directions, dtype=np.float64),
        own_state,
        np.zeros(count) if draws is None else np.ascontiguousarray(draws, dtype=np.float64),
        out,
        out_dirs,
        phase,
    )
    if state is not None and own_state is not state:
        state[...] = own_state
    return out, out_dirs
