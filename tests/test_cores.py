"""The choice between a kernel's one-chunk and shared splits follows measured call times."""

import itertools
import os
import subprocess
import sys

import pytest

from vehicles.cores import BURST, FIRST_PROBE, LAST_PROBE, ONE, SHARED, CoreShare

ROWS = 1000
THREADS = 2


def share_of(**options):
    return CoreShare(smallest=256, threads=lambda: THREADS, **options)


def run(share, calls, cost):
    """``calls`` calls timed by ``cost(chunks)``; the chunk counts the share chose."""
    chosen = []
    for _ in range(calls):
        chunks = share.chunks(ROWS)
        chosen.append(chunks)
        share.took(cost(chunks))
    return chosen


def idle(chunks):  # two cores free: sharing halves the time
    return 1.0 if chunks == 1 else 0.5


def busy(chunks):  # every core taken: a shared call waits for a worker
    return 1.0 if chunks == 1 else 10.0


def probes(chosen, split):
    """How many bursts of ``split`` there are in ``chosen``."""
    return sum(1 for i, c in enumerate(chosen) if c == split and (i == 0 or chosen[i - 1] != c))


def test_an_idle_machine_settles_on_sharing_within_the_first_calls():
    chosen = run(share_of(), 200, idle)
    assert chosen[2 * BURST :].count(THREADS) > 0.9 * (200 - 2 * BURST)


def test_a_busy_machine_settles_on_one_chunk_and_tries_sharing_ever_more_rarely():
    chosen = run(share_of(), 4000, busy)
    assert probes(chosen, THREADS) <= 9  # the first, then 32, 64, ... 1024, 1024 calls apart
    starts = [i for i, c in enumerate(chosen) if c == THREADS and chosen[i - 1] == 1]
    gaps = [b - a for a, b in itertools.pairwise(starts)]
    assert gaps == sorted(gaps) and gaps[-1] <= LAST_PROBE + BURST + 1


def test_a_shared_split_that_is_only_fast_in_the_median_loses_to_one_chunk():
    # a shared call of 0.5, but every fourth waits 4.0: mean 1.375 against one chunk's 1.0
    calls = iter(range(10**6))

    def spiky(chunks):
        return 1.0 if chunks == 1 else (4.0 if next(calls) % 4 == 3 else 0.5)

    chosen = run(share_of(), 2000, spiky)
    assert chosen[-FIRST_PROBE:].count(1) > FIRST_PROBE - BURST


def test_when_the_load_goes_the_shared_split_returns_within_one_probe_interval():
    share = share_of()
    run(share, 4000, busy)
    chosen = run(share, LAST_PROBE + 2 * BURST + 20, idle)
    assert chosen[-20:] == [THREADS] * 20


def test_the_first_call_of_a_probe_is_not_counted():
    # the first shared call after a pause wakes the threads (slow); the others are fast
    last = [1]

    def waking(chunks):
        cost = idle(chunks) + (20.0 if chunks == THREADS and last[0] == 1 else 0.0)
        last[0] = chunks
        return cost

    chosen = run(share_of(), 300, waking)
    assert chosen[-50:].count(THREADS) > 40


def test_small_calls_one_thread_and_a_fixed_split():
    share = share_of()
    assert [share.chunks(255) for _ in range(10)] == [1] * 10
    assert run(CoreShare(smallest=256, threads=lambda: 1), 10, idle) == [1] * 10
    assert run(share_of(always=SHARED), 10, busy) == [THREADS] * 10
    assert run(share_of(always=ONE), 10, idle) == [1] * 10
    assert probes([1, 2, 2, 1, 2], THREADS) == 2


SPIN_SCRIPT = """
import time
import numba
import numpy as np
from vehicles.jit import parallel_kernel


@parallel_kernel
def fill(out):
    for i in numba.prange(out.shape[0]):
        out[i] = i * 0.5


out = np.zeros(10_000)
fill(out)  # compile and start the threads
pause = 0.002  # seconds between calls, as between two kernels of a step
start, mine = time.process_time(), time.thread_time()
for _ in range(100):
    fill(out)
    time.sleep(pause)
others = (time.process_time() - start) - (time.thread_time() - mine)
print(others / (100 * pause))  # the workers' CPU time as a share of the pauses
"""


def workers_busy_share(tmp_path, **extra_env):
    """The worker threads' CPU time over the pauses between parallel calls, in a fresh process."""
    script = tmp_path / "spin.py"
    script.write_text(SPIN_SCRIPT)
    env = {k: v for k, v in os.environ.items() if k not in ("GOMP_SPINCOUNT", "OMP_WAIT_POLICY")}
    env.update(extra_env)
    env["NUMBA_NUM_THREADS"] = "2"
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "cache")
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, env=env, timeout=120
    )
    assert done.returncode == 0, done.stderr
    return float(done.stdout.split()[-1])


@pytest.mark.slow
def test_idle_worker_threads_sleep_instead_of_spinning(tmp_path):
    # GNU OpenMP's own default (GOMP_SPINCOUNT=300000) gives about 1: a core spinning
    assert workers_busy_share(tmp_path) < 0.3
