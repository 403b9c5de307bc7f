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

#: How every kernel is compiled (see the module docstring).
OPTIONS: dict[str, Any] = {"nogil": True, "fastmath": False, "error_model": "numpy"}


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


def uncached(function: F) -> F:
    """Like :func:`inlined`, without a disk cache: for small functions built at run time
    (closures) that only other kernels call, which cache them as part of themselves.

    Args:
        function: a function of numpy arrays and scalars only.
    """
    return cast(F, numba.njit(cache=False, inline="always", **OPTIONS)(function))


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
