"""`experiment learn`: the exploration design, the curves from records, and a tiny real run.

The curves are checked on records written as Figure 1 says deliveries go (no physics), where what the
posterior must converge to is known; the run itself is a tiny real one (one learning trial and one
evaluation scene per condition, 1 s of simulated time each), run with --jobs 2 and with --jobs 1.
"""

from __future__ import annotations

import json
import random
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from sitrobot.cli import main
from sitrobot.errors import UsageError
from sitrobot.experiments.learn import (
    DEFAULT_PRIORS,
    PAIRS,
    _first_lasting,
    check_job,
    experiment_trials,
    exploration_pairs,
    format_summary,
    summarise,
)
from sitrobot.experiments.learn_curves import (
    CELLS,
    area_agreement,
    figure1_areas,
    learn_curves,
    posterior_location,
)
from sitrobot.situation import (
    ACTIONS,
    CONDITIONS,
    TARGET_CLASS,
    DeliveryPosterior,
    OutcomeMatrix,
    decide,
    figure1,
)
from sitrobot.situation.figure1 import outcomes
from sitrobot.situation.learned import PRIORS
from sitrobot.tasks.cleanup_rescue.experience import deliveries


@pytest.mark.parametrize("condition", CONDITIONS)
def test_every_block_of_four_learning_trials_explores_every_action_pair(condition):
    pairs = exploration_pairs(5, condition, 40)
    assert len(pairs) == 40
    for block in range(10):
        assert sorted(pairs[4 * block: 4 * block + 4]) == sorted(PAIRS)
    assert exploration_pairs(5, condition, 13) == pairs[:13]  # trial k's pair does not depend on K
    assert exploration_pairs(6, condition, 40) != pairs
    assert len(set(map(tuple, (pairs[i: i + 4] for i in range(0, 40, 4))))) > 1  # the order is drawn


def test_the_trials_are_scripted_learners_and_paired_evaluation_runs():
    trials, conditions = experiment_trials(8, 3, seed=1, eval_seed=2, victims=(1, 2), hazards=(1, 2))
    learning = [t for t in trials if t.condition.startswith("learn-")]
    evaluation = [t for t in trials if t.condition.startswith("eval-")]
    assert len(learning) == 16 and len(evaluation) == 12
    for t in learning:
        condition = t.condition.removeprefix("learn-")
        assert (t.config.strategy, t.config.operator) == exploration_pairs(1, condition, 8)[t.index]
        assert t.config.condition == condition
    assert Counter(t.condition for t in evaluation) == {f"eval-{c}-{a}": 3 for c in CONDITIONS
                                                        for a in ("cleanup", "rescue")}
    # both robot actions of a scene share the scene's seed; the operator is max_own as in Figure 8
    for m in range(3):
        runs = [t for t in evaluation if t.index == m and t.condition.startswith("eval-dependent")]
        assert runs[0].seed.spawn_key == runs[1].seed.spawn_key
        assert {t.config.strategy for t in runs} == {"cleanup", "rescue"}
        assert all(t.config.operator == "max_own" for t in runs)
    assert conditions["learn-dependent"]["strategy"] == "scripted"
    with pytest.raises(UsageError, match="fixed by the learning experiment"):
        experiment_trials(2, 1, 1, 2, operator="max_own")


def _learning_record(condition, k, robot, operator):
    """A learning trial's record as Figure 1's delivery pattern would make it."""
    joint = condition == "dependent" and robot == operator
    ok_robot = condition == "independent" or joint
    mine = {"object": f"{TARGET_CLASS[robot]}_r{k}", "class": TARGET_CLASS[robot], "delivered": ok_robot}
    theirs = dict(mine) if joint else {"object": f"{TARGET_CLASS[operator]}_o{k}",
                                        "class": TARGET_CLASS[operator], "delivered": ok_robot}
    return {"condition_name": f"learn-{condition}", "trial": k, "status": "ok", "condition": condition,
            "robot_action": robot, "operator_action": operator,
            "sent_for": {"robot": mine, "operator": theirs}}


def _eval_records(condition, m, victims, hazards):
    """A scene's two evaluation runs; the operator rescues, a lone dependent robot delivers nothing."""
    out = []
    for action in ("cleanup", "rescue"):
        delivered = condition == "independent" or action == "rescue"
        out.append({
            "condition_name": f"eval-{condition}-{action}", "trial": m, "status": "ok",
            "perceived": {"victims": victims, "hazards": hazards},
            "seed_sequence": {"entropy": 2008, "spawn_key": [m]},
            "delivered": {"victims": int(delivered), "hazards": int(action == "cleanup" and delivered)},
            "outcome": {"robot": float(delivered), "operator": float(delivered)}})
    return out


def _records(trials=12, seed=3):
    records = [_learning_record(c, k, *pair) for c in CONDITIONS
               for k, pair in enumerate(exploration_pairs(seed, c, trials))]
    for c in CONDITIONS:
        for m, (v, h) in enumerate([(4, 1), (5, 2), (6, 6)]):
            records += _eval_records(c, m, v, h)
    return records


def test_curves_converge_to_figure_1_and_do_not_depend_on_the_records_order():
    records = _records()
    options = {"trials": 12, "seed": 3, "area_samples": 400, "samples": 100}
    curves = learn_curves(records, ["jeffreys"], **options)
    shuffled = list(records)
    random.Random(0).shuffle(shuffled)  # finish order under --jobs
    again = learn_curves(shuffled, ["jeffreys"], **options)
    for prior in curves:
        for condition in CONDITIONS:
            a, b = curves[prior][condition], again[prior][condition]
            assert a["curve"] == b["curve"] and a["given"] == b["given"]
            np.testing.assert_array_equal(a["posterior"].a, b["posterior"].a)
    dependent = curves["jeffreys"]["dependent"]["curve"]
    assert dependent[0]["area_agreement"] < 0.5  # the prior puts most of the dependent cells in l_l
    assert dependent[-1]["area_agreement"] >= 0.85  # 3 trials per action pair
    assert 0.0 <= dependent[0]["p_figure1_area"] < dependent[-1]["p_figure1_area"] <= 1.0
    widths = [point["ci_width"]["alpha_robot"] for point in dependent]
    assert widths[-1] < widths[0]
    assert curves["jeffreys"]["dependent"]["learning_trials_used"] == 12
    # a robot that learned the dependence rescues with the operator, as the one given Figure 1 does
    final = dependent[-1]["robots"]["learned_most_probable_area"]
    given = curves["jeffreys"]["dependent"]["given"]["figure1_process"]
    assert final["victims_rescued"] == given["victims_rescued"] == 3
    summary = summarise(curves, trials=12, eval_trials=3)
    row = summary["priors"]["jeffreys"]["dependent"]
    assert row["targets"]["victims_gap_per_30"]["most_probable_area"] == 0.0
    assert len(row["curve"]) == 13 and row["evaluation_scenes"] == 3


def _sharp(condition: str, joint: float, lone: float) -> DeliveryPosterior:
    """A posterior sure (10^6 objects a cell) that matching dependent pairs deliver with rate `joint` and
    a lone robot with rate `lone` (every independent pair: `joint`)."""
    model = DeliveryPosterior()
    c = CONDITIONS.index(condition)
    for i in range(2):
        for j in range(2):
            rate = joint if condition == "independent" or i == j else lone
            model.a[c, i, j] += 1e6 * rate
            model.b[c, i, j] += 1e6 * (1 - rate)
    return model


@pytest.mark.parametrize(("joint", "lone"), [(1.0, 0.0), (0.9, 0.0), (1.0, 0.05), (1.0, 0.1), (0.8, 0.2)])
def test_the_area_agreement_is_the_share_of_cells_whose_matrix_lies_in_figure_1s_area(joint, lone):
    # the metric on a posterior without spread: the most probable area is the area of the one matrix
    # it believes, so the agreement is the share of (V, H) whose exact matrix decide() puts where
    # Figure 1's is. A lone robot's rate above 0 lowers alpha_R: the l_hh cells just above 0.75 go l_l
    model = _sharp("dependent", joint, lone)
    p_area, _ = posterior_location(model, "dependent", 200, np.random.SeedSequence(1))
    measured = area_agreement(p_area, "dependent")
    rates = np.broadcast_to((joint * np.eye(2) + lone * (1 - np.eye(2)))[:, :, None], (2, 2, 2))
    agree = []
    for v, h in CELLS:
        robot, human = outcomes(rates, v, h)
        believed = decide(OutcomeMatrix(robot, human, ACTIONS, ACTIONS)).area
        agree.append(believed == decide(figure1("dependent", v, h)).area)
    assert measured["area_agreement"] == pytest.approx(np.mean(agree))
    assert measured["disagreeing_cells"] == [list(CELLS[n]) for n, ok in enumerate(agree) if not ok]
    assert measured["p_figure1_area"] == pytest.approx(np.mean(agree))  # P(area) is 0 or 1 here
    if lone == 0.0:  # the joint rate scales both matching cells alike: alpha_R does not move
        assert measured["area_agreement"] == 1.0
    if lone == 0.05:
        assert measured["disagreeing_cells"] == [[2, 5]]  # alpha_R 0.765 on Figure 1 itself
    if lone == 0.1:
        assert [1, 2] in measured["disagreeing_cells"] and [3, 6] in measured["disagreeing_cells"]


def test_the_robots_prior_learns_the_dependent_areas_from_40_trials_and_the_uniform_does_not():
    # deliveries exactly as Figure 1 says (as the physics delivered them in every measured run: a
    # lone robot never lifts a heavy object, a pair always carries it), the design's 40 trials (10 per
    # pair): the uniform prior's pull of the lone rate toward 1/2 (mean 1/12, Jeffreys' 1/22) leaves
    # the cells near alpha_R = 0.75 in l_l, Jeffreys' leaves at most (2, 5) (alpha_R 0.765)
    assert DEFAULT_PRIORS == ("jeffreys", "uniform")
    records = [_learning_record("dependent", k, *pair)
               for k, pair in enumerate(exploration_pairs(2026, "dependent", 40))]
    final = {}
    for name in DEFAULT_PRIORS:
        model = DeliveryPosterior(PRIORS[name])
        for record in records:
            model.update(deliveries(record))
        assert model.trials.sum() == 40
        p_area, _ = posterior_location(model, "dependent", 4000, np.random.SeedSequence(2026))
        final[name] = area_agreement(p_area, "dependent")
    assert final["jeffreys"]["area_agreement"] >= 35 / 36
    assert set(map(tuple, final["jeffreys"]["disagreeing_cells"])) <= {(2, 5)}
    assert final["uniform"]["area_agreement"] < 0.95
    assert {(1, 2), (2, 4), (2, 5), (3, 6)} <= set(map(tuple, final["uniform"]["disagreeing_cells"]))
    assert final["jeffreys"]["p_figure1_area"] > final["uniform"]["p_figure1_area"]


def test_the_summary_names_the_robots_prior_and_whether_it_meets_the_target():
    records = _records(trials=4)
    curves = learn_curves(records, ["uniform", "jeffreys"], trials=4, seed=3, area_samples=200, samples=50)
    summary = summarise(curves, trials=4, eval_trials=3)
    assert summary["robot_prior"] == "jeffreys"
    met = all(summary["priors"]["jeffreys"][c]["targets"]["area_agreement_met"] for c in CONDITIONS)
    assert summary["robot_prior_met"] is met
    text = format_summary(summary)
    assert "jeffreys*" in text and "uniform*" not in text
    assert f"* the robot's prior (jeffreys): area agreement {'>=' if met else 'below'} 0.95" in text
    only_uniform = summarise({"uniform": curves["uniform"]}, trials=4, eval_trials=3)
    assert only_uniform["robot_prior_met"] is None
    assert "the robot's prior (jeffreys): not run" in format_summary(only_uniform)
    assert check_job({})["priors"] == DEFAULT_PRIORS  # tasks/learn.toml's default as the command's


def test_the_areas_of_figure_1_and_the_first_lasting_k():
    assert len(CELLS) == 36
    assert (figure1_areas("independent") == 0).all()  # l_l everywhere
    assert (figure1_areas("dependent") == 1).sum() == 31  # l_hh but for five cells near alpha_R = 0.75
    curve = [{"k": k, "area_agreement": a} for k, a in enumerate([0.5, 0.96, 0.9, 0.95, 1.0])]
    assert _first_lasting(curve, 0.95) == 3
    assert _first_lasting(curve[:3], 0.95) is None


def _run(out: Path, jobs: int, capsys) -> dict:
    code = main(["experiment", "learn", "--trials", "1", "--eval-trials", "1", "--jobs", str(jobs),
                 "--victims", "1", "--hazards", "1", "--time-limit", "1", "--priors", "uniform",
                 "--samples", "100", "--area-samples", "200", "--out", str(out), "--no-progress", "--json"])
    assert code == 0
    return json.loads(capsys.readouterr().out)


def test_a_tiny_real_run_is_the_same_with_any_jobs_and_resumes(tmp_path: Path, capsys):
    two = _run(tmp_path / "two", 2, capsys)
    one = _run(tmp_path / "one", 1, capsys)
    two.pop("files"), one.pop("files")
    assert one == two
    records = [json.loads(line) for line in (tmp_path / "one" / "results.jsonl").read_text().splitlines()]
    assert len(records) == 6 and {r["status"] for r in records} == {"ok"}
    assert all("sent_for" in r for r in records)
    posterior = DeliveryPosterior.load(tmp_path / "two" / "posterior-uniform.json")
    assert posterior.trials.sum() == 2  # one learning trial per condition
    assert (tmp_path / "two" / "learn.png").stat().st_size > 10_000
    again = _run(tmp_path / "one", 1, capsys)  # everything is there: nothing runs again
    again.pop("files")
    assert again == one
    assert len((tmp_path / "one" / "results.jsonl").read_text().splitlines()) == 6


def test_the_job_refuses_unknown_and_bad_parameters(tmp_path: Path):
    from sitrobot.experiments.learn import run_job
    from sitrobot.specs import RunOptions

    with pytest.raises(UsageError, match=r"unknown parameter\(s\) \['trails'\]"):
        run_job({"trails": 3}, tmp_path, RunOptions())
    with pytest.raises(UsageError, match="trials must be a whole number"):
        run_job({"trials": 2.5}, tmp_path, RunOptions())
    with pytest.raises(UsageError, match="unknown prior\\(s\\) flat; known: jeffreys, uniform"):
        run_job({"priors": ["flat"]}, tmp_path, RunOptions())
