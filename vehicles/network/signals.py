"""The finite-state rule: every signal in a network stays within :data:`SIGNAL_LIMIT`.

Feedback is allowed (a history node wired to itself with scale 2 doubles its value every tick),
so without a bound a valid network could grow a signal without end, reach infinity, and then
poison everything it is wired to (``0 x inf`` is NaN). The evaluator therefore clamps, every
pulse:

- each sensor value as it enters the network,
- each node input (the sum of its wires, ``scale * value + offset``),
- each node output,
- each effector's summed input,

to ``[-SIGNAL_LIMIT, SIGNAL_LIMIT]``, and a NaN (which only a node's own arithmetic on extreme
but finite values could make) becomes 0. File numbers are at most ``1e9`` in size
(:mod:`vehicles.reading`) and a network has at most 2,048 wires, so a sum of clamped signals
times scales is always finite before it is clamped again. Signals of ordinary networks are far
inside the bound, which therefore never changes their behaviour. The network kernel applies the
rule (:func:`vehicles.network.kernels.bound`); :func:`bounded_value` is the same for plain
Python code.
"""

from __future__ import annotations

SIGNAL_LIMIT = 1e6  # the largest size of any node input, node output or effector input


def bounded_value(value: float) -> float:
    """One value by the rule (for plain-float code such as the reference loop; the network
    kernel applies the same rule, :func:`vehicles.network.kernels.bound`)."""
    if value != value:  # NaN
        return 0.0
    return min(SIGNAL_LIMIT, max(-SIGNAL_LIMIT, value))
