"""Random wire scales and offsets (a wire carries ``scale * value + offset``, paper 2.3).

Most wires are plain (scale 1, offset 0); some are negated, scaled, biased, or constants
(scale 0 and an offset: the loophole that drives a motor blind). Every draw is clipped to the
bounds the level's rules set on new wires (:attr:`SearchSpace.wires`).
"""

from __future__ import annotations

import numpy as np

#: Kinds of wire and their chances (summing to 1).
WIRE_KINDS = ("plain", "negated", "scaled", "biased", "constant")
WIRE_CHANCES = (0.5, 0.15, 0.2, 0.07, 0.08)
SCALE_SPAN = (-3.0, 3.0)  # a scaled or biased wire's scale
OFFSET_SPAN = (-1.0, 1.0)  # a biased wire's offset
CONSTANT_SPAN = (0.2, 1.5)  # a constant wire's offset
NUDGE_SIGMA = 0.5  # a retuned wire's scale is multiplied by exp(N(0, sigma))
DIGITS = 3  # decimals kept, so a written network file reads cleanly


def random_wire(
    rng: np.random.Generator, bounds: tuple[tuple[float, float], tuple[float, float]]
) -> tuple[float, float]:
    """``(scale, offset)`` of a new wire, within ``bounds`` (scale span, offset span)."""
    kind = WIRE_KINDS[int(rng.choice(len(WIRE_KINDS), p=WIRE_CHANCES))]
    if kind == "plain":
        scale, offset = 1.0, 0.0
    elif kind == "negated":
        scale, offset = -1.0, 0.0
    elif kind == "scaled":
        scale, offset = float(rng.uniform(*SCALE_SPAN)), 0.0
    elif kind == "biased":
        scale, offset = float(rng.uniform(*SCALE_SPAN)), float(rng.uniform(*OFFSET_SPAN))
    else:
        scale, offset = 0.0, float(rng.uniform(*CONSTANT_SPAN))
    return within(scale, offset, bounds)


def nudged_wire(
    scale: float,
    offset: float,
    rng: np.random.Generator,
    bounds: tuple[tuple[float, float], tuple[float, float]],
) -> tuple[float, float]:
    """A retuned wire: its scale multiplied by a log-normal factor, its offset nudged."""
    factor = float(np.exp(rng.normal(0.0, NUDGE_SIGMA)))
    shift = float(rng.normal(0.0, NUDGE_SIGMA)) * 0.1 if offset else 0.0
    return within(scale * factor, offset + shift, bounds)


def within(
    scale: float, offset: float, bounds: tuple[tuple[float, float], tuple[float, float]]
) -> tuple[float, float]:
    (s_low, s_high), (o_low, o_high) = bounds
    scale = min(max(round(scale, DIGITS), s_low), s_high)
    offset = min(max(round(offset, DIGITS), o_low), o_high)
    return scale, offset
