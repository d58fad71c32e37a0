"""The study's statistics: Wilson intervals of counts and one-sided Fisher exact tests.

A cell's `k` of `n` trials is a binomial count: its 95 % Wilson score interval says which
rates are compatible with it (unlike the normal approximation it stays inside [0, 1] and is not
empty at 0/n or n/n). Two formulations at the same planned mass are compared by Fisher's exact
test on their 2x2 table, one-sided: the paper's claim is that the bilevel plan pivots *more*
often, so only that direction is tested.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import binomtest, fisher_exact

#: the significance level every verdict states (one test per planned mass, uncorrected)
ALPHA = 0.05
#: the Wilson intervals' confidence level
CONFIDENCE = 0.95


def wilson(k: int, n: int, confidence: float = CONFIDENCE) -> tuple[float, float]:
    """The Wilson score interval [-] of a rate observed as `k` successes in `n` trials."""
    ci = binomtest(k, n).proportion_ci(confidence_level=confidence, method="wilson")
    return float(ci.low), float(ci.high)


def fisher_greater(k_a: int, n_a: int, k_b: int, n_b: int) -> float:
    """One-sided Fisher exact p-value of "A succeeds more often than B" from A's `k_a` of `n_a`
    and B's `k_b` of `n_b` (1.0 when the table says nothing, e.g. no success at all)."""
    _, p = fisher_exact(np.array([[k_a, n_a - k_a], [k_b, n_b - k_b]]), alternative="greater")
    return float(p)


@dataclass(frozen=True)
class Comparison:
    """Bilevel against benchmark at one planned mass [kg]: their counts and the one-sided p-value."""

    planned_mass: float
    bilevel: tuple[int, int]  # (pivoted, trials)
    benchmark: tuple[int, int]
    p_value: float

    @property
    def significant(self) -> bool:
        """Whether "bilevel pivots more often" is shown at ALPHA."""
        return self.p_value < ALPHA


def compare(planned_mass: float, bilevel: tuple[int, int], benchmark: tuple[int, int]) -> Comparison:
    """The one-sided test of bilevel > benchmark at one planned mass [kg] from (pivoted, trials) pairs."""
    return Comparison(planned_mass, bilevel, benchmark, fisher_greater(*bilevel, *benchmark))


def fmt_p(p: float) -> str:
    """`p = 0.085`: two significant digits, `p < 1e-4` below that (the exact value is in the JSON)."""
    return "p < 1e-4" if p < 1e-4 else f"p = {p:.2g}"


def verdict(label: str, comparisons: list[Comparison], untested: list[str]) -> str:
    """One line: where bilevel > benchmark is shown at ALPHA, where not (masses in g), and what
    could not be tested (`untested`: already-worded reasons, e.g. "100 g (benchmark not certified)")."""
    shown = [c for c in comparisons if c.significant]
    not_shown = [c for c in comparisons if not c.significant]
    parts = []
    if shown:
        parts.append(
            "bilevel > benchmark at " + ", ".join(f"{1e3 * c.planned_mass:g} g ({fmt_p(c.p_value)})" for c in shown)
        )
    if not_shown:
        head = "not shown" if shown else "bilevel > benchmark not shown"
        parts.append(f"{head} at " + ", ".join(f"{1e3 * c.planned_mass:g} g ({fmt_p(c.p_value)})" for c in not_shown))
    if untested:
        parts.append("untested at " + ", ".join(untested))
    return f"{label}: " + ("; ".join(parts) if parts else "nothing to compare")


__all__ = ["ALPHA", "CONFIDENCE", "Comparison", "compare", "fisher_greater", "fmt_p", "verdict", "wilson"]
