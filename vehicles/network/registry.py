"""The registry of node types: small, documented units that map input signals to outputs.

Each node type declares, on the class:

- ``name`` (the ``type`` written in files) and a one-line ``description``;
- ``Params``, a pydantic model of its typed, bounded parameters;
- its ports, which may depend on the parameters (``inputs``/``outputs``);
- ``kernel``: its law, a compiled function (:func:`vehicles.jit.inlined`) for the vehicles of
  a group at once: ``kernel(params, values, directions, state, draws, out, out_directions,
  phase)``. ``params`` is what ``pack`` made of the prepared parameters (a flat float array);
  the other arrays have the vehicle on axis 0: ``values`` ``(V, n)`` are the node's input
  signals and ``directions`` ``(V, n, 2)`` the unit vectors that ride along with them (body
  frame, zero when a signal carries no direction, paper 2.1); ``state`` is the node's state
  ``(V, k)``; ``draws`` ``(V,)`` uniform numbers in [0, 1) from the world's generator (for a type
  with ``draws``); it writes ``out`` ``(V, n_outputs)`` and ``out_directions``. The arrays may be
  wider than the node's ports (they are scratch rows shared by the nodes of a network), so a law
  takes its port counts from ``params``. A law never calls a helper that takes arrays once
  per vehicle: numba counts a reference to every array handed to an inlined function, atomic
  operations that would cost more than the law; the loop over the vehicles goes inside the
  helper. ``phase`` says what to do, as a sum of :data:`BEGIN` (advance the state at the start
  of a tick), :data:`PULSE` (the outputs from the inputs) and
  :data:`END` (update the state from the tick's settled inputs): a tick asks for BEGIN once,
  PULSE until the outputs settle and END once, so pulsing never advances the state twice. The
  network kernel (:mod:`vehicles.network.kernels`) runs every node of a group in one call,
  dispatching on the type at compile time; ``pulse``, ``begin_tick`` and ``end_tick`` below run
  the same law from Python (the tests' view of one node).
- ``pack``: the prepared parameters as the flat float array the kernel reads.

A type may also declare:

- ``routes``: which inputs it passes on to which outputs (arbitrate passes ``avoid0`` to
  ``out0``). The compiler follows wires and routes from each node output to the motors it
  finally drives, and hands ``prepare`` a :class:`NodeContext` saying, per output, how much
  forward push and turning torque one unit of that output makes. That is how love, hate and
  avoid know which motor turns the body which way, for any motor layout. ``route_gain`` says
  how the output follows the routed input: +1 rising with it (the default), -1 falling (a
  falling transfer function), 0 not in one direction (a transfer function that rises and
  falls, or a constant). A node without routes (and, or, not, random, the steering nodes)
  passes nothing on; the port checks refuse a steering output whose wires reach a motor only
  through such a node or a zero gain (the turning signs would silently be 0).
- ``one_to_one``: inputs and outputs pair up by position (love, hate, avoid); the checks refuse
  a wiring where input i is connected and output i is not, or the other way round.
- ``uses_directions``: whether ``pulse`` reads the direction vectors; when no node of a network
  does, the evaluator skips carrying them.

A stateful type (history, random, and the steering nodes' turning memory) also gives
``initial_state`` (an array with the vehicle on axis 0, part of the world's state); a type that
draws random numbers sets ``draws`` (one draw per vehicle per tick, in the evaluator's fixed
order, from the world's seeded generator, so runs repeat).

The registry is an immutable mapping built once from the node modules; nothing registers at run
time, so two worlds never disagree about what a type means.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel, ValidationError

from vehicles.errors import Problem
from vehicles.schema_types import PATTERN_HINTS, Spec

BEGIN = 1  # kernel phase: advance the state at the start of a tick
PULSE = 2  # kernel phase: the outputs from the inputs
END = 4  # kernel phase: update the state from the tick's settled inputs


@dataclass(frozen=True)
class NodeContext:
    """What the wiring tells a node about where its outputs go.

    Attributes:
        push: ``(n_outputs, 2)``: per unit of each output, the forward force (body +x) and the
            torque (counter-clockwise positive) it makes on the body through the motors it
            reaches, summed over wires (with their scales) and routing nodes.
    """

    push: np.ndarray


class NodeType:
    """Base class of node types; subclasses are stateless singletons."""

    name: ClassVar[str] = ""
    description: ClassVar[str] = ""
    Params: ClassVar[type[BaseModel]] = Spec
    one_to_one: ClassVar[bool] = False
    uses_directions: ClassVar[bool] = False
    draws: ClassVar[bool] = False
    #: The compiled law (see the module docstring); set by every concrete type.
    kernel: ClassVar[Callable[..., None]]

    def __deepcopy__(self, memo: dict[int, Any]) -> NodeType:
        """A singleton stays one: a copied world's nodes keep the very type the registry holds
        (networks compiled after the copy compare node types by identity)."""
        return self

    def inputs(self, params: Any) -> tuple[str, ...]:
        return ("in",)

    def outputs(self, params: Any) -> tuple[str, ...]:
        return ("out",)

    def routes(self, params: Any) -> tuple[tuple[str, str], ...]:
        """``(input, output)`` pairs along which the node passes signals on."""
        return ()

    def route_gain(self, params: Any) -> float:
        """How each routed output follows its input: +1 rises, -1 falls, 0 neither."""
        return 1.0

    def parse(self, raw: Mapping[str, Any], path: tuple[str | int, ...] = ()) -> Any:
        """Validate raw parameters into ``Params``.

        Raises:
            NodeParamsError: with one :class:`Problem` per bad parameter, paths under ``path``.
        """
        try:
            return self.Params.model_validate(dict(raw))
        except ValidationError as exc:
            raise NodeParamsError(problems_from_validation(exc, path)) from None

    def prepare(self, params: Any, context: NodeContext) -> Any:
        """Precompute what ``pulse`` needs from the parameters and the wiring (arrays,
        constants); once per compile, not per pulse. The default hands the parameters on."""
        return params

    def output_count(self, prepared: Any) -> int:
        """How many outputs a node of these prepared parameters has."""
        return 1

    def pack(self, prepared: Any) -> np.ndarray:
        """The prepared parameters as the flat float64 array ``kernel`` reads."""
        return np.zeros(0)

    def initial_state(self, prepared: Any, count: int) -> np.ndarray | None:
        return None

    def pulse(
        self, prepared: Any, values: np.ndarray, directions: np.ndarray, state: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Outputs ``(V, n_outputs)`` and their directions ``(V, n_outputs, 2)`` of ``V``
        vehicles from their inputs ``(V, n_inputs)`` and directions ``(V, n_inputs, 2)``,
        through ``kernel`` (a state, when given, is read, and a steering node notes its turn)."""
        return self._run(prepared, values, directions, state, None, PULSE)

    def begin_tick(self, prepared: Any, state: np.ndarray, rng: np.random.Generator) -> None:
        """Advance per-tick state before the pulses (a random node draws here)."""
        draws = rng.random(len(state)) if self.draws else None
        count = len(state)
        self._run(prepared, np.zeros((count, 0)), np.zeros((count, 0, 2)), state, draws, BEGIN)

    def end_tick(
        self, prepared: Any, values: np.ndarray, outputs: np.ndarray, state: np.ndarray
    ) -> None:
        """Update per-tick state from the settled inputs."""
        self._run(prepared, values, np.zeros((*values.shape, 2)), state, None, END)

    def _run(
        self,
        prepared: Any,
        values: np.ndarray,
        directions: np.ndarray,
        state: np.ndarray | None,
        draws: np.ndarray | None,
        phase: int,
    ) -> tuple[np.ndarray, np.ndarray]:
        from vehicles.network.kernels import run_node  # the kernels import the registry

        return run_node(self, prepared, values, directions, state, draws, phase)


class NodeParamsError(Exception):
    def __init__(self, problems: list[Problem]) -> None:
        self.problems = problems
        super().__init__("; ".join(p.message for p in problems))


def problems_from_validation(
    exc: ValidationError, prefix: tuple[str | int, ...] = ()
) -> list[Problem]:
    """pydantic's errors as :class:`Problem` objects whose paths follow the file's keys."""
    problems = []
    for error in exc.errors(include_url=False):
        loc = tuple(part for part in error["loc"] if not _is_internal(part))
        problems.append(Problem(prefix + loc, _expected(error)))
    return problems


def _shown(value: Any) -> str:
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list | tuple):
        return "a list"
    return repr(value)


def _expected(error: Any) -> str:
    """One error as 'expected ..., got ...' in the words of the file."""
    kind, ctx, got = error["type"], error.get("ctx") or {}, error.get("input")
    bounds = {
        "greater_than": "above {gt}",
        "greater_than_equal": "of at least {ge}",
        "less_than": "below {lt}",
        "less_than_equal": "of at most {le}",
    }
    if kind in bounds:
        limits = {k: f"{v:g}" if isinstance(v, float) else v for k, v in ctx.items()}
        return f"expected a number {bounds[kind].format(**limits)}, got {_shown(got)}"
    simple = {
        "extra_forbidden": "unknown key",
        "missing": "required key is missing",
        "float_type": "expected a number",
        "int_type": "expected a whole number",
        "bool_type": "expected true or false",
        "string_type": "expected a string",
        "finite_number": "expected a finite number",
        "tuple_type": "expected a list",
        "list_type": "expected a list",
        "dict_type": "expected a table",
        "model_type": "expected a table",
        "model_attributes_type": "expected a table",
        "dataclass_type": "expected a table",
        "dataclass_args_type": "expected a table",
        "int_from_float": "expected a whole number",
        "int_parsing": "expected a whole number",
        "float_parsing": "expected a number",
        "bool_parsing": "expected true or false",
    }
    if kind in simple:
        return simple[kind] + (
            "" if kind in ("extra_forbidden", "missing") else f", got {_shown(got)}"
        )
    if kind == "literal_error":
        return f"expected {ctx.get('expected')}, got {_shown(got)}"
    if kind == "string_pattern_mismatch":
        hint = PATTERN_HINTS.get(str(ctx.get("pattern")), "not in the form expected here")
        return f"{hint}; got {_shown(got)}"
    sizes = {
        "string_too_short": "expected at least {min_length} characters",
        "string_too_long": "expected at most {max_length} characters",
        "too_short": "expected at least {min_length} entries",
        "too_long": "expected at most {max_length} entries",
    }
    if kind in sizes:
        shown = f"{len(got):,}" if isinstance(got, str | list | tuple | dict) else "?"
        return sizes[kind].format(**ctx) + f", got {shown}"
    message = error["msg"]
    if message.startswith("Value error, "):
        message = message[len("Value error, ") :]
    return message


def _is_internal(part: str | int) -> bool:
    # pydantic adds validator names such as "function-after[...]" to some locations.
    return isinstance(part, str) and ("[" in part and "]" in part)


class Registry(Mapping[str, NodeType]):
    """Node types by name, read-only."""

    def __init__(self, types: Iterable[NodeType]) -> None:
        table: dict[str, NodeType] = {}
        for node_type in types:
            if node_type.name in table:
                raise ValueError(f"node type {node_type.name!r} registered twice")
            table[node_type.name] = node_type
        self._types = MappingProxyType(table)

    def __getitem__(self, name: str) -> NodeType:
        return self._types[name]

    def __iter__(self):
        return iter(self._types)

    def __len__(self) -> int:
        return len(self._types)

    def __deepcopy__(self, memo: dict[int, Any]) -> Registry:
        return self  # immutable: a copied world shares it
