"""The one parser of what a player types (vehicles.play.values), without pygame."""

import math
import subprocess
import sys

import pytest
from hypothesis import given
from hypothesis import strategies as st

from vehicles.network.nodes import NODE_TYPES
from vehicles.play.values import (
    example_for,
    optional_in,
    parse_number,
    parse_value,
    show_value,
)

ATOMS = st.one_of(
    st.booleans(),
    st.integers(),
    st.floats(allow_nan=False, allow_infinity=False),
    st.text(),
)
LISTS = st.recursive(
    ATOMS,
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.tuples(inner, inner)),
    max_leaves=12,
)
VALUES = st.one_of(st.none(), LISTS)  # None stands alone: an optional field left blank


def same(a, b):
    """Equal and of the same kinds all the way down (True is not 1, 1.0 is not 1)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, list | tuple):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float):
        return a == b and math.copysign(1, a) == math.copysign(1, b)  # -0.0 stays -0.0
    return a == b


@given(VALUES)
def test_every_value_shown_reads_back_as_itself(value):
    assert same(parse_value(show_value(value), value), value)


@given(VALUES)
def test_a_value_shown_applies_unchanged_when_applied_again(value):
    once = parse_value(show_value(value), value)
    assert same(parse_value(show_value(once), once), value)


def test_arbitrate_s_names_are_read_as_names_bare_or_quoted():
    groups = ["avoid", "seek"]
    assert show_value(groups) == "[avoid, seek]"
    for text in ("[avoid, seek]", "avoid, seek", '["avoid", "seek"]', "  [ avoid ,seek ]  "):
        assert parse_value(text, groups) == groups
    assert parse_value("flee, avoid, seek", groups) == ["flee", "avoid", "seek"]


def test_a_blank_optional_field_is_none_and_a_blank_required_one_is_refused():
    assert parse_value("", None) is None
    assert parse_value("  ", ["avoid", "seek"], optional=True) is None
    with pytest.raises(ValueError, match="a value is needed"):
        parse_value("", 0.5)


def test_a_field_that_is_none_now_reads_the_kind_its_schema_names():
    schema = NODE_TYPES["arbitrate"].Params.model_json_schema()["properties"]["priority"]
    assert optional_in(schema) and example_for(schema) == [""]
    typed = parse_value("seek, avoid", None, optional=True, example=example_for(schema))
    assert typed == ["seek", "avoid"]
    pair = {"anyOf": [{"type": "array", "prefixItems": [{"type": "number"}] * 2}, {"type": "null"}]}
    assert parse_value("1, 0", None, example=example_for(pair)) == [1.0, 0.0]


def test_numbers_are_read_as_the_kind_shown():
    assert parse_value("3", 1.0) == 3.0 and isinstance(parse_value("3", 1.0), float)
    assert parse_value("3", 1) == 3 and isinstance(parse_value("3", 1), int)
    assert parse_value("[[0, 0], [150, 1]]", [[0.0, 0.0]]) == [[0.0, 0.0], [150.0, 1.0]]
    assert parse_value("[0, 0], [1, 1]", [[0.0, 0.0]]) == [[0.0, 0.0], [1.0, 1.0]]
    assert parse_value("[0, 0]", [[0.0, 0.0], [1.0, 1.0]]) == [[0.0, 0.0]]  # one point
    assert parse_value("True", False) is True


def test_a_field_with_no_kind_reads_the_text_s_own_kind():
    assert parse_value("2", None) == 2 and parse_value("2.5", None) == 2.5
    assert parse_value("false", None) is False
    assert parse_value("[1, a]", None) == [1, "a"]
    assert parse_value("nearest", None) == "nearest"


@pytest.mark.parametrize(
    ("text", "current", "reason"),
    [
        ("[avoid", ["a"], "has a [ without its ]"),
        ("avoid]", ["a"], "has a ] without its ["),
        ("1,,2", [1.0], "has a value missing"),
        ("abc", 1.0, "'abc' is not a number"),
        ("2.5", 1, "'2.5' is not a whole number"),
        ("maybe", True, "'maybe' is not true or false"),
        ("[a] b", ["a"], "needs a comma before 'b'"),
        ('"open', "text", "has a quote without its end"),
        ("1, [2]", [1.0], "'[2]' is a list; one value is needed here"),
        ("7", [[0.0, 0.0]], "'7' is not a list like [0, 0]"),
    ],
)
def test_a_bad_value_is_refused_with_a_reason(text, current, reason):
    with pytest.raises(ValueError, match=reason.replace("[", r"\[").replace("]", r"\]")):
        parse_value(text, current)


def test_parse_number_keeps_its_bounds():
    assert parse_number("0.5", 0, 1) == 0.5
    assert parse_number("4", 1, 64, whole=True) == 4
    for text, reason in (("inf", "finite"), ("2", "above 1"), ("-1", "below 0"), ("x", "not a")):
        with pytest.raises(ValueError, match=reason):
            parse_number(text, 0, 1)


def test_the_values_module_imports_no_pygame():
    code = "import sys, vehicles.play.values; print('pygame' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_widgets_keep_no_parser_of_their_own():
    from vehicles.frontend import widgets

    assert not hasattr(widgets, "parse_number")
