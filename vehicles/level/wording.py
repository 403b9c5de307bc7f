"""How a level's rules are said to the player: counts, wires and bounds in words."""

from __future__ import annotations

from vehicles.level.schema import CountRule, WireRules
from vehicles.network.model import Connection


def count(number: int, noun: str) -> str:
    """``3 parts``, ``1 part``."""
    return f"{number} {noun}" if number == 1 else f"{number} {noun}s"


def wire_text(wire: Connection) -> str:
    """A wire as the player reads it: ``love.out0 -> left_motor``, with its scale and offset
    when they are not those of a plain wire (``eye -> motor (scale 0, offset 1)``)."""
    text = f"{wire.source} -> {wire.target}"
    extras = []
    if wire.scale != 1:
        extras.append(f"scale {wire.scale:g}")
    if wire.offset != 0:
        extras.append(f"offset {wire.offset:g}")
    return f"{text} ({', '.join(extras)})" if extras else text


def bounds_text(bounds: tuple[float, float]) -> str:
    """``1`` for fixed bounds, else ``between 0.5 and 2``."""
    low, high = bounds
    return f"{low:g}" if low == high else f"between {low:g} and {high:g}"


def count_rule_text(node_type: str, rule: CountRule) -> str:
    """A count rule: ``exactly 2 history``, ``at least 1 random``, ``at most 1 love``, ``1 to
    3 random``, ``no hate``."""
    low, high = rule.at_least, rule.at_most
    if high == 0:
        return f"no {node_type}"
    if high == low:
        return f"exactly {low} {node_type}"
    if high is None:
        return f"at least {low} {node_type}" if low else f"any number of {node_type}"
    if low == 0:
        return f"at most {high} {node_type}"
    return f"{low} to {high} {node_type}"


def wire_rules_text(wires: WireRules) -> str:
    """Wire bounds: ``scale 1 and offset between 0 and 0.5`` (empty when none is bounded)."""
    bounds = [
        f"{field} {bounds_text(b)}"
        for field, b in (("scale", wires.scale), ("offset", wires.offset))
        if b is not None
    ]
    return " and ".join(bounds)
