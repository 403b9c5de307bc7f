"""A cluster: the same runs sent to a Dask distributed scheduler.

Why Dask and not Ray: ``dask[distributed]`` is pure Python (dask, distributed, tornado,
msgpack, cloudpickle...), a few megabytes that install anywhere Python does, while Ray is a
large compiled wheel with its own object store and raylet process, built for fewer platforms and
usually behind on new Python versions. Dask's ``Client.get_executor()`` is a
``concurrent.futures.Executor``, so the cluster runs the very tasks the process pool runs,
through the same loop (:func:`vehicles.study.execute.run_tasks`); and a ``LocalCluster`` starts
in a second or two, so a test can start one with two workers and compare its rows with the
pool's.

The workers need this package installed (``pip install -e ".[cluster]"`` on each machine of the
cluster); each builds its world from the level text the task carries. Without ``--scheduler``
a local cluster of ``--workers`` processes is started for the sweep.
"""

from __future__ import annotations

from concurrent.futures import Executor
from types import TracebackType
from typing import Any

from vehicles.errors import InputError, Problem

CONNECT_TIMEOUT_S = 5  # seconds to reach the scheduler before giving up
INSTALL_HINT = 'install the cluster extra: pip install -e ".[cluster]"'


class DaskBackend:
    """Dask distributed: a scheduler's workers, or a local cluster when no address is given.

    Args:
        address: the scheduler (``tcp://host:8786``); None starts a local cluster.
        workers: processes of the local cluster (ignored with an address).
    """

    name = "dask"

    def __init__(self, address: str | None, workers: int) -> None:
        try:
            import distributed  # noqa: F401  (checked here, before any run)
        except ImportError:
            raise InputError("--backend dask", [Problem((), INSTALL_HINT)]) from None
        self.address = address
        self.workers = workers
        self._client: Any = None
        self._cluster: Any = None
        self._executor: Any = None

    def __enter__(self) -> Executor:
        from distributed import Client, LocalCluster

        if self.address is None:
            self._cluster = LocalCluster(
                n_workers=self.workers, threads_per_worker=1, dashboard_address=None
            )
            address = self._cluster.scheduler_address
        else:
            address = self.address
        try:
            self._client = Client(address, timeout=CONNECT_TIMEOUT_S)
        except (OSError, TimeoutError) as exc:
            self._close()
            raise InputError(
                "--scheduler", [Problem((), f"cannot reach the scheduler {address}: {exc}")]
            ) from None
        info = self._client.scheduler_info()
        threads = sum(w.get("nthreads", 1) for w in info.get("workers", {}).values())
        self.workers = threads or self.workers
        self._executor = self._client.get_executor(pure=False)
        return self._executor

    def halt(self) -> None:
        """Stop at once: cancel every run not finished."""
        if self._executor is not None:
            self._executor.shutdown(wait=False)

    def _close(self) -> None:
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        if kind is not None:
            self.halt()
        self._executor = None
        self._close()
