"""The campaign in the window: briefing and result cards with real events, the editor keeping
a level's rules, progress on the title screen, the sandbox's puzzle maker, and readability."""

import os

import numpy as np
import pygame
import pytest
from frontend_util import click, drag, frame, key, press

from vehicles.campaign.attempt import attempt
from vehicles.campaign.entries import load_campaign, par
from vehicles.campaign.progress import ProgressStore
from vehicles.frontend.app import App
from vehicles.frontend.cards import result_blocks
from vehicles.frontend.editor.diagram import diagram
from vehicles.frontend.screens.replay import ReplayScreen
from vehicles.frontend.screens.title import SANDBOX_LEVEL, TitleScreen
from vehicles.frontend.view import EFFECTOR_COLOUR, SENSOR_COLOUR
from vehicles.network.model import Connection, Network
from vehicles.replay.store import saved_replays
from vehicles.resources import CAMPAIGN_FILE
from vehicles.run.summary import Summary

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

FIRST = 0  # the campaign's first level: one eye wired to one motor, parts budget 2
FAST_FORWARD = 4  # presses of "+" (1x to 8x)
MAX_FRAMES = 2000
MIN_VEHICLE_PIXELS = 24  # the floor for a vehicle drawn at the fitted zoom


@pytest.fixture
def app(tmp_path, monkeypatch):
    monkeypatch.setenv("VEHICLES_DATA_DIR", str(tmp_path))
    application = App((1280, 720))
    application.progress = ProgressStore(tmp_path / "progress.json")
    yield application
    application.screen.close()
    application.stop_background()


def port(editor, name, side, k=0):
    box = {b.name: b for b in diagram(editor.ports(), editor.network())}[name]
    return editor.to_screen(*(box.output_at(k) if side == "out" else box.input_at(k)))


def run_until_decided(app, screen):
    """Run (Space, when stopped) at 8x until the result card shows; its score."""
    if screen.clock.paused:
        key(app, pygame.K_SPACE, " ")
    for _ in range(FAST_FORWARD):
        key(app, pygame.K_PLUS, "+")
    for _ in range(MAX_FRAMES):
        frame(app, seconds=1 / 30)
        if screen.loop.showing == "result":
            frame(app)
            return screen.loop.score
    raise AssertionError("the goal was never decided")


def wire_eye_to_motor(app, screen):
    """Press the briefing card's Wire button and drag the eye's output to the motor."""
    press(app, screen.loop.card.by_name["wire"])
    editor = screen.editor
    drag(app, port(editor, "eye", "out"), port(editor, "motor", "in"))
    return editor


def test_the_briefing_card_shows_the_levels_briefing_goal_and_rules(app):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    level = screen.puzzle.level
    assert screen.loop.showing == "briefing" and screen.loop.card.panel.alive()
    assert screen.clock.paused
    lines = screen.puzzle.rules_lines()
    assert f"Parts budget: {level.constraints.parts} (nodes plus connections)." in lines
    assert any(", ".join(level.constraints.node_types) in line for line in lines)
    assert f"within {level.goal.time_limit:g} s" in screen.puzzle.goal_line()
    key(app, pygame.K_SPACE, " ")  # Start
    assert screen.loop.card is None and not screen.clock.paused


def test_the_result_card_when_the_goal_is_met_matches_the_headless_run_and_is_kept(app):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    editor = wire_eye_to_motor(app, screen)
    network = screen.world.network_of("vehicle")
    assert [(c.source, c.target) for c in network.connections] == [("eye", "motor")]
    key(app, pygame.K_ESCAPE)  # close the editor
    assert screen.editor is None and editor is not None
    score = run_until_decided(app, screen)
    expected = attempt(screen.puzzle.level, network)  # the headless runner's score
    assert score.met and expected.met
    assert score.time_to_goal == pytest.approx(expected.time_to_goal)
    assert (score.parts, score.collisions) == (expected.parts, expected.collisions) == (1, 0)
    assert screen.clock.paused and screen.loop.card.panel.alive()
    assert screen.loop.card.by_name["next"].is_enabled
    progress = app.progress.load()[0].of(screen.puzzle.key)
    assert progress.solved and progress.best["time"].value == pytest.approx(score.time_to_goal)
    assert progress.best["parts"].solution == network
    # Watch again: this run in the replay player, then Back to the result as it was
    decided_at = screen.world.step_count
    press(app, screen.loop.card.by_name["watch"])
    player = app.screen
    assert isinstance(player, ReplayScreen) and player.playback.end == decided_at
    assert player.take.visible and player.scrub_rect().width > 0
    player.playback.build_index()  # what playing a while does, a few ms a frame
    player.seek_to = decided_at // 2  # the scrub bar seeks
    frame(app)
    assert player.playback.step == decided_at // 2
    press(app, player.back_button)
    assert app.screen is screen and screen.world.step_count == decided_at
    assert screen.loop.showing == "result" and screen.loop.card.panel.alive()
    assert len(app.progress.load()[0].of(screen.puzzle.key).attempts) == 1
    # Retry: from t = 0 with the player's network, the card gone
    press(app, screen.loop.card.by_name["retry"])
    assert screen.world.time == 0 and screen.loop.card is None
    assert screen.world.network_of("vehicle") == network
    # Next: the campaign's second level
    screen.loop.show("result")
    press(app, screen.loop.card.by_name["next"])
    assert app.screen is not screen and app.screen.puzzle.index == FIRST + 1


def test_the_result_card_when_time_runs_out_says_why_and_next_stays_shut(app):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    key(app, pygame.K_SPACE, " ")  # start with the empty network: the vehicle sits still
    score = run_until_decided(app, screen)
    limit = screen.puzzle.level.goal.time_limit
    assert not score.met
    assert score.reason == f"the time limit of {limit:g} s passed and vehicle did not reach light"
    assert score.decided_at == pytest.approx(limit, abs=screen.world.spec.time_step)
    assert screen.world.time == score.decided_at  # at 8x too, the world stops where decided
    par_score = Summary(
        "met", "reached light", 250, 5.0, 5.0, score.parts + 4, score.collisions + 1
    )
    said = [block.text for block in result_blocks("One eye", score, par_score, 6)]
    assert not any("under" in line or "over" in line for line in said)  # no verdict on par
    assert screen.world.goal_status.state == "failed"
    assert not screen.loop.card.by_name["next"].is_enabled
    progress = app.progress.load()[0].of(screen.puzzle.key)
    assert not progress.solved and len(progress.attempts) == 1


def test_the_editor_offers_only_allowed_node_types_and_refuses_going_over_budget(app):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    press(app, screen.loop.card.by_name["wire"])
    editor = screen.editor
    allowed = screen.puzzle.level.constraints.node_types
    assert set(editor.toolbar.palette.values()) == set(allowed)  # no button for a forbidden type
    before = editor.network()
    press(app, editor.toolbar.locked_button)
    assert editor.network() == before
    assert "allows these node types only: transfer" in editor.message.text
    budget = screen.puzzle.level.constraints.parts
    press(app, next(b for b, name in editor.toolbar.palette.items() if name == "transfer"))
    node = editor.network().nodes[0].id
    drag(app, port(editor, "eye", "out"), port(editor, node, "in"))
    assert len(editor.network().nodes) + len(editor.network().connections) == budget
    full = editor.network()
    drag(app, port(editor, node, "out"), port(editor, "motor", "in"))
    assert editor.network() == full
    assert f"over the level's budget of {budget}" in editor.message.text
    assert screen.world.network_of("vehicle") == full


def test_a_loaded_network_that_breaks_the_rules_is_refused(app, tmp_path):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    press(app, screen.loop.card.by_name["wire"])
    editor = screen.editor
    too_big = Network(
        connections=(Connection(source="eye", target="motor"),) * 3,
    )
    before = editor.network()
    editor._replace(too_big, editor.scope)
    assert editor.network() == before and "budget" in editor.message.text


def test_the_title_screen_lists_the_campaign_in_order_locked_open_and_solved(app):
    entries = load_campaign(CAMPAIGN_FILE)
    app.show_title()
    title = app.screen
    assert isinstance(title, TitleScreen)
    items = title.campaign.items
    assert len(items) == len(entries)
    for i, (item, entry) in enumerate(zip(items, entries, strict=True)):
        assert item.startswith(f"{i + 1:2d}.") and entry.level.name in item
    assert "[open]" in items[0] and all("[locked]" in item for item in items[1:])
    # a locked level does not open
    title.campaign.play_chosen(1)
    assert app.screen is title and "locked" in title.campaign.message.text
    # solve the first level headless and record it as the window does
    score = attempt(entries[0].level, entries[0].solution)
    app.progress.record(entries[0].key, score, entries[0].solution)
    app.show_title()
    items = app.screen.campaign.items
    assert "[solved]" in items[0] and f"best {score.time:.2f} s" in items[0]
    assert "[open]" in items[1] and "[locked]" in items[2]
    app.screen.campaign.play_chosen(1)
    assert app.screen.puzzle.index == 1


def test_a_docked_editor_leaves_the_world_in_view_and_a_see_through_one_shows_it(app):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    press(app, screen.loop.card.by_name["wire"])
    light = screen.world.by_name["light"]
    assert screen.editor.view_mode == "overlay"
    press(app, screen.editor.toolbar.view_button)
    assert screen.editor.view_mode == "translucent"
    frame(app)
    editor = screen.editor
    where = screen.camera.point_to_screen(light.position)
    offset = light.shape.circle * screen.camera.zoom  # on the region's outline
    pixel = (round(where[0] + offset - 2), round(where[1]))
    assert editor.area().collidepoint(pixel)
    seen = app.window.get_at(pixel)[:3]
    assert seen[0] > 60 and seen[1] > 60  # the yellow outline shows through the editor
    press(app, screen.editor.toolbar.view_button)
    editor = screen.editor
    assert editor.view_mode == "docked"
    view = pygame.Rect(screen.camera.viewport)
    assert not view.colliderect(editor.rect)
    assert view.contains(screen.view.world_rect())
    w, h = screen.world.spec.size
    corners = screen.camera.to_screen(np.array([[0.0, 0.0], [w, h]]))
    assert all(view.collidepoint(p) for p in corners.astype(int).tolist())
    key(app, pygame.K_ESCAPE)  # closing a docked editor gives the world the whole view back
    assert screen.editor is None and pygame.Rect(screen.camera.viewport).width > view.width


@pytest.mark.parametrize("index", range(len(load_campaign(CAMPAIGN_FILE))))
def test_every_campaign_vehicle_is_drawn_at_least_24_pixels_across(app, index):
    app.open_campaign(index)
    screen = app.screen
    screen.loop.answer("look")
    screen.view.options.trails = False
    screen.view.options.sensor_lines = screen.view.options.effector_lines = False
    frame(app)
    surface = app.window
    for obj in screen.world.moving:
        if obj.controller < 0 or obj.blueprint is None:
            continue
        colour = pygame.Color(obj.colour)[:3]
        cx, cy = (int(v) for v in screen.camera.point_to_screen(screen.world.pose(obj.name)[0]))
        reach = 2 * MIN_VEHICLE_PIXELS
        xs, ys = [], []
        for x in range(cx - reach, cx + reach):
            for y in range(cy - reach, cy + reach):
                if surface.get_clip().collidepoint(x, y) and surface.get_at((x, y))[:3] == colour:
                    xs.append(x)
                    ys.append(y)
        across = max(max(xs) - min(xs), max(ys) - min(ys)) + 1
        assert across >= MIN_VEHICLE_PIXELS, f"{obj.name} is {across} px across"


def test_the_sandbox_makes_a_puzzle_that_plays_like_a_shipped_one(app):
    app.open_level(SANDBOX_LEVEL, sandbox=True)
    screen = app.screen
    frame(app)
    assert screen.puzzle is None and "puzzle" in screen.control.tools
    press(app, screen.control.tools["vehicle"])
    click(app, screen.camera.point_to_screen((200, 300)))
    press(app, screen.control.tools["puzzle"])
    press(app, screen.maker.place)
    click(app, screen.camera.point_to_screen((700, 300)))
    maker = screen.maker
    assert "goal1" in [r.name for r in screen.world.level.regions]
    assert maker.region.selected_option[0] == "goal1"
    maker.parts.set_text("3")
    maker.time_limit.set_text("25")
    maker.types["love"].set_state(False)
    press(app, maker.play)
    assert app.screen is screen and maker.audit is not None  # audited before it is saved
    assert maker.audit.wait(60)
    frame(app)
    played = app.screen
    assert played is not screen and played.puzzle is not None
    level = played.puzzle.level
    assert level.goal.region == "goal1" and level.goal.time_limit == 25
    assert level.constraints.parts == 3 and "love" not in level.constraints.node_types
    assert played.loop.showing == "briefing" and not played.play.editable
    vehicle = next(o.name for o in played.world.objects if o.controller >= 0)
    assert played.world.network_of(vehicle) == Network()  # the player starts from nothing


def test_a_puzzle_the_level_loader_refuses_is_not_saved_and_says_why(app):
    app.open_level(SANDBOX_LEVEL, sandbox=True)
    screen = app.screen
    frame(app)
    press(app, screen.control.tools["puzzle"])
    maker = screen.maker
    maker.time_limit.set_text("soon")
    press(app, maker.save)
    assert "Refused" in maker.message.text and app.screen is screen


def test_a_sensor_the_level_does_not_let_the_player_move_stays_put_with_the_reason(app):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    screen.loop.answer("look")
    vehicle = screen.play.vehicle_to_wire()
    rules = screen.puzzle.level.constraints
    sensor = screen.world.by_name[vehicle].sensors[0]
    assert sensor.name not in rules.movable
    screen.select(vehicle)
    screen.panels.edit_part(vehicle, f"sensor:{sensor.name}", "position", "5, 3")
    assert screen.world.by_name[vehicle].sensors[0].position == sensor.position
    assert "may not be moved" in screen.inspector.message.text


def test_the_hint_shows_on_the_briefing_card_when_asked_for(app):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    assert screen.puzzle.level.hint and "hint" in screen.loop.card.by_name
    press(app, screen.loop.card.by_name["hint"])
    assert screen.loop.hinted and screen.loop.showing == "briefing"
    assert "hint" not in screen.loop.card.by_name  # asked once, the hint is on the card


def test_sensors_and_motors_are_drawn_distinct_where_the_glyph_puts_them(app):
    app.open_campaign(FIRST)
    screen = app.screen
    screen.loop.answer("look")
    frame(app)
    obj = screen.world.by_name[screen.play.vehicle_to_wire()]
    (x, y), heading = screen.world.pose(obj.name)
    assert heading == 0  # the first level's vehicle faces +x: body frame = world frame
    scale = screen.view.glyph_scale()[obj.body_index]
    assert scale > 1  # drawn larger than its physical size at this zoom
    seen = {}
    for kind, part, colour in (
        ("sensor", obj.sensors[0], SENSOR_COLOUR),
        ("motor", obj.effectors[0], EFFECTOR_COLOUR),
    ):
        local = np.array(part.position) * scale
        pixel = screen.camera.point_to_screen((x + local[0], y + local[1]))
        seen[kind] = app.window.get_at((round(pixel[0]), round(pixel[1])))[:3]
        assert seen[kind] == tuple(colour.tolist()), kind
    assert seen["sensor"] != seen["motor"]


def test_reset_from_the_control_panel_puts_the_result_card_away(app):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    key(app, pygame.K_SPACE, " ")
    run_until_decided(app, screen)
    press(app, screen.control.reset)
    assert screen.world.time == 0 and screen.loop.card is None


def test_a_campaign_level_opened_by_its_path_is_played_as_that_campaign_level(app):
    entry = load_campaign(CAMPAIGN_FILE)[FIRST]
    relative = os.path.relpath(entry.level_path)  # as typed: main.py play levels/campaign/...
    assert app.open_level(relative)
    screen = app.screen
    frame(app)
    assert screen.puzzle.index == FIRST and screen.puzzle.key == entry.key
    assert screen.puzzle.par() == par(entry)  # the result card shows par, not "no par"
    wire_eye_to_motor(app, screen)
    key(app, pygame.K_ESCAPE)
    score = run_until_decided(app, screen)
    assert score.met and screen.loop.card.by_name["next"].is_enabled
    progress = app.progress.load()[0].of(entry.key)  # kept as the campaign's own progress
    assert progress.solved and progress.best["time"].value == pytest.approx(score.time_to_goal)


def test_n_after_look_first_opens_the_editor_on_the_vehicle_to_wire(app):
    app.open_campaign(0)
    screen = app.screen
    screen.loop.answer("look")
    assert screen.view.selected is None
    key(app, pygame.K_n, "n")
    assert screen.editor is not None and screen.editor.vehicle == screen.play.vehicle_to_wire()


def test_ctrl_s_in_a_puzzle_says_it_is_not_saved_as_a_level(app):
    app.open_campaign(0)
    screen = app.screen
    screen.loop.answer("look")
    key(app, pygame.K_s, "\x13", pygame.KMOD_LCTRL)
    assert "not saved as a level" in screen.control.message.text


def test_taking_over_a_replay_of_a_campaign_level_plays_on_as_that_puzzle(app):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    wire_eye_to_motor(app, screen)
    key(app, pygame.K_n, "n")  # close the editor
    key(app, pygame.K_PERIOD, ".")
    key(app, pygame.K_F5)  # keep the run's replay, one step in
    [path] = saved_replays()
    app.open_replay(path)
    press(app, app.screen.take)
    taken = app.screen
    assert taken.puzzle is not None and taken.puzzle.key == screen.puzzle.key
    assert taken.loop.showing is None and taken.loop.card is None  # no briefing again
    assert not taken.play.editable  # the level's rules still hold
    assert run_until_decided(app, taken).met


def test_the_puzzle_maker_proposes_the_blueprint_of_the_worlds_first_vehicle(app):
    from tests.conftest import LEVELS

    app.open_level(LEVELS / "paper-attraction.toml", sandbox=True)  # wanderer, then followers
    screen = app.screen
    frame(app)
    press(app, screen.control.tools["puzzle"])
    assert screen.maker.blueprint.selected_option[0] == "wanderer"  # not "follower", first by name


def test_the_histogram_caption_names_only_the_marks_it_draws():
    from vehicles.frontend.cards import histogram_caption

    assert histogram_caption(1, True, True) == (
        "Your earlier time to goal (bars), this one (gold), par (green)"
    )
    assert "par" not in histogram_caption(3, True, False)  # no par, no green mark
    assert "3 earlier times" in histogram_caption(3, False, False)
    assert "par" not in histogram_caption(0, True, False)


def test_region_names_read_as_words_in_the_goal_and_the_result(app):
    avoid = next(i for i, e in enumerate(load_campaign(CAMPAIGN_FILE)) if "avoid" in e.key)
    app.open_campaign(avoid)
    puzzle = app.screen.puzzle
    assert puzzle.level.goal.region == "far_side"
    assert "must reach the far side" in puzzle.goal_line()
    score = Summary("met", "reached far_side", 450, 9.0, 9.0, 8, 0)
    said = [block.text for block in result_blocks("Avoid", score, None, None)]
    assert "Why: reached far side." in said


def test_the_restore_question_comes_before_the_briefing_card(app):
    app.open_campaign(FIRST)
    screen = app.screen
    frame(app)
    wire_eye_to_motor(app, screen)  # autosaved
    app.open_campaign(FIRST)
    again = app.screen
    frame(app)
    assert again.questions.restore_work is not None and not again.loop.card.panel.visible
    press(app, again.questions.restore_work.cancel_button)  # declined
    assert again.questions.restore_work is None and again.loop.card.panel.visible
