"""Mittag-Leffler functions with one, two and three parameters.

The three-parameter (Prabhakar) function is

.. math::

    E^{\\gamma}_{\\alpha,\\beta}(z) = \\sum_{k=0}^{\\infty}
        \\frac{(\\gamma)_k\\, z^k}{k!\\, \\Gamma(\\alpha k + \\beta)},

with the Pochhammer symbol :math:`(\\gamma)_k`. It is evaluated by inverting its Laplace
transform on an optimal parabolic contour (Garrappa 2015); small arguments use the
power series.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import rgamma

from ._validate import _check_real as _check_finite_real

__all__ = ["mittag_leffler", "mittag_leffler_derivative"]

#: log of the target accuracy of one contour integral (Garrappa's default 1e-15)
_LOG_EPSILON = math.log(1e-15)
#: log of the unit round-off
_LOG_EPS = math.log(np.finfo(float).eps)
#: the power series is used for |z| below this
_SERIES_RADIUS = 0.5
#: ... and below this for alpha < 1/2
_SERIES_RADIUS_SMALL_ALPHA = 0.9
#: a contour with more than this many nodes per half is rejected for a looser tolerance
_MAX_NODES = 200


#: the supported region (see mittag_leffler, Notes): accurate to _ACCURACY there
_ALPHA_MAX = 2.5
_BETA_MAX = 5.0
_GAMMA_MAX = 3.0
#: lowest beta by range of gamma: (gamma_upto, beta_min); s^(alpha gamma - beta) grows
#: along the contour for negative beta, and poles of higher order cancel more digits
_BETA_MIN = ((1.0, -2.5), (2.0, -1.0), (3.0, 0.5))


def _beta_min(gamma: float) -> float:
    return next(low for upto, low in _BETA_MIN if gamma <= upto)


def _check_region(alpha: float, beta: float, gamma: float, what: str = "") -> None:
    """Refuse parameters outside the region where the accuracy was verified."""
    where = f" ({what})" if what else ""
    if alpha > _ALPHA_MAX:
        raise ValueError(
            f"alpha must be in (0, {_ALPHA_MAX}] (the verified region of mittag_leffler), got "
            f"{alpha}{where}"
        )
    if gamma > _GAMMA_MAX:
        raise ValueError(
            f"gamma must be in (0, {_GAMMA_MAX}] (the verified region of mittag_leffler: "
            f"beyond it the Laplace inversion loses its accuracy), got gamma={gamma}{where}"
        )
    low = _beta_min(gamma)
    if not low <= beta <= _BETA_MAX:
        raise ValueError(
            f"beta must be in [{low}, {_BETA_MAX}] for gamma={gamma} (the verified region "
            f"of mittag_leffler: beta >= -2.5, -1, 0.5 for gamma <= 1, 2, 3 and beta <= "
            f"{_BETA_MAX}), got beta={beta}{where}"
        )


def _check_real(value: Any, name: str, positive: bool) -> float:
    value = _check_finite_real(value, name)
    if positive and value <= 0:
        raise ValueError(f"{name} must be > 0, got {value}")
    return value


def _as_z(z: ArrayLike) -> np.ndarray:
    if isinstance(z, str):
        raise TypeError(f"z must be a number or an array of numbers, got the string {z!r}")
    arr = np.asarray(z)
    if arr.dtype.kind not in "biufc":
        raise TypeError(f"z must hold real or complex numbers, got dtype {arr.dtype}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("z must be finite, got non-finite values (nan or inf)")
    return arr


def mittag_leffler(
    z: ArrayLike, alpha: float, beta: float = 1.0, gamma: float = 1.0
) -> Any:
    r"""Mittag-Leffler function :math:`E^{\gamma}_{\alpha,\beta}(z)`.

    Evaluates the one-parameter (``E_alpha``), two-parameter (``E_{alpha,beta}``) and
    three-parameter Prabhakar function

    .. math::

        E^{\gamma}_{\alpha,\beta}(z) = \sum_{k=0}^{\infty}
            \frac{(\gamma)_k\, z^k}{k!\, \Gamma(\alpha k + \beta)}

    for real or complex `z` of any size. For :math:`|z| < 1/2` the power series is
    summed; elsewhere the function is the inverse Laplace transform at :math:`t = 1` of
    :math:`s^{\alpha\gamma-\beta} (s^\alpha - z)^{-\gamma}`, computed with the
    trapezoidal rule on the optimal parabolic contour of Garrappa, choosing among the
    regions between the singularities :math:`s^\alpha = z` the one with the fewest
    nodes and adding the residues of the poles it leaves to its right (integer
    ``gamma``); for non-integer ``gamma`` the contour passes to the right of all
    singularities.

    Parameters
    ----------
    z : array_like of float or complex
        Arguments; must be finite.
    alpha : float
        Order, ``0 < alpha <= 2.5``.
    beta : float, optional
        Real second parameter (default 1), ``beta <= 5`` and ``beta >= -2.5``,
        ``-1``, ``0.5`` for ``gamma <= 1``, ``<= 2``, ``<= 3``.
    gamma : float, optional
        Real third parameter, ``0 < gamma <= 3`` (default 1).

    Returns
    -------
    float, complex or ndarray
        Same shape as `z`. Real input (including integer input) gives a real result,
        since the function has real Taylor coefficients; complex input gives a complex
        result (also where its imaginary part happens to vanish). Scalars give numpy
        scalars.

    Raises
    ------
    ValueError
        If `alpha`, `beta` or `gamma` is outside the supported region (the message
        names the parameter and the range), any argument is not finite, the value
        overflows, or ``gamma != 1`` and `z` is where no accurate contour exists
        (see Notes).

    Notes
    -----
    **Supported region and accuracy.** ``0 < alpha <= 2.5``, ``0 < gamma <= 3``,
    ``beta <= 5`` and ``beta >= -2.5`` (``gamma <= 1``), ``-1`` (``gamma <= 2``),
    ``0.5`` (``gamma <= 3``), any finite `z` (for ``gamma != 1``: :math:`|z|^{1/\alpha}
    \le 250`, see below). There every returned value is within
    :math:`5 \cdot 10^{-11} \max(1, |E|)` of the exact one (verified against mpmath
    on a grid of parameters including the region's edges, with :math:`|z|` up to 200
    and :math:`|z|^{1/\alpha}` up to 250, plus the larger arguments of the test
    suite; the worst cases are at the edges: the lowest beta, ``beta = 5`` with small
    ``gamma``, ``gamma`` near 3); typically the
    error is about :math:`10^{-14}` relative to the value (absolute, about
    :math:`10^{-16}`, where the value is exponentially small, e.g. :math:`E_1(-30)`).
    For large :math:`|z|` the value is dominated by the residues
    :math:`s^{1-\beta} e^{s}/\alpha` at the poles :math:`s^\alpha = z`, whose phase
    :math:`\mathrm{Im}\, s` is large (``E_2(-x) = cos(sqrt(x))``): for ``gamma = 1``
    they are formed in extended precision (mpmath, about :math:`\log_{10}|s|` extra
    digits) from the exact double `z`, so the bound holds for every finite `z`
    (checked up to :math:`|z| = 10^{300}` for ``alpha = 2``). For integer
    ``gamma > 1`` the residues come from a double-precision circle rule, whose phase
    error grows like :math:`|z|^{1/\alpha}` units in the last place: the bound is met
    for :math:`|z|^{1/\alpha} \le 250` (the verified grid) and degrades
    proportionally beyond it.
    Outside the region ``ValueError`` is raised instead of returning a value: large
    ``gamma`` makes the poles of the Laplace transform of high order and the contour
    integral cancel catastrophically (``E^{21}_{0.7,15}(0.5)`` came out as -8.3, not
    5.7e-11), large ``beta`` makes the value tiny against the integrand
    (``1/Gamma(beta)``), and negative ``beta`` cancels digits (the integrand
    :math:`s^{\alpha\gamma-\beta}` grows along the contour: :math:`10^{-11}` relative
    for ``beta = -2.5``, ``gamma = 1``). Where the Taylor series is used
    (:math:`|z| < 1/2`, or :math:`|z| < 0.9` for ``alpha < 1/2``) it is summed until
    its tail is provably negligible. For integer ``gamma > 1`` the singularities
    :math:`s^\alpha = z` are poles of order ``gamma``, whose residues are computed by
    the trapezoidal rule on small circles (accuracy about :math:`10^{-12}`). For
    non-integer ``gamma`` they are branch points, which cannot be passed by residues:
    only arguments whose singularities on the principal sheet are close to the origin
    are supported (:math:`|\arg z| > \alpha\pi`, or :math:`|z|^{1/\alpha}` of order
    one). Where no contour meets the accuracy target (non-integer ``gamma`` far out,
    or ``gamma >= 3`` with ``alpha`` near 2 and above) ``ValueError`` is raised
    rather than an inaccurate value returned.

    The contour and its parameters follow R. Garrappa,
    "Numerical evaluation of two and three parameter Mittag-Leffler functions",
    SIAM J. Numer. Anal. 53 (2015) 1350-1369.

    Examples
    --------
    >>> import numpy as np
    >>> from fotf import mittag_leffler
    >>> float(mittag_leffler(1.0, 1.0))            # E_1(z) = exp(z)
    2.718281828459045
    >>> bool(np.isclose(mittag_leffler(-4.0, 2.0), np.cos(2.0)))   # E_2(-z^2) = cos z
    True
    >>> bool(np.isclose(mittag_leffler(-1000.0, 0.5), 1 / (1000 * np.sqrt(np.pi)),
    ...                 rtol=1e-5))
    True
    """
    alpha = _check_real(alpha, "alpha", positive=True)
    beta = _check_real(beta, "beta", positive=False)
    gamma = _check_real(gamma, "gamma", positive=True)
    _check_region(alpha, beta, gamma)
    arr = _as_z(z)
    real_input = arr.dtype.kind != "c"
    flat = arr.astype(complex).ravel()
    out = np.empty(flat.shape, dtype=complex)
    # for alpha < 1/2 the contour is worst near the origin (the singularities
    # z^(1/alpha) crowd it) while the series still converges fast: use it further out
    radius = _SERIES_RADIUS if alpha >= 0.5 else _SERIES_RADIUS_SMALL_ALPHA
    small = np.abs(flat) < radius
    if np.any(small):
        out[small] = _series(flat[small], alpha, beta, gamma)
    for idx in np.flatnonzero(~small):
        zk = flat[idx]
        if real_input:
            zk = complex(zk.real, 0.0)
        out[idx] = _lt_inversion(zk, alpha, beta, gamma)
    out = out.reshape(arr.shape)
    if real_input:
        out = out.real.copy()
    return out[()]


def mittag_leffler_derivative(
    z: ArrayLike, alpha: float, beta: float = 1.0, gamma: float = 1.0, order: int = 1
) -> Any:
    r"""Derivative of :math:`E^{\gamma}_{\alpha,\beta}(z)` with respect to `z`.

    Uses the identity

    .. math::

        \frac{d^k}{dz^k} E^{\gamma}_{\alpha,\beta}(z) =
            (\gamma)_k\, E^{\gamma+k}_{\alpha,\beta + k\alpha}(z),

    obtained by differentiating the series term by term (as in R. Garrappa, SIAM J.
    Numer. Anal. 53 (2015) 1350-1369), and evaluates the right side with
    :func:`mittag_leffler`; integer `gamma` keeps ``gamma + k`` an integer, for which
    the poles are handled by residues.

    Parameters
    ----------
    z : array_like of float or complex
        Arguments; must be finite.
    alpha : float
        Order ``alpha > 0``.
    beta : float, optional
        Real second parameter (default 1).
    gamma : float, optional
        Third parameter ``gamma > 0`` (default 1).
    order : int, optional
        Order ``k >= 0`` of the derivative (default 1). The function
        ``E^{gamma+k}_{alpha, beta+k alpha}`` must lie in the supported region of
        :func:`mittag_leffler` (``gamma + k <= 3``, ``beta + k alpha <= 5``), else
        ``ValueError``: for ``E_alpha`` (``gamma = 1``) derivatives up to order 2.

    Returns
    -------
    float, complex or ndarray
        Same shape and type rules as :func:`mittag_leffler`.

    Examples
    --------
    >>> import numpy as np
    >>> from fotf import mittag_leffler_derivative
    >>> bool(np.isclose(mittag_leffler_derivative(0.7, 1.0), np.exp(0.7)))
    True
    """
    if isinstance(order, bool) or not isinstance(order, numbers.Integral) or order < 0:
        raise ValueError(f"order must be an integer >= 0, got {order!r}")
    alpha = _check_real(alpha, "alpha", positive=True)
    beta = _check_real(beta, "beta", positive=False)
    gamma = _check_real(gamma, "gamma", positive=True)
    _check_region(
        alpha, beta + order * alpha, gamma + order,
        f"order={order} needs E^(gamma + order)_(alpha, beta + order*alpha) = "
        f"E^{gamma + order:g}_({alpha:g}, {beta + order * alpha:g})",
    )
    factor = 1.0
    for j in range(order):
        factor *= gamma + j
    return factor * mittag_leffler(z, alpha, beta + order * alpha, gamma + order)


# --------------------------------------------------------------------- series
def _series(z: np.ndarray, alpha: float, beta: float, gamma: float) -> np.ndarray:
    """Taylor series for |z| < 1/2 (terms decay at least like 2^-k)."""
    total = np.zeros(z.shape, dtype=complex)
    power = np.ones(z.shape, dtype=complex)
    coef = 1.0  # (gamma)_k / k!
    zmax = float(np.max(np.abs(z)))
    for k in range(4000):
        term_scale = abs(coef) * zmax**k * abs(float(rgamma(alpha * k + beta)))
        total += coef * float(rgamma(alpha * k + beta)) * power
        # once alpha k + beta > 2, 1/Gamma decreases and (gamma)_k/k! grows at most
        # polynomially, so a negligible term bounds the tail; before that a term can
        # vanish at a pole of Gamma (alpha k + beta = 0, -1, ...) without the tail
        # being small
        if (
            k > 5
            and alpha * k + beta > 2.0
            and term_scale < 1e-17 * max(1.0, float(np.max(np.abs(total))))
        ):
            break
        power = power * z
        coef *= (gamma + k) / (k + 1)
    return total


# ------------------------------------------------------------ contour method
def _lt_inversion(z: complex, alpha: float, beta: float, gamma: float) -> complex:
    """Garrappa's inversion of s^(alpha*gamma - beta) / (s^alpha - z)^gamma at t = 1."""
    log_epsilon = _LOG_EPSILON
    theta = math.atan2(z.imag, z.real)
    # singularities s^alpha = z on the principal sheet: |theta + 2 k pi| < alpha pi
    kmin = math.ceil(-alpha / 2 - theta / (2 * math.pi))
    kmax = math.floor(alpha / 2 - theta / (2 * math.pi))
    branches = [k for k in range(kmin, kmax + 1)
                if abs((theta + 2 * k * math.pi) / alpha) < math.pi]
    s_star = [_pole(z, k, alpha) for k in branches]
    phi = [(s.real + abs(s)) / 2 for s in s_star]
    order = sorted(range(len(s_star)), key=lambda i: phi[i])
    s_star = [s_star[i] for i in order if phi[i] > 1e-15]
    branch_of = {s_star_i: branches[i] for i, s_star_i in zip(
        [i for i in order if phi[i] > 1e-15], s_star, strict=True)}
    phi = [phi[i] for i in order if phi[i] > 1e-15]
    # for integer gamma the singularities s^alpha = z are poles (of order gamma)
    residues_allowed = float(gamma).is_integer()
    # singularities: the origin, then the poles sorted by phi
    s_all = [0j, *s_star]
    phi_all = [0.0, *phi]
    n_sing = len(s_all)
    strength_left = [max(0.0, -2 * (alpha * gamma - beta + 1)), *([gamma] * (n_sing - 1))]
    strength_right = [*([gamma] * (n_sing - 1)), math.inf]
    phi_all.append(math.inf)
    while True:
        limit = log_epsilon - _LOG_EPS
        regions = [
            j
            for j in range(n_sing)
            if phi_all[j] < limit and phi_all[j] < phi_all[j + 1]
        ]
        if not residues_allowed:
            # without residues the contour must leave every singularity to its left
            regions = [j for j in regions if j == n_sing - 1]
        if not regions:
            raise ValueError(
                f"mittag_leffler: non-integer gamma is supported only where the "
                f"singularities s**alpha = z of the Laplace transform stay near the origin "
                f"(|z|**(1/alpha) small or |arg z| > alpha*pi); got z = {z}, "
                f"alpha = {alpha}, gamma = {gamma}"
            )
        best = None
        for j in regions:
            if j < n_sing - 1:
                params = _optimal_param_rb(
                    phi_all[j], phi_all[j + 1], strength_left[j], strength_right[j],
                    log_epsilon,
                )
            else:
                params = _optimal_param_ru(phi_all[j], strength_left[j], log_epsilon)
            if params is not None and (best is None or params[2] < best[1][2]):
                best = (j, params)
        if best is not None and best[1][2] <= _MAX_NODES:
            break
        log_epsilon += math.log(10.0)
        if log_epsilon > -10 * math.log(10.0):
            raise ValueError(
                f"mittag_leffler: no accurate contour found for z = {z}, alpha = {alpha}, "
                f"beta = {beta}, gamma = {gamma}"
            )
    j, (mu, h, n_nodes) = best
    u = h * np.arange(-n_nodes, n_nodes + 1)
    s = mu * (1j * u + 1) ** 2
    ds = 2 * mu * (1j - u)
    log_s = np.log(s)
    values = np.exp(s - beta * log_s - gamma * np.log(1 - z * np.exp(-alpha * log_s)))
    integral = h * np.sum(values * ds) / (2j * math.pi)
    residues = 0j
    with np.errstate(over="ignore", invalid="ignore"):
        # overflow is reported below as a ValueError
        for sj in s_all[j + 1 :]:
            if gamma == 1.0:
                # residue of e^s s^(alpha - beta) / (s^alpha - z) at s^alpha = z
                residues += _simple_residue(z, branch_of[sj], alpha, beta)
            else:
                residues += _residue_on_circle(sj, s_all, z, alpha, beta, gamma)
        result = complex(integral + residues)
    if not (math.isfinite(result.real) and math.isfinite(result.imag)):
        raise ValueError(
            f"mittag_leffler: the value at z = {z} overflows double precision "
            f"(alpha = {alpha}, beta = {beta}, gamma = {gamma})"
        )
    return result


def _pole(z: complex, k: int, alpha: float) -> complex:
    """The singularity ``s = |z|^(1/alpha) e^{j (arg z + 2 k pi)/alpha}`` (double)."""
    a = (math.atan2(z.imag, z.real) + 2 * k * math.pi) / alpha
    return abs(z) ** (1 / alpha) * complex(math.cos(a), math.sin(a))


def _simple_residue(z: complex, k: int, alpha: float, beta: float) -> complex:
    """Residue ``s^(1-beta) e^s / alpha`` at the simple pole ``s^alpha = z`` of branch `k`.

    The pole and the exponential are formed in extended precision (mpmath, with
    about ``log10 |s|`` extra digits) from the exact double `z`: ``e^s`` has
    condition number ``|s|``, so in double precision the phase of ``e^{j Im s}``
    would be off by ``|s|`` units in the last place (5.7e-11 for ``E_2(-10^12)``).
    """
    import mpmath

    extra = max(0, int(math.log10(max(abs(z), 1.0)) / alpha)) + 10
    with mpmath.workdps(17 + extra):
        zm = mpmath.mpc(z.real, z.imag)
        log_s = (mpmath.log(abs(zm)) + 1j * (mpmath.arg(zm) + 2 * k * mpmath.pi)) / alpha
        value = mpmath.exp(log_s * (1 - beta) + mpmath.exp(log_s)) / alpha
        return complex(value)


def _residue_on_circle(
    sj: complex, s_all: list[complex], z: complex, alpha: float, beta: float, gamma: float
) -> complex:
    """Residue at the pole sj of order gamma (an integer), by the trapezoidal rule.

    On a circle of radius rho about sj, at most half the distance to the other
    singularities and to the branch cut, the rule converges like 2^-M for M nodes.
    """
    dist = [abs(s - sj) for s in s_all if s != sj]
    if sj.real < 0:
        dist.append(abs(sj.imag))
    # a radius above 1 would let e^s vary by more than e^(2 rho) around the circle
    rho = min(0.5 * min(dist), 1.0)
    theta = 2 * math.pi * np.arange(64) / 64
    circle = sj + rho * np.exp(1j * theta)
    log_s = np.log(circle)
    values = np.exp(circle - beta * log_s - gamma * np.log(1 - z * np.exp(-alpha * log_s)))
    # (1/2 pi i) contour integral of g(s) ds with ds = i rho e^{i theta} d theta
    return complex(rho * np.mean(values * np.exp(1j * theta)))


def _optimal_param_rb(
    phi_j: float, phi_j1: float, p: float, q: float, log_epsilon: float
) -> tuple[float, float, int] | None:
    """Parabola between two singularities (Garrappa 2015), at t = 1."""
    fac = 1.01
    f_max = math.exp(log_epsilon - _LOG_EPS)
    sq_j = math.sqrt(phi_j)
    threshold = 2 * math.sqrt(log_epsilon - _LOG_EPS)
    sq_j1 = min(math.sqrt(phi_j1), threshold - sq_j)
    if sq_j1 <= sq_j:
        return None
    small = 1e-14
    if p < small and q < small:
        sqb_j, sqb_j1 = sq_j, sq_j1
        f_bar = 1.0
    elif p < small:
        sqb_j = sq_j
        f_min = fac * (sq_j / (sq_j1 - sq_j)) ** q if sq_j > 0 else fac
        if f_min >= f_max:
            return None
        f_bar = f_min + f_min / f_max * (f_max - f_min)
        fq = f_bar ** (-1 / q)
        sqb_j1 = (2 * sq_j1 - fq * sq_j) / (2 + fq)
    elif q < small:
        sqb_j1 = sq_j1
        f_min = fac * (sq_j1 / (sq_j1 - sq_j)) ** p
        if f_min >= f_max:
            return None
        f_bar = f_min + f_min / f_max * (f_max - f_min)
        fp = f_bar ** (-1 / p)
        sqb_j = (2 * sq_j + fp * sq_j1) / (2 - fp)
    else:
        f_min = fac * (sq_j + sq_j1) / (sq_j1 - sq_j) ** max(p, q)
        if f_min >= f_max:
            return None
        f_min = max(f_min, 1.5)
        f_bar = f_min + f_min / f_max * (f_max - f_min)
        fp = f_bar ** (-1 / p)
        fq = f_bar ** (-1 / q)
        w = -phi_j1 / log_epsilon
        den = 2 + w - (1 + w) * fp + fq
        sqb_j = ((2 + w + fq) * sq_j + fp * sq_j1) / den
        sqb_j1 = (-(1 + w) * fq * sq_j + (2 + w - (1 + w) * fp) * sq_j1) / den
    log_eps_j = log_epsilon - math.log(f_bar)
    w = -(sqb_j1**2) / log_eps_j
    mu = (((1 + w) * sqb_j + sqb_j1) / (2 + w)) ** 2
    h = -2 * math.pi / log_eps_j * (sqb_j1 - sqb_j) / ((1 + w) * sqb_j + sqb_j1)
    if not (mu > 0 and h > 0):
        return None
    n_nodes = math.ceil(math.sqrt(1 - log_eps_j / mu) / h)
    return mu, h, n_nodes


def _optimal_param_ru(
    phi_j: float, p: float, log_epsilon: float
) -> tuple[float, float, int] | None:
    """Parabola to the right of the last singularity (Garrappa 2015), at t = 1."""
    sq_phi = math.sqrt(phi_j)
    phib = phi_j * 1.01 if phi_j > 0 else 0.01
    sq_phib = math.sqrt(phib)
    f_min, f_max, f_tar = 1.0, 10.0, 5.0
    for _ in range(100):
        log_eps_phi = log_epsilon / phib
        n_nodes = math.ceil(phib / math.pi * (1 - 3 * log_eps_phi / 2
                                              + math.sqrt(1 - 2 * log_eps_phi)))
        a_par = math.pi * n_nodes / phib
        sq_mu = sq_phib * abs(4 - a_par) / abs(7 - math.sqrt(1 + 12 * a_par))
        f_bar = ((sq_phib - sq_phi) / sq_mu) ** (-p)
        if p < 1e-14 or f_min < f_bar < f_max:
            break
        sq_phib = f_tar ** (-1 / p) * sq_mu + sq_phi
        phib = sq_phib**2
    mu = sq_mu**2
    h = (-3 * a_par - 2 + 2 * math.sqrt(1 + 12 * a_par)) / (4 - a_par) / n_nodes
    threshold = log_epsilon - _LOG_EPS
    if mu > threshold:
        # keep the round-off under control: move the contour left, pay in nodes
        big_q = 0.0 if abs(p) < 1e-14 else f_tar ** (-1 / p) * math.sqrt(mu)
        phib = (big_q + sq_phi) ** 2
        if phib >= threshold:
            return None
        w = math.sqrt(-_LOG_EPS / threshold)
        u = math.sqrt(-phib / _LOG_EPS)
        mu = threshold
        n_nodes = math.ceil(w * log_epsilon / (2 * math.pi * (u * w - 1)))
        h = w / n_nodes
    return mu, h, n_nodes
