"""The study's statistics against values computed by hand (issue 26 item 4)."""

from __future__ import annotations

import math

import pytest

from pivotspec.study.stats import ALPHA, compare, fisher_greater, fmt_p, verdict, wilson

Z = 1.959963984540054  # the standard normal's 97.5 % quantile


def wilson_by_hand(k: int, n: int) -> tuple[float, float]:
    """The Wilson score interval from its formula (Wilson 1927)."""
    p = k / n
    centre = (p + Z * Z / (2 * n)) / (1 + Z * Z / n)
    half = Z / (1 + Z * Z / n) * math.sqrt(p * (1 - p) / n + Z * Z / (4 * n * n))
    return centre - half, centre + half


def hypergeometric_tail(k_a: int, n_a: int, k_b: int, n_b: int) -> float:
    """P(A's successes >= k_a) given the margins: the one-sided Fisher p-value by hand."""
    total, hits = n_a + n_b, k_a + k_b
    return sum(
        math.comb(hits, x) * math.comb(total - hits, n_a - x) for x in range(k_a, min(hits, n_a) + 1)
    ) / math.comb(total, n_a)


@pytest.mark.parametrize("k, n", [(6, 10), (0, 10), (10, 10), (1, 20), (17, 20)])
def test_wilson_is_the_score_interval(k, n):
    lo, hi = wilson(k, n)
    by_hand = wilson_by_hand(k, n)
    assert lo == pytest.approx(max(0.0, by_hand[0]), abs=1e-12) and hi == pytest.approx(min(1.0, by_hand[1]), abs=1e-12)


def test_wilson_of_6_in_10():
    assert wilson(6, 10) == pytest.approx((0.312674, 0.831820), abs=1e-6)


def test_wilson_stays_in_the_unit_interval_and_is_not_empty_at_the_ends():
    lo, hi = wilson(0, 20)
    assert lo == 0.0 and hi == pytest.approx(0.161125, abs=1e-6)
    lo, hi = wilson(20, 20)
    assert lo == pytest.approx(0.838875, abs=1e-6) and hi == 1.0


def test_fisher_of_20_in_20_against_0_in_20():
    # one table of the 40 choose 20 has every success in A's row
    assert fisher_greater(20, 20, 0, 20) == pytest.approx(1 / math.comb(40, 20), rel=1e-9)


@pytest.mark.parametrize("a, b", [((6, 10), (2, 10)), ((9, 10), (1, 10)), ((3, 20), (5, 20)), ((12, 20), (12, 20))])
def test_fisher_is_the_hypergeometric_tail(a, b):
    assert fisher_greater(*a, *b) == pytest.approx(hypergeometric_tail(*a, *b), rel=1e-9)


def test_fisher_is_one_sided():
    assert fisher_greater(6, 10, 2, 10) == pytest.approx(15686 / 184756, rel=1e-9)  # 0.0849
    assert fisher_greater(2, 10, 6, 10) > 0.9  # the other direction is not "bilevel > benchmark"
    assert fisher_greater(0, 10, 0, 10) == 1.0  # no success at all: nothing shown


def test_a_verdict_follows_the_tests_at_alpha():
    shown = compare(0.170, (20, 20), (0, 20))
    near = compare(0.140, (6, 10), (2, 10))
    assert shown.significant and not near.significant and ALPHA == 0.05
    line = verdict("gear1 paper floating default mu error 0.1", [near, shown], ["100 g (no replayed benchmark plan)"])
    assert line == (
        "gear1 paper floating default mu error 0.1: bilevel > benchmark at 170 g (p < 1e-4); "
        "not shown at 140 g (p = 0.085); untested at 100 g (no replayed benchmark plan)"
    )
    assert verdict("x", [near], []) == "x: bilevel > benchmark not shown at 140 g (p = 0.085)"
    assert verdict("x", [], []) == "x: nothing to compare"


def test_p_values_print_with_two_digits():
    assert [fmt_p(p) for p in (0.6, 0.0849, 0.001, 3e-5)] == ["p = 0.6", "p = 0.085", "p = 0.001", "p < 1e-4"]
