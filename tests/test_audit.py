"""The audit: it searches networks within a level's rules, finds what a loose level lets
through, takes a reference apart, repeats itself whatever the workers, and says so in one
line. Speed is measured by ``python -m benchmarks.audit``, never here."""

import re

import pytest

from tests.conftest import DATA, LEVELS
from vehicles.audit.ablations import ablations
from vehicles.audit.background import BackgroundAudit, maker_verdict
from vehicles.audit.candidates import candidate, same_network
from vehicles.audit.runs import run_network
from vehicles.audit.solver import audit_level, inferred_teaches
from vehicles.audit.space import SearchSpace
from vehicles.campaign.entries import TeachesSpec, load_campaign
from vehicles.level.io import load_level
from vehicles.level.solution import check_solution, load_solution
from vehicles.resources import CAMPAIGN_FILE
from vehicles.run.cli import main
from vehicles.study.pool import PoolBackend

LOOSE = DATA / "audit" / "loose.toml"
LOOSE_TRIES = 100  # enough for the seeded search to find the constant wire
LINE = re.compile(
    r"^audit: level=(?P<level>\S+) tries=(?P<tries>\d+) solved=(?P<solved>\d+)"
    r" rate=(?P<rate>\d+\.\d)% ablations_solved=(?P<ablations>\d+)"
    r" robust=(?P<robust>\d+/\d+) best_time=(?P<time>\d+\.\d\d|-)"
    r" best_parts=(?P<parts>\d+|-) tries_per_s=(?P<speed>\d+\.\d)"
    r" blind_rate=(?P<blind>\d+\.\d)%$"
)


def _entry(stem):
    return next(e for e in load_campaign(CAMPAIGN_FILE) if stem in e.key)


def _audit(capsys, *args):
    code = main(["audit", *args, "--quiet"])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_every_candidate_is_drawn_from_its_seed_and_index_alone_and_keeps_the_rules():
    entry = _entry("06-arbitrate")
    space = SearchSpace.of(entry.level, entry.solution)
    drawn = [candidate(space, 5, i) for i in range(30)]
    again = [candidate(space, 5, i) for i in reversed(range(30))][::-1]
    assert [c.network for c in drawn] == [c.network for c in again]
    assert len({repr(c.network) for c in drawn}) > 20  # different indices, different networks
    assert {c.kind for c in drawn} >= {"wiring", "nodes", "start", "mutation", "retune"}
    for c in drawn:
        check_solution(entry.level, c.network)  # raises when a rule is broken
        assert c.network.node("love") == entry.level.blueprints["seeker"].network.node("love")


def _near(points, reference, factor):
    """Whether two transfer functions have as many points, each coordinate within ``factor``
    of the reference's (0 where it is 0)."""
    if len(points) != len(reference):
        return False
    pairs = [
        (a, b) for p, r in zip(points, reference, strict=True) for a, b in zip(p, r, strict=True)
    ]
    return all(b == a == 0 or (b != 0 and 1 / factor <= a / b <= factor) for a, b in pairs)


def test_a_retuning_searches_close_around_a_transfer_functions_shape():
    """Points are nudged, not only redrawn: most retunings of level 9's reference keep its
    shape within a factor of 2 per coordinate, in order of x, and differ from it."""
    entry = _entry("09-transfer")
    space = SearchSpace.of(entry.level, entry.solution)
    reference = {n.id: n.params["points"] for n in entry.solution.nodes if n.type == "transfer"}
    retunes = [c for c in (candidate(space, 3, i) for i in range(200)) if c and c.kind == "retune"]
    shapes = [
        (n.params["points"], reference[n.id])
        for c in retunes
        for n in c.network.nodes
        if n.id in reference and n.params["points"] != reference[n.id]
    ]
    near = [p for p, r in shapes if _near(p, r, 2.0)]
    assert len(shapes) >= 10 and len(near) >= len(shapes) // 2
    assert all(list(p) == sorted(p, key=lambda xy: xy[0]) for p in near)


def test_no_try_is_the_network_it_was_drawn_from_unchanged():
    """A mutation or a retuning that changes nothing would count the reference's own run as a
    try (level 8's reference solved 7 of its 20 solved mutations so): it is drawn again."""
    entry = _entry("08-history")
    space = SearchSpace.of(entry.level, entry.solution)
    drawn = [c for c in (candidate(space, 0, i) for i in range(120)) if c is not None]
    for c in drawn:
        base = space.start if c.kind == "start" else space.reference
        if c.kind in ("start", "mutation", "retune"):
            assert not same_network(c.network, base, space), (c.kind, c.index)
    assert {"mutation", "retune"} <= {c.kind for c in drawn}


def test_the_same_network_is_told_apart_from_a_changed_one_whatever_its_order_and_defaults():
    entry = _entry("08-history")
    space = SearchSpace.of(entry.level, entry.solution)
    reference = entry.solution
    spelled = reference.model_copy(
        update={
            "nodes": tuple(
                reversed([n.model_copy(update={"at": (1.0, 2.0)}) for n in reference.nodes])
            ),
            "connections": tuple(reversed(reference.connections)),
        }
    )
    history = next(n for n in reference.nodes if n.type == "history")
    defaults = space.registry["history"].Params().model_dump()
    filled = spelled.with_params(
        history.id, **{k: v for k, v in defaults.items() if k not in history.params}
    )
    assert same_network(filled, reference, space)
    assert not same_network(reference.with_params(history.id, rate=0.004), reference, space)
    assert not same_network(reference.without_node(history.id), reference, space)


def test_the_audit_finds_the_constant_wire_that_solves_a_loose_level(tmp_path, capsys):
    constant = DATA / "audit" / "loose-constant.toml"  # scale 0, offset 1: the loophole
    assert main(["run", str(LOOSE), "--solution", str(constant), "--quiet"]) == 0
    capsys.readouterr()
    code, out, _ = _audit(
        capsys, str(LOOSE), "--tries", str(LOOSE_TRIES), "--workers", "1", "--out", str(tmp_path)
    )
    assert code == 0
    fields = LINE.match(out.strip().splitlines()[-1])
    assert fields is not None, out
    assert fields["level"] == "loose" and fields["tries"] == str(LOOSE_TRIES)
    assert int(fields["solved"]) > 0 and fields["parts"] == "1"
    assert fields["robust"] == "0/0"  # no reference: nothing to take apart or move
    level = load_level(LOOSE)
    best = load_solution(level, tmp_path / "fewest-parts.toml")
    (wire,) = best.connections
    assert wire.offset > 0  # the eye sees nothing: only an offset drives the motor
    assert main(["run", str(LOOSE), "--solution", str(tmp_path / "fastest.toml"), "--quiet"]) == 0


def test_stopping_a_run_that_no_longer_changes_keeps_its_verdict():
    level = load_level(LOOSE)
    space = SearchSpace.of(level)
    stopped = 0
    for index in range(40):
        network = candidate(space, 0, index).network
        early = run_network(level, network)
        full = run_network(level, network, stop_when_frozen=False)
        assert early.met == full.met
        if full.met:
            assert (early.time, early.steps, early.frozen) == (full.time, full.steps, False)
        stopped += early.frozen
    assert stopped > 20  # most blind tries leave the cart standing: they stop at once


def test_the_ablations_of_a_level_that_needs_its_idea_all_fail():
    """Inhibition: its kept transfers cannot go nor become plain wires (the rules refuse it);
    silenced, or with the default rising points, they never follow the lantern home."""
    entry = _entry("03-inhibition")
    taken = ablations(entry.level, entry.solution, entry.teaches)
    assert [a.label for a in taken] == [
        "without transfer",
        "transfer as a wire",
        "transfer silenced",
        "transfer.points at its default",
    ]
    for ablation in taken[:2]:
        assert "the node 'left_wire' is fixed" in ablation.refused
    for ablation in taken[2:]:
        assert not ablation.refused
        assert not run_network(entry.level, ablation.network).met, ablation.label
    assert run_network(entry.level, entry.solution).met


def test_an_ablation_the_rules_refuse_says_why():
    entry = _entry("05-avoid")  # its cruise node is fixed
    taken = ablations(entry.level, entry.solution, TeachesSpec(nodes=("transfer",)))[0]
    assert taken.label == "without transfer"
    assert "the node 'cruise' is fixed" in taken.refused


def test_the_report_counts_ablations_and_moved_starts_of_the_reference():
    entry = _entry("03-inhibition")
    report = audit_level(
        entry.level, "03-inhibition", tries=4, reference=entry.solution, teaches=entry.teaches
    )
    assert report.reference is not None and report.reference.met
    assert len(report.ablations) == 4 and report.ablations_solved == 0
    assert report.robust[1] == 10  # ten moved starts; no chance in this level, so no seeds
    fields = LINE.match(report.line())
    assert fields is not None and fields["ablations"] == "0"
    assert fields["robust"] == f"{report.robust[0]}/10"


def test_a_level_outside_the_campaign_is_taken_to_teach_what_its_reference_adds_and_tunes():
    entry = _entry("10-narrow-gap")  # love and arbitrate are fixed; avoid is the player's
    taught = inferred_teaches(entry.level, entry.solution)
    assert taught.nodes == ()  # the starting network has all three
    assert "avoid.range" in taught.params  # [0, 25], not the default [0, 100]
    assert all(p.startswith("avoid.") for p in taught.params)
    entry = _entry("03-inhibition")  # its transfers come with the starting network, reshaped
    assert inferred_teaches(entry.level, entry.solution).params == ("transfer.points",)


def test_one_worker_and_two_find_the_same_tries():
    level = load_level(LOOSE)
    here = audit_level(level, "loose", tries=24, seed=7)
    with PoolBackend(2) as executor:
        there = audit_level(level, "loose", tries=24, seed=7, executor=executor, workers=2)
    assert [(t.index, t.kind, t.outcome) for t in here.tries] == [
        (t.index, t.kind, t.outcome) for t in there.tries
    ]
    same = lambda line: line.rsplit(" tries_per_s=", 1)[0]  # noqa: E731
    assert same(here.line()) == same(there.line())


@pytest.mark.parametrize(
    ("args", "reason"),
    [
        (["--tries", "0"], "argument --tries: expected a whole number above 0"),
        (["--workers", "two"], "argument --workers: expected a whole number"),
        (["--seed", "-1"], "argument --seed: expected a whole number of 0 or more"),
        (["--backend", "ray"], "argument --backend: invalid choice: 'ray'"),
    ],
)
def test_bad_arguments_exit_2_with_a_one_line_reason(capsys, args, reason):
    with pytest.raises(SystemExit) as stopped:
        main(["audit", str(LOOSE), *args])
    assert stopped.value.code == 2
    err = capsys.readouterr().err
    assert reason in err.strip().splitlines()[-1] and "Traceback" not in err


@pytest.mark.parametrize(
    ("args", "reason"),
    [
        ([str(LEVELS / "paper-attraction.toml")], "the level has no goal: nothing to audit"),
        ([str(LOOSE), "--scheduler", "tcp://nowhere:1"], "--scheduler: goes with --backend dask"),
        (
            [str(LOOSE), "--reference", str(DATA / "audit" / "loose-over-budget.toml")],
            "loose-over-budget.toml: 2 parts (0 nodes + 2 connections) is over the level's"
            " budget of 1",
        ),
        ([str(LOOSE), "--out", str(LOOSE)], "cannot make the folder"),
    ],
)
def test_bad_input_exits_2_with_one_line_naming_it(capsys, args, reason):
    code, out, err = _audit(capsys, *args)
    assert code == 2 and out == ""
    (line,) = err.strip().splitlines()
    assert reason in line


def test_a_puzzle_random_wiring_solves_often_is_told_so_and_a_tight_one_is_not():
    campaign = load_campaign(CAMPAIGN_FILE)
    loose = BackgroundAudit(campaign[0].level, "one eye", tries=40)  # the open first tutorial
    assert loose.wait(120) and loose.report is not None and loose.error == ""
    said, often = maker_verdict(loose.report)
    assert often and "Random wiring solves this puzzle often" in said
    assert said.startswith("40 random networks within its rules tried: ")
    tight = BackgroundAudit(campaign[7].level, "transfer", tries=40)  # no reference: blind
    assert tight.wait(120) and tight.report is not None
    said, often = maker_verdict(tight.report)
    assert not often and "often" not in said
