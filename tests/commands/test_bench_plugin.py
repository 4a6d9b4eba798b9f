"""`sitrobot bench plugin` prints its three rates and the overheads derived from them."""

import json

from sitrobot.cli import main


def test_bench_plugin_reports_rates_and_overheads(capsys):
    assert main(["bench", "plugin", "--steps", "5", "--repeats", "1", "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    rates = figures["steps_per_s"]
    assert set(rates) == {"env", "manual", "plugin"} and all(v > 0 for v in rates.values())
    assert figures["same_trajectory"] is True  # the plug-in acts exactly as the hand-wired players
    assert figures["plugin_overhead"] == round(rates["manual"] / rates["plugin"] - 1, 4) or \
        abs(figures["plugin_overhead"] - (rates["manual"] / rates["plugin"] - 1)) < 0.01


def test_bench_plugin_refuses_bad_counts(capsys):
    assert main(["bench", "plugin", "--steps", "0"]) == 2
    assert "--steps and --repeats must be >= 1" in capsys.readouterr().err


def test_bench_plugin_refuses_a_period_that_is_not_finite_before_running(capsys):
    for period in ("nan", "inf"):
        assert main(["bench", "plugin", "--period", period]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "--period a finite number >= 0" in err
