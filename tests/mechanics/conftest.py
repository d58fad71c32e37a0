"""Fixtures for the mechanics tests (shared data lives in mech_data.py)."""

import numpy as np
import pytest


@pytest.fixture
def rng():
    """A seeded generator: the random tests are reproducible."""
    return np.random.default_rng(20220523)
