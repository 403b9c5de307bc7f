"""Input-output behaviour of every node type (paper 2.3)."""

import math

import numpy as np
import pytest

from tests.nodes_util import REAR_MOTORS, NodeUnderTest
from vehicles.network.nodes import NODE_TYPES
from vehicles.network.registry import NodeParamsError

LEFT = [math.cos(math.radians(40)), math.sin(math.radians(40))]  # body frame, ahead-left
RIGHT = [LEFT[0], -LEFT[1]]


def test_every_node_type_is_registered_with_a_description():
    assert set(NODE_TYPES) == {
        "transfer",
        "love",
        "hate",
        "avoid",
        "arbitrate",
        "and",
        "or",
        "not",
        "random",
        "history",
    }
    for node_type in NODE_TYPES.values():
        assert node_type.description.endswith(".")


def test_love_pushes_forward_and_turns_toward_the_stimulus():
    love = NodeUnderTest("love", push=REAR_MOTORS, forward_scale=1.0, revolute_scale=0.5)
    # stimulus ahead-left on both eyes: turn left, so the right motor pushes harder
    out = love.tick([[0.6, 0.4]], [[LEFT, LEFT]])
    assert out.tolist() == [[1.0, 1.5]]
    out = love.tick([[0.4, 0.6]], [[RIGHT, RIGHT]])
    assert out.tolist() == [[1.5, 1.0]]


def test_hate_turns_away():
    hate = NodeUnderTest("hate", push=REAR_MOTORS, forward_scale=1.0, revolute_scale=0.5)
    assert hate.tick([[0.6, 0.4]], [[LEFT, LEFT]]).tolist() == [[1.5, 1.0]]


def test_steering_follows_the_motor_layout_not_the_port_order():
    # Motors at the front, facing backward (they pull): forward push is negative per unit,
    # and the torques swap sides. The node must still drive forward and turn left.
    front = np.array([[-1.0, 7.0], [-1.0, -7.0]])
    love = NodeUnderTest("love", push=front, forward_scale=1.0, revolute_scale=0.5)
    out = love.tick([[0.5, 0.5]], [[LEFT, LEFT]])
    assert out.tolist() == [[-1.0 + 0.5, -1.0]]  # port 0 turns left here: it gets the extra


def test_love_ignores_stimuli_outside_its_range_and_is_silent_without_any():
    love = NodeUnderTest("love", push=REAR_MOTORS, range=[0.2, 0.8])
    assert love.tick([[0.9, 0.1]], [[LEFT, RIGHT]]).tolist() == [[0.0, 0.0]]
    assert love.tick([[0.0, 0.0]]).tolist() == [[0.0, 0.0]]


def test_angular_threshold_is_a_relay_with_hysteresis():
    love = NodeUnderTest(
        "love", push=REAR_MOTORS, forward_scale=0.0, revolute_scale=1.0, angular_threshold=20
    )

    def turn(bearing_deg):
        d = [math.cos(math.radians(bearing_deg)), math.sin(math.radians(bearing_deg))]
        out = love.tick([[1.0, 1.0]], [[d, d]])[0]
        return {(0.0, 1.0): "left", (1.0, 0.0): "right", (0.0, 0.0): "none"}[tuple(out)]

    assert turn(30) == "left"  # beyond the threshold
    assert turn(10) == "left"  # inside the band: keeps turning the same way
    assert turn(-10) == "left"  # still inside: overshoots to the other side (a zig-zag)
    assert turn(-30) == "right"
    assert turn(5) == "right"
    prompt = NodeUnderTest("love", push=REAR_MOTORS, forward_scale=0.0, revolute_scale=1.0)
    d = [math.cos(0.01), -math.sin(0.01)]
    assert prompt.tick([[1.0, 1.0]], [[d, d]]).tolist() == [[1.0, 0.0]]  # threshold 0: at once


def test_avoid_answers_like_hate_at_the_edge_of_its_range_and_grows_exponentially_nearer():
    avoid = NodeUnderTest(
        "avoid",
        push=REAR_MOTORS,
        range=[0, 100],
        revolute_scale=1.0,
        forward_scale=0.5,
        steepness=3.0,
    )
    # an obstacle ahead-left at distance d on the left sensor; the right sensor sees nothing
    distances = (150, 100, 99.999, 75, 50, 25, 0)
    turning, forward = [], []
    for d in distances:
        out = avoid.tick([[d, 200]], [[LEFT, [0, 0]]])[0]
        turning.append(out[0] - out[1])  # turning right: the left motor gets the extra push
        forward.append(out[1])  # the right motor gets only the forward part
    assert turning[:2] == [0.0, 0.0] and forward[:2] == [0.0, 0.0]  # at and beyond the range
    # just inside: the full scale factors, as hate gives anything in its range
    assert turning[2] == pytest.approx(1.0, abs=1e-3)
    assert forward[2] == pytest.approx(0.5, abs=1e-3)
    urgency = [math.exp(3 * (1 - d / 100)) for d in distances[2:]]
    assert turning[2:] == pytest.approx(urgency)
    assert forward[2:] == pytest.approx([0.5 * u for u in urgency])
    assert turning[-1] == pytest.approx(math.exp(3))  # at contact
    # exponential: equal steps nearer multiply the output by the same factor
    ratios = np.diff(np.log(turning[3:]))
    assert ratios == pytest.approx([0.75] * 3)


def test_arbitrate_lets_the_highest_active_group_through():
    arb = NodeUnderTest("arbitrate", groups=["avoid", "seek"], ports=2)
    # inputs: avoid0, avoid1, seek0, seek1
    assert arb.tick([[0, 0, 3, 4]]).tolist() == [[3, 4]]  # no avoidance: seek passes
    assert arb.tick([[2, 0, 3, 4]]).tolist() == [[2, 0]]  # avoidance switches seek off
    assert arb.tick([[0, 0, 0, 0]]).tolist() == [[0, 0]]
    leaky = NodeUnderTest("arbitrate", groups=["avoid", "seek"], ports=2, pass_through=0.5)
    assert leaky.tick([[2, 0, 3, 4]]).tolist() == [[3.5, 2.0]]
    reversed_ = NodeUnderTest(
        "arbitrate", groups=["avoid", "seek"], ports=2, priority=["seek", "avoid"]
    )
    assert reversed_.tick([[2, 0, 3, 4]]).tolist() == [[3, 4]]
    rows = arb.tick([[2, 0, 3, 4], [0, 0, 3, 4]])  # vehicles decide independently
    assert rows.tolist() == [[2, 0], [3, 4]]


def test_arbitrate_priorities_must_resolve():
    with pytest.raises(NodeParamsError, match="leaves out avoid"):
        NODE_TYPES["arbitrate"].parse({"groups": ["avoid", "seek"], "priority": ["seek"]})
    with pytest.raises(NodeParamsError, match="given twice"):
        NODE_TYPES["arbitrate"].parse({"groups": ["a", "a"]})


def test_logic_nodes_treat_zero_as_false_and_anything_else_as_true():
    rows = [[0, 0], [0, -0.3], [2.5, 0], [1e-9, -4]]
    assert NodeUnderTest("and").tick(rows)[:, 0].tolist() == [0, 0, 0, 1]
    assert NodeUnderTest("or", value=2.0).tick(rows)[:, 0].tolist() == [0, 2, 2, 2]
    assert NodeUnderTest("not").tick([[0], [0.1], [-3]])[:, 0].tolist() == [1, 0, 0]
    assert NodeUnderTest("and", inputs=3).tick([[1, 1, 1], [1, 0, 1]])[:, 0].tolist() == [1, 0]


def test_random_pulses_with_its_probability_magnitude_and_hold():
    never = NodeUnderTest("random", probability=0.0)
    assert all(never.tick(np.zeros((5, 0))).max() == 0 for _ in range(50))
    always = NodeUnderTest("random", probability=1.0, magnitude=3.0)
    assert always.tick(np.zeros((5, 0)))[:, 0].tolist() == [3.0] * 5
    some = NodeUnderTest("random", probability=0.2, hold=3, rng=np.random.default_rng(5))
    series = np.array([some.tick(np.zeros((200, 0)))[:, 0] for _ in range(300)])  # (ticks, V)
    on = series > 0
    for column in on.T:  # every run of pulses is a whole number of three-tick pulses
        edges = np.flatnonzero(np.diff(np.concatenate(([0], column.astype(int), [0]))))
        lengths = edges[1::2] - edges[::2]
        assert all(length % 3 == 0 for length in lengths[:-1])  # the last may be cut off
    # quiet for (1 - p) / p ticks on average, then on for 3: on 3p / (3p + 1 - p) of the time
    assert on.mean() == pytest.approx(0.6 / 1.4, abs=0.03)


def test_random_draws_repeat_with_the_seed():
    a = NodeUnderTest("random", probability=0.3, rng=np.random.default_rng(9))
    b = NodeUnderTest("random", probability=0.3, rng=np.random.default_rng(9))
    for _ in range(20):
        assert a.tick(np.zeros((10, 0))).tolist() == b.tick(np.zeros((10, 0))).tolist()


def test_history_habit_raises_and_accommodation_lowers_the_gain_within_bounds():
    habit = NodeUnderTest("history", mode="habit", rate=0.1, bounds=[0, 2])
    accommodation = NodeUnderTest("history", mode="accommodation", rate=0.1, bounds=[0.5, 2])
    up = [habit.tick([[1.0]])[0, 0] for _ in range(15)]
    down = [accommodation.tick([[1.0]])[0, 0] for _ in range(15)]
    assert up[:3] == pytest.approx([1.0, 1.1, 1.2])
    assert up[-1] == pytest.approx(2.0)  # held at the upper bound
    assert down[:3] == pytest.approx([1.0, 0.9, 0.8])
    assert down[-1] == pytest.approx(0.5)


def test_history_recovers_toward_its_initial_gain_without_input():
    node = NodeUnderTest("history", mode="accommodation", rate=0.5, recovery=0.5)
    node.tick([[1.0]])  # gain 1 -> 0.5
    node.tick([[0.0]])  # recovers half the way: 0.75
    assert node.tick([[1.0]])[0, 0] == pytest.approx(0.75)


def test_a_transfer_function_may_step_vertically_at_a_threshold():
    # 0 up to x = 1, then 5: the first point at x = 1 is the value just left of the step
    step = NodeUnderTest("transfer", points=[[0, 0], [1, 0], [1, 5], [2, 5]])
    inputs = [-1.0, 0.5, 1.0 - 1e-9, 1.0, 1.0 + 1e-9, 1.5, 3.0]
    out = step.tick([[x] for x in inputs])[:, 0]
    assert out.tolist() == [0.0, 0.0, 0.0, 5.0, 5.0, 5.0, 5.0]
    # a step between two slopes keeps both slopes either side of it
    ramp = NodeUnderTest("transfer", points=[[0, 0], [1, 1], [1, 3], [2, 4]])
    out = ramp.tick([[0.5], [0.999], [1.0], [1.5], [5.0]])[:, 0]
    assert out == pytest.approx([0.5, 0.999, 3.0, 3.5, 4.0])


def test_the_reference_loop_agrees_with_the_transfer_step():
    from benchmarks.reference import ReferenceEvaluator

    points = [[0, 0], [1, 0], [1, 5], [2, 7]]
    node = NodeUnderTest("transfer", points=points)
    reference = ReferenceEvaluator.__new__(ReferenceEvaluator)
    for x in (-1.0, 0.5, 1.0, 1.25, 2.0, 9.0):
        node_row = ("f", "transfer", node.params, None, None, None)
        expected = reference._node(node_row, [(x, (0, 0))], {}, {})
        assert node.tick([[x]])[0, 0] == pytest.approx(expected[0][0])
