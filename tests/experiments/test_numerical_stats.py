"""The statistics of the numerical experiments on samples worked out by hand."""

import math

import pytest

from sitrobot.experiments.stats import mean_ci95, paired_p, stat_dict


def test_mean_ci95_is_the_two_sided_student_t_interval():
    # 1..5: mean 3, sample sd sqrt(2.5), t(0.975, 4 d.f.) = 2.7764451
    mean, half, n = mean_ci95([1.0, 2.0, 3.0, 4.0, 5.0])
    assert (mean, n) == (3.0, 5)
    assert half == pytest.approx(2.7764451 * math.sqrt(2.5) / math.sqrt(5), rel=1e-6)
    assert stat_dict([4.0, 6.0]) == pytest.approx({"mean": 5.0, "ci95": 12.7062047 * 1.0, "n": 2})
    with pytest.raises(ValueError, match="at least one value"):
        mean_ci95([])


def test_paired_p_pairs_the_samples():
    # differences (1, 2, 1, 2): mean 1.5, sd sqrt(1/3), t = 1.5 / (sqrt(1/3) / 2) = 5.196 on 3 d.f.
    a = [10.0, 20.0, 30.0, 40.0]
    b = [9.0, 18.0, 29.0, 38.0]
    assert paired_p(a, b) == pytest.approx(0.013846, rel=1e-3)  # unpaired, the spread hides it: p ~0.9
    assert paired_p(a, a) == 1.0
    assert paired_p([2.0, 3.0], [1.0, 2.0]) == 0.0  # the pairs always differ by the same amount
