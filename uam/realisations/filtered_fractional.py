r"""The filtered fractional derivative ``s^mu / (1 + s/N)^mu`` by an Oustaloup filter.

``s^mu / (1 + s/N)^mu = (N s / (s + N))^mu`` behaves as ``s^mu`` well below ``N``
and tends to ``N^mu`` above it, so the derivative's high-frequency gain is bounded
(``kd N^mu``) as with the PID's filtered derivative ``N s / (s + N)``, which it
equals at ``mu = 1``. It is realised by Oustaloup's approximation of ``p^mu``
(A. Oustaloup, F. Levron, B. Mathieu, F. M. Nanot, IEEE Trans. Circuits Syst. I
47(1), 2000, FOMCON form ``K prod_k (p + w'_k) / (p + w_k)``) with the first-order
map ``p = N s / (s + N)`` substituted: each factor stays first order,

.. math::

    \frac{p + w'}{p + w} = \frac{N + w'}{N + w}\,
    \frac{s + w' N / (N + w')}{s + w N / (N + w)},

so the filter has the order of the plain Oustaloup filter, its poles and zeros
are the plain ones pulled below ``N`` (all stable), and it matches
``(j omega N / (j omega + N))^mu`` to the Oustaloup accuracy in the band. FOPID
``realisation="filtered-oustaloup"`` (``N``: the controller's ``N``, default
``"uam.control.filter_N"``); the integral channel is the plain Oustaloup
``s^-lam``. The channel is a linear filter (:mod:`uam.realisations.lti`): no
compiled code of its own.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import lti


def _oustaloup_corners(
    mu: float, band: tuple[float, float], order: int
) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """Corner frequencies ``w'_k`` (zeros at ``-w'_k``), ``w_k`` (poles) and gain of
    Oustaloup's ``p^mu``, ``|mu| < 1``: :func:`fotf.oustaloup`'s (FOMCON) distribution,

    ``w'_k = w_b (w_h/w_b)^((k + N + (1 - mu)/2) / (2N + 1))``,
    ``w_k = w_b (w_h/w_b)^((k + N + (1 + mu)/2) / (2N + 1))``, ``k = -N..N``,
    gain ``w_h^mu`` (Oustaloup et al., IEEE Trans. Circuits Syst. I, 2000).
    """
    wb, wh = band
    j = np.arange(2 * order + 1)  # k + N
    npairs = 2 * order + 1
    return (wb * (wh / wb) ** ((j + 0.5 * (1 - mu)) / npairs),
            wb * (wh / wb) ** ((j + 0.5 * (1 + mu)) / npairs), float(wh**mu))


def filtered_oustaloup(mu: float, N: float, band: tuple[float, float], order: int) -> lti.Filter:
    """State space of the Oustaloup filter of ``(N s / (s + N))^mu`` (a series of sections).

    The sections ``(s + z_k) / (s + p_k)`` in series after the gain ``K`` give
    ``x_k' = -p_k x_k + u_k-1``, ``u_k = u_k-1 + (z_k - p_k) x_k``, ``u_0 = K e``.
    """
    wz, wp, gain = _oustaloup_corners(mu, band, order)
    z = wz * N / (N + wz)
    p = wp * N / (N + wp)
    K = gain * float(np.prod((N + wz) / (N + wp)))
    n = z.size
    A = np.diag(-p)
    for k in range(n):
        A[k, :k] = (z - p)[:k]
    return lti.Filter(A, np.full(n, K), z - p, K)


def fopid(c: Any) -> dict[str, Any]:
    """FOPID ``"filtered-oustaloup"``: ``ki Oust(s^-lam) + kd Oust((N s/(s + N))^mu)``."""
    return dict(i_kind=lti.KIND, d_kind=lti.KIND,
                i_filter=lti.oustaloup_filter(-c.lam, c.band, c.order),
                d_filter=filtered_oustaloup(c.mu, c.N, c.band, c.order))
