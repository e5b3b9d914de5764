"""python-control plumbing of :class:`~fotf.FOTF`: the :class:`control.LTI` base.

:class:`FractionalLTI` is the base class of :class:`~fotf.FOTF`. It makes a
fractional transfer function a SISO, continuous-time (``dt = 0``) python-control
system with a name and signal names, so that python-control's own functions that
only *evaluate* a system accept it: ``control.frequency_response(G, omega)``,
``control.evalfr``, ``control.dcgain``, ``control.poles``/``zeros`` and the
block-diagram functions ``control.series``, ``control.parallel`` and
``control.feedback`` (which call ``G * H``, ``G + H`` and ``G.feedback``).

What python-control cannot do with an FOTF is anything that needs a rational model:
time responses, margins computed from polynomials, conversions to
``StateSpace``/``TransferFunction``. Those functions send every argument through
``control.statesp._convert_to_statespace`` or
``control.xferfcn._convert_to_transfer_function``, which know only their own
classes, numbers and arrays and replace any error with a generic ``TypeError``
("Can't convert given type ..."). python-control 0.10.2 has no extension point
there; the only code of ours that runs is the conversion of the system to a number
(numpy's ``float(G)``/``complex(G)``), so :meth:`FractionalLTI.__float__` raises a
``TypeError`` that names the exact alternative, and Python shows it in the
traceback above python-control's message ("During handling of the above exception,
another exception occurred"). The ``LTI`` methods that would call those functions
(``G.step_response()``, ``G.bode_plot()``, ``G.to_tf()``, ...) are overridden here
to call the exact ``fotf`` functions or to refuse with that message. The mapping
is tabulated in the getting-started guide.
"""

from __future__ import annotations

from typing import Any

import control
import numpy as np
from numpy.typing import ArrayLike

from ._validate import _as_real_vector
from .config import get_default

__all__ = ["FractionalLTI", "PLOTS_NEED_RESPONSES", "RATIONAL_ONLY"]

#: what to call instead of the python-control functions that need a rational model
RATIONAL_ONLY = (
    "an FOTF is not a rational (state-space or polynomial) model, so python-control's "
    "time responses, polynomial margins and conversions cannot take it. Exact "
    "alternatives: fotf.step_response(G, timepts), fotf.impulse_response, "
    "fotf.forced_response (instead of control.*_response); fotf.stability_margins(L), "
    "fotf.margin(L) (instead of control.stability_margins/margin); fotf.feedback, "
    "fotf.series, fotf.parallel or G * H, G + H (instead of control.* with a "
    "TransferFunction/StateSpace on the left: convert it with fotf.fotf(H)); for a "
    "rational model, G.approx(...) (TransferFunction) or G.to_ss(...) (StateSpace)"
)


#: attributes of response data that python-control's plot functions read from
#: anything that is not a StateSpace or TransferFunction (bode_plot: plot_phase,
#: frdata; nichols_plot: magnitude; nyquist_plot: response)
_RESPONSE_ATTRIBUTES = frozenset({"plot_phase", "frdata", "magnitude", "phase", "response"})

#: what to call instead of python-control's frequency plots
PLOTS_NEED_RESPONSES = (
    "python-control's bode_plot, nyquist_plot and nichols_plot compute a response only "
    "for StateSpace/TransferFunction and read any other system as response data; call "
    "fotf.bode_plot(G), fotf.nyquist_plot(G) or fotf.nichols_plot(G) (python-control's "
    "signatures, exact responses), or pass G.frequency_response(omega) to control.bode_plot"
)


def _signal_names(value: Any, name: str) -> Any:
    """One signal name: ``None`` -> ``1`` (python-control's ``"u[0]"``), str or [str]."""
    if value is None:
        return 1
    if isinstance(value, str):
        return [value]
    if isinstance(value, (list, tuple)) and len(value) == 1 and isinstance(value[0], str):
        return list(value)
    raise TypeError(
        f"{name} must be one signal name (a str or a list of one str; an FOTF is SISO), "
        f"got {value!r}"
    )


class FractionalLTI(control.LTI):
    """SISO continuous-time :class:`control.LTI` base of :class:`~fotf.FOTF`.

    Subclasses implement ``__call__(s)`` (the exact value), ``dcgain`` and the
    arithmetic. This base gives them python-control's names and timebase, the
    ``squeeze`` convention, :meth:`frequency_response`, and routes the ``LTI``
    plotting and time-response methods to their exact ``fotf`` counterparts.

    Parameters
    ----------
    name : str, optional
        System name (default ``"sys[k]"``, python-control's counter).
    inputs, outputs : str or list of one str, optional
        Input and output signal names (default ``"u[0]"``, ``"y[0]"``).

    Examples
    --------
    >>> import control, fotf
    >>> G = fotf.fotf("1/(s^0.5 + 1)")
    >>> isinstance(G, control.LTI), G.isctime(), G.issiso()
    (True, True, True)
    """

    def __init__(
        self,
        name: str | None = None,
        inputs: str | list[str] | None = None,
        outputs: str | list[str] | None = None,
    ) -> None:
        if name is not None and not isinstance(name, str):
            raise TypeError(f"name must be a str or None, got {name!r}")
        control.LTI.__init__(
            self,
            inputs=_signal_names(inputs, "inputs"),
            outputs=_signal_names(outputs, "outputs"),
            states=None,
            name=name,
            dt=0,
        )

    # ------------------------------------------------------------ evaluation
    @staticmethod
    def _squeezed(value: np.ndarray, scalar: bool, squeeze: bool | None) -> Any:
        """python-control's ``squeeze`` convention for a SISO response.

        ``None`` or ``True``: the shape of the argument (a complex scalar for a
        scalar argument); ``False``: a ``(1, 1, ...)`` array indexed by output and
        input first.
        """
        if squeeze is None:
            squeeze = control.config.defaults["control.squeeze_frequency_response"]
        if squeeze is None or squeeze is True:
            return complex(value.ravel()[0]) if scalar else value
        if squeeze is False:
            return value.reshape((1, 1) + (() if scalar else value.shape))
        raise ValueError(f"squeeze must be None, True or False, got {squeeze!r}")

    def frequency_response(
        self,
        omega: ArrayLike | None = None,
        squeeze: bool | None = None,
        *,
        name: str | None = None,
    ) -> control.FrequencyResponseData:
        """Exact frequency response ``G(j omega)`` as python-control FRD.

        This is the method ``control.frequency_response(G, omega)`` calls; with a
        list of systems or for a default grid from the corner frequencies, see
        :func:`fotf.frequency_response`.

        Parameters
        ----------
        omega : array_like, optional
            Angular frequencies in rad/s (finite, >= 0), kept in the order given
            (:func:`fotf.frequency_response` sorts them, as python-control does for
            its systems). Default: ``freq.omega_num`` log-spaced points in
            ``freq.omega_limits`` (see :mod:`fotf.config`).
        squeeze : bool, optional
            python-control's ``squeeze`` for the arrays the FRD unpacks to.
        name : str, optional
            Name of the returned FRD; python-control's plots use it for legends.
            Default: the system's name if it was given, else ``"G"``.

        Returns
        -------
        control.FrequencyResponseData
            The values ``G(j omega)`` including the delay factor
            ``exp(-j omega tau)``; ``mag, phase, omega = frd`` unpacks as for
            python-control systems. It can be passed to ``control.bode_plot``,
            ``control.nyquist_plot`` and ``control.nichols_plot``.

        Examples
        --------
        >>> import numpy as np
        >>> from fotf import FOTF
        >>> G = FOTF([1.0], [0.0], [1.0, 1.0], [0.5, 0.0])
        >>> frd = G.frequency_response([0.1, 1.0, 10.0])
        >>> bool(np.allclose(frd.frdata[0, 0], G(1j * np.array([0.1, 1.0, 10.0]))))
        True
        """
        if omega is None:
            lo, hi = get_default("freq.omega_limits")
            omega_arr = np.logspace(np.log10(lo), np.log10(hi), get_default("freq.omega_num"))
        else:
            omega_arr = _as_real_vector(omega, "omega")
            if np.any(omega_arr < 0):
                raise ValueError(f"omega must be >= 0, got {omega_arr.min()}")
        if name is None:
            name = "G" if self._generic_name_check() else self.name
        if not isinstance(name, str):
            raise TypeError(f"name must be a string, got {name!r}")
        resp = np.asarray(self(1j * omega_arr), dtype=complex)
        return control.FrequencyResponseData(
            resp,
            omega_arr,
            name=name,
            return_magphase=True,
            squeeze=squeeze,
            inputs=self.input_labels,
            outputs=self.output_labels,
            plot_type="bode",
        )

    def _isstatic(self) -> bool:
        # python-control's name for "a constant gain" (used by its time responses)
        return bool(self.is_static())

    def bandwidth(self, dbdrop: float = -3) -> float:
        """First frequency where the gain drops `dbdrop` dB below the DC gain.

        Computed exactly by :func:`fotf.bandwidth` (``control.bandwidth(G)`` calls
        this method).

        Parameters
        ----------
        dbdrop : float, optional
            Negative drop in dB (default -3).

        Returns
        -------
        float
            The bandwidth in rad/s (conventions of :func:`control.bandwidth`).

        Examples
        --------
        >>> import control, fotf
        >>> round(float(control.bandwidth(fotf.fotf("1/(s+1)"))), 6)
        1.0
        """
        from .margins import bandwidth

        return bandwidth(self, dbdrop=dbdrop)

    def __getattr__(self, name: str) -> Any:
        # only reached for attributes that do not exist
        if name in _RESPONSE_ATTRIBUTES:
            raise AttributeError(
                f"{type(self).__name__!r} object has no attribute {name!r}: "
                + PLOTS_NEED_RESPONSES
            )
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    # ------------------------------------------- refused: needs a rational model
    def __float__(self) -> float:
        # numpy calls this when python-control tries to read a system as a gain
        raise TypeError(RATIONAL_ONLY)

    def __complex__(self) -> complex:
        raise TypeError(RATIONAL_ONLY)

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        # python-control's conversions call np.array(sys) on a system they do not know
        raise TypeError(RATIONAL_ONLY)

    def to_tf(self, *args: Any, **kwargs: Any) -> Any:
        """Refused: an FOTF has no exact rational model.

        Parameters
        ----------
        *args, **kwargs
            Ignored.

        Raises
        ------
        TypeError
            Always, naming ``G.approx(...)`` for a rational approximation.

        Examples
        --------
        >>> import fotf
        >>> fotf.fotf("1/(s^0.5 + 1)").to_tf()
        Traceback (most recent call last):
            ...
        TypeError: an FOTF is not a rational ...
        """
        raise TypeError(RATIONAL_ONLY)

    def initial_response(self, *args: Any, **kwargs: Any) -> Any:
        """Refused: an FOTF has no state vector to start from.

        Parameters
        ----------
        *args, **kwargs
            Ignored.

        Raises
        ------
        TypeError
            Always; use :func:`fotf.solve_fde` for a fractional differential
            equation with initial values, or ``G.to_ss(...)`` for a rational model.

        Examples
        --------
        >>> import fotf
        >>> fotf.fotf("1/(s^0.5 + 1)").initial_response()
        Traceback (most recent call last):
            ...
        TypeError: an FOTF has no state vector ...
        """
        raise TypeError(
            "an FOTF has no state vector for control.initial_response: use "
            "fotf.solve_fde for a fractional differential equation with initial values, "
            "or G.to_ss(...) for a rational state-space approximation"
        )

    def step_response(self, *args: Any, **kwargs: Any) -> Any:
        """Exact step response: :func:`fotf.step_response` (``G.step_response(...)``).

        Parameters
        ----------
        *args, **kwargs
            Passed to :func:`fotf.step_response`.

        Returns
        -------
        control.TimeResponseData
            As :func:`fotf.step_response`.

        Examples
        --------
        >>> import fotf
        >>> resp = fotf.fotf('1/(s + 1)').step_response([0.0, 1.0])
        >>> round(float(resp.outputs[-1]), 3)
        0.632
        """
        from .timeresp import step_response  # imported at call time (it imports fotf.core)

        return step_response(self, *args, **kwargs)

    def impulse_response(self, *args: Any, **kwargs: Any) -> Any:
        """Exact impulse response: :func:`fotf.impulse_response` (``G.impulse_response(...)``).

        Parameters
        ----------
        *args, **kwargs
            Passed to :func:`fotf.impulse_response`.

        Returns
        -------
        control.TimeResponseData
            As :func:`fotf.impulse_response`.

        Examples
        --------
        >>> import fotf
        >>> resp = fotf.fotf('1/(s + 1)').impulse_response([0.5, 1.0])
        >>> round(float(resp.outputs[-1]), 4)
        0.3679
        """
        from .timeresp import impulse_response  # imported at call time (it imports fotf.core)

        return impulse_response(self, *args, **kwargs)

    def forced_response(self, *args: Any, **kwargs: Any) -> Any:
        """Exact forced response: :func:`fotf.forced_response` (``G.forced_response(...)``).

        Parameters
        ----------
        *args, **kwargs
            Passed to :func:`fotf.forced_response`.

        Returns
        -------
        control.TimeResponseData
            As :func:`fotf.forced_response`.

        Examples
        --------
        >>> import fotf
        >>> resp = fotf.fotf('1/(s + 1)').forced_response([0.0, 1.0], [1.0, 1.0])
        >>> resp.outputs.shape
        (2,)
        """
        from .timeresp import forced_response  # imported at call time (it imports fotf.core)

        return forced_response(self, *args, **kwargs)

    def bode_plot(self, *args: Any, **kwargs: Any) -> Any:
        """Bode plot of the exact response: :func:`fotf.bode_plot` (``G.bode_plot(...)``).

        Parameters
        ----------
        *args, **kwargs
            Passed to :func:`fotf.bode_plot`.

        Returns
        -------
        control.ControlPlot
            As :func:`fotf.bode_plot`.

        Examples
        --------
        >>> import fotf
        >>> fotf.fotf('1/(s^0.5 + 1)').bode_plot().axes.shape
        (2, 1)
        """
        from .freqplot import bode_plot  # imported at call time (it imports fotf.core)

        return bode_plot(self, *args, **kwargs)

    def nyquist_plot(self, *args: Any, **kwargs: Any) -> Any:
        """Nyquist plot of the exact response: :func:`fotf.nyquist_plot` (``G.nyquist_plot(...)``).

        Parameters
        ----------
        *args, **kwargs
            Passed to :func:`fotf.nyquist_plot`.

        Returns
        -------
        control.ControlPlot
            As :func:`fotf.nyquist_plot`.

        Examples
        --------
        >>> import fotf
        >>> len(fotf.fotf('1/(s^0.5 + 1)').nyquist_plot().lines)
        1
        """
        from .freqplot import nyquist_plot  # imported at call time (it imports fotf.core)

        return nyquist_plot(self, *args, **kwargs)

    def nichols_plot(self, *args: Any, **kwargs: Any) -> Any:
        """Nichols plot of the exact response: :func:`fotf.nichols_plot` (``G.nichols_plot(...)``).

        Parameters
        ----------
        *args, **kwargs
            Passed to :func:`fotf.nichols_plot`.

        Returns
        -------
        control.ControlPlot
            As :func:`fotf.nichols_plot`.

        Examples
        --------
        >>> import fotf
        >>> len(fotf.fotf('1/(s^0.5 + 1)').nichols_plot().lines)
        1
        """
        from .freqplot import nichols_plot  # imported at call time (it imports fotf.core)

        return nichols_plot(self, *args, **kwargs)

