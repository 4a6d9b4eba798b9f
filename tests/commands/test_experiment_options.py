"""The physical commands share one definition of the scene, parallel and results options."""

from __future__ import annotations

import pytest

from sitrobot.cli import build_parser, main
from sitrobot.commands.experiment_options import DEFAULT_TIME_LIMIT_S
from sitrobot.tasks.cleanup_rescue.trial_config import TrialConfig

COMMANDS = (["trial"], ["experiment", "cleanup"], ["experiment", "partners"], ["experiment", "learn"])


def test_the_help_states_the_configurations_time_limit():
    assert DEFAULT_TIME_LIMIT_S == TrialConfig(condition="independent", strategy="max_own").time_limit_s


@pytest.mark.parametrize("command", COMMANDS, ids=" ".join)
def test_every_physical_command_reads_the_scene_options_alike(command):
    args = build_parser().parse_args([*command, "--victims", "2..3", "--hazards", "4",
                                      "--perception", "camera", "--time-limit", "7"])
    assert (args.victims, args.hazards, args.perception, args.time_limit_s) == ("2..3", "4", "camera", 7.0)


@pytest.mark.parametrize("command", COMMANDS, ids=" ".join)
@pytest.mark.parametrize("option, value, named", [("--victims", "5..2", "--victims"),
                                                   ("--hazards", "many", "--hazards"),
                                                   ("--time-limit-s", "-1", "--time-limit-s")])
def test_every_physical_command_refuses_a_bad_scene_in_one_line(command, option, value, named, capsys,
                                                                tmp_path):
    extra = [] if command == ["trial"] else ["--out", str(tmp_path / "out"), "--no-progress"]
    assert main([*command, option, value, *extra]) == 2
    err = capsys.readouterr().err
    assert named in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "out").exists()  # refused before anything was written
