"""The one way the simulation compiles its hot loops: numba, cached on disk.

Every kernel (sensor read, node pulses, effector and dynamics laws) is a plain function over flat
numpy arrays decorated with :func:`kernel`. numba compiles it to machine code the first time it is
called with a given set of argument types and, because ``cache=True``, keeps the machine code on
disk so later processes load it instead of compiling again.

Where the cache lives: numba writes beside the source file (``__pycache__``) when the package
folder is writable; when it is not (a wheel installed system-wide), numba falls back by itself to
a folder in the user's cache directory (``~/.cache/numba`` on Linux, or ``NUMBA_CACHE_DIR`` when
set). Nothing here sets global state but numba's CFFI and BLAS support (off; see below) and,
unless already set, ``GOMP_SPINCOUNT`` (see :data:`OPENMP_SPIN`).

Kernels see only validated worlds (see ``vehicles.reading``), so they do no input checking of
their own; they must stay deterministic: no parallel reductions, no ``fastmath`` (which would let
the compiler reorder floating-point sums and break bit-for-bit replays). A kernel over many
independent rows (sensors, vehicles) may share its outer loop among the machine's cores
(:func:`parallel_kernel`, ``numba.prange``): each row is then computed by one thread alone, in
the same arithmetic as the serial loop, and nothing is summed across rows, so the results do
not depend on how many threads ran or how the rows were split. Arithmetic follows
numpy's rules (``error_model="numpy"``): a division by zero gives an infinity or NaN, which the
laws then clamp, instead of raising.

A function decorated with :func:`kernel` may call other kernels; numba compiles the callees into
the caller, so a cached caller does not notice when a callee in *another file* changes (numba's
cache checks the caller's own file only). Kernels that call into other modules therefore carry a
fingerprint of those modules' source (see ``vehicles.network.kernels``).

What the first compile costs, and how it is kept down (about 20 s of processor time on the
2-core test machine; ``python -m benchmarks.startup --cold``): a callee is compiled on its own
and its code is then linked into every caller, where LLVM optimises and translates it to
machine code again, once per level of calls, and numba's parallel kernels add two levels of
their own; numba's own inlining (:func:`inlined`) copies a callee's intermediate code into each
call site before typing it, which grows with the callee's size. So small functions are
inlined, large ones called once per row or per node are :func:`helper` functions (compiled
once), large kernels used from several places are called by the address of their machine
code (:func:`by_address`: no copy at all), every kernel that shares its rows among the cores
does it through one small parallel kernel (:func:`run_chunks`, :func:`sharing`), and each
kernel is compiled for one set of argument types only (a literal ``0`` passed where a variable
is passed elsewhere makes numba compile a second version: such arguments are typed,
``np.int64(0)``). The compiler's many short-lived objects
are collected seldom while it runs (:data:`vehicles.prepare.COMPILING_THRESHOLDS`).

Start-up cost of a process (``benchmarks/startup.py``): importing numba, then numba setting up
its CPU target at the first kernel call,
cache loads included (0.3 s of CPU on the 2-core test machine, once per process), then linking
each cached kernel (2-20 ms each, the sensor read and the tick the longest; a kernel with
``prange`` also starts the thread pool, 10-20 ms, once). Two parts of numba's set-up serve
features no kernel here uses, and are skipped by importing numba's modules that look for them
while those libraries cannot be imported (:func:`_import_numba`): its support for calling CFFI
functions, which builds a ``cffi.FFI()`` and with it cffi's C parser (50-80 ms; cffi is always
installed, pymunk is built on it), and its BLAS check for ``np.dot`` and ``np.linalg``, which
imports ``scipy.linalg`` when scipy happens to be installed (0.25 s; scipy is not a dependency,
so no kernel can rely on BLAS anyway). numba then records both as unsupported; everything else,
pymunk included, imports cffi and scipy as usual.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import os
import sys
from collections.abc import Callable
from types import ModuleType
from typing import Any, TypeVar, cast

import numpy as np

F = TypeVar("F", bound=Callable[..., Any])


#: Libraries numba looks for to offer features no kernel here uses, each with the numba module
#: that looks (see the module docstring).
UNUSED_BY_KERNELS = {"cffi": "numba.core.typing.cffi_utils", "scipy": "numba.np.arraymath"}


def _import_numba() -> ModuleType:
    """numba, with the modules of :data:`UNUSED_BY_KERNELS` imported while the libraries they
    look for cannot be imported (a ``None`` in ``sys.modules`` makes ``import`` fail), so that
    numba's target set-up does not import those libraries; a module whose library is not
    installed is left to be imported by numba as usual."""
    installed = [
        name
        for name in UNUSED_BY_KERNELS
        if name in sys.modules or importlib.util.find_spec(name) is not None
    ]
    absent = object()
    saved = {name: sys.modules.get(name, absent) for name in installed}
    sys.modules.update(dict.fromkeys(installed, None))  # type: ignore[arg-type]
    try:
        numba = importlib.import_module("numba")  # its own version check of scipy included
        for name in installed:
            importlib.import_module(UNUSED_BY_KERNELS[name])
    finally:
        for name, module in saved.items():
            if module is absent:
                del sys.modules[name]
            else:
                sys.modules[name] = module  # type: ignore[assignment]
    return numba


#: How long (busy-waiting iterations) an idle OpenMP worker keeps spinning after a parallel
#: region before it sleeps, unless the environment says otherwise. GNU OpenMP's default
#: (300,000) keeps the second core spinning between the sensor read and the network tick and
#: on through the rest of the step: a whole core burnt for no gain (measured on the 2-core test
#: machine: a soak of 80 vehicles used 2.0 s of CPU per second of wall time, and 1.0 with this
#: bound, equally fast; the 1,000-vehicle step took the same time either way).
OPENMP_SPIN = "10000"

os.environ.setdefault("GOMP_SPINCOUNT", OPENMP_SPIN)  # read when numba first starts threads
numba = _import_numba()
importlib.import_module("numba.extending")  # (its intrinsics, below)

#: How every kernel is compiled (see the module docstring). No kernel is handed to C as a
#: function pointer, so none needs numba's C-callable wrapper (:func:`by_address` calls the
#: kernel itself).
OPTIONS: dict[str, Any] = {
    "nogil": True,
    "fastmath": False,
    "error_model": "numpy",
    "no_cfunc_wrapper": True,
}


def kernel(function: F) -> F:
    """Compile ``function`` with numba in nopython mode, cached on disk.

    Args:
        function: a function of numpy arrays and scalars only.

    Returns:
        The compiled dispatcher; it is called exactly like ``function``.
    """
    return cast(F, numba.njit(cache=True, **OPTIONS)(function))


def parallel_kernel(function: F) -> F:
    """Like :func:`kernel`, with ``numba.prange`` loops shared among the cores (numba's
    ``parallel=True``; see the module docstring for what keeps it deterministic). numba uses
    every core by default; :func:`one_thread` limits a process (a sweep's worker) to one.

    Args:
        function: a function of numpy arrays and scalars only, whose ``prange`` iterations
            write disjoint rows and read nothing another iteration writes.
    """
    return cast(F, numba.njit(cache=True, parallel=True, **OPTIONS)(function))


def one_thread() -> None:
    """Run this process's parallel kernels on one thread (for processes that already share
    the cores among themselves, such as a sweep's workers)."""
    numba.set_num_threads(1)


def inlined(function: F) -> F:
    """Like :func:`kernel`, but compiled *into* every kernel that calls it (numba's
    ``inline="always"``): for node laws and small helpers that an inner loop calls once per
    vehicle, where a real call (numba passes each array as a dozen scalars) would cost more
    than the work.

    Args:
        function: a function of numpy arrays and scalars only.
    """
    return cast(F, numba.njit(cache=True, inline="always", **OPTIONS)(function))


def helper(function: F) -> F:
    """A function only other kernels call, compiled once on its own and linked into each
    caller's machine code (where the optimiser may inline it), without a disk cache (the
    callers cache it as part of themselves). Its options are a kernel's: numba keeps the
    library functions it compiles (``np.zeros``, ``min``) per set of options, so every kernel
    and helper shares one set.

    For large functions called once per node or per row, or from several places: numba's own
    inlining (:func:`inlined`) copies the function's intermediate code into every call site
    before typing it, which for large ones costs seconds of the first compile (measured: with
    the node laws inlined, each of the three settling kernels took about 9 s to compile;
    compiled once and called, the laws take 3 s).

    Args:
        function: a function of numpy arrays and scalars only.
    """
    return cast(F, numba.njit(cache=False, **OPTIONS)(function))


def by_address(argument_types: tuple[Any, ...], returns: Any = None) -> Any:
    """An intrinsic for kernels, ``call(address, arguments)``: runs the kernel whose machine
    code is at ``address`` (:class:`Address`, passed in as an integer) with the tuple
    ``arguments``, whose numba types must be ``argument_types`` exactly (a kernel calling it
    with anything else is refused when it compiles, so a wrong address type cannot slip
    through), and gives what the callee returns (``returns``: its numba type; None for
    nothing).

    Why: when a kernel calls another directly, numba links a copy of the callee's code into
    the caller and optimises and translates it to machine code again, and again in every
    kernel above; a parallel kernel adds two levels of its own (numba's gufunc and its
    wrapper). A kernel calling by address holds no copy (measured on the 2-core test machine:
    the sensor read's and the network tick's parallel kernels, each with its serial kernel
    linked in, took 3 to 5 s to compile; calling by address, with one small parallel kernel
    for both (:func:`run_chunks`, :func:`sharing`), the three take under a second). The
    address is a value at run time, so the caller's disk cache stays valid.

    Args:
        argument_types: numba types of the callee's parameters, in order.
    """
    from numba.core import errors, types
    from numba.extending import intrinsic

    expected = tuple(argument_types)
    result = types.none if returns is None else returns

    def call(typingctx: Any, address: Any, arguments: Any) -> Any:
        if not isinstance(address, types.Integer) or not isinstance(arguments, types.BaseTuple):
            return None
        given: tuple[Any, ...] = tuple(iter(arguments))  # type: ignore[call-overload]
        if given != expected:
            raise errors.TypingError(f"arguments {given} are not {expected}")

        def codegen(context: Any, builder: Any, signature: Any, values: Any) -> Any:
            where, packed = values
            parts = [builder.extract_value(packed, k) for k in range(len(expected))]
            function = context.call_conv.get_function_type(result, expected)
            callee = builder.inttoptr(where, function.as_pointer())
            _, value = context.call_conv.call_function(builder, callee, result, expected, parts)
            return context.get_dummy_value() if result is types.none else value

        return result(address, arguments), codegen

    return intrinsic(call)


class Address:
    """Where ``dispatcher``'s machine code for ``argument_types`` is, for :func:`by_address`:
    compiled (or loaded from the disk cache) the first time it is called for, then kept.

    Args:
        dispatcher: a function made by :func:`kernel` (cached on disk: a helper's code would be
            compiled again by every process that asks).
        argument_types: numba types of its parameters, as given to :func:`by_address`.
    """

    def __init__(self, dispatcher: Any, argument_types: tuple[Any, ...]) -> None:
        self.dispatcher = dispatcher
        self.argument_types = tuple(argument_types)
        self._address = 0

    def __call__(self) -> int:
        """The address (an integer to pass to a kernel)."""
        if not self._address:
            signature = self.argument_types
            if signature not in self.dispatcher.overloads:
                self.dispatcher.compile(signature)
            compiled = self.dispatcher.overloads[signature]
            name = compiled.fndesc.llvm_func_name
            self._address = compiled.library.get_pointer_to_function(name)
        return self._address


_INT = numba.core.types.int64
#: A chunks' kernel's parameters: the chunk's number, how many chunks, the address of the
#: arguments it is shared (see :func:`sharing`).
CHUNK_TYPES = (_INT, _INT, _INT)
_call_chunk = by_address(CHUNK_TYPES)


@parallel_kernel
def run_chunks(task: int, arguments: int, chunks: int) -> None:
    """Call the kernel at ``task`` (a chunks' kernel: parameters :data:`CHUNK_TYPES`) for
    each of ``chunks`` chunks, shared among the cores (``numba.prange``): the one parallel
    kernel, compiled once for every kernel that shares its rows out (see :func:`sharing`)."""
    for chunk in numba.prange(chunks):
        _call_chunk(task, (np.int64(chunk), chunks, arguments))  # (prange counts unsigned)


RUN_CHUNKS_AT = Address(run_chunks, CHUNK_TYPES)


def sharing(arguments_type: Any) -> tuple[Any, Any]:
    """Two intrinsics, for a kernel that shares its rows out among the cores and for the
    chunks' kernel it shares them with, for arguments (a tuple) of numba type
    ``arguments_type`` exactly (anything else is refused when the kernel compiles):

    - ``share(RUN_CHUNKS_AT(), task, chunks, arguments)``: the kernel at ``task`` (a chunks'
      kernel, parameters :data:`CHUNK_TYPES`) for each of ``chunks`` chunks, shared among the
      cores by :func:`run_chunks`. The tuple ``arguments`` is kept in the calling kernel's
      frame, and alive, until every chunk is done, and handed over by its address: so a
      kernel hands any number of arguments to one small parallel kernel as one integer;
    - ``load(address)``, in the chunks' kernel: those arguments, as a reference of its own.

    Args:
        arguments_type: a numba ``Tuple`` type.
    """
    from numba.core import cgutils, errors, types
    from numba.extending import intrinsic

    def share(typingctx: Any, runner: Any, task: Any, chunks: Any, arguments: Any) -> Any:
        if not all(isinstance(t, types.Integer) for t in (runner, task, chunks)):
            return None
        if arguments != arguments_type:
            raise errors.TypingError(f"arguments {arguments} are not {arguments_type}")

        def codegen(context: Any, builder: Any, signature: Any, values: Any) -> Any:
            where, callee, count, packed = values
            slot = cgutils.alloca_once_value(builder, packed)
            address = builder.ptrtoint(slot, context.get_value_type(_INT))
            function = context.call_conv.get_function_type(types.none, CHUNK_TYPES)
            runs = builder.inttoptr(where, function.as_pointer())
            given = [callee, address, count]
            context.call_conv.call_function(builder, runs, types.none, CHUNK_TYPES, given)
            return context.get_dummy_value()

        return types.none(runner, task, chunks, arguments), codegen

    def load(typingctx: Any, address: Any) -> Any:
        if not isinstance(address, types.Integer):
            return None

        def codegen(context: Any, builder: Any, signature: Any, values: Any) -> Any:
            kind = context.get_value_type(arguments_type).as_pointer()
            value = builder.load(builder.inttoptr(values[0], kind))
            context.nrt.incref(builder, arguments_type, value)
            return value

        return arguments_type(address), codegen

    return intrinsic(share), intrinsic(load)


def is_cached(dispatcher: Any) -> bool:
    """Whether numba's disk cache already holds machine code for ``dispatcher`` as its source
    is now (any signature), so that calling it loads instead of compiling.

    Reads the cache's index file only (a few milliseconds; numba itself is not set up), through
    numba's cache internals (:func:`vehicles.internals.cache_index`); if they cannot be read,
    the answer is False, so at worst a start says it is preparing when it need not.

    Args:
        dispatcher: a function made by :func:`kernel`.
    """
    try:
        from numba.core.serialize import dumps

        from vehicles.internals import cache_index

        index = cache_index(dispatcher)
        function = dispatcher.py_func
        cells = function.__closure__
        variables = dumps(tuple(c.cell_contents for c in cells)) if cells is not None else b""
        wanted = (
            hashlib.sha256(function.__code__.co_code).hexdigest(),
            hashlib.sha256(variables).hexdigest(),
        )
        return any(key[2] == wanted for key in index)
    except Exception:
        return False
