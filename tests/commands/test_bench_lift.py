"""`sitrobot bench lift`: a robot's lift capacity by a load sweep and its tipping margin, per robot."""

from __future__ import annotations

import json

import pytest

from sitrobot.bench.lift import tipping
from sitrobot.cli import main


def test_the_long_arm_holds_a_load_below_its_capacity_and_does_not_tip(capsys):
    assert main(["bench", "lift", "--robot", "long_arm", "--reach", "0.62", "--from", "5.0", "--to", "5.0",
                 "--json"]) == 0
    figures = json.loads(capsys.readouterr().out)
    assert figures["robot"] == "long_arm" and figures["held_up_to_kg"] == 5.0
    assert figures["dropped_from_kg"] is None and figures["warnings"] == 0
    assert figures["held_base_pitch_rad"] < 0.01 and figures["tipping"]["margin"] > 1.0


def test_the_base_models_tipping_moments_are_its_model_cards():
    # models/wheeled_manipulator/README.md: 5.8 kg at 0.36 m beyond the front caster (2.1 kg m) against
    # the robot's 23.65 kg with its centre of mass 0.16 m behind it (3.7 kg m)
    moments = tipping(5.8)
    assert moments["robot_mass_kg"] == pytest.approx(23.65)
    assert moments["load_beyond_caster_m"] == pytest.approx(0.36)
    assert moments["com_behind_caster_m"] == pytest.approx(0.16, abs=0.005)
    assert moments["tipping_kg_m"] == pytest.approx(2.1, abs=0.05)
    assert moments["restoring_kg_m"] == pytest.approx(3.7, abs=0.1)


@pytest.mark.parametrize(("argv", "message"), [
    (["--robot", "tracked"], "--robot: unknown robot 'tracked'"),
    (["--reach", "0.1"], "--reach must lie within 0.2..1.0 m"),
    (["--from", "7", "--to", "5"], "--from and --to must satisfy"),
    (["--step", "0"], "--step must lie within"),
    (["--reach", "0.9"], "out of wheeled_manipulator's reach"),
])
def test_bad_input_is_refused_in_one_line(argv, message, capsys):
    assert main(["bench", "lift", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
