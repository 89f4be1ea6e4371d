import os

os.environ.setdefault("MPLBACKEND", "Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from problems import RNG_SEED  # noqa: E402


@pytest.fixture
def rng():
    """A generator with the suite's fixed seed: two runs give the same numbers."""
    return np.random.default_rng(RNG_SEED)
