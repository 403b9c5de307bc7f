"""Property: any mutated level or network file is either loaded or refused with an InputError,
never anything else; and an accepted level runs a few steps with finite state.

Hypothesis draws the mutations (see benchmarks/fuzz.py for what they are); the number of
examples is bounded so the suite stays quick. ``python -m benchmarks.fuzz`` is the longer run.
"""

import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from benchmarks.fuzz import Chooser, check_sample, generate

EXAMPLES = 120  # files per run of the suite


@settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=True,  # the same files every run: CI never fails by luck
    database=None,  # nothing to replay: the examples are derived from the test itself
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
@given(st.data())
def test_a_mutated_file_is_loaded_or_refused_and_runs_finite(data):
    choose = Chooser(lambda n: data.draw(st.integers(0, n - 1)))
    sample = generate(choose)
    with tempfile.TemporaryDirectory() as folder:
        outcome = check_sample(sample, Path(folder))
    assert outcome in ("accepted", "refused"), outcome
