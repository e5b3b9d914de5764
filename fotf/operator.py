"""Streaming fractional derivatives and integrals with full memory.

:class:`FractionalOperator` applies ``D^alpha`` (``alpha > 0``) or the integral
``I^-alpha`` (``alpha < 0``) to a signal sample by sample,

.. math::

    y_n = \\sum_{j=0}^{n} w_j\\, z_{n-j}, \\qquad w_j = h^{-\\alpha} \\omega_j ,

with the Grünwald–Letnikov (``method="gl"``) or Lubich BDF (``method="flmm"``)
weights ``omega_j`` of :mod:`fotf.weights`, and ``z`` the working signal
(``z_k = x_k - x_0`` for the Caputo definition, ``z_k = x_k`` for
Riemann–Liouville). The memory is never truncated. The sum is split as in
Hairer, Lubich and Schlichte's fast convolution: the lower-triangular Toeplitz
matrix is tiled by squares of sizes ``B, 2B, 4B, ...`` (``B`` = :attr:`block`);
each square is evaluated once, by FFT (direct sums for small squares), as soon as
its input samples are committed, and added to a far-field accumulator. The cost
is ``O(N log^2 N)`` for ``N`` samples instead of ``O(N^2)``, and the result equals
the direct sum to round-off.

.. rubric:: Using the operator inside compiled loops

A numba (or any compiled) loop can use the same machinery block by block:

* :attr:`FractionalOperator.weights` -- the scaled weights ``w_j`` (only
  ``w[0:B]`` are needed inside the loop);
* :meth:`FractionalOperator.far_field` -- at the start of a block of ``B`` steps,
  the contribution ``F[i]`` (``i = 0 .. B-1``) of every sample committed so far to
  the outputs of this block; shape ``(B,) + shape``;
* :meth:`FractionalOperator.commit_block` -- append the ``B`` raw samples of the
  finished block (exactly ``B``; the operator subtracts ``x_0`` itself).

Inside the block, with ``n0`` the index of its first sample and ``z = x - x0``
(Caputo, ``x0`` the very first sample of the signal, i.e. ``x[0]`` of the first
block) or ``z = x`` (Riemann–Liouville):

.. math::

    y_{n_0 + i} = F[i] + \\sum_{j=0}^{i} w_j\\, z_{n_0 + i - j}.

No starting-weight correction is applied (none is needed for the first-order GL
method; for ``"flmm"`` the order ``p`` is reached for signals with
``z(t) = O(t^{p-1})`` at the start, e.g. smooth ``z`` with ``z(0) = 0``: order 2 for
BDF2 with the Caputo subtraction). A trailing partial block is simply not committed;
to continue afterwards feed those samples to :meth:`FractionalOperator.step`, which
shares the same state. Example (the loop body is plain Python here; decorate an
equivalent function with ``numba.njit`` in real code):

>>> import numpy as np
>>> from fotf.operator import FractionalOperator
>>> op = FractionalOperator(0.5, 1e-2, definition="riemann-liouville")
>>> B = op.block
>>> x = np.ones(4 * B)
>>> w = op.weights
>>> y = np.empty_like(x)
>>> for n0 in range(0, x.size, B):
...     F = op.far_field()
...     for i in range(B):
...         acc = F[i]
...         for j in range(i + 1):
...             acc += w[j] * x[n0 + i - j]
...         y[n0 + i] = acc
...     op.commit_block(x[n0:n0 + B])
>>> direct = np.convolve(x, w[:x.size])[:x.size]
>>> bool(np.max(np.abs(y - direct)) < 1e-12 * np.max(np.abs(direct)))
True

Conventions: ``alpha = 0`` is the identity (the input is returned unchanged, for
both definitions). The Caputo definition is supported for ``alpha <= 1`` and is the
Riemann–Liouville operator applied to ``x - x_0``; the initial value ``x_0`` is the
first sample, so a signal that jumps right after ``t = 0`` has that jump inside its
Caputo derivative. For integrals (``alpha < 0``) both definitions coincide.
"""

from __future__ import annotations

import functools
import math
import numbers
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import fft as sfft

from ._validate import _check_band, _check_int, _check_real
from .approx_methods import _oustaloup_frac
from .config import get_default
from .weights import gl_weights, lubich_weights

__all__ = ["FractionalOperator", "direct_convolution"]

_METHODS = ("gl", "flmm", "oustaloup")
_DEFINITIONS = ("caputo", "riemann-liouville")
#: squares up to this size (samples) are summed directly, larger ones by FFT
_DIRECT_MAX = 128


# ----------------------------------------------------------------- numba kernels
def _njit_on_first_call(func: Any) -> Any:
    """``numba.njit(cache=True)(func)``, compiled (and numba imported) at the first call.

    Importing numba costs about 0.2 s; ``import fotf`` should not pay it for users
    who never build a :class:`FractionalOperator`.
    """
    dispatcher = None

    @functools.wraps(func)
    def call(*args: Any) -> Any:
        nonlocal dispatcher
        if dispatcher is None:
            import numba

            dispatcher = numba.njit(cache=True)(func)
        return dispatcher(*args)

    return call


@_njit_on_first_call
def _near_step(w, zb, i, F, out):  # pragma: no cover - compiled
    """out[c] = F[i, c] + sum_{j<=i} w[j] zb[i-j, c]."""
    nc = zb.shape[1]
    for c in range(nc):
        acc = F[i, c]
        for j in range(i + 1):
            acc += w[j] * zb[i - j, c]
        out[c] = acc


@_njit_on_first_call
def _near_step_scalar(w, zb, i, F):  # pragma: no cover - compiled
    """F[i, 0] + sum_{j<=i} w[j] zb[i-j, 0] for a scalar signal."""
    acc = F[i, 0]
    for j in range(i + 1):
        acc += w[j] * zb[i - j, 0]
    return acc


@_njit_on_first_call
def _near_block(w, zb, F, out):  # pragma: no cover - compiled
    """out[i, c] = F[i, c] + sum_{j<=i} w[j] zb[i-j, c] for a whole block."""
    nb, nc = zb.shape
    for i in range(nb):
        for c in range(nc):
            acc = F[i, c]
            for j in range(i + 1):
                acc += w[j] * zb[i - j, c]
            out[i, c] = acc


@_njit_on_first_call
def _foh_filter(E, g0, g1, res, gain, zprev, zcur, state, out):  # pragma: no cover
    """One step of the diagonal first-order-hold filter for every channel."""
    npol = E.shape[0]
    nc = zcur.shape[0]
    for c in range(nc):
        acc = zcur[c]
        for k in range(npol):
            s = E[k] * state[k, c] + (g0[k] - g1[k]) * zprev[c] + g1[k] * zcur[c]
            state[k, c] = s
            acc += res[k] * s
        out[c] = gain * acc


def direct_convolution(weights: ArrayLike, x: ArrayLike) -> NDArray[np.float64]:
    """Full-memory sum ``y_n = sum_{j<=n} w_j x_{n-j}`` evaluated directly.

    The ``O(N^2)`` reference for :class:`FractionalOperator` (``numpy.convolve``
    sums the products directly, no FFT).

    Parameters
    ----------
    weights : array_like, shape (M,)
        Weights ``w_j`` with ``M >= len(x)``.
    x : array_like, shape (N,) or (N, ...)
        Samples; further axes are channels.

    Returns
    -------
    ndarray
        ``y`` with the shape of `x`.

    Examples
    --------
    >>> from fotf.operator import direct_convolution
    >>> direct_convolution([1.0, 1.0, 1.0], [1.0, 2.0, 3.0]).tolist()
    [1.0, 3.0, 6.0]
    """
    w = np.asarray(weights, dtype=float)
    xa = np.asarray(x, dtype=float)
    n = xa.shape[0]
    if w.ndim != 1 or w.size < n:
        raise ValueError(f"weights must be 1-D with at least len(x) = {n} entries, got {w.shape}")
    flat = xa.reshape(n, -1)
    out = np.empty_like(flat)
    for c in range(flat.shape[1]):
        out[:, c] = np.convolve(flat[:, c], w[:n])[:n]
    return out.reshape(xa.shape)


class FractionalOperator:
    r"""Streaming fractional derivative or integral with full memory.

    ``op.step(x_k)`` returns ``y_k ~ D^alpha x (t_k)`` for ``alpha > 0`` or
    ``I^{-alpha} x (t_k)`` for ``alpha < 0``, ``t_k = k dt``, using every sample
    since the last :meth:`reset`. See the module docstring for the block interface
    used from compiled loops ("Using the operator inside compiled loops").

    Parameters
    ----------
    alpha : float
        Order; ``alpha = 0`` is the identity.
    dt : float
        Sample time ``> 0``.
    method : {"gl", "flmm", "oustaloup"}, optional
        ``"gl"``: Grünwald–Letnikov (first order); ``"flmm"``: Lubich's fractional
        BDF weights of order `order` (2 or 3, default 2; without starting
        weights, so the achieved order depends on the signal at ``t = 0``, see
        Notes); ``"oustaloup"``: an
        Oustaloup rational approximation of ``s^alpha`` (``|alpha| < 1``) in
        `band` with `order` (``2 order + 1`` pole/zero pairs), realised as a
        diagonal state-space filter discretised exactly for a piecewise-linear
        (first-order-hold) input. Only ``"gl"`` and ``"flmm"`` have full memory
        and the block interface.
    shape : tuple of int, optional
        Shape of one sample (channels), ``()`` for a scalar signal.
    definition : {"caputo", "riemann-liouville"}, optional
        Caputo (default, ``alpha <= 1``) applies the operator to ``x - x_0``.
    band : (float, float), optional
        Band of the Oustaloup approximation in rad/s; default ``"approx.band"``.
    order : int, optional
        ``"flmm"``: BDF order 2 or 3; ``"oustaloup"``: ``N`` (default
        ``"approx.order"``); must be ``None`` or 1 for ``"gl"``.
    block : int, optional
        Base block size ``B`` of the fast convolution (power of two, default 64).

    Notes
    -----
    Accuracy: no starting weights are applied (the output is exactly the
    convolution sum, see the module docstring), so the order of ``"flmm"`` is
    that of the working signal ``z`` at ``t = 0``: order ``p`` needs
    ``z(t) = O(t^{p-1})``. For a smooth signal this gives

    * Caputo (``z(0) = 0``): order 2 for BDF2 and for BDF3 (order 3 only if
      also ``x'(0) = 0``);
    * Riemann-Liouville, and every integral (``alpha < 0``), of a signal with
      ``x(0) != 0`` (e.g. of a step): order 1, like ``"gl"``.

    :func:`fotf.forced_response` treats the start exactly and keeps order ``p``.

    Fast convolution: E. Hairer, C. Lubich, M. Schlichte, "Fast numerical solution
    of nonlinear Volterra convolution equations", SIAM J. Sci. Stat. Comput. 6(3),
    532-541, 1985. Weights: C. Lubich, "Discretized fractional calculus", SIAM J.
    Math. Anal. 17(3), 704-719, 1986. Oustaloup filter: A. Oustaloup et al., IEEE
    Trans. Circuits Syst. I 47(1), 2000.

    Examples
    --------
    Half-integral of a unit step, ``I^0.5 1 = 2 sqrt(t / pi)``:

    >>> import numpy as np
    >>> from fotf.operator import FractionalOperator
    >>> op = FractionalOperator(-0.5, 1e-3, method="flmm")
    >>> y = op.process(np.ones(1001))
    >>> bool(abs(y[-1] - 2 * np.sqrt(1.0 / np.pi)) < 1e-3)
    True
    """

    def __init__(
        self,
        alpha: float,
        dt: float,
        method: str = "gl",
        shape: tuple[int, ...] = (),
        definition: str = "caputo",
        band: tuple[float, float] | None = None,
        order: int | None = None,
        block: int = 64,
    ) -> None:
        self.alpha = _check_real(alpha, "alpha")
        dt = _check_real(dt, "dt")
        if dt <= 0:
            raise ValueError(f"dt must be > 0, got {dt}")
        self.dt = dt
        if method not in _METHODS:
            raise ValueError(f"method must be one of {_METHODS}, got {method!r}")
        self.method = method
        if definition not in _DEFINITIONS:
            raise ValueError(f"definition must be one of {_DEFINITIONS}, got {definition!r}")
        if definition == "caputo" and self.alpha > 1:
            raise ValueError(
                "definition='caputo' needs alpha <= 1 (only x(0) is subtracted), "
                f"got alpha = {self.alpha}; use definition='riemann-liouville'"
            )
        self.definition = definition
        try:
            self.shape = tuple(int(s) for s in shape)
        except TypeError:
            raise TypeError(f"shape must be a tuple of ints, got {shape!r}") from None
        if any(s <= 0 for s in self.shape):
            raise ValueError(f"shape must hold positive ints, got {shape!r}")
        self._nc = int(np.prod(self.shape, dtype=int))
        if not isinstance(block, numbers.Integral) or block < 1 or block & (block - 1):
            raise ValueError(f"block must be a power of two >= 1, got {block!r}")
        self._B = int(block)
        self._subtract = definition == "caputo" and self.alpha > 0
        self._scalar_fast = self.shape == () and method != "oustaloup" and self.alpha != 0.0
        if method == "oustaloup":
            if not abs(self.alpha) < 1.0:
                raise ValueError(
                    f"method='oustaloup' needs |alpha| < 1 (alpha = 0 is the identity), "
                    f"got alpha = {self.alpha}"
                )
            # the checks of fotf.oustaloup, with the same defaults and messages
            self.band = _check_band(band)
            self.order = _check_int(get_default("approx.order", order), "order", 0)
            self._setup_oustaloup()
        else:
            self.band = None
            if method == "gl":
                if order not in (None, 1):
                    raise ValueError(f"order must be None or 1 for method='gl', got {order!r}")
                self.order = 1
            else:
                order = 2 if order is None else order
                if order not in (2, 3) or isinstance(order, bool):
                    raise ValueError(f"order must be 2 or 3 for method='flmm', got {order!r}")
                self.order = int(order)
            self._cap = 0
            self._w = np.zeros(0)
        self.reset()

    # ------------------------------------------------------------- properties
    @property
    def block(self) -> int:
        """Base block size ``B`` of the block interface."""
        return self._B

    @property
    def weights(self) -> NDArray[np.float64]:
        """Scaled weights ``w_j = dt^-alpha omega_j`` for the current capacity.

        At least :attr:`block` long; call :meth:`reserve` for more.
        """
        self._require_memory("weights")
        return self._w[: self._cap]

    @property
    def x0(self) -> NDArray[np.float64] | float | None:
        """Initial value subtracted by the Caputo definition (``None`` before data)."""
        if self._x0 is None:
            return None
        return float(self._x0[0]) if self.shape == () else self._x0.reshape(self.shape).copy()

    @property
    def n_samples(self) -> int:
        """Number of samples processed since the last :meth:`reset`."""
        return self._n

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Forget all samples (start again at ``t = 0``).

        Examples
        --------
        >>> from fotf.operator import FractionalOperator
        >>> op = FractionalOperator(1.0, 0.5, definition="riemann-liouville")
        >>> op.step(1.0), op.step(3.0)
        (2.0, 4.0)
        >>> op.reset(); op.step(1.0)
        2.0
        """
        self._n = 0
        self._x0 = None
        self._ybuf = np.zeros(self._nc)
        if self.method == "oustaloup":
            self._state = np.zeros((self._E.size, self._nc))
            self._zprev = np.zeros(self._nc)
            return
        self._q = 0  # committed blocks
        self._i = 0  # samples in the pending block
        self._zb = np.zeros((self._B, self._nc))
        self._fft_cache: dict[int, NDArray] = {}
        self._pad: dict[int, NDArray] = {}  # zero-padded FFT work buffers
        self._grow(max(self._cap, 8 * self._B))
        self._z[:] = 0.0
        self._acc[:] = 0.0
        self._F = self._acc[:, 0 : self._B].T

    def reserve(self, n: int) -> None:
        """Make room for `n` samples (weights and buffers), e.g. before a compiled loop.

        Parameters
        ----------
        n : int
            Number of samples.

        Examples
        --------
        >>> from fotf.operator import FractionalOperator
        >>> op = FractionalOperator(0.5, 1e-3)
        >>> op.reserve(5000); op.weights.size >= 5000
        True
        """
        self._require_memory("reserve")
        if not isinstance(n, numbers.Integral) or n < 0:
            raise ValueError(f"n must be an int >= 0, got {n!r}")
        self._grow(int(n))

    def _require_memory(self, what: str) -> None:
        if self.method == "oustaloup":
            raise ValueError(f"{what} needs method 'gl' or 'flmm', not 'oustaloup'")

    def _grow(self, n: int) -> None:
        cap = max(self._cap, self._B)
        while cap < n:
            cap *= 2
        if cap == self._cap:
            return
        if self.alpha == 0.0:
            omega = np.zeros(cap)
            omega[0] = 1.0
        elif self.method == "gl":
            omega = gl_weights(self.alpha, cap)
        else:
            omega = lubich_weights(self.alpha, cap, self.order)
        self._w = omega * self.dt ** (-self.alpha)
        self._w.setflags(write=False)  # handed out by the weights property
        # channel-major storage: contiguous FFTs and direct sums along time
        z = np.zeros((self._nc, cap))
        acc = np.zeros((self._nc, cap))
        if self._cap:
            z[:, : self._cap] = self._z
            acc[:, : self._cap] = self._acc
        self._z, self._acc, self._cap = z, acc, cap
        self._fft_cache = {}

    # ------------------------------------------------------------ block level
    def _as_samples(self, x: Any, name: str, lead: int | None) -> NDArray[np.float64]:
        arr = np.asarray(x, dtype=float)
        want = self.shape if lead is None else (lead, *self.shape)
        if arr.shape != want:
            raise ValueError(f"{name} must have shape {want}, got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} must be finite, got NaN or inf")
        return arr.reshape(-1, self._nc) if lead is not None else arr.reshape(self._nc)

    def far_field(self) -> NDArray[np.float64]:
        """Contributions of all committed samples to the next block's outputs.

        Returns
        -------
        ndarray, shape ``(block,) + shape``
            ``F[i]`` for the outputs ``n0 + i``, ``n0`` = number of committed samples.

        Examples
        --------
        >>> import numpy as np
        >>> from fotf.operator import FractionalOperator
        >>> op = FractionalOperator(-1.0, 1.0, block=2)     # running sum
        >>> op.commit_block(np.array([1.0, 2.0]))
        >>> op.far_field().tolist()
        [3.0, 3.0]
        """
        self._require_memory("far_field")
        if self._i:
            raise ValueError("far_field needs a block boundary; step() left a partial block")
        return self._F.reshape((self._B, *self.shape)).copy()

    def commit_block(self, x_block: ArrayLike) -> None:
        """Append one block of exactly :attr:`block` raw samples.

        Parameters
        ----------
        x_block : array_like, shape ``(block,) + shape``
            The samples ``x_{n0} .. x_{n0+B-1}`` (not shifted by ``x_0``).

        Examples
        --------
        >>> import numpy as np
        >>> from fotf.operator import FractionalOperator
        >>> op = FractionalOperator(0.5, 0.1, block=4)
        >>> op.commit_block(np.arange(4.0)); op.n_samples
        4
        """
        self._require_memory("commit_block")
        if self._i:
            raise ValueError("commit_block needs a block boundary; step() left a partial block")
        xb = self._as_samples(x_block, "x_block", self._B)
        if self._x0 is None:
            self._x0 = xb[0].copy() if self._subtract else np.zeros(self._nc)
        self._commit_z(xb - self._x0)

    def _commit_z(self, zb: NDArray[np.float64]) -> None:
        B = self._B
        q = self._q
        if (q + 1) * B > self._cap:
            self._grow((q + 1) * B)
        self._z[:, q * B : (q + 1) * B] = zb.T
        q += 1
        self._q = q
        self._n = q * B
        level = (q & -q).bit_length() - 1  # trailing zeros of q
        m = B << level
        n0 = q * B
        if n0 + m > self._cap:
            self._grow(n0 + m)
        k0 = n0 - m
        kernel = self._square_kernel(level, m)
        if m <= _DIRECT_MAX:
            # small square: Toeplitz matrix product, T[r, i] = w[m + r - i]
            self._acc[:, n0 : n0 + m] += self._z[:, k0:n0] @ kernel
        else:
            # circular convolution of length 2m: outputs m..2m-1 see no wrap-around
            buf = self._pad.get(m)
            if buf is None:
                buf = self._pad[m] = np.zeros((self._nc, 2 * m))
            buf[:, :m] = self._z[:, k0:n0]
            zf = sfft.rfft(buf, axis=1)
            zf *= kernel
            self._acc[:, n0 : n0 + m] += sfft.irfft(zf, axis=1)[:, m:]
        self._F = self._acc[:, n0 : n0 + B].T

    def _square_kernel(self, level: int, m: int) -> NDArray:
        """Transposed Toeplitz block (small squares) or FFT of ``w[:2m]`` (large)."""
        hit = self._fft_cache.get(level)
        if hit is None:
            if m <= _DIRECT_MAX:
                idx = m + np.arange(m)[None, :] - np.arange(m)[:, None]  # [i, r] -> m + r - i
                hit = np.ascontiguousarray(self._w[idx])
            else:
                hit = sfft.rfft(self._w[: 2 * m])
            self._fft_cache[level] = hit
        return hit

    # ------------------------------------------------------------- per sample
    def step(self, x: ArrayLike) -> Any:
        """Process one sample and return the operator's output at that time.

        Parameters
        ----------
        x : float or array_like of shape `shape`
            The sample ``x_k``.

        Returns
        -------
        float or ndarray of shape `shape`
            ``y_k``.

        Examples
        --------
        >>> from fotf.operator import FractionalOperator
        >>> op = FractionalOperator(-1.0, 0.5)     # rectangle-rule integral
        >>> [op.step(1.0) for _ in range(3)]
        [0.5, 1.0, 1.5]
        """
        if self._scalar_fast and self._x0 is not None and isinstance(x, float | int):
            # fast path for scalar signals: no array conversions
            if not math.isfinite(x):
                raise ValueError(f"x must be finite, got {x}")
            i = self._i
            self._zb[i, 0] = x - self._x0[0]
            y = _near_step_scalar(self._w, self._zb, i, self._F)
            self._advance()
            return y
        xs = self._as_samples(x, "x", None)
        if self._x0 is None:
            self._x0 = xs.copy() if self._subtract else np.zeros(self._nc)
        z = xs - self._x0
        out = self._ybuf
        if self.alpha == 0.0:
            out = xs.copy()
            if self.method == "oustaloup":
                self._n += 1
            else:
                self._push(z)
        elif self.method == "oustaloup" and self._n == 0:
            # the filter starts at rest at t = 0: only the direct term acts
            out = self._gain * z
            self._zprev = z
            self._n += 1
        elif self.method == "oustaloup":
            _foh_filter(self._E, self._g0, self._g1, self._res, self._gain,
                        self._zprev, z, self._state, out)
            self._zprev = z
            self._n += 1
            out = out.copy()
        else:
            i = self._i
            self._zb[i] = z
            _near_step(self._w, self._zb, i, self._F, out)
            out = out.copy()
            self._advance()
        return float(out[0]) if self.shape == () else out.reshape(self.shape)

    def _push(self, z: NDArray[np.float64]) -> None:
        self._zb[self._i] = z
        self._advance()

    def _advance(self) -> None:
        self._i += 1
        self._n += 1
        if self._i == self._B:
            self._i = 0
            self._commit_z(self._zb.copy())

    def process(self, x: ArrayLike) -> NDArray[np.float64]:
        """Process a sequence of samples (same result as repeated :meth:`step`).

        Parameters
        ----------
        x : array_like, shape ``(n,) + shape``
            Consecutive samples.

        Returns
        -------
        ndarray, shape ``(n,) + shape``
            The outputs.

        Examples
        --------
        >>> import numpy as np
        >>> from fotf.operator import FractionalOperator
        >>> op = FractionalOperator(1.0, 0.1, method="flmm", definition="riemann-liouville")
        >>> t = 0.1 * np.arange(50)
        >>> y = op.process(t**2)               # BDF2 differentiates t^2 exactly (after start)
        >>> bool(np.allclose(y[3:], 2 * t[3:]))
        True
        """
        xa = np.asarray(x, dtype=float)
        if xa.ndim == 0 or xa.shape[1:] != self.shape:
            raise ValueError(f"x must have shape (n,) + {self.shape}, got {xa.shape}")
        n = xa.shape[0]
        out = np.empty((n, *self.shape))
        if self.method == "oustaloup" or self.alpha == 0.0:
            for k in range(n):
                out[k] = self.step(xa[k])
            return out
        flat = self._as_samples(xa, "x", n)
        outf = out.reshape(n, self._nc)
        k = 0
        while k < n and (self._i or self._x0 is None):
            outf[k] = np.asarray(self.step(xa[k])).reshape(self._nc)
            k += 1
        B = self._B
        yb = np.empty((B, self._nc))
        while k + B <= n:
            zb = flat[k : k + B] - self._x0
            _near_block(self._w, zb, self._F, yb)
            outf[k : k + B] = yb
            self._commit_z(zb)
            k += B
        while k < n:
            outf[k] = np.asarray(self.step(xa[k])).reshape(self._nc)
            k += 1
        return out

    # -------------------------------------------------------------- oustaloup
    def _setup_oustaloup(self) -> None:
        if self.alpha == 0.0:  # the identity: no filter state
            self._E = np.zeros(0)
            return
        # the shared Oustaloup kernel of fotf.approx; here as positive corners s + w
        ou = _oustaloup_frac(self.alpha, self.band, self.order)
        zeros, poles, gain = -ou.zeros.real, -ou.poles.real, ou.gain
        # s^r ~ gain * prod (s + z_k)/(s + p_k) = gain * (1 + sum_k res_k / (s + p_k))
        res = np.empty(poles.size)
        for k, p in enumerate(poles):
            others = np.delete(poles, k)
            res[k] = np.prod(zeros - p) / np.prod(others - p)
        x = poles * self.dt
        E = np.exp(-x)
        small = x < 1e-2
        # g0 = h (1 - e^-x)/x, g1 = h (x - 1 + e^-x)/x^2 (series for small x)
        g0 = np.where(small, 0.0, -np.expm1(-x) / np.where(small, 1.0, x))
        g1 = np.where(small, 0.0, (x + np.expm1(-x)) / np.where(small, 1.0, x) ** 2)
        xs = x[small]
        g0[small] = 1 - xs / 2 + xs**2 / 6 - xs**3 / 24 + xs**4 / 120 - xs**5 / 720
        g1[small] = 0.5 - xs / 6 + xs**2 / 24 - xs**3 / 120 + xs**4 / 720 - xs**5 / 5040
        self._E = E
        self._g0 = g0 * self.dt
        self._g1 = g1 * self.dt
        self._res = res
        self._gain = float(gain)
        self._E.setflags(write=False)
