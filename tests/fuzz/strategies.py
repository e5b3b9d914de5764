"""Hypothesis strategies shared by the uam and analysis fuzz suites: bad numbers."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

#: floats of every kind: NaN, +-inf, subnormal, huge, negative zero
ANY_FLOAT = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-300, 1e300, -1e300, 1.7e308, 5e-324]),
)

#: what a user may pass where a number is wanted
ANY_SCALAR = st.one_of(ANY_FLOAT, st.integers(-10, 10), st.booleans(), st.none(),
                       st.text(max_size=3), st.just([1.0, 2.0]), st.just(1j))


def vectors(shape):
    """Float arrays of `shape` with entries from :data:`ANY_FLOAT`."""
    return hnp.arrays(np.float64, shape, elements=ANY_FLOAT)
