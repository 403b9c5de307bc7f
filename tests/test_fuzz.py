"""Property: any mutated level, network, replay or command file is either loaded or refused with
an InputError, never anything else; an accepted level runs a few steps with finite state, an
accepted replay plays with finite state, and an accepted command file applies (each command
applied or refused with a reason in the player's words).

Hypothesis draws the mutations (see benchmarks/mutations.py for what they are); the number of
examples is bounded so the suite stays quick. ``python -m benchmarks.fuzz`` (with ``--kind
replay`` or ``--kind commands``) is the longer run.
"""

import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from benchmarks import fuzz_runs
from benchmarks.fuzz import Chooser, check_sample, generate

EXAMPLES = 120  # level and network files per run of the suite
RUN_EXAMPLES = 40  # replays, and command files, per run of the suite
FUZZ = {
    "deadline": None,
    "derandomize": True,  # the same files every run: CI never fails by luck
    "database": None,  # nothing to replay: the examples are derived from the test itself
    "suppress_health_check": [HealthCheck.too_slow, HealthCheck.data_too_large],
}


def _chooser(data) -> Chooser:
    return Chooser(lambda n: data.draw(st.integers(0, n - 1)))


@pytest.mark.slow
@settings(max_examples=EXAMPLES, **FUZZ)
@given(st.data())
def test_a_mutated_file_is_loaded_or_refused_and_runs_finite(data):
    sample = generate(_chooser(data))
    with tempfile.TemporaryDirectory() as folder:
        outcome = check_sample(sample, Path(folder))
    assert outcome in ("accepted", "refused"), outcome


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["replay", "commands"])
@settings(max_examples=RUN_EXAMPLES, **FUZZ)
@given(data=st.data())
def test_a_mutated_replay_or_command_file_is_read_or_refused_in_one_plain_line(kind, data):
    sample = fuzz_runs.generate(kind, _chooser(data))
    with tempfile.TemporaryDirectory() as folder:
        outcome = fuzz_runs.check(sample, Path(folder))
    assert outcome in ("accepted", "refused"), outcome
