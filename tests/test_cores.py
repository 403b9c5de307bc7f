"""The choice between a kernel's one-chunk and shared splits follows measured call times."""

import itertools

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
