"""The campaign: every level is a real puzzle, par comes from running its reference solution,
and solutions are checked against the level's rules headless."""

import io
import re
import subprocess
import sys

import pytest
from rich.console import Console

from tests.conftest import DATA, LEVELS, ROOT
from vehicles.campaign.attempt import attempt
from vehicles.campaign.entries import best_of, load_campaign, par, scores
from vehicles.campaign.report import report_campaign
from vehicles.errors import InputError
from vehicles.level.constraints import parts_used, wired_blueprint
from vehicles.level.io import load_level
from vehicles.level.solution import apply_solution, load_solution, starting_network
from vehicles.level.tuning import unnamed_changes
from vehicles.resources import CAMPAIGN_FILE, shipped_levels
from vehicles.run.service import steps_for
from vehicles.run.summary import Summary
from vehicles.world import World

ENTRIES = load_campaign(CAMPAIGN_FILE)
KEYS = [e.key for e in ENTRIES]
AVOID_LEVEL = LEVELS / "campaign" / "05-avoid.toml"
PAR_CAMPAIGN = DATA / "campaign" / "par" / "campaign.toml"


@pytest.fixture(scope="module")
def pars() -> dict[str, Summary]:
    return {e.key: par(e) for e in ENTRIES}


def test_the_campaign_has_at_least_twelve_puzzles_each_with_its_words_and_rules():
    assert len(ENTRIES) >= 12
    assert len(set(KEYS)) == len(KEYS)
    for entry in ENTRIES:
        level = entry.level
        assert level.name and len(level.briefing.split(".")) >= 3, entry.key
        assert level.goal is not None and level.goal.time_limit is not None
        assert level.constraints is not None and wired_blueprint(level) is not None
    assert CAMPAIGN_FILE not in shipped_levels()  # the title screen's list holds levels only


@pytest.mark.parametrize("index", range(len(ENTRIES)), ids=KEYS)
def test_the_reference_solution_meets_the_goal_within_the_rules(index, pars):
    entry = ENTRIES[index]
    score = attempt(entry.level, entry.solution)
    goal, rules = entry.level.goal, entry.level.constraints
    assert score.met, score.line()
    assert score.time_to_goal < goal.time_limit
    assert score.parts == parts_used(entry.solution) <= rules.parts
    best = pars[entry.key]  # par is never worse than the reference
    assert best.decision_time <= score.decision_time and best.parts <= score.parts
    if not goal.allow_collisions:
        assert score.collisions == 0
    if goal.max_collisions is not None:
        assert score.collisions <= goal.max_collisions


@pytest.mark.parametrize("index", range(len(ENTRIES)), ids=KEYS)
def test_every_value_the_reference_tunes_is_named_in_the_briefing_or_hint(index):
    """Solvable from the screen: what the reference sets away from the starting network and
    the defaults, the level's words name (or the default works, and the reference keeps it)."""
    entry = ENTRIES[index]
    unnamed = unnamed_changes(entry.level, entry.solution)
    assert [c.line() for c in unnamed] == []


@pytest.mark.parametrize("index", range(len(ENTRIES)), ids=KEYS)
def test_the_starting_network_alone_does_not_meet_the_goal(index):
    entry = ENTRIES[index]
    score = attempt(entry.level, starting_network(entry.level))
    assert not score.met, score.line()
    assert score.reason


@pytest.mark.parametrize("index", range(len(ENTRIES)), ids=KEYS)
def test_every_known_solution_meets_the_goal_within_the_rules(index):
    """A known solution sets par where it beats the reference: it must be a real one."""
    entry = ENTRIES[index]
    for path, network in entry.known:
        score = attempt(entry.level, network)
        assert score.met, f"{path.name}: {score.line()}"
        assert score.parts == parts_used(network) <= entry.level.constraints.parts


def test_par_is_the_best_time_and_the_fewest_parts_of_every_known_solution():
    """The reference (one wire, 1 part) is slower than the known constant push (2 parts):
    par takes the time of one and the parts of the other."""
    (entry,) = load_campaign(PAR_CAMPAIGN)
    reference = attempt(entry.level, entry.solution)
    ((fast_path, fast_network),) = entry.known
    fast = attempt(entry.level, fast_network)
    assert fast_path.name == "fast.toml"
    assert reference.met and fast.met
    assert fast.decision_time < reference.decision_time and fast.parts > reference.parts
    best = par(entry)
    assert best.met
    assert best.decision_time == fast.decision_time and best.time_to_goal == fast.time_to_goal
    assert best.parts == reference.parts == 1
    assert best.collisions == min(fast.collisions, reference.collisions)
    assert [s for _, s in scores(entry)] == [reference, fast]
    assert best_of([reference]) == reference  # no known solution: par is the reference's run


def test_par_ignores_a_known_solution_that_misses_the_goal():
    fast = attempt(ENTRIES[0].level, ENTRIES[0].solution)
    missed = Summary(goal="failed", reason="crashed", steps=3, time=0.06, decided_at=0.06, parts=0)
    assert best_of([fast, missed]) == fast
    assert best_of([missed]) == missed  # none met: the reference's own run


def test_the_campaign_table_says_where_par_comes_from():
    out = io.StringIO()
    status = report_campaign(PAR_CAMPAIGN, Console(file=out, width=240), audit_tries=0)
    assert status == 0
    row = next(r for r in out.getvalue().splitlines() if " 01-one-eye " in r)
    fast = attempt(ENTRIES[0].level, load_campaign(PAR_CAMPAIGN)[0].known[0][1])
    assert f" {fast.decision_time:.2f} " in row and " 1 " in row
    assert "time fast, parts reference" in row and "meets the goal" in row


def test_par_is_what_the_world_and_its_goal_monitor_measure(pars):
    """The par is not typed anywhere: stepping the world by hand with the fastest known
    solution gives its time and collisions, and its parts are the fewest of a known solution."""
    for entry in ENTRIES[:3]:
        score = pars[entry.key]
        runs = [(network, attempt(entry.level, network)) for _, network in entry.solutions()]
        fastest = next(n for n, s in runs if s.decision_time == score.decision_time)
        world = World(apply_solution(entry.level, fastest))
        for _ in range(steps_for(world, None)):
            world.step()
            if world.goal_status.state != "running":
                break
        status = world.goal_status
        assert status.state == "met"
        assert status.time == score.time_to_goal
        assert status.collisions >= score.collisions
        assert score.parts == min(parts_used(n) for n, s in runs if s.met)
        assert score == par(entry)  # and it repeats bit for bit


def test_the_campaign_command_prints_every_par_it_measured(pars):
    out = io.StringIO()
    status = report_campaign(CAMPAIGN_FILE, Console(file=out, width=200), audit_tries=0)
    text = out.getvalue()
    assert status == 0
    for entry in ENTRIES:
        stem = entry.level_path.stem
        line = next(row for row in text.splitlines() if f" {stem} " in row)
        assert f"{pars[entry.key].decision_time:.2f}" in line and "meets the goal" in line
        assert " ".join(entry.level.description.split()[:3]) in line  # the idea it teaches
    assert f"{len(ENTRIES)} of {len(ENTRIES)} reference solutions meet their goal" in text


def test_the_campaign_table_gives_each_level_its_audit_beside_its_par():
    out = io.StringIO()
    campaign = DATA / "campaign" / "two_levels.toml"
    status = report_campaign(campaign, Console(file=out, width=240), audit_tries=3, workers=1)
    text = out.getvalue()
    assert status == 0
    header = next(row for row in text.splitlines() if "ablations met" in row)
    assert "audit" in header and "blind" in header and "robust" in header
    inhibition = next(row for row in text.splitlines() if " 03-inhibition " in row)
    assert re.search(r" \d+\.\d% .* \d+\.\d% .* 0/4 .* \d+/10 ", inhibition), inhibition
    one_eye = next(row for row in text.splitlines() if " 01-one-eye " in row)
    assert " 0/0 " in one_eye  # it teaches nothing to take away
    assert "audit: 3 tries per level, seed 0" in text


def test_every_shipped_campaign_level_names_what_it_teaches_from_level_3_on():
    for entry in ENTRIES[2:]:
        assert entry.teaches.nodes, entry.key


def _main(*args):
    return subprocess.run(
        [sys.executable, "main.py", *args], cwd=ROOT, capture_output=True, text=True
    )


@pytest.mark.slow
def test_run_with_a_solution_exits_0_when_met_and_1_when_not():
    solution = "levels/solutions/05-avoid.toml"
    met = _main("run", "levels/campaign/05-avoid.toml", "--solution", solution)
    assert met.returncode == 0, met.stderr
    assert met.stdout.startswith("goal met")
    crashes = _main(
        "run",
        "levels/campaign/05-avoid.toml",
        "--solution",
        "tests/data/solutions/good_but_crashes.toml",
    )
    assert crashes.returncode == 1
    assert "goal failed (rover collided with block1)" in crashes.stdout


BAD_SOLUTIONS = {
    "bad_forbidden_type": (
        "nodes[1].type",
        "node type 'love' is not allowed in this level; allowed: transfer, avoid",
    ),
    "bad_over_budget": ("", "11 parts (3 nodes + 8 connections) is over the level's budget of 8"),
    "bad_fixed_removed": ("nodes", "the node 'cruise' is fixed; keep it"),
    "bad_fixed_changed": ("nodes[0]", "'cruise' is fixed; its type and parameters cannot change"),
    "bad_port": ("connections[1].from", "no sensor or node named 'nose'"),
    "bad_toml": ("", "not valid TOML"),
    "bad_format": ("format", "expected 'vehicles-network', got 'vehicles-level'"),
}


def test_every_bad_solution_has_a_case():
    assert {p.stem for p in (DATA / "solutions").glob("bad_*.toml")} == set(BAD_SOLUTIONS)


@pytest.mark.parametrize("name", sorted(BAD_SOLUTIONS))
def test_a_bad_solution_names_the_file_the_path_and_the_broken_rule(name):
    where, expected = BAD_SOLUTIONS[name]
    source = str(DATA / "solutions" / f"{name}.toml")
    with pytest.raises(InputError) as caught:
        load_solution(load_level(AVOID_LEVEL), source)
    assert len(caught.value.problems) == 1, caught.value.render()
    line = caught.value.render()
    assert line.startswith(f"{source}: {where}: " if where else f"{source}: "), line
    assert expected in line


@pytest.mark.slow
@pytest.mark.parametrize("name", ["bad_forbidden_type", "bad_over_budget", "bad_toml"])
def test_run_refuses_a_bad_solution_with_status_2_and_one_line(name):
    path = f"tests/data/solutions/{name}.toml"
    out = _main("run", "levels/campaign/05-avoid.toml", "--solution", path)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(path)


def test_run_refuses_a_missing_solution_file():
    out = _main("run", "levels/campaign/05-avoid.toml", "--solution", "no/such.toml")
    assert out.returncode == 2
    assert out.stderr.strip() == "no/such.toml: cannot read the file: No such file or directory"


BAD_CAMPAIGNS = {
    "bad_missing_level": (
        "levels[1].level",
        "no such file '../../../levels/campaign/99-no-such-level.toml' (paths are relative",
    ),
    "bad_no_goal": ("levels[0].level", "has no goal with a time limit"),
    "bad_unknown_key": ("levels[0].par", "unknown key"),
    "bad_empty": ("levels", "expected at least one [[levels]] entry"),
    "bad_teaches_node": ("levels[0].teaches.nodes[0]", "unknown node type 'lust'; known: and,"),
    "bad_teaches_absent": (
        "levels[0].teaches.nodes[1]",
        "the reference solution has no arbitrate node",
    ),
    "bad_teaches_param": (
        "levels[0].teaches.params[0]",
        "no love node of the reference solution sets range",
    ),
    "bad_teaches_path": (
        "levels[0].teaches.params[0]",
        "expected TYPE.PARAM, such as avoid.range; got 'range'",
    ),
    "bad_missing_known": (
        "levels[0].known[0]",
        "no such file '../../../levels/solutions/01-no-such-solution.toml' (paths are relative",
    ),
}


def test_every_bad_campaign_has_a_case():
    assert {p.stem for p in (DATA / "campaign").glob("bad_*.toml")} == set(BAD_CAMPAIGNS)


@pytest.mark.parametrize("name", sorted(BAD_CAMPAIGNS))
def test_a_bad_campaign_names_the_file_the_path_and_what_was_expected(name):
    where, expected = BAD_CAMPAIGNS[name]
    source = str(DATA / "campaign" / f"{name}.toml")
    with pytest.raises(InputError) as caught:
        load_campaign(source)
    assert len(caught.value.problems) == 1, caught.value.render()
    line = caught.value.render()
    assert line.startswith(f"{source}: {where}: "), line
    assert expected in line


def test_the_campaign_command_reports_a_bad_campaign_with_status_2():
    path = "tests/data/campaign/bad_missing_level.toml"
    out = _main("campaign", path)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    assert out.stderr.strip().startswith(f"{path}: levels[1].level: no such file '")


@pytest.mark.slow
def test_check_validates_a_campaign_file_like_a_level():
    good = _main("check", "levels/campaign.toml")
    assert (good.returncode, good.stdout.strip()) == (0, "levels/campaign.toml: ok")
    bad = _main("check", "tests/data/campaign/bad_no_goal.toml")
    assert bad.returncode == 2 and "has no goal with a time limit" in bad.stderr


def test_the_springy_level_is_solved_by_its_elastic_wall_alone():
    """Campaign 12 teaches elastic versus inelastic walls: the reference solution bounces the
    puck off the pink wall; with that wall made inelastic, like the grey ones, the same
    network leaves the puck against it, and the goal is not met."""
    entry = next(e for e in ENTRIES if e.key.endswith("springy.toml"))
    level = entry.level
    assert level.world.collision == "inelastic" and level.world.dynamics == "newtonian"
    springy = [o for o in level.obstacles if o.collision == "elastic"]
    assert [o.name for o in springy] == ["springy_wall"]
    assert attempt(level, entry.solution).met
    dead = level.model_copy(
        update={
            "obstacles": tuple(
                o.model_copy(update={"collision": "inelastic"}) if o in springy else o
                for o in level.obstacles
            )
        }
    )
    score = attempt(dead, entry.solution)
    assert not score.met, score.line()
    world = World(apply_solution(dead, entry.solution))
    world.step(steps_for(world, None))
    (_, y), _ = world.pose("puck")
    pocket = level.regions[0]
    assert y < pocket.position[1] - pocket.shape.box[1] / 2  # held below it, by the dead wall
