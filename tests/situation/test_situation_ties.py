"""The tie rules of the action selection: `first` (the paper's) and `partner` (the partner's column)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from sitrobot.situation import TIE_RULES, OutcomeMatrix, decide, decide_batch, figure1
from sitrobot.situation.batch import partner_actions

SETTINGS = settings(max_examples=80, deadline=None)
cells = st.integers(0, 3).map(float)  # few values: ties are common


def test_dependent_balance_goes_to_the_partners_action_under_partner_and_to_cleanup_under_first():
    # V = H: max_joint [[1.5, 0], [0, 1.5]]; the partner (max_own on its [[0.5, 0], [0, 1]]) rescues
    m = figure1("dependent", victims=1, hazards=1)
    first, partner = decide(m), decide(m, tie="partner")
    assert (first.transformation, partner.transformation) == ("max_joint", "max_joint")
    np.testing.assert_array_equal(first.effective, [[1.5, 0], [0, 1.5]])
    assert (first.action_label, first.tie) == ("cleanup", "first")
    assert (partner.action_label, partner.tie) == ("rescue", "partner")
    assert partner.to_dict()["tie"] == "partner"
    assert decide_batch(m.robot[None], m.human[None], tie="partner").actions.tolist() == [1]
    assert decide_batch(m.robot[None], m.human[None]).actions.tolist() == [0]


def test_partner_rule_falls_back_to_the_first_row_when_the_partners_column_does_not_separate():
    # every row ties in every column (max_own on a robot matrix with equal rows)
    m = OutcomeMatrix([[2, 1], [2, 1]], [[0, 5], [0, 5]])
    assert decide(m, transformation="max_own", tie="partner").action_index == 0
    # rows tied at 2, the partner takes column 1 where row 1 is better
    m = OutcomeMatrix([[2, 0, 0], [1, 1, 2]], [[0, 5, 0], [0, 5, 0]])
    assert decide(m, transformation="max_own", tie="partner").action_index == 1
    assert decide(m, transformation="max_own").action_index == 0


def test_unknown_tie_rule_names_the_known_ones():
    with pytest.raises(ValueError, match="unknown tie rule 'last'; known: first, partner"):
        decide(figure1("dependent", 1, 1), tie="last")
    with pytest.raises(ValueError, match="unknown tie rule"):
        decide_batch(np.zeros((1, 2, 2)), np.zeros((1, 2, 2)), tie=None)
    assert TIE_RULES == ("first", "partner")


@st.composite
def matrices(draw):
    n, m = draw(st.integers(2, 4)), draw(st.integers(2, 4))
    return OutcomeMatrix(draw(arrays(np.float64, (n, m), elements=cells)),
                         draw(arrays(np.float64, (n, m), elements=cells)))


@SETTINGS
@given(matrices(), st.sampled_from([None, "max_own", "max_joint", "min_risk", "max_other"]))
def test_partner_rule_picks_among_the_tied_rows_the_best_in_the_partners_column(m, transformation):
    d = decide(m, transformation=transformation, tie="partner")
    effective = d.effective
    row_best = effective.max(axis=1)
    tied = np.flatnonzero(row_best == row_best.max())
    assert d.action_index in tied  # never a worse action than `first` would take
    column = int(decide(m.swapped(), transformation="max_own").action_index)  # the partner's max_own
    against = effective[tied, column]
    best = tied[against == against.max()]
    assert d.action_index == best[0]
    if len(tied) == 1:
        assert d.action_index == decide(m, transformation=transformation).action_index
    assert int(partner_actions(m.robot[None], m.human[None])[0]) == column


@SETTINGS
@given(st.integers(0, 2**32 - 1), st.sampled_from([(2, 2), (3, 2)]), st.sampled_from(TIE_RULES))
def test_batch_equals_decide_per_matrix_under_each_tie_rule(seed, shape, tie):
    rng = np.random.default_rng(seed)
    robot = rng.integers(0, 3, (40, *shape)).astype(float)
    human = rng.integers(0, 3, (40, *shape)).astype(float)
    batch = decide_batch(robot, human, tie=tie).actions
    single = [decide(OutcomeMatrix(r, h), tie=tie).action_index for r, h in zip(robot, human, strict=True)]
    assert batch.tolist() == single


def test_random_ties_under_partner_are_seeded_and_stay_among_the_best_rows():
    m = OutcomeMatrix([[1, 1], [1, 1], [0, 0]], [[0, 0], [0, 0], [0, 0]])
    picks = {decide(m, tie="partner", rng=np.random.default_rng(s)).action_index for s in range(40)}
    assert picks == {0, 1}
    a = [decide(m, tie="partner", rng=np.random.default_rng(7)).action_index for _ in range(3)]
    assert len(set(a)) == 1
