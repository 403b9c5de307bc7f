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
builds from the registry a small dispatcher, ``DISPATCH(kind, ...)``, an if-chain into which
the laws are inlined, so a node costs a branch, not a call from Python; it is compiled once,
into the cached kernel :data:`pulse_rows`, which the settling kernel calls by the address of
its machine code (:func:`vehicles.jit.by_address`: it is not copied into the settling kernel
and compiled there again). Because numba's cache only watches the file a cached function
lives in, each kernel here is built as a closure over a fingerprint of the source of every
node module (and of this one's helpers): numba keys its cache entries on the closure's values,
so adding or changing a node type compiles them again instead of loading stale ones.

Two ways to settle, in one kernel (:data:`settle_tick`, one loop over the nodes for both):

- a network without cycles whose pulse limit is at least its longest chain: every node once,
  feeders first (``order``), every phase at once, which is exactly where synchronous pulses
  end up;
- otherwise synchronous pulses: every node reads the outputs of the previous pulse; the group
  stops when no output of any of its vehicles moved by more than ``SETTLED``.

How the work is shared among the cores: settling in order, every vehicle's tick reads and
writes only its own rows, so :func:`tick` can cut a group into chunks of :data:`CHUNK`
vehicles and run them on every core (:func:`shared_tick`, through
:func:`vehicles.jit.run_chunks`, ``numba.prange``), each chunk one call of :data:`settle_tick`
(by address) on scratch rows of its own, in exactly the arithmetic of one chunk: nothing is
summed across vehicles, so the results are the same bit for bit whatever the number of
threads. Whether it
does is the evaluator's choice, measured tick by tick (:class:`vehicles.cores.CoreShare`:
sharing is slower on a machine whose cores are busy); a group smaller than
:data:`PARALLEL_FROM` always runs as one chunk on the calling thread (starting the threads costs
a few microseconds, about what ten vehicles' ticks cost). Synchronous pulses stay on one
thread: when to stop is decided over all the group's vehicles at once.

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
import math
import sys
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numba.core import types

from vehicles.jit import (
    CHUNK_TYPES,
    RUN_CHUNKS_AT,
    Address,
    by_address,
    helper,
    inlined,
    kernel,
    sharing,
)
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import BEGIN, END, PULSE, NodeType
from vehicles.network.signals import SIGNAL_LIMIT

SETTLED = 1e-9  # largest change of any node output that still counts as settled
ALL_PHASES = BEGIN | PULSE | END

# Columns of a compiled network's node table (one row per node).
KIND, IN0, NIN, OUT0, NOUT, ST0, NST, PAR0, NPAR, DRAW = range(10)
NODE_COLUMNS = 10
HEADER = 6  # ints before the node table in the packed tables (see pack_tables)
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
    """``dispatch(kind, *args)``: ``laws[kind](*args)``, as one flat if-chain (written out as
    source, since numba compiles branches, not lookups in a table of functions) into which the
    laws are inlined; a :func:`~vehicles.jit.helper`, compiled into :data:`pulse_rows`, which
    the settling kernel calls once per node."""
    args = "p, values, directions, state, draw, out, out_directions, phase"
    lines = [f"def dispatch(kind, {args}):"]
    for k in range(len(laws)):
        lines.append(f"    {'if' if k == 0 else 'elif'} kind == {k}:")
        lines.append(f"        law{k}({args})")
    namespace: dict[str, Any] = {f"law{k}": law for k, law in enumerate(laws)}
    exec("\n".join(lines), namespace)
    return helper(namespace["dispatch"])


DISPATCH = _chain(LAWS)

_INT1, _FLOAT1 = types.Array(types.int64, 1, "C"), types.Array(types.float64, 1, "C")
_INT2, _FLOAT2 = types.Array(types.int64, 2, "C"), types.Array(types.float64, 2, "C")
_FLOAT3 = types.Array(types.float64, 3, "C")
#: The numba types of :data:`DISPATCH`'s parameters, as the settling kernels pass them.
DISPATCH_TYPES = (
    *(types.int64, _FLOAT1),  # the law's kind, its packed parameters
    *(_FLOAT2, _FLOAT3, _FLOAT2, _FLOAT1),  # values, directions, state, draws
    *(_FLOAT2, _FLOAT3, types.int64),  # outputs, their directions, the phase
)
_call_laws = by_address(DISPATCH_TYPES)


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
                norm = math.sqrt(dx * dx + dy * dy)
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


def _rows_kernel(fingerprint: str) -> Callable[..., None]:
    """Every node law, for the rows of a group: ``laws[kind](...)`` (see :data:`DISPATCH`),
    cached, keyed in numba's cache by ``fingerprint``; called by address (:data:`LAWS_AT`) by
    the settling kernel, and from Python by :func:`run_node`."""

    def rows(kind, p, values, directions, state, draws, out, out_directions, phase):
        key = fingerprint  # noqa: F841  (the closure's value keys numba's cache)
        DISPATCH(kind, p, values, directions, state, draws, out, out_directions, phase)

    return kernel(rows)


pulse_rows = _rows_kernel(FINGERPRINT)
LAWS_AT = Address(pulse_rows, DISPATCH_TYPES)


@inlined
def _scratch(nodes, rows):
    """Scratch rows for the laws of ``rows`` vehicles, as wide as the widest node needs:
    ``(values, dirs, own_state, drawn, out, out_dirs, p)``. The laws read and write only
    these (copied in and out for each node), so no array view is made, which would cost a
    reference count per node per vehicle."""
    values = np.zeros((rows, _widest(nodes, NIN)))
    dirs = np.zeros((rows, _widest(nodes, NIN), 2))
    own_state = np.zeros((rows, _widest(nodes, NST)))
    drawn = np.zeros(rows)
    out = np.zeros((rows, _widest(nodes, NOUT)))
    out_dirs = np.zeros((rows, _widest(nodes, NOUT), 2))
    p = np.zeros(_widest(nodes, NPAR))
    return values, dirs, own_state, drawn, out, out_dirs, p


def _settle_kernel(fingerprint: str) -> Callable[..., int]:
    """The tick of a range of vehicles, keyed in numba's cache by ``fingerprint``."""

    def settle_tick(
        laws,  # the address of DISPATCH
        lo,  # first vehicle (row) of the range
        hi,  # one past its last
        in_order,  # 1 to settle in order, 0 by synchronous pulses
        max_pulses,
        ints,
        floats,
        with_directions,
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
        """A whole tick of vehicles ``lo .. hi`` (arguments as :func:`tick`'s); returns the
        number of pulses (0 in order).

        In order: sensors, every node once with every phase (feeders first), effectors.
        Synchronous (the whole group): every node's BEGIN, then pulses, every node reading
        the outputs of the pulse before, until no node output of any vehicle moves by more
        than SETTLED (at most ``max_pulses``), then every node's END, as rounds of one loop;
        when to stop is decided over all the group's vehicles at once."""
        key = fingerprint  # noqa: F841  (the closure's value keys numba's cache)
        (nodes, order, in_ptr, in_src, in_scale, in_offset) = _node_tables(ints, floats)
        (eff_ptr, eff_src, eff_scale, eff_offset, params) = _effector_tables(ints, floats)
        with_dirs = with_directions != 0
        direct = in_order != 0  # outputs written at once (in order), or after each pulse
        slots = outputs.shape[1]
        sensors = sensor_index.shape[1]
        values, dirs, own_state, drawn, out, out_dirs, p = _scratch(nodes, hi - lo)
        _sense(lo, hi, sensor_values, sensor_dirs, sensor_index, outputs, directions)
        new_outputs, new_dirs = outputs, directions
        if not direct:
            new_outputs, new_dirs = outputs.copy(), directions.copy()
        pulses = 0
        phase = np.int64(ALL_PHASES) if direct else np.int64(BEGIN)
        while True:
            for i in range(nodes.shape[0]):
                k = order[i] if direct else i  # (the order within a pulse does not matter)
                _params_of(nodes, k, params, p)
                first, n_in = nodes[k, IN0], nodes[k, NIN]
                o0, n_out = nodes[k, OUT0], nodes[k, NOUT]
                s0, width, row = nodes[k, ST0], nodes[k, NST], nodes[k, DRAW]
                if phase & PULSE:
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
                for r in range(hi - lo):
                    v = lo + r
                    if phase == END:
                        for j in range(n_in):
                            values[r, j] = inputs[v, first + j]
                    for c in range(width):
                        own_state[r, c] = state[v, s0 + c]
                    drawn[r] = draws[row, v] if row >= 0 and phase & BEGIN else 0.0
                kind = nodes[k, KIND]
                _call_laws(laws, (kind, p, values, dirs, own_state, drawn, out, out_dirs, phase))
                for r in range(hi - lo):
                    v = lo + r
                    for c in range(width):
                        state[v, s0 + c] = own_state[r, c]
                    if direct:
                        for o in range(n_out):
                            outputs[v, o0 + o] = bound(out[r, o])
                            if with_dirs:
                                directions[v, o0 + o, 0] = out_dirs[r, o, 0]
                                directions[v, o0 + o, 1] = out_dirs[r, o, 1]
                    elif phase == PULSE:
                        for o in range(n_out):
                            new_outputs[v, o0 + o] = out[r, o]
                            if with_dirs:
                                new_dirs[v, o0 + o, 0] = out_dirs[r, o, 0]
                                new_dirs[v, o0 + o, 1] = out_dirs[r, o, 1]
            if direct or phase == END:
                break
            if phase == BEGIN:
                phase = np.int64(PULSE)
                continue
            pulses += 1
            change = 0.0
            for v in range(lo, hi):
                for o in range(sensors, slots):
                    value = bound(new_outputs[v, o])
                    change = max(change, abs(value - outputs[v, o]))
                    outputs[v, o] = value
                    if with_dirs:
                        directions[v, o, 0] = new_dirs[v, o, 0]
                        directions[v, o, 1] = new_dirs[v, o, 1]
            if change <= SETTLED or pulses >= max_pulses:
                phase = np.int64(END)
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
        return pulses

    return kernel(settle_tick)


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


@inlined
def _node_tables(ints, floats):
    """The node table, the order, and the node inputs' wires (see :func:`pack_tables`)."""
    count, n_in, n_w = ints[0], ints[1], ints[2]
    at = HEADER
    nodes = ints[at : at + count * NODE_COLUMNS].reshape((count, NODE_COLUMNS))  # node table
    at += count * NODE_COLUMNS
    order = ints[at : at + count]  # node rows, feeders first (any order when not in order)
    at += count
    in_ptr = ints[at : at + n_in + 1]  # wires into node input i: in_ptr[i] .. in_ptr[i + 1]
    at += n_in + 1
    in_src = ints[at : at + n_w]  # each wire's source output slot
    in_scale = floats[0:n_w]  # each wire's summed scale
    in_offset = floats[n_w : n_w + n_in]  # each node input's summed offset
    return nodes, order, in_ptr, in_src, in_scale, in_offset


@inlined
def _effector_tables(ints, floats):
    """The effector inputs' wires and every node's packed parameters (see :func:`pack_tables`)."""
    count, n_in, n_w, n_eff, n_ew, n_par = ints[0], ints[1], ints[2], ints[3], ints[4], ints[5]
    at = HEADER + count * NODE_COLUMNS + count + n_in + 1 + n_w
    eff_ptr = ints[at : at + n_eff + 1]  # the same for the effector inputs
    at += n_eff + 1
    eff_src = ints[at : at + n_ew]
    at = n_w + n_in
    eff_scale = floats[at : at + n_ew]
    eff_offset = floats[at + n_ew : at + n_ew + n_eff]
    at += n_ew + n_eff
    params = floats[at : at + n_par]  # every node's packed parameters
    return eff_ptr, eff_src, eff_scale, eff_offset, params


settle_tick = _settle_kernel(FINGERPRINT)

#: The numba types of :data:`settle_tick`'s parameters, as :func:`tick` passes them.
SETTLE_TYPES = (
    *(types.int64, types.int64, types.int64),  # the laws' address, lo, hi
    *(types.int64, types.int64),  # in order, pulses at most
    *(_INT1, _FLOAT1, types.int64),  # the tables, whether directions are read
    *(_FLOAT1, _FLOAT2, _INT2),  # sensor values, directions and index
    *(_FLOAT2, _FLOAT3, _FLOAT2, _FLOAT2, _FLOAT2),  # outputs, directions, inputs, state, draws
    *(_INT2, _FLOAT1, _FLOAT2),  # effector index, world's and group's effector inputs
)
_call_settle = by_address(SETTLE_TYPES, types.int64)
SETTLE_AT = Address(settle_tick, SETTLE_TYPES)


#: What a shared tick hands its chunks (:func:`_settle_task`): the settling kernel's address,
#: the laws' address, then the settling kernel's arguments after its range and settling mode.
SETTLE_ARGUMENTS = types.Tuple((types.int64, types.int64, *SETTLE_TYPES[5:]))
OUTPUTS = 8  # where the group's outputs are in SETTLE_ARGUMENTS
_share_settle, _load_settle = sharing(SETTLE_ARGUMENTS)


@kernel
def _settle_task(chunk, chunks, arguments):
    """One chunk of a shared tick (a chunks' kernel for :func:`vehicles.jit.run_chunks`):
    :data:`settle_tick`, in order, for the chunk's :data:`CHUNK` vehicles."""
    given = _load_settle(arguments)
    lo = chunk * CHUNK
    hi = min(lo + CHUNK, given[OUTPUTS].shape[0])
    _call_settle(given[0], (given[1], lo, hi, np.int64(1), np.int64(0), *given[2:]))


@kernel
def shared_tick(
    settle_at,
    laws,
    task_at,
    chunks_at,
    chunks,
    ints,
    floats,
    with_directions,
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
):
    """:data:`settle_tick` (at ``settle_at``), in order, for each of ``chunks`` chunks of
    :data:`CHUNK` vehicles, the chunks shared among the cores by
    :func:`vehicles.jit.run_chunks` (at ``chunks_at``), each run by :func:`_settle_task` (at
    ``task_at``)."""
    arguments = (
        settle_at, laws, ints, floats, with_directions, sensor_values, sensor_dirs,
        sensor_index, outputs, directions, inputs, state, draws, effector_index,
        effector_inputs, group_effector_inputs,
    )  # fmt: skip
    _share_settle(chunks_at, task_at, np.int64(chunks), arguments)


SETTLE_TASK_AT = Address(_settle_task, CHUNK_TYPES)


def tick(
    ints: np.ndarray,
    floats: np.ndarray,
    settle_in_order: int,
    max_pulses: int,
    with_dirs: int,
    shared: int,
    sensor_values: np.ndarray,
    sensor_dirs: np.ndarray,
    sensor_index: np.ndarray,
    outputs: np.ndarray,
    directions: np.ndarray,
    inputs: np.ndarray,
    state: np.ndarray,
    draws: np.ndarray,
    effector_index: np.ndarray,
    effector_inputs: np.ndarray,
    group_effector_inputs: np.ndarray,
) -> int:
    """One network tick of a group (see the module docstring); returns the pulses it took
    (0 when settling in order).

    Args:
        ints: the network's int tables, packed (see :func:`pack_tables`).
        floats: its float tables, packed.
        settle_in_order: 1 to settle in order (see the module docstring), 0 by pulses.
        max_pulses: pulses per tick at most.
        with_dirs: 1 when some node reads directions.
        shared: 1 to share the vehicles among the cores (settling in order only).
        sensor_values: ``(world sensors,)`` this tick's readings.
        sensor_dirs: ``(world sensors, 2)`` their directions, body frame.
        sensor_index: ``(V, S)`` int64: each vehicle's sensors in the world's arrays.
        outputs: ``(V, O)`` output slots (sensors, then node outputs), kept between ticks.
        directions: ``(V, O, 2)``.
        inputs: ``(V, I)`` node inputs of the last pulse.
        state: ``(V, K)`` every node's state.
        draws: ``(R, V)`` this tick's uniform draws, one row per drawing node.
        effector_index: ``(V, E)`` int64: each vehicle's effectors in the world's arrays.
        effector_inputs: ``(world effectors,)``: filled with each effector's summed input.
        group_effector_inputs: ``(V, E)``: the same, per vehicle.
    """
    if settle_in_order == 0 and ints[0] == 0:
        settle_in_order = 1  # no nodes: nothing to pulse
    if shared == 0 or settle_in_order == 0:
        return settle_tick(
            LAWS_AT(), 0, outputs.shape[0], settle_in_order, max_pulses, ints, floats, with_dirs,
            sensor_values, sensor_dirs, sensor_index, outputs, directions, inputs, state, draws,
            effector_index, effector_inputs, group_effector_inputs,
        )  # fmt: skip
    shared_tick(
        SETTLE_AT(), LAWS_AT(), SETTLE_TASK_AT(), RUN_CHUNKS_AT(),
        (outputs.shape[0] + CHUNK - 1) // CHUNK, ints, floats, with_dirs, sensor_values,
        sensor_dirs, sensor_index, outputs, directions, inputs, state, draws, effector_index,
        effector_inputs, group_effector_inputs,
    )  # fmt: skip
    return 0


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
    pulse_rows(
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
