"""Every parameter of every node type, wire, sensor kind and effector kind is set in the
network editor's panel with its real widgets (entries, Apply), read back as the panel shows it,
and that text applies again unchanged."""

import pygame
import pytest
import tomli_w
from frontend_util import frame, key, press, type_into

from vehicles.frontend.app import App
from vehicles.frontend.editor.diagram import diagram
from vehicles.level.schema import EffectorSpec, QualityFilter, SensorSpec
from vehicles.network.nodes import NODE_TYPES
from vehicles.play.params import NOT_FOR_KIND, PART_FIXED
from vehicles.play.values import parse_value, show_value

pytestmark = pytest.mark.slow  # a window, processes or big searches: not in the fast subset

SENSORS = [
    {"name": "eye_distance", "kind": "distance", "position": [9, 5], "range": [0, 200]},
    {
        "name": "eye_proximity",
        "kind": "proximity",
        "position": [9, -5],
        "range": [0, 80],
        "scale": [20, 0],
    },
    {
        "name": "eye_quality",
        "kind": "quality",
        "position": [9, 0],
        "range": [0, 400],
        "filter": {"colour": "#30d050", "tolerance": 0.2},
    },
]
EFFECTORS = [
    {"name": "motor", "position": [-8, 7]},
    {"name": "lamp", "kind": "colour", "colours": ["#202020", "#ffff00"]},
]
LEVEL = {
    "format": "vehicles-level",
    "version": 1,
    "world": {"size": [800, 600]},
    "blueprints": {
        "probe": {"shape": {"circle": 10}, "sensors": SENSORS, "effectors": EFFECTORS},
    },
    "vehicles": [{"name": "probe", "blueprint": "probe", "position": [400, 300]}],
}

#: What the player types, step by step (each step applied at once), for every parameter.
NODE_STEPS = {
    "transfer": [{"points": "[[0, 0], [0.5, 0.25], [1, 1]]"}],
    "love": [
        {"ports": "3"},
        {"range": "[0.1, 100]"},
        {"forward_scale": "0.5"},
        {"revolute_scale": "0.75"},
        {"angular_threshold": "7.5"},
    ],
    "avoid": [
        {"ports": "1"},
        {"range": "[0, 80]"},
        {"forward_scale": "0.25"},
        {"revolute_scale": "1.5"},
        {"angular_threshold": "4"},
        {"steepness": "2.5"},
    ],
    "arbitrate": [
        {"pass_through": "0.2"},
        {"groups": "[flee, seek]"},
        {"priority": "seek, flee"},
        {"ports": "3"},
        {"priority": ""},  # cleared: the order of the groups again
        {"groups": '["avoid", "seek", "wander"]'},
    ],
    "and": [{"value": "2.5"}, {"inputs": "3"}],
    "or": [{"value": "-1"}, {"inputs": "4"}],
    "not": [{"value": "0.5"}],
    "random": [{"probability": "0.2"}, {"magnitude": "2"}, {"hold": "5"}],
    "history": [
        {"mode": "habit"},
        {"rate": "0.05"},
        {"recovery": "0.1"},
        {"initial": "2"},
        {"bounds": "[0.5, 3]"},
    ],
}
NODE_STEPS["hate"] = NODE_STEPS["love"]
PART_STEPS = {
    "eye_distance": [
        {"position": "[8, 4]"},
        {"orientation": "20"},
        {"range": "[5, 150]"},
        {"angle": "45"},
        {"scale": "[2, 0.5]"},
        {"mode": "average"},
        {"scale": ""},
    ],
    "eye_proximity": [
        {"position": "[8, -4]"},
        {"orientation": "-20"},
        {"range": "[0, 60]"},
        {"angle": "90"},
        {"scale": "[10, 1]"},
        {"falloff": "0.5"},
        {"mode": "average"},
    ],
    "eye_quality": [
        {"position": "[10, 0]"},
        {"orientation": "5"},
        {"range": "[0, 300]"},
        {"angle": "120"},
        {"scale": "[1, 0.25]"},
        {"falloff": "0.25"},
        {"mode": "average"},
        {"filter.colour": "#ff0000"},
        {"filter.value": "0.5"},
        {"filter.tolerance": "0.4"},
        {"filter.colour": "", "filter.tag": "food"},  # a tag instead of a colour
    ],
    "motor": [
        {"position": "[-8, 6]"},
        {"direction": "10"},
        {"gain": "2"},
        {"limit": "500"},
    ],
    "lamp": [
        {"position": "[0, 1]"},
        {"direction": "90"},
        {"gain": "3"},
        {"limit": "20"},
        {"colours": "[#ff0000, #00ff00]"},
    ],
}
PART_KINDS = {s["name"]: s.get("kind", "motor") for s in SENSORS + EFFECTORS}


@pytest.fixture
def editor_app(tmp_path):
    path = tmp_path / "probe.toml"
    path.write_text(tomli_w.dumps(LEVEL))
    app = App((1280, 720))
    app.open_level(path)
    frame(app)
    screen = app.screen
    screen.open_editor("probe")
    assert screen.editor is not None
    yield app, screen.editor
    app.screen.close()
    pygame.quit()


def select(app, editor, name):
    box = {b.name: b for b in diagram(editor.ports(), editor.network())}[name]
    rect = editor.view.box_rect(box)
    press_at = (rect.x + rect.width // 3, rect.y + rect.height // 2)
    frame(app, pygame.event.Event(pygame.MOUSEMOTION, pos=press_at, rel=(0, 0), buttons=(0, 0, 0)))
    frame(
        app,
        pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=press_at, button=1),
        pygame.event.Event(pygame.MOUSEBUTTONUP, pos=press_at, button=1),
    )
    assert editor.selection.names == {name}


def shown(editor):
    """The panel's fields and what each shows, by name."""
    return {f.name: f for f in editor.fields.fields}, editor.fields.texts()


def apply_step(app, editor, step, read):
    """Type a step's values in the panel and apply them; then the panel shows what was set,
    and that, applied again, changes nothing. ``read``: the value now, by field."""
    fields, _ = shown(editor)
    expected = {name: fields[name].read(text) for name, text in step.items()}
    if len(step) == 1:
        ((name, text),) = step.items()
        type_into(app, editor.fields.entries[name], text)  # Enter applies
    else:
        for name, text in step.items():
            editor.fields.entries[name].set_text(text)
        press(app, editor.fields.apply_button)
    assert "Refused" not in editor.message.text, (step, editor.message.text)
    after, texts = shown(editor)
    for name, value in expected.items():
        assert read(name) == value, (name, read(name), value)
        assert texts[name] == show_value(value) == after[name].text
        assert parse_value(texts[name], after[name].value, optional=after[name].optional) == value
    before = {name: read(name) for name in after}
    press(app, editor.fields.apply_button)  # the text shown, applied again
    assert "Nothing changed" in editor.message.text, editor.message.text
    assert {name: read(name) for name in after} == before


def test_every_node_type_has_steps_for_every_parameter():
    for name, node_type in NODE_TYPES.items():
        touched = {field for step in NODE_STEPS[name] for field in step}
        assert touched == set(node_type.Params.model_fields), name


@pytest.mark.parametrize("node_type", list(NODE_TYPES))
def test_every_parameter_of_every_node_type_is_set_in_the_editor(editor_app, node_type):
    app, editor = editor_app
    press(app, next(b for b, t in editor.toolbar.palette.items() if t == node_type))
    (node,) = [n.id for n in editor.network().nodes]
    select(app, editor, node)
    assert set(shown(editor)[0]) == set(NODE_TYPES[node_type].Params.model_fields)

    def read(field):
        params = NODE_TYPES[node_type].parse(editor.network().node(node).params)
        return params.model_dump(mode="json")[field]

    for step in NODE_STEPS[node_type]:
        apply_step(app, editor, step, read)


def test_every_part_kind_has_steps_for_every_field():
    for name, kind in PART_KINDS.items():
        model = SensorSpec if name.startswith("eye") else EffectorSpec
        fields = set(model.model_fields) - set(PART_FIXED) - set(NOT_FOR_KIND.get(kind, ()))
        if kind == "quality":
            fields |= {f"filter.{k}" for k in QualityFilter.model_fields}
        touched = {field for step in PART_STEPS[name] for field in step}
        assert touched == fields, name


@pytest.mark.parametrize("part", list(PART_STEPS))
def test_every_parameter_of_every_sensor_and_effector_kind_is_set_in_the_editor(editor_app, part):
    app, editor = editor_app
    select(app, editor, part)
    steps = PART_STEPS[part]
    assert set(shown(editor)[0]) == {field for step in steps for field in step}
    world = app.screen.world

    def read(field):
        obj = world.by_name["probe"]
        spec = next(p for p in (*obj.sensors, *obj.effectors) if p.name == part)
        data = spec.model_dump(mode="json")
        table, _, key = field.partition(".")
        return data[table][key] if key else data[field]

    for step in steps:
        apply_step(app, editor, step, read)
    key(app, pygame.K_z, "z", mod=pygame.KMOD_CTRL)  # each change is undone like any other
    assert "Undone" in editor.message.text


def test_every_parameter_of_a_wire_is_set_in_the_editor(editor_app):
    app, editor = editor_app
    press(app, next(b for b, t in editor.toolbar.palette.items() if t == "transfer"))
    from vehicles.network.edits import Connect

    assert editor.apply(Connect("eye_distance", "transfer1"))
    a, b = (editor.to_screen(*p) for p in wire_points(editor))
    middle = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
    pos = (int(middle[0]), int(middle[1]))
    frame(app, pygame.event.Event(pygame.MOUSEMOTION, pos=pos, rel=(0, 0), buttons=(0, 0, 0)))
    frame(
        app,
        pygame.event.Event(pygame.MOUSEBUTTONDOWN, pos=pos, button=1),
        pygame.event.Event(pygame.MOUSEBUTTONUP, pos=pos, button=1),
    )
    assert editor.selection.wire == 0

    def read(field):
        return getattr(editor.network().connections[0], field)

    for step in ({"scale": "2.5"}, {"offset": "-0.5"}, {"scale": "1e-3", "offset": "4"}):
        fields, _ = shown(editor)
        expected = {name: fields[name].read(text) for name, text in step.items()}
        for name, text in step.items():
            editor.fields.entries[name].set_text(text)
        press(app, editor.fields.apply_button)
        assert "Wire set" in editor.message.text
        texts = editor.fields.texts()
        for name, value in expected.items():
            assert read(name) == value and texts[name] == show_value(value)
        before = editor.network()
        press(app, editor.fields.apply_button)
        assert editor.network() == before


def wire_points(editor):
    from vehicles.frontend.editor.geometry import wire_ends

    boxes = {b.name: b for b in diagram(editor.ports(), editor.network())}
    return wire_ends(editor.network().connections[0], boxes)
