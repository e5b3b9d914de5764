"""fotf: fractional-order transfer functions for python-control.

A fractional transfer function is a ratio of sums of terms ``a_k s^alpha_k``
with real orders. :class:`FOTF` evaluates exactly on the principal branch,
answers stability questions with Matignon's theorem, computes margins and
norms on the exact frequency response, and turns itself into ordinary
python-control systems through rational approximations.
"""

from .config import defaults, get_default, reset_defaults, set_defaults

# --- core: the FOTF class, parsing, arithmetic, stability -------------------
from .core import FOTF
from .interconnect import feedback, parallel, series
from .parse import FOTFParseError, fotf, parse
from .stability import StabilityResult, commensurate_order, poles, stability, zeros
from .symbolic import from_sympy, to_sympy
# --- end core ---------------------------------------------------------------

# --- frequency: margins and norms -------------------------------------------
from .margins import bandwidth, h2_norm, hinf_norm, margin, stability_margins
# --- end frequency ----------------------------------------------------------

# --- approximations, FOPID, discretisation ----------------------------------
from . import approx as _approx
from .approx import (
    ApproximationErrorData,
    ApproximationInfo,
    approximate,
    approximation_error,
    carlson,
    crone,
    matsuda,
    oustaloup,
    refined_oustaloup,
    to_ss,
)
from .discretize import discretize, discretize_ss
from .fopid import FOPID

# FOTF.approx / FOTF.to_ss live in fotf/approx.py (core.py is owned elsewhere)
FOTF.approx = _approx._approx_method
FOTF.to_ss = _approx._to_ss_method
# --- end approximations -----------------------------------------------------

# --- time domain: Mittag-Leffler, responses, FDEs, streaming operators ------
from .operator import FractionalOperator
from .timeresp import forced_response, impulse_response, step_response
from .mittag_leffler import mittag_leffler, mittag_leffler_derivative
from .laplace import inverse_laplace_response
from .fde import FDEResult, solve_fde
# --- end time domain --------------------------------------------------------

__all__ = [name for name in dir() if not name.startswith("_")]
