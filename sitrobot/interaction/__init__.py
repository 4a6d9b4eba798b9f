"""Repeated interaction: operator types, robot strategies and the rounds of a trial.

numpy and the situation module only (no MuJoCo): `operators` (who teleoperates the second robot,
a registry other front ends extend), `strategies` (how the autonomous robot chooses, including the
partner-modelling robot), `choosers` (both at once, or an outside agent), `view` (what both know at a
decision point), `rounds` and `record` (a trial's rounds and their JSON).
"""

from sitrobot.interaction.choosers import ExternalChooser, RoundChoice, StrategyChooser, make_chooser
from sitrobot.interaction.operators import (
    Operator,
    OperatorContext,
    OperatorKind,
    check_operator,
    make_operator,
    operator_kinds,
    register_operator,
)
from sitrobot.interaction.strategies import STRATEGY_NAMES, Strategy, check_strategy, make_strategy
from sitrobot.interaction.view import RoundView, round_view

__all__ = [
    "STRATEGY_NAMES", "ExternalChooser", "Operator", "OperatorContext", "OperatorKind", "RoundChoice",
    "RoundView", "Strategy", "StrategyChooser", "check_operator", "check_strategy", "make_chooser",
    "make_operator", "make_strategy", "operator_kinds", "register_operator", "round_view",
]
