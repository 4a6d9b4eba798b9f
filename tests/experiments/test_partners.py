"""The partners experiment: its cells, statistics, figures, spec job, and a tiny resumable physical run."""

from __future__ import annotations

import json
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from sitrobot.errors import UsageError
from sitrobot.experiments.partners import (
    final_belief,
    format_summary,
    partners_cells,
    run_experiment,
    run_job,
)
from sitrobot.experiments.partners_plot import plot_identification, plot_partners
from sitrobot.experiments.partners_stats import predicted_from, rounds_to_know, summarise, trial_metrics
from sitrobot.situation import PartnerBelief
from sitrobot.specs import RunOptions, load_spec

ROOT = Path(__file__).parents[2]


def _round(k, robot_action, operator_action, delivered, outcome, belief=None, operator_type="max_own"):
    record = {"round": k, "robot_action": robot_action, "operator_action": operator_action,
              "operator_type": operator_type, "delivered": delivered, "outcome": outcome,
              "failures": {"robot": "", "operator": ""}}
    if belief is not None:
        record["belief"] = belief
    return record


def _trial(name, trial, rounds, status="ok"):
    return {"condition_name": name, "trial": trial, "status": status, "rounds": rounds,
            "sim_time_s": 100.0, "wall_time_s": 5.0}


def _belief(p_rescue, posterior_max_own):
    return {"prior": {}, "predicted_operator": {"cleanup": 1 - p_rescue, "rescue": p_rescue},
            "posterior": {"max_own": posterior_max_own, "max_joint": 1 - posterior_max_own}}


def test_the_cells_cross_condition_operator_and_strategy():
    cells = partners_cells(rounds=3)
    assert len(cells) == 2 * 6 * 3
    config = cells["dependent-partner_model-switch:max_own,max_other,4"]
    assert (config.condition, config.strategy, config.operator, config.rounds) == (
        "dependent", "partner_model", "switch:max_own,max_other,4", 3)
    with pytest.raises(UsageError, match="needs a person at the terminal"):
        partners_cells(operators=("max_own", "prompt"))
    with pytest.raises(UsageError, match="unknown operator 'maxown'"):
        partners_cells(operators=("maxown",))
    with pytest.raises(UsageError, match="distinct strategies"):
        partners_cells(strategies=("situation", "situation"))
    with pytest.raises(UsageError, match="set by the partners experiment"):
        partners_cells(strategy="max_own")


def test_statistics_sum_the_rounds_and_pair_the_trials():
    cells = partners_cells(strategies=("situation", "partner_model"), operators=("max_own",),
                           conditions=("dependent",), rounds=2)
    sit, pm = "dependent-situation-max_own", "dependent-partner_model-max_own"
    miss = _round(1, "cleanup", "rescue", {"victims": 0, "hazards": 0}, {"robot": 0.0, "operator": 0.0})
    joint = _round(2, "rescue", "rescue", {"victims": 1, "hazards": 0}, {"robot": 2.0, "operator": 4.0})
    records = [
        _trial(sit, 0, [miss, {**miss, "round": 2}]), _trial(sit, 1, [miss, joint]),
        _trial(sit, 2, [{**joint, "round": 1}, joint]),
        _trial(pm, 0, [{**miss, "belief": _belief(0.3, 0.3)}, {**joint, "belief": _belief(0.95, 0.6)}]),
        _trial(pm, 1, [{**joint, "round": 1, "belief": _belief(0.3, 0.3)},
                       {**joint, "belief": _belief(0.95, 0.6)}]),
        _trial(pm, 2, [], status="error"),
    ]
    assert trial_metrics(records[1]) == {"victims": 1.0, "hazards": 0.0, "net_robot": 2.0,
                                         "net_operator": 4.0, "net": 6.0, "rounds": 2.0}
    summary = summarise(records, cells, rounds=2)
    row = summary["cells"][sit]
    assert (row["trials"], row["completed"]) == (3, 3)
    assert row["victims"]["mean"] == pytest.approx(1.0) and row["victims"]["n"] == 3
    assert row["victims"]["ci95"] == pytest.approx(4.303 * 1.0 / np.sqrt(3), rel=1e-3)  # t(2) quantile
    assert row["coordination"] == pytest.approx(3 / 6)
    assert summary["cells"][pm]["failed_trials"] == 1
    ident = summary["cells"][pm]["identification"]
    # the operator rescued in every round: P(rescue) was 0.3 before round 1, 0.95 before round 2
    assert ident["p_actual_action"] == pytest.approx([0.3, 0.95])
    assert ident["share_known"] == [0.0, 1.0] and ident["rounds_to_know"] == 2
    assert ident["share_predicted"] == [0.0, 1.0]
    assert ident["predicted_from_median"] == 2 and ident["predicted_from_share"] == 1.0
    assert ident["posterior_true_type"] == pytest.approx([0.3, 0.6])
    comparison = summary["paired"]["dependent-max_own"]
    assert comparison["pairs"] == 2  # trial 2 of partner_model failed
    assert comparison["victims"]["mean_difference"] == pytest.approx(((1 - 0) + (2 - 1)) / 2)
    assert 0 <= comparison["net"]["t_p"] <= 1 and 0 <= comparison["net"]["wilcoxon_p"] <= 1
    text = format_summary({**summary, "trials_per_cell": 3, "rounds": 2,
                           "strategies": ["situation", "partner_model"], "operators": ["max_own"],
                           "conditions": ["dependent"]})
    assert "minus situation, paired by trial" in text and "partner_model dependent-max_own" in text
    curve = summary["cells"][pm]["learning_curve"]
    assert curve["victims"] == [1.0, 2.0, None] and curve["p_actual_first_round"] == [0.3, 0.3, None]
    assert curve["predicted_from_trial"] is None  # a trial failed: no first-round prediction to judge
    assert "victims by trial 12." in text


def test_every_partner_model_is_paired_with_situation_and_its_learning_curve_kept():
    cells = partners_cells(strategies=("situation", "partner_model:carry", "partner_model:told"),
                           operators=("max_own",), conditions=("dependent",), rounds=1)
    rescue = _round(1, "rescue", "rescue", {"victims": 1, "hazards": 0}, {"robot": 2.0, "operator": 4.0})
    miss = _round(1, "cleanup", "rescue", {"victims": 0, "hazards": 0}, {"robot": 0.0, "operator": 0.0})
    records = []
    for k, p in enumerate((0.3, 0.9, 0.4, 0.9, 0.95)):  # the carried belief learns, slips, then knows
        records.append(_trial("dependent-situation-max_own", k, [miss]))
        records.append(_trial("dependent-partner_model:carry-max_own", k,
                              [{**(rescue if p > 0.5 else miss), "belief": _belief(p, p)}]))
        records.append(_trial("dependent-partner_model:told-max_own", k,
                              [{**rescue, "belief": _belief(1, 1)}]))
    summary = summarise(records, cells, rounds=1)
    assert set(summary["paired"]) == {"dependent-max_own-partner_model:carry",
                                      "dependent-max_own-partner_model:told"}
    told = summary["paired"]["dependent-max_own-partner_model:told"]
    assert told["victims"]["mean_difference"] == pytest.approx(1.0)
    assert told["strategy"] == "partner_model:told"
    curve = summary["cells"]["dependent-partner_model:carry-max_own"]["learning_curve"]
    assert curve["victims"] == [0.0, 1.0, 0.0, 1.0, 1.0] and curve["predicted_from_trial"] == 4
    assert curve["followed_from_trial"] == 1  # _belief reports no "followed": taken as followed
    text = format_summary({**summary, "trials_per_cell": 5, "rounds": 1, "carry_belief": False,
                           "strategies": ["situation", "partner_model:carry", "partner_model:told"],
                           "operators": ["max_own"], "conditions": ["dependent"]})
    assert "partner_model:carry-max_own: victims by trial 01011; first round's prediction right from " \
           "trial 4 on, followed from trial 1 on" in text
    assert "partner_model:told-max_own: victims by trial 11111\n" in text  # told: nothing to learn


def test_rounds_to_know_ignores_rounds_no_trial_reached():
    assert rounds_to_know({"share_known": [0.2, 0.95, 1.0, None]}) == 2
    assert rounds_to_know({"share_known": [0.95, 0.5, 1.0]}) == 3
    assert rounds_to_know({"share_known": [0.2, 0.5]}) is None


def test_predicted_from_is_the_round_after_the_last_wrong_prediction():
    assert predicted_from([0.3, 0.95, 0.6]) == 2
    assert predicted_from([0.7, 0.2, 0.8, 0.9]) == 3  # right in round 1, wrong in round 2
    assert predicted_from([0.9, 0.9]) == 1
    assert predicted_from([0.9, 0.5]) is None  # a coin-flip prediction is not a prediction
    assert predicted_from([]) is None


def test_the_job_refuses_unknown_parameters_and_the_spec_loads(tmp_path):
    with pytest.raises(UsageError, match=r"unknown parameter\(s\) \['trails'\]"):
        run_job({"trails": 3}, tmp_path, RunOptions())
    with pytest.raises(UsageError, match="operators must be a list of names"):
        run_job({"operators": "max_own"}, tmp_path, RunOptions())
    with pytest.raises(UsageError, match="carry_belief must be true or false"):
        run_job({"carry_belief": "yes"}, tmp_path, RunOptions())
    (job,) = load_spec(ROOT / "tasks" / "partners.toml")
    assert job.kind == "partners" and job.params["rounds"] == 6 and len(job.params["operators"]) == 6


def test_a_tiny_run_writes_its_files_and_resumes(tmp_path):
    # light objects, one of each: both robots deliver in round 1, so round 2 finds the area empty
    options = dict(trials=1, rounds=2, strategies=("situation", "partner_model"), operators=("max_own",),
                   conditions=("independent",), victims=(1, 1), hazards=(1, 1), progress=False)
    summary = run_experiment(tmp_path, **options)
    lines = (tmp_path / "results.jsonl").read_text().splitlines()
    assert len(lines) == 2
    records = [json.loads(line) for line in lines]
    assert all(r["status"] == "ok" and r["ended"] == "area empty" for r in records), records
    assert all(r["cpu_time_s"] > 0 for r in records)
    assert summary["cost"]["trial_rounds"] == 2 and summary["cost"]["cpu_s_per_trial_round"] > 0
    row = summary["cells"]["independent-partner_model-max_own"]
    assert (row["victims"]["mean"], row["hazards"]["mean"]) == (1.0, 1.0)
    for name in ("partners.png", "partners_identification.png"):
        assert iio.imread(tmp_path / name).shape[1] > 500
    again = run_experiment(tmp_path, **options)  # nothing left to run: the same records, the same summary
    assert (tmp_path / "results.jsonl").read_text().splitlines() == lines
    assert again["cells"] == summary["cells"]
    with pytest.raises(UsageError, match="holds a run with different conditions"):
        run_experiment(tmp_path, **{**options, "rounds": 3})


@pytest.mark.parametrize("strategy, flag", [("partner_model", True), ("partner_model:carry", False)])
def test_carried_beliefs_start_each_trial_where_the_last_one_ended(tmp_path, strategy, flag):
    # two physical trials of one round against a max_joint operator: the second starts from the first's
    # posterior; the folder then refuses a run without carried beliefs
    options = dict(trials=2, rounds=1, strategies=(strategy,), operators=("max_joint",),
                   conditions=("independent",), victims=(1, 1), hazards=(1, 1), progress=False)
    summary = run_experiment(tmp_path, carry_belief=flag, **options)
    assert summary["carry_belief"] is flag
    first, second = [json.loads(line) for line in (tmp_path / "results.jsonl").read_text().splitlines()]
    assert (first["trial"], second["trial"]) == (0, 1)
    fresh = pytest.approx(PartnerBelief().posterior())
    assert first["rounds"][0]["belief"]["prior"] == fresh
    ended = final_belief(first)
    assert ended != fresh
    assert second["rounds"][0]["belief"]["prior"] == pytest.approx(ended)
    again = run_experiment(tmp_path, carry_belief=flag, **options)  # resumed: nothing to run
    assert again["cells"] == summary["cells"]
    if flag:
        with pytest.raises(UsageError, match="holds a run with different carry_belief"):
            run_experiment(tmp_path, **options)


def test_the_figures_draw_cells_without_trials(tmp_path):
    cells = partners_cells(strategies=("max_own", "partner_model"), operators=("max_own", "random"),
                           conditions=("independent", "dependent"), rounds=2)
    summary = {**summarise([], cells, rounds=2), "trials_per_cell": 0, "rounds": 2,
               "strategies": ["max_own", "partner_model"], "operators": ["max_own", "random"],
               "conditions": ["independent", "dependent"]}
    plot_partners(summary, tmp_path / "a.png")
    plot_identification(summary, tmp_path / "b.png")
    assert iio.imread(tmp_path / "a.png").shape[0] > 400


def test_the_command_refuses_a_person_as_operator(capsys, tmp_path):
    from sitrobot.cli import main

    assert main(["experiment", "partners", "--operators", "max_own", "prompt", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "needs a person at the terminal" in err
