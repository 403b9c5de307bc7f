"""The network tick as compiled kernels: every node of every vehicle of a group, in one call.

The evaluator (:mod:`vehicles.network.evaluator`) keeps the signals of a group as flat arrays
with the vehicle on axis 0 and hands them, with the compiled network's tables
(:class:`~vehicles.network.compiled.CompiledNetwork`, packed into one int and one float array by
:func:`pack_tables`, since every array handed to a kernel costs a fraction of a microsecond per
call), to :func:`tick`, which does for each vehicle what the paper's section 3 says: set the
sensor values, pulse the nodes until they settle (or ``max_pulses``), sum each effector's wires.
Node inputs, outputs and effector inputs are clamped by the finite-state rule
(:mod:`vehicles.network.signals`).

How a node's law is found: each node type in the registry (:mod:`vehicles.network.nodes`)
carries its own compiled law, ``NodeType.kernel``, for the rows of a group. :func:`_chain`
builds from the registry a small dispatcher, ``DISPATCH(kind, ...)``, an if-chain over those
laws that numba compiles *into* the kernels that settle a tick (:data:`in_order` and
:data:`synchronous`), so a pulse costs a branch, not a call from Python; they are cached on disk
with it. Because numba's cache only watches the file a cached function lives in, each kernel
here is built as a closure over a fingerprint of the source of every node module (and of this
one's helpers): numba keys its cache entries on the closure's values, so adding or changing a
node type compiles them again instead of loading stale ones.

Two ways to settle:

- a network without cycles whose pulse limit is at least its longest chain: every node once,
  feeders first (``order``), which is exactly where synchronous pulses end up
  (:data:`in_order`);
- otherwise synchronous pulses: every node reads the outputs of the previous pulse; the group
  stops when no output of any of its vehicles moved by more than ``SETTLED``
  (:data:`synchronous`).

How the work is shared among the cores: settling in order, every vehicle's tick reads and
writes only its own rows, so :func:`tick` can cut a group into chunks of :data:`CHUNK`
vehicles and run them with ``numba.prange``
(:func:`vehicles.jit.parallel_kernel`), each chunk one call of :data:`in_order` on scratch rows
of its own, in exactly the arithmetic of one chunk: nothing is summed across vehicles, so the
results are the same bit for bit whatever the number of threads. Whether it does is the
evaluator's choice, measured tick by tick (:class:`vehicles.cores.CoreShare`: sharing is slower
on a machine whose cores are busy); a group smaller than :data:`PARALLEL_FROM` always runs as
one chunk on the calling thread (starting the threads costs a few microseconds, about what ten
vehicles' ticks cost). Synchronous pulses stay on one thread: when to stop is decided over all
the group's vehicles at once. The settling kernels are compiled apart from :func:`tick` (which
only calls them): numba's parallel passes over the inlined laws would take minutes.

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

import numba
import numpy as np

from vehicles.jit import inlined, kernel, parallel_kernel, uncached
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import BEGIN, END, PULSE, NodeType
from vehicles.network.signals import SIGNAL_LIMIT

SETTLED = 1e-9  # largest change of any node output that still counts as settled
ALL_PHASES = BEGIN | PULSE | END

# Columns of a compiled network's node table (one row per node).
KIND, IN0, NIN, OUT0, NOUT, ST0, NST, PAR0, NPAR, DRAW = range(10)
NODE_COLUMNS = 10
CHUNK = 128  # vehicles per chunk of the in-order path (each with its own scratch rows)
PARALLEL_FROM = 256  # vehicles in a group from which its chunks are shared among the cores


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
    outputs,
    directions,
    ptr,
    src,
    scale,
    offset,
    first,
    count,
    values,
    dirs,
    with_dirs,
    inputs,
    lo,
    hi,
):
    """Node inputs ``first .. first + count`` of the vehicles ``lo .. hi`` from their output
    slots (and their directions) into ``values[v - lo, :count]`` and ``inputs[v, first:first +
    count]`` (and ``dirs[v - lo]``): each the sum of its wires, ``scale * value``, plus its
    offset, clamped; with ``with_dirs`` also the direction arriving at it, the sources'
    directions weighted by ``|value * scale|`` and normalised (else 0). One call per node: the
    loop over vehicles is inside, so the arrays are bound once."""
    for v in range(lo, hi):
        r = v - lo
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
            values[r, j] = value
            inputs[v, i] = value
            if with_dirs:
                norm = np.sqrt(dx * dx + dy * dy)
                inverse = 1.0 / norm if norm > 0 else 0.0
                dirs[r, j, 0] = dx * inverse
                dirs[r, j, 1] = dy * inverse
            else:
                dirs[r, j, 0] = 0.0
                dirs[r, j, 1] = 0.0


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


@inlined
def _sense(lo, hi, sensor_values, sensor_dirs, sensor_index, outputs, directions):
    """The sensor slots of vehicles ``lo .. hi``: this tick's readings, clamped."""
    for v in range(lo, hi):
        for j in range(sensor_index.shape[1]):
            s = sensor_index[v, j]
            outputs[v, j] = bound(sensor_values[s])
            directions[v, j, 0] = sensor_dirs[s, 0]
            directions[v, j, 1] = sensor_dirs[s, 1]


@inlined
def _effect(
    lo,
    hi,
    eff_ptr,
    eff_src,
    eff_scale,
    eff_offset,
    outputs,
    effector_index,
    effector_inputs,
    group_effector_inputs,
):
    """Each effector input of vehicles ``lo .. hi``: the sum of its wires, clamped."""
    for v in range(lo, hi):
        for e in range(effector_index.shape[1]):
            total = 0.0
            for w in range(eff_ptr[e], eff_ptr[e + 1]):
                term = outputs[v, eff_src[w]] * eff_scale[w]
                total = term if w == eff_ptr[e] else total + term
            value = bound(total + eff_offset[e])
            group_effector_inputs[v, e] = value
            effector_inputs[effector_index[v, e]] = value


def _in_order_kernel(fingerprint: str) -> Callable[..., None]:
    """The in-order tick of a range of vehicles, keyed in numba's cache by ``fingerprint`` (a
    kernel of its own, called by :func:`tick` for each chunk: compiled inside the parallel tick
    it would make numba's parallel passes take minutes)."""

    def in_order(
        lo,  # first vehicle (row) of the range
        hi,  # one past its last
        nodes,
        order,
        in_ptr,
        in_src,
        in_scale,
        in_offset,
        eff_ptr,
        eff_src,
        eff_scale,
        eff_offset,
        params,
        with_dirs,
        sensor_values,
        sensor_dirs,
        sensor_index,
        outputs,
        directions,
        inputs,
        state,
        draws,
        effector_index,
        effector_inputs,
        group_effector_inputs,
    ) -> None:
        """A whole tick of vehicles ``lo .. hi`` settling in order (arguments as :func:`tick`'s):
        sensors, every node once (feeders first), effectors. Node laws work on scratch rows of
        the range's own (``values``, ``dirs``, ``own_state``, ``drawn``, ``out``, ``out_dirs``,
        ``p``), copied in and out, so the loops create no array views (each view would cost a
        reference count per node per vehicle)."""
        key = fingerprint  # noqa: F841  (the closure's value keys numba's cache)
        rows = hi - lo
        values = np.zeros((rows, _widest(nodes, NIN)))
        dirs = np.zeros((rows, _widest(nodes, NIN), 2))
        own_state = np.zeros((rows, _widest(nodes, NST)))
        drawn = np.zeros(rows)
        out = np.zeros((rows, _widest(nodes, NOUT)))
        out_dirs = np.zeros((rows, _widest(nodes, NOUT), 2))
        p = np.zeros(_widest(nodes, NPAR))
        _sense(lo, hi, sensor_values, sensor_dirs, sensor_index, outputs, directions)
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
                lo,
                hi,
            )
            for r in range(rows):
                for c in range(width):
                    own_state[r, c] = state[lo + r, s0 + c]
                drawn[r] = draws[row, lo + r] if row >= 0 else 0.0
            DISPATCH(kind, p, values, dirs, own_state, drawn, out, out_dirs, ALL_PHASES)
            for r in range(rows):
                v = lo + r
                for c in range(width):
                    state[v, s0 + c] = own_state[r, c]
                for o in range(n_out):
                    outputs[v, o0 + o] = bound(out[r, o])
                    if with_dirs:
                        directions[v, o0 + o, 0] = out_dirs[r, o, 0]
                        directions[v, o0 + o, 1] = out_dirs[r, o, 1]
        _effect(
            lo,
            hi,
            eff_ptr,
            eff_src,
            eff_scale,
            eff_offset,
            outputs,
            effector_index,
            effector_inputs,
            group_effector_inputs,
        )

    return kernel(in_order)


def _synchronous_kernel(fingerprint: str) -> Callable[..., int]:
    """The synchronous tick of a group, keyed in numba's cache by ``fingerprint``."""

    def synchronous(
        nodes,
        in_ptr,
        in_src,
        in_scale,
        in_offset,
        eff_ptr,
        eff_src,
        eff_scale,
        eff_offset,
        params,
        max_pulses,
        with_dirs,
        sensor_values,
        sensor_dirs,
        sensor_index,
        outputs,
        directions,
        inputs,
        state,
        draws,
        effector_index,
        effector_inputs,
        group_effector_inputs,
    ) -> int:
        """A whole tick of a group by synchronous pulses (arguments as :func:`tick`'s) until no
        node output of any vehicle moves by more than SETTLED, at most ``max_pulses``: every
        node's BEGIN, then the pulses, then every node's END, as rounds of one loop (so the laws
        are compiled in once). Returns the number of pulses. One thread: when to stop is decided
        over all the group's vehicles at once."""
        key = fingerprint  # noqa: F841  (the closure's value keys numba's cache)
        vehicles, slots = outputs.shape
        sensors = sensor_index.shape[1]
        count = nodes.shape[0]
        _sense(0, vehicles, sensor_values, sensor_dirs, sensor_index, outputs, directions)
        values = np.zeros((vehicles, _widest(nodes, NIN)))
        dirs = np.zeros((vehicles, _widest(nodes, NIN), 2))
        own_state = np.zeros((vehicles, _widest(nodes, NST)))
        drawn = np.zeros(vehicles)
        out = np.zeros((vehicles, _widest(nodes, NOUT)))
        out_dirs = np.zeros((vehicles, _widest(nodes, NOUT), 2))
        p = np.zeros(_widest(nodes, NPAR))
        new_outputs = outputs.copy()
        new_dirs = directions.copy()
        pulses = 0
        phase = BEGIN
        while True:
            for k in range(count):
                _params_of(nodes, k, params, p)
                first, n_in = nodes[k, IN0], nodes[k, NIN]
                o0, n_out = nodes[k, OUT0], nodes[k, NOUT]
                s0, width, row = nodes[k, ST0], nodes[k, NST], nodes[k, DRAW]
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
                        0,
                        vehicles,
                    )
                for v in range(vehicles):
                    if phase == END:
                        for j in range(n_in):
                            values[v, j] = inputs[v, first + j]
                    for c in range(width):
                        own_state[v, c] = state[v, s0 + c]
                    drawn[v] = draws[row, v] if row >= 0 and phase == BEGIN else 0.0
                DISPATCH(nodes[k, KIND], p, values, dirs, own_state, drawn, out, out_dirs, phase)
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
                break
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
        _effect(
            0,
            vehicles,
            eff_ptr,
            eff_src,
            eff_scale,
            eff_offset,
            outputs,
            effector_index,
            effector_inputs,
            group_effector_inputs,
        )
        return pulses

    return kernel(synchronous)


in_order = _in_order_kernel(FINGERPRINT)
synchronous = _synchronous_kernel(FINGERPRINT)


def pack_tables(
    nodes: np.ndarray,
    order: np.ndarray,
    in_ptr: np.ndarray,
    in_src: np.ndarray,
    in_scale: np.ndarray,
    in_offset: np.ndarray,
    eff_ptr: np.ndarray,
    eff_src: np.ndarray,
    eff_scale: np.ndarray,
    eff_offset: np.ndarray,
    params: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """A compiled network's tables (see :func:`tick`) packed into one int64 and one float64
    array, which :func:`tick` unpacks: every array handed to a kernel costs a fraction of a
    microsecond to pass, on every call.

    The ints are a header (nodes, node inputs, node wires, effectors, effector wires,
    parameters), then the node table, ``order``, ``in_ptr``, ``in_src``, ``eff_ptr`` and
    ``eff_src``; the floats are ``in_scale``, ``in_offset``, ``eff_scale``, ``eff_offset`` and
    ``params``.
    """
    header = [len(nodes), len(in_offset), len(in_src), len(eff_offset), len(eff_src), len(params)]
    ints = np.concatenate(
        [np.asarray(header), np.asarray(nodes).reshape(-1), order, in_ptr, in_src, eff_ptr, eff_src]
    ).astype(np.int64)
    floats = np.concatenate([in_scale, in_offset, eff_scale, eff_offset, params])
    return ints, floats.astype(np.float64)


def _tick_kernel(fingerprint: str) -> Callable[..., int]:
    """The tick kernel, keyed in numba's cache by ``fingerprint`` (see the module docstring)."""

    def tick(
        ints,  # the network's int tables, packed (see pack_tables)
        floats,  # its float tables, packed
        settle_in_order,  # int: 1 to settle in order (see the module docstring; returns 0 pulses)
        max_pulses,  # int: pulses per tick at most
        with_dirs,  # int: 1 when some node reads directions
        shared,  # int: 1 to share the vehicles among the cores (settling in order only)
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
        # the tables (see pack_tables):
        count, n_in, n_w, n_eff, n_ew, n_par = ints[0], ints[1], ints[2], ints[3], ints[4], ints[5]
        at = 6
        nodes = ints[at : at + count * NODE_COLUMNS].reshape((count, NODE_COLUMNS))  # node table
        at += count * NODE_COLUMNS
        order = ints[at : at + count]  # node rows, feeders first (any order when not in order)
        at += count
        in_ptr = ints[at : at + n_in + 1]  # wires into node input i: in_ptr[i] .. in_ptr[i + 1]
        at += n_in + 1
        in_src = ints[at : at + n_w]  # each wire's source output slot
        at += n_w
        eff_ptr = ints[at : at + n_eff + 1]  # the same for the effector inputs
        at += n_eff + 1
        eff_src = ints[at : at + n_ew]
        in_scale = floats[0:n_w]  # each wire's summed scale
        in_offset = floats[n_w : n_w + n_in]  # each node input's summed offset
        at = n_w + n_in
        eff_scale = floats[at : at + n_ew]
        eff_offset = floats[at + n_ew : at + n_ew + n_eff]
        at += n_ew + n_eff
        params = floats[at : at + n_par]  # every node's packed parameters
        vehicles = outputs.shape[0]
        dirs = with_dirs != 0
        if settle_in_order == 0 and count > 0:
            return synchronous(
                nodes,
                in_ptr,
                in_src,
                in_scale,
                in_offset,
                eff_ptr,
                eff_src,
                eff_scale,
                eff_offset,
                params,
                max_pulses,
                dirs,
                sensor_values,
                sensor_dirs,
                sensor_index,
                outputs,
                directions,
                inputs,
                state,
                draws,
                effector_index,
                effector_inputs,
                group_effector_inputs,
            )
        chunks = (vehicles + CHUNK - 1) // CHUNK if shared != 0 else 1
        if chunks == 1:
            in_order(
                0,
                vehicles,
                nodes,
                order,
                in_ptr,
                in_src,
                in_scale,
                in_offset,
                eff_ptr,
                eff_src,
                eff_scale,
                eff_offset,
                params,
                dirs,
                sensor_values,
                sensor_dirs,
                sensor_index,
                outputs,
                directions,
                inputs,
                state,
                draws,
                effector_index,
                effector_inputs,
                group_effector_inputs,
            )
            return 0
        for chunk in numba.prange(chunks):
            in_order(
                chunk * CHUNK,
                min(chunk * CHUNK + CHUNK, vehicles),
                nodes,
                order,
                in_ptr,
                in_src,
                in_scale,
                in_offset,
                eff_ptr,
                eff_src,
                eff_scale,
                eff_offset,
                params,
                dirs,
                sensor_values,
                sensor_dirs,
                sensor_index,
                outputs,
                directions,
                inputs,
                state,
                draws,
                effector_index,
                effector_inputs,
                group_effector_inputs,
            )
        return 0

    return parallel_kernel(tick)


tick = _tick_kernel(FINGERPRINT)


def _rows_kernel(fingerprint: str) -> Callable[..., None]:
    """One node's law over rows of vehicles, outside a network, keyed in numba's cache by
    ``fingerprint`` like the ticks: the laws are compiled in from the node modules, whose
    changes numba's own check (this file only) does not see."""

    def rows(kind, p, values, directions, state, draws, out, out_directions, phase):
        key = fingerprint  # noqa: F841  (the closure's value keys numba's cache)
        DISPATCH(kind, p, values, directions, state, draws, out, out_directions, phase)

    return kernel(rows)


_rows = _rows_kernel(FINGERPRINT)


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
